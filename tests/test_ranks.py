"""Ranks and Spearman's rho in numpy (``analysis.ranks``) against SciPy's, ties and NaN
included; the design sweep's Latin hypercube (``design_sweep.sampling``) against SciPy's
``qmc.LatinHypercube``, value for value."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.stats import qmc, rankdata, spearmanr

from dctvib.linear.design_sweep.sampling import latin_hypercube
from dctvib.results.ranks import average_ranks, spearman_rho

# few distinct values: many ties; NaN now and then
_values = st.sampled_from([-1.5, 0.0, 0.0, 2.0, 3.25, 1e9, float("nan")])


@settings(max_examples=200, deadline=None)
@given(arrays(float, st.tuples(st.integers(1, 4), st.integers(1, 9)), elements=_values),
       st.sampled_from([0, 1, -1]))
def test_average_ranks_are_scipys(a, axis):
    assert np.array_equal(average_ranks(a, axis=axis), rankdata(a, axis=axis),
                          equal_nan=True)


def test_ties_share_the_mean_of_their_ranks():
    assert average_ranks([10.0, 20.0, 10.0, 5.0, 20.0, 20.0]).tolist() == [
        2.5, 5.0, 2.5, 1.0, 5.0, 5.0]


@settings(max_examples=100, deadline=None)
@given(arrays(float, st.integers(3, 40), elements=st.floats(-1e6, 1e6)),
       st.integers(0, 2 ** 32 - 1))
def test_spearman_rho_is_scipys(x, seed):
    y = np.random.default_rng(seed).permutation(x) + np.arange(x.size) % 3
    if np.ptp(x) == 0 or np.ptp(y) == 0:
        return  # undefined (the design sweep reports 0 for a constant column)
    assert spearman_rho(x, y) == pytest.approx(spearmanr(x, y).statistic, rel=1e-12,
                                               abs=1e-15)


def test_a_monotone_relation_has_rho_one():
    x = np.linspace(0.1, 5.0, 17)
    assert spearman_rho(x, np.exp(x)) == pytest.approx(1.0, abs=1e-15)
    assert spearman_rho(x, -x ** 3) == pytest.approx(-1.0, abs=1e-15)


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 300), st.integers(1, 8), st.integers(0, 2 ** 32 - 1))
def test_latin_hypercube_is_scipys_value_for_value(n, d, seed):
    assert np.array_equal(latin_hypercube(n, d, seed),
                          qmc.LatinHypercube(d=d, seed=seed).random(n))


def test_each_stratum_holds_exactly_one_point():
    u = latin_hypercube(50, 3, seed=4)
    assert u.shape == (50, 3) and np.all((u >= 0) & (u < 1))
    for k in range(3):
        assert sorted(np.floor(u[:, k] * 50).astype(int)) == list(range(50))
