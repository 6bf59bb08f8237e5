"""Confidence intervals (dctvib.results.intervals): Wilson against scipy and the closed
form, bootstrap coverage on a known distribution, paired differences' identity."""

import numpy as np
import pytest

from dctvib.errors import InputError
from dctvib.results.intervals import (
    bootstrap_interval,
    paired_difference,
    samples_for_wilson_half_width,
    wilson_half_width,
    wilson_interval,
    z_value,
)


@pytest.mark.parametrize(("k", "n"), [(0, 10), (1, 10), (5, 10), (10, 10), (3, 400),
                                      (37, 1000)])
def test_wilson_matches_scipy(k, n):
    from scipy.stats import binomtest

    ref = binomtest(k, n).proportion_ci(0.95, method="wilson")
    lo, hi = wilson_interval(k, n)
    # the same closed form: round-off only
    assert lo == pytest.approx(ref.low, abs=1e-12)
    assert hi == pytest.approx(ref.high, abs=1e-12)


def test_wilson_closed_cases():
    # k = 0: [0, z^2 / (n + z^2)]; k = n: [n / (n + z^2), 1]
    z = z_value(0.95)
    assert z == pytest.approx(1.959963984540054, rel=1e-12)
    lo, hi = wilson_interval(0, 400)
    assert lo == pytest.approx(0.0, abs=1e-15)
    assert hi == pytest.approx(z * z / (400 + z * z), rel=1e-12)
    lo, hi = wilson_interval(400, 400)
    assert lo == pytest.approx(400 / (400 + z * z), rel=1e-12)
    assert hi == pytest.approx(1.0, abs=1e-15)
    lo, hi = wilson_interval(np.array([0, 5]), np.array([10, 10]))
    assert lo.shape == (2,)
    assert wilson_half_width(0.5, 10) == pytest.approx((hi[1] - lo[1]) / 2, rel=1e-12)


def test_sample_size_for_a_stated_width_is_the_fewest_that_gives_it():
    for w, p in ((0.05, 0.5), (0.02, 0.1), (0.01, 0.0)):
        n = samples_for_wilson_half_width(w, p)
        assert wilson_half_width(p, n) <= w < wilson_half_width(p, n - 1)
    # Wald's z^2 p (1-p) / w^2 = 384.1 at p = 0.5, w = 0.05; Wilson's is close below it
    assert samples_for_wilson_half_width(0.05) == pytest.approx(381, abs=3)
    with pytest.raises(InputError) as e:
        samples_for_wilson_half_width(0.0)
    assert e.value.field == "half_width"


def test_bootstrap_mean_interval_covers_the_true_mean_at_about_its_level():
    # 300 normal samples of size 60, true mean 1: a 95 % interval misses in about 5 %;
    # percentile intervals undercover slightly at n = 60 (about 94 %): accept 90-98 %
    rng = np.random.default_rng(7)
    hits = 0
    reps = 300
    for r in range(reps):
        x = rng.normal(1.0, 2.0, 60)
        iv = bootstrap_interval(x, "mean", resamples=500, seed=r)
        hits += iv.low <= 1.0 <= iv.high
    assert 0.90 <= hits / reps <= 0.98


def test_bootstrap_interval_width_matches_the_normal_theory():
    # the mean's interval is about +-1.96 sigma / sqrt(n) wide for a large sample
    x = np.random.default_rng(1).normal(0.0, 1.0, 4000)
    iv = bootstrap_interval(x, "mean", resamples=2000, seed=0)
    assert iv.half_width == pytest.approx(1.96 / np.sqrt(4000), rel=0.1)
    assert iv.value == pytest.approx(np.mean(x), rel=1e-12)
    p95 = bootstrap_interval(x, "p95", seed=0)
    assert p95.low < 1.6449 < p95.high  # the normal's 95th percentile


def test_paired_difference_of_identical_samples_is_exactly_zero():
    x = np.random.default_rng(3).exponential(1.0, 200)
    for name in ("mean", "p50", "p95"):
        for rel in (False, True):
            d = paired_difference(x, x.copy(), name, relative=rel)
            assert (d.value, d.low, d.high) == (0.0, 0.0, 0.0)  # same rows both sides
            assert d.includes_zero


def test_paired_difference_sees_a_shift_the_unpaired_spread_would_hide():
    rng = np.random.default_rng(5)
    b = rng.normal(10.0, 3.0, 100)
    a = b + 0.1 + rng.normal(0.0, 0.01, 100)  # shifted by 0.1, spread 3
    d = paired_difference(a, b, "mean")
    assert d.low > 0.05 and d.high < 0.15
    assert not d.includes_zero
    r = paired_difference(a, b, "mean", relative=True)
    assert r.value == pytest.approx(d.value / np.mean(b), rel=1e-12)


def test_paired_difference_is_seeded_and_checks_its_input():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=50), rng.normal(size=50)
    assert paired_difference(a, b, seed=4) == paired_difference(a, b, seed=4)
    with pytest.raises(InputError) as e:
        paired_difference(a, b[:-1])
    assert e.value.field == "b"
    with pytest.raises(InputError) as e:
        paired_difference(a, b, "p99")
    assert e.value.field == "statistic"
    with pytest.raises(InputError) as e:
        bootstrap_interval(a, level=1.5)
    assert e.value.field == "level"
    with pytest.raises(InputError) as e:
        bootstrap_interval(np.array([1.0, np.nan]))
    assert e.value.field == "x"


@pytest.mark.parametrize("n", [2, 7, 400, 401])
def test_statistics_from_one_sort_are_numpys(n):
    from dctvib.results.intervals import _sorted_statistics, statistic

    x = np.random.default_rng(n).lognormal(size=n)
    got = _sorted_statistics(np.sort(x), ("mean", "p50", "p95"))
    for name, v in got.items():
        # the same linear interpolation between order statistics: round-off only
        assert v == pytest.approx(statistic(x, name), rel=1e-14)


def test_paired_statistics_give_each_side_its_own_bootstrap_interval():
    from dctvib.results.intervals import paired_statistics

    rng = np.random.default_rng(11)
    a, b = rng.gamma(2.0, size=120), rng.gamma(2.5, size=120)
    r = paired_statistics(a, b, ("mean", "p95"), resamples=500, seed=3)
    for name in ("mean", "p95"):
        # the same seed draws the same rows: each side is the one-sample interval (to
        # the round-off of a mean summed in another order: sorted or not)
        for side, x in (("a", a), ("b", b)):
            one = bootstrap_interval(x, name, resamples=500, seed=3)
            got = r[name][side]
            assert (got.value, got.low, got.high) == pytest.approx(
                (one.value, one.low, one.high), rel=1e-12)
        assert r[name]["difference"].value == pytest.approx(
            r[name]["a"].value - r[name]["b"].value, rel=1e-12)
    z = paired_statistics(a, np.zeros(120), ("mean",), resamples=200)["mean"]
    assert z["relative"] is None  # no relative difference to a zero statistic
