"""Monte Carlo engagements compared like with like: the same random inputs with and
without harmonics (paired differences with bootstrap intervals), probabilities with
Wilson intervals, outputs that mean what they say (NaN not -1, the repr's numbers)."""

import json
import math

import numpy as np
import pytest

from dctvib.results.intervals import wilson_interval
from dctvib.timedomain.engagement import monte_carlo, prepare
from dctvib.timedomain.engagement.result import MonteCarloResult
from dctvib.timedomain.engagement.run import _mc_stats, _samples, _without_harmonics


@pytest.fixture(scope="module")
def mc():
    return monte_carlo(prepare("single", 4, "inline4", 100.0, 100.0), 24, seed=2)


def test_harmonics_off_on_both_sides_gives_exactly_zero_differences():
    setup = prepare("single", 4, "inline4", 100.0, 100.0, harmonics=False)
    theta, psi = _samples(setup, 12, 1)
    st, on = _mc_stats(setup, theta, psi)
    st_off, off = _mc_stats(_without_harmonics(setup), theta, psi)
    mc = MonteCarloResult(on, st, dict(setup.info), 1, st_off, off)
    c = mc.comparison(resamples=200)
    assert (c[["difference", "difference_low", "difference_high"]].to_numpy() == 0).all()
    assert not c.detectable.any()
    # the dog offset matters without harmonics: the samples are not all one value
    assert np.ptp(on["complete_time_s"]) > 0
    assert (mc.comparison(("complete_time_s",), resamples=200).difference == 0).all()


def test_comparison_pairs_the_same_inputs_and_its_numbers_are_the_samples(mc):
    assert (mc.samples.crank_angle_rad == mc.baseline_samples.crank_angle_rad).all()
    assert (mc.samples.dog_offset_rad == mc.baseline_samples.dog_offset_rad).all()
    c = mc.comparison(resamples=300).set_index(["metric", "statistic"])
    a = mc.samples.sync_time_s.to_numpy()
    b = mc.baseline_samples.sync_time_s.to_numpy()
    row = c.loc["sync_time_s", "p95"]
    assert row.with_harmonics == pytest.approx(np.percentile(a, 95), rel=1e-12)
    assert row.without_harmonics == pytest.approx(np.percentile(b, 95), rel=1e-12)
    assert row.difference == pytest.approx(row.with_harmonics - row.without_harmonics,
                                           rel=1e-12)
    assert row.difference_low <= row.difference <= row.difference_high
    assert row.detectable == (not row.difference_low <= 0 <= row.difference_high)
    assert row.relative == pytest.approx(row.difference / row.without_harmonics, rel=1e-12)
    m = c.loc["sync_time_s", "mean"]
    assert m.difference == pytest.approx(np.mean(a) - np.mean(b), rel=1e-12)
    assert set(c.index.get_level_values(0)) >= {"friction_work_j", "clash_probability",
                                                "premature_unblock_probability"}


def test_probabilities_carry_wilson_intervals(mc):
    p = mc.probabilities().set_index(["event", "harmonics"])
    for ev in ("clash", "premature_unblock"):
        k = int(mc.samples[ev].sum())
        lo, hi = wilson_interval(k, 24)
        assert p.loc[(ev, True), "probability_low"] == lo
        assert p.loc[(ev, True), "probability_high"] == hi
        assert mc.statistics[f"{ev}_probability_ci95"] == [lo, hi]
    assert mc.statistics["sync_time_s"]["p50"] == pytest.approx(
        np.median(mc.samples.sync_time_s), rel=1e-12)


def test_repr_says_its_numbers(mc):
    text = repr(mc)
    assert text.startswith("<MonteCarloResult: 24 engagements, seed 2, paired without "
                           "harmonics>")
    st = mc.statistics
    assert f"p95 {st['sync_time_s']['p95']:.4g} s" in text
    lo, hi = st["clash_probability_ci95"]
    assert f"P(clash): {st['clash_probability']:.4g} (95 % Wilson [{lo:.3g}, {hi:.3g}])" \
        in text
    from dctvib.results.result_repr import MAX_LINES

    assert len(text.splitlines()) <= MAX_LINES  # as concise as every result's repr


def test_no_premature_unblock_gives_nan_and_json_null():
    from dctvib.timedomain.engagement import engagement

    r = engagement("single", 4, "inline4", 100.0, 100.0, sample_interval=None,
                   compare=False)
    assert r.summary["premature_unblock"] is False
    assert math.isnan(r.summary["premature_unblock_time_s"])
    assert json.loads(json.dumps(r.to_dict()))["premature_unblock_time_s"] is None


def test_ecdf_plot_draws_both_sides(mc):
    import matplotlib

    matplotlib.use("Agg")
    axes = mc.plot_ecdf()
    assert len(axes) == 2
    for ax in axes:
        lines = [ln for ln in ax.get_lines() if ln.get_label() in ("with harmonics",
                                                                  "without harmonics")]
        assert len(lines) == 2
        y = lines[0].get_ydata()
        assert y[-1] == 1.0 and len(y) == 24
    import matplotlib.pyplot as plt

    plt.close("all")


def test_without_harmonics_the_crank_angle_does_not_matter_and_the_dog_offset_does():
    base = _without_harmonics(prepare("single", 4, "inline4", 100.0, 100.0))
    _, t = _mc_stats(base, np.array([0.0, 1.0, 3.0, 7.0, 0.0]),
                     np.array([0.01, 0.01, 0.01, 0.01, -0.04]))
    for c in ("sync_time_s", "friction_work_j", "dog_contact_slip_rad_s",
              "complete_time_s"):
        assert np.ptp(t[c].to_numpy()[:4]) == 0.0, c  # the same computation bit for bit
    assert t.complete_time_s[4] != t.complete_time_s[0]


def test_statistics_of_engagements_whose_rings_never_blocked_give_nan_quietly(mc):
    import warnings

    from dctvib.timedomain.engagement.run import statistics

    tab = mc.samples.copy()
    tab["min_lock_ratio"] = np.nan
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "All-NaN slice" RuntimeWarning on stderr
        st = statistics(tab)
    assert math.isnan(st["min_lock_ratio"])
    tab.loc[3, "min_lock_ratio"] = -0.2
    assert statistics(tab)["min_lock_ratio"] == -0.2
