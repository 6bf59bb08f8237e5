"""The ensemble verdicts (dctvib.findings.verdicts) beyond their agreement with
the report's (tests/test_ensemble.py): each finding's verdict and metric against the rule
written out here set by set, on peak-to-peak tables built to sit on the thresholds
(ties, 0.35 and 0.65, a ratio of exactly 1); the peak-to-peak of every study variant
against one steady-state solution of that variant alone; the tables a user reads."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib import powertrain
from dctvib.errors import ParameterError
from dctvib.findings import verdicts as vd
from dctvib.findings.verdicts import (
    FINDINGS,
    QUANTITIES,
    evaluate_findings,
    study_p2p,
)
from dctvib.linear.steady_state import steady_state
from dctvib.parameters import GEARS, load_parameter_set, operating_point

MODELS = ("single", "dual")
A, V, ACC = QUANTITIES
WIDTH = {"fig7": 3, "fig9": 6, "fig10": 4, "fig11": 5}


def _tables(rows):
    """``rows[set][study][model][quantity]`` -> study_p2p's ``{study: {model: {q: (N, k)}}}``."""
    return {s: {m: {q: np.array([r[s][m][q] for r in rows], float) for q in QUANTITIES}
                for m in MODELS} for s in WIDTH}


def _uniform(values):
    """The same row for every model and quantity."""
    return {m: {q: list(values) for q in QUANTITIES} for m in MODELS}


def _set_holding():
    """Every finding holds, each on its threshold: inline4 tied with the V8 (argmax keeps
    the first), the V8 ratio 0.35 and 0.65, C1 with two equal values (non-decreasing),
    the dual 0.999 of the single at most."""
    r = {"fig7": {"single": {A: [4.0, 1.1, 4.0], V: [4.0, 2.0, 2.0], ACC: [8.0, 1.5, 2.0]},
                  "dual": {A: [2.0, 1.0, 1.4], V: [2.0, 1.0, 1.3], ACC: [4.0, 1.0, 1.2]}},
         "fig9": _uniform([1.0, 1.5, 2.0, 2.5, 3.0, 6.0]),
         "fig10": _uniform([1.0, 2.0, 3.0, 4.0]),
         "fig11": _uniform([1.0, 1.0, 2.0, 3.0, 4.0])}
    for s in ("fig9", "fig10", "fig11"):  # dual 0.999 of the single
        r[s]["dual"] = {q: [0.999 * x for x in r[s]["single"][q]] for q in QUANTITIES}
    return r


def _set_failing():
    """Every finding fails, each just beside its threshold."""
    r = {"fig7": {"single": {A: [4.0, 1.0, 2.0], V: [4.0, 1.0, 2.0], ACC: [4.0, 1.0, 2.0]},
                  # inline4 below the inline6 in one quantity of one model only
                  "dual": {A: [0.698, 0.2, 0.698], V: [0.5, 0.6, 0.7], ACC: [2.0, 1.0, 0.7]}},
         # one tie of consecutive gears: not strictly rising
         "fig9": _uniform([1.0, 2.0, 2.0, 3.0, 4.0, 5.0]),
         # soft equal to stiff (not below); the largest K1 not the largest response
         "fig10": _uniform([1.0, 3.0, 3.0, 4.0]),
         "fig11": _uniform([1.0, 2.0, 1.5, 3.0, 4.0])}
    for s in ("fig9", "fig10"):
        r[s]["dual"] = {q: [0.5 * x for x in r[s]["single"][q]] for q in QUANTITIES}
    # the dual equal to the single in one variant (not below)
    r["fig11"]["dual"] = {q: [0.5, 0.5, 0.5, 3.0, 2.0] for q in QUANTITIES}
    # the stiffest damper the largest in every quantity but one
    r["fig10"]["dual"][ACC] = [1.0, 3.0, 5.0, 4.0]
    return r


def _random_set(rng):
    return {s: {m: {q: list(rng.uniform(0.5, 2.0, k)) for q in QUANTITIES} for m in MODELS}
            for s, k in WIDTH.items()}


def _steps(row):
    """Consecutive pairs (a, b) of a row."""
    return zip(row[:-1], row[1:], strict=True)


def _rule(r):
    """Each finding's (holds, metric) for one set, from the statements of FINDINGS."""
    out = {}
    f7 = r["fig7"]
    ok, met = True, np.inf
    for m in MODELS:
        for q in QUANTITIES:
            p = f7[m][q]
            ok &= p[0] >= max(p[1:])  # inline4 the largest (a tie counts: first index)
            met = min(met, p[0] / max(p[1:]))
    out["fig7_inline4_largest"] = (ok, met)
    ratios = [f7["dual"][q][2] / f7["single"][q][2] for q in QUANTITIES]
    out["fig7c_v8_half"] = (all(0.35 <= x <= 0.65 for x in ratios), ratios[0])
    f9 = r["fig9"]
    out["fig9_gear_trend"] = (
        all(b > a for m in MODELS for a, b in _steps(f9[m][A])),
        min(b / a for m in MODELS for a, b in _steps(f9[m][A])))
    f10 = r["fig10"]
    out["fig10_soft_isolates"] = (
        all(max(f10[m][A][:2]) < min(f10[m][A][2:]) for m in MODELS),
        max(max(f10[m][A][:2]) / min(f10[m][A][2:]) for m in MODELS))
    K1 = operating_point()["K1_values_n_m_per_rad"]
    out["fig10d_stiff_worst"] = (
        all(int(np.argmax(f10[m][q])) == 3 for m in MODELS for q in QUANTITIES),
        K1[int(np.argmax(f10["single"][A]))])
    f11 = r["fig11"]
    out["fig11_c1_increases"] = (
        all(b >= a for m in MODELS for a, b in _steps(f11[m][A])),
        min(b / a for m in MODELS for a, b in _steps(f11[m][A])))
    ratio = [d / s for k in WIDTH for d, s in zip(r[k]["dual"][A], r[k]["single"][A], strict=True)]
    out["dual_below_single"] = (all(x < 1 for x in ratio), max(ratio))
    return out


def test_each_finding_is_its_rule_set_by_set(monkeypatch):
    rng = np.random.default_rng(3)
    rows = [_set_holding(), _set_failing()] + [_random_set(rng) for _ in range(6)]
    monkeypatch.setattr(vd, "study_p2p", lambda members, params: _tables(rows))
    res = evaluate_findings({"single": {}, "dual": {}})
    assert res.n_sets == len(rows)
    assert [f.key for f in res.findings] == list(FINDINGS)
    for f in res.findings:
        assert (f.statement, f.metric_name) == FINDINGS[f.key]
        assert f.holds.dtype == bool and f.metric.dtype == float
    want = [_rule(r) for r in rows]
    for f in res.findings:
        assert f.holds.tolist() == [w[f.key][0] for w in want], f.key
        np.testing.assert_allclose(f.metric, [w[f.key][1] for w in want], rtol=1e-15,
                                   err_msg=f.key)
    assert all(bool(f.holds[0]) for f in res.findings)  # the set built to hold
    assert not any(bool(f.holds[1]) for f in res.findings)  # the set built to fail
    # the thresholds themselves: the V8 at 0.35 and 0.65, the tie of inline4 (ratio 1)
    assert res["fig7c_v8_half"].metric[0] == pytest.approx(0.35, rel=1e-15)
    assert res["fig7_inline4_largest"].metric[0] == 1.0
    assert res["fig11_c1_increases"].metric[0] == 1.0
    assert res["dual_below_single"].metric[:2].tolist() == pytest.approx([0.999, 1.0],
                                                                         rel=1e-15)
    assert res["fig10d_stiff_worst"].metric[:2].tolist() == [50000.0, 50000.0]
    with pytest.raises(KeyError):
        res["no_such_finding"]


def test_tables_a_user_reads(monkeypatch):
    rows = [_set_holding(), _set_failing(), _set_holding()]
    monkeypatch.setattr(vd, "study_p2p", lambda members, params: _tables(rows))
    res = evaluate_findings({"single": {}, "dual": {}})
    df = res.to_dataframe().set_index("finding")
    assert list(df.index) == list(FINDINGS)
    assert (df.holds_in_sets == 2).all() and (df.n_sets == 3).all()
    assert (df.robustness == "parameter-dependent").all()
    assert df.loc["fig10d_stiff_worst", "metric_distribution"] == "50000: 3"
    assert df.loc["fig11_c1_increases", "metric_distribution"] == "0.666667: 1, 1: 2"  # dual 2 / 3
    per = res.per_set_dataframe()
    assert per["set"].tolist() == [0, 1, 2]
    assert per["fig9_gear_trend_holds"].tolist() == [True, False, True]
    assert per["fig9_gear_trend_metric"].tolist() == pytest.approx([1.2, 1.0, 1.2],
                                                                   rel=1e-15)


def _other_params(folder):
    """The shipped set with both models' K3 raised by 5 % and gear 1's ratio changed (a
    set that is not the default, so that the one given is read)."""
    from importlib import resources

    text = resources.files("dctvib").joinpath(
        "data", "parameters", "walker2014-table1-fit.toml").read_text(encoding="utf-8")
    for old, new in (("K3 = { value = 34000.0,", "K3 = { value = 35700.0,"),
                     ("K3 = { value = 34440.0,", "K3 = { value = 36162.0,")):
        assert text.count(old) == 1
        text = text.replace(old, new)
    f = folder / "k3.toml"
    f.write_text(text, encoding="utf-8")
    return str(f)


def test_study_p2p_is_each_variant_on_its_own(tmp_path):
    """Two sets (K2 and J1 of each model changed) of a set not the default; every variant
    of every study is one steady-state solution of the grounded model (Eqs. 16-19) at the
    paper's operating point, element 4's peak-to-peak of angle, velocity and
    acceleration."""
    params = _other_params(tmp_path)
    members = {"single": {"K2": np.array([9000.0, 14000.0]), "J1": np.array([0.2, 0.3])},
               "dual": {"K2": np.array([10000.0, 13000.0]), "J1": np.array([0.25, 0.2])}}
    got = study_p2p(members, params)
    op = operating_point()
    ps = load_parameter_set(params)
    ratios = [ps.gear_ratios[f"gear{g}"].value for g in GEARS]
    variants = {"fig7": [("engine", e) for e in ("inline4", "inline6", "v8")],
                "fig9": [("i1", x) for x in ratios],
                "fig10": [("K1", x) for x in op["K1_values_n_m_per_rad"]],
                "fig11": [("C1", x) for x in op["C1_values_n_m_s_per_rad"]]}
    assert set(got) == set(variants)
    for study, vs in variants.items():
        for m in MODELS:
            for q in QUANTITIES:
                assert got[study][m][q].shape == (2, len(vs)), (study, m, q)
            for k in range(2):
                for j, (name, x) in enumerate(vs):
                    over = {p: float(v[k]) for p, v in members[m].items()}
                    eng = op["engine"]
                    if name == "engine":
                        eng = x
                    else:
                        over[name] = float(x)
                    pt = powertrain(m, params, op["gear"], vehicle="grounded",
                                    overrides=over)
                    res = steady_state(pt.system, eng, op["engine_speed_rad_s"],
                                       op["mean_torque_nm"])
                    for q in QUANTITIES:
                        want = float(np.squeeze(res.peak_to_peak(q.split("_")[0],
                                                                 "synchronizer")))
                        # batched against one system: 1e-9 relative
                        assert got[study][m][q][k, j] == pytest.approx(want, rel=1e-9), (
                            study, m, q, k, j)


def test_study_p2p_without_members_is_the_base_set():
    got = study_p2p({"single": {}, "dual": {}})
    one = study_p2p({"single": {"J1": np.array([0.25])}, "dual": {"J1": np.array([0.25])}})
    base = study_p2p({m: {"J1": np.array([load_parameter_set(
        "walker2014-table1-fit").tables[m]["J1"].value])} for m in MODELS})
    for s in WIDTH:
        for m in MODELS:
            for q in QUANTITIES:
                assert got[s][m][q].shape == (1, WIDTH[s])
                np.testing.assert_allclose(got[s][m][q], base[s][m][q], rtol=1e-14)
    assert not np.allclose(one["fig7"]["single"][A], got["fig7"]["single"][A], rtol=1e-6)


def test_study_p2p_needs_every_gear(tmp_path, monkeypatch):
    ps = load_parameter_set("walker2014-table1-fit")
    ratios = {k: v for k, v in ps.gear_ratios.items() if k != "gear5"}
    monkeypatch.setattr(vd, "load_parameter_set",
                        lambda name: type(ps)(**{**ps.__dict__, "gear_ratios": ratios}))
    with pytest.raises(ParameterError) as exc:
        study_p2p({"single": {}, "dual": {}})
    assert exc.value.field == "gear5" and exc.value.value is None
    assert "missing gear ratio in set 'walker2014-table1-fit' (Fig. 9 needs gears 1-6)" in \
        exc.value.message


def test_metric_distribution_counts_up_to_six_values_else_quantiles():
    from dctvib.findings.verdicts import FindingVerdict

    def dist(metric):
        m = np.asarray(metric, float)
        return FindingVerdict("k", "s", "m", np.ones(m.size, bool), m).distribution()

    assert dist([1, 2, 3, 4, 5, 6, 6]) == "1: 1, 2: 1, 3: 1, 4: 1, 5: 1, 6: 2"
    # seven values: min, 5 %, median, 95 %, max (linear interpolation, numpy's default)
    m = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 60.0]
    assert dist(m) == "min 0, 5 % 0.3, median 3, 95 % 43.5, max 60"


def test_unknown_finding_is_a_key_error_naming_it():
    res = vd.EnsembleVerdicts((), 0)
    with pytest.raises(KeyError) as exc:
        res["fig12"]
    assert exc.value.args == ("fig12",)
