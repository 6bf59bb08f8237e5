"""Design-sweep sampling plans sample every dimension independently of the others:
rank correlations near zero, Latin-hypercube and Sobol' stratification per dimension and
per pair, the grid the full Cartesian product. A plan that gives every parameter the same
unit samples (or ties them together) must fail here, since the rank-correlation
sensitivities built on it would then mean nothing."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.stats import spearmanr

from dctvib.linear.design_sweep import DesignSpace, Dimension, Sampling, Scale, design_sweep

# four dimensions, linear and log, different ranges
DIMS = (Dimension("K1", 500.0, 50_000.0, Scale.LOG), Dimension("C1", 0.0, 10.0),
        Dimension("K5", 600.0, 2400.0), Dimension("J1", 0.05, 0.5, Scale.LOG))
SPACE = DesignSpace(DIMS)


def to_unit(dim, x):
    """Inverse of the range map, written out: linear (x - lo) / (hi - lo), log
    ln(x / lo) / ln(hi / lo)."""
    x = np.asarray(x, float)
    if dim.scale is Scale.LOG:
        return np.log(x / dim.low) / math.log(dim.high / dim.low)
    return (x - dim.low) / (dim.high - dim.low)


def unit_samples(s):
    return np.column_stack([to_unit(d, s[d.symbol]) for d in DIMS])


N = 2048
# independent continuous samples: Spearman's rho ~ N(0, 1/(N-1)), sd 0.022 for N = 2048;
# 0.11 is 5 sd (a false alarm once in ~2e6 per pair); identical dimensions give rho = 1
RHO_MAX = 5.0 / math.sqrt(N - 1)


@pytest.mark.parametrize("method", [Sampling.LHS, Sampling.SOBOL, Sampling.RANDOM])
def test_dimensions_are_uncorrelated(method):
    s = SPACE.sample(N, method, seed=3)
    assert set(s) == {d.symbol for d in DIMS}
    u = unit_samples(s)
    assert u.shape == (N, 4)
    assert np.all((u >= 0.0) & (u <= 1.0))  # within the ranges
    for a, b in itertools.combinations(range(4), 2):
        rho = spearmanr(u[:, a], u[:, b]).statistic
        assert abs(rho) < RHO_MAX, (method, DIMS[a].symbol, DIMS[b].symbol, rho)
    # not the same samples in another order either: the 2-D occupancy of an 8 x 8 grid of
    # cells is near uniform (N / 64 = 32 per cell, Poisson sd 5.7; < 8 or > 60 is > 4 sd;
    # LHS and Sobol' are more even still). Identical or sorted-together dimensions fill
    # only the diagonal (0 in 56 cells).
    for a, b in itertools.combinations(range(4), 2):
        counts, _, _ = np.histogram2d(u[:, a], u[:, b], bins=8, range=[[0, 1], [0, 1]])
        assert counts.min() >= 8 and counts.max() <= 60, (method, a, b, counts)


def test_latin_hypercube_one_sample_per_stratum_per_dimension():
    n = 500
    u = unit_samples(SPACE.sample(n, Sampling.LHS, seed=11))
    strata = np.floor(u * n).astype(int)
    for j in range(4):
        # exactly one sample in each of the n strata [k/n, (k+1)/n) of every dimension
        assert sorted(strata[:, j]) == list(range(n)), DIMS[j].symbol
    # and the strata are permuted independently across dimensions: the stratum indices of
    # two dimensions are far from identical (or reversed) orders
    for a, b in itertools.combinations(range(4), 2):
        assert abs(spearmanr(strata[:, a], strata[:, b]).statistic) < 5 / math.sqrt(n - 1)


def test_sobol_is_a_net_per_dimension_and_per_pair():
    """Scrambled Sobol' with N = 2^m points: every dimension has one point in each of the
    N intervals of length 1/N (a (0, m, 1)-net); the first two dimensions form a
    (0, m, 2)-net: each box of size 2^-a x 2^-(m-a) holds exactly one point."""
    m = 8
    n = 2 ** m
    u = unit_samples(SPACE.sample(n, Sampling.SOBOL, seed=5))
    for j in range(4):
        assert sorted(np.floor(u[:, j] * n).astype(int)) == list(range(n))
    for a_bits in range(m + 1):
        ia = np.floor(u[:, 0] * 2 ** a_bits).astype(int)
        ib = np.floor(u[:, 1] * 2 ** (m - a_bits)).astype(int)
        assert len(set(zip(ia, ib, strict=True))) == n, a_bits


@pytest.mark.parametrize("n", [2, 5])
def test_grid_is_the_full_cartesian_product(n):
    s = SPACE.sample(n, Sampling.GRID)
    values = {d.symbol: np.asarray(s[d.symbol]) for d in DIMS}
    assert all(len(v) == n ** 4 for v in values.values())
    # expected axis values, written out: n points from low to high, evenly in the value or
    # in its logarithm
    axes = []
    for d in DIMS:
        k = np.arange(n) / (n - 1)
        axes.append(d.low * (d.high / d.low) ** k if d.scale is Scale.LOG
                    else d.low + k * (d.high - d.low))
    expected = set(itertools.product(*[range(n)] * 4))
    got = set()
    for row in zip(*(values[d.symbol] for d in DIMS), strict=True):
        # nearest axis value (the two maps agree to ~1e-13 relative; axis points are
        # at least 1/(n-1) of the range apart)
        idx = tuple(int(np.argmin(np.abs(ax - x))) for ax, x in zip(axes, row, strict=True))
        for ax, i, x in zip(axes, idx, row, strict=True):
            assert x == pytest.approx(ax[i], rel=1e-12, abs=1e-12)
        got.add(idx)
    assert got == expected  # every combination exactly once (n^4 rows, n^4 distinct)


def test_sweep_samples_designs_independently():
    """The sweep itself (not only the space) hands the evaluation independent samples."""
    res = design_sweep("single", SPACE, 512, sampling=Sampling.LHS, seed=2)
    u = unit_samples(res.samples)
    for a, b in itertools.combinations(range(4), 2):
        assert abs(spearmanr(u[:, a], u[:, b]).statistic) < 5 / math.sqrt(511)
