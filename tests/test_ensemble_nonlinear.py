"""The shipped nonlinear-damper cache (Figs. 12-13 on every ensemble set): it answers the
shipped ensembles, matches a recomputation on a few members, and its per-set verdicts equal
a loop of the nonlinear section's single-set tests."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.calibration.ensemble import load_ensemble
from dctvib.findings import nonlinear_ensemble as nle

MODELS = ("single", "dual")


@pytest.fixture(scope="module")
def shipped():
    ens = {m: load_ensemble(m) for m in MODELS}
    n = min(e.size for e in ens.values())
    return {m: e.overrides(np.arange(n)) for m, e in ens.items()}, n, nle.load_cached()


def test_cache_answers_the_shipped_ensembles(shipped):
    members, n, cache = shipped
    assert cache.n == n >= 200
    assert cache.inputs == nle.inputs_fingerprint(members, n), (
        f"stale cache: rerun '{nle.COMMAND}'")
    for m in MODELS:
        for v, _, _ in nle.VARIANTS:
            assert set(cache.data[m][v]) == {"angle_p2p_rad", "acceleration_p2p_rad_s2",
                                              "stable", "residual"}
            assert cache.data[m][v]["angle_p2p_rad"].shape == (n,)


@pytest.mark.parametrize("model,k", [("single", 0), ("dual", 137)])
def test_cache_matches_a_recomputation(shipped, model, k):
    """2e-5 relative: the harmonics are raised until the peak-to-peak values change by
    < 1e-5 (htol), so a recomputation that lands on another H (round-off of another
    numpy / BLAS) agrees to that; with the same H, to the 12 stored digits."""
    members, _, cache = shipped
    got = nle.solve_member(model, {p: v[k] for p, v in members[model].items()})
    for v, _, _ in nle.VARIANTS:
        for f in ("angle_p2p_rad", "acceleration_p2p_rad_s2"):
            assert got[v][f] == pytest.approx(cache.data[model][v][f][k], rel=2e-5), (v, f)
        assert got[v]["stable"] == cache.data[model][v]["stable"][k]


def test_verdicts_equal_a_loop_of_single_set_tests(shipped):
    _, n, cache = shipped
    batched = nle.nonlinear_verdicts(cache)
    kinds = ("alt1", "alt2", "alt3", "alt4")
    for k in range(0, n, 17):
        d = {m: {v: {f: float(a[k]) for f, a in fl.items()} for v, fl in cache.data[m].items()}
             for m in MODELS}
        ratios = [max(d[m][q]["angle_p2p_rad"] for q in kinds)
                  / min(d[m][q]["angle_p2p_rad"] for q in kinds) for m in MODELS]
        strong = all(r >= nle.STRONG_VARIATION_RATIO for r in ratios)
        below = all(d["dual"][q][f] < d["single"][q][f] for q in ("linear", *kinds)
                    for f in ("angle_p2p_rad", "acceleration_p2p_rad_s2"))
        stable = all(d[m][q]["stable"] == 1.0 for m in MODELS for q in ("linear", *kinds))
        assert batched["nonlinear_strong_variation"][0][k] == strong
        assert batched["nonlinear_strong_variation"][1][k] == pytest.approx(min(ratios))
        assert batched["nonlinear_dual_below"][0][k] == below
        assert batched["nonlinear_stable"][0][k] == stable


def test_cache_toml_round_trip(shipped, tmp_path):
    _, _, cache = shipped
    p = tmp_path / "c.toml"
    p.write_text(cache.to_toml(), encoding="utf-8")
    back = nle.load_cached(p)
    assert back.inputs == cache.inputs and back.n == cache.n
    for m in MODELS:
        for v, _, _ in nle.VARIANTS:
            np.testing.assert_array_equal(back.data[m][v]["angle_p2p_rad"],
                                          cache.data[m][v]["angle_p2p_rad"])


def test_unreadable_cache_is_an_input_error(tmp_path):
    from dctvib.errors import InputError

    p = tmp_path / "bad.toml"
    p.write_text("[meta]\nn = 3\n", encoding="utf-8")
    with pytest.raises(InputError):
        nle.load_cached(p)


def test_reading_verdicts_equal_the_sections_test_per_set(shipped):
    """Batched over the sets against the hysteresis section's own single-set test
    (model_forms.nonlinear_findings_by_reading on a per-set table)."""
    import pandas as pd

    from dctvib.calibration.model_forms import nonlinear_findings_by_reading

    members, n, cache = shipped
    rd = nle.load_cached(which="readings")
    assert rd.n == n and rd.inputs == nle.inputs_fingerprint(members, n,
                                                             nle.READING_VARIANTS)
    got = nle.reading_verdicts(cache, rd)
    for k in range(0, n, 23):
        rows = []
        for reading in ("sign", "drive-coast", "stage"):
            for m in MODELS:
                for kind in ("linear", "alt1", "alt2", "alt3", "alt4"):
                    src = (rd.data[m][f"{kind}_{reading}"] if reading != "sign"
                           and kind in ("alt3", "alt4") else cache.data[m][kind])
                    rows.append({"reading": reading, "model": m, "damper": kind,
                                 "angle_p2p_rad": float(src["angle_p2p_rad"][k])})
        res = nonlinear_findings_by_reading(pd.DataFrame(rows))
        assert got["readings_strong_variation"][0][k] == all(v["strong"] for v in res.values())
        assert got["readings_dual_below"][0][k] == all(v["dual_below"] for v in res.values())
        ratio = min(min(v["ratio_single"], v["ratio_dual"]) for v in res.values())
        assert got["readings_strong_variation"][1][k] == pytest.approx(ratio, rel=1e-12)


def test_readings_cache_matches_a_recomputation(shipped):
    """As the findings cache: 2e-5 covers another converged H (htol 1e-5)."""
    members, _, _ = shipped
    rd = nle.load_cached(which="readings")
    k = 61
    got = nle.solve_member("single", {p: v[k] for p, v in members["single"].items()},
                           variants=nle.READING_VARIANTS)
    for v, *_ in nle.READING_VARIANTS:
        assert got[v]["angle_p2p_rad"] == pytest.approx(rd.data["single"][v]["angle_p2p_rad"][k],
                                                        rel=2e-5), v
