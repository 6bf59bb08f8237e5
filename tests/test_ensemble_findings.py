"""The report's parameter-dependent findings beyond Figs. 7-11, batched over ensemble sets,
against the single-set code paths of their sections run on each member as a parameter file
(campbell(), the transient check's exact linear theory, design_sweep(), phase_ranges())."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.calibration.ensemble import load_ensemble, parameter_set_toml
from dctvib.findings import ensemble_findings as ef
from dctvib.parameters import operating_point

MODELS = ("single", "dual")
PICK = np.array([0, 7, 93])


@pytest.fixture(scope="module")
def members_and_files(tmp_path_factory):
    ens = {m: load_ensemble(m) for m in MODELS}
    members = {m: e.overrides(PICK) for m, e in ens.items()}
    d = tmp_path_factory.mktemp("members")
    files = []
    for k in PICK:
        p = d / f"member{k}.toml"
        p.write_text(parameter_set_toml({m: ens[m].member(int(k)) for m in MODELS},
                                        f"member-{k}"), encoding="utf-8")
        files.append(str(p))
    return members, files


def test_campbell_verdict_equals_campbell_resonances_per_member(members_and_files):
    from dctvib.linear.campbell import campbell
    from dctvib.presets import powertrain

    members, files = members_and_files
    holds, metric = ef.campbell_verdict(members)["campbell_order2_mode2"]
    op = operating_point()
    w0 = op["engine_speed_rad_s"]
    for k, f in enumerate(files):
        ok, worst = True, 0.0
        for m in MODELS:
            pt = powertrain(m, f, op["gear"], vehicle="grounded")
            res = campbell(pt.system, op["engine"], np.linspace(*ef.CAMPBELL_RANGE_RAD_S, 5),
                           op["mean_torque_nm"]).resonances()
            rel = np.abs(res.speed_rad_s - w0) / w0
            near = res.iloc[int(np.argmin(rel.to_numpy()))]
            hit = res[(res.order == 2) & (res["mode"] == 2)]
            d = float(np.abs(hit.speed_rad_s.iloc[0] - w0) / w0)
            ok &= bool(near.order == 2 and near["mode"] == 2 and d <= ef.CAMPBELL_NEAR)
            worst = max(worst, d)
        assert holds[k] == ok
        assert metric[k] == pytest.approx(worst, rel=1e-10)  # same frequencies, round-off


def test_simplification_verdict_equals_scalar_linear_theory(members_and_files):
    """The report's check, minus the simulation: direct_response of the balanced full model
    (its own operating_point and road-load linearisation) against the grounded reference;
    1e-9 relative: the same linear solves in another batch layout."""
    from dctvib.excitation import RoadLoad, engine
    from dctvib.presets import powertrain
    from dctvib.timedomain.transient.scenario import operating_point as balanced
    from dctvib.timedomain.transient.simplification import (
        _grounded_reference,
        direct_response,
    )

    members, files = members_and_files
    holds, metric = ef.simplification_verdict(members)["transient_simplification"]
    eng = engine("inline4")
    for k, f in enumerate(files):
        worst = 0.0
        for m in MODELS:
            pt = powertrain(m, f, 4)
            road = RoadLoad.from_parameters(pt.parameters)
            op = balanced(pt, speed=100.0, torque=100.0, road=road, balance="incline")
            s = pt.system
            iv = s.dofs.index("vehicle")
            extra = np.zeros((s.n, s.n))
            extra[iv, iv] = road.dtorque_dspeed(op.wheel_speed)
            X = direct_response(s, s.B[:, s.input_index("engine")],
                                eng.complex_amplitudes(100.0), eng.orders * op.engine_speed,
                                extra)[:, s.dofs.index("synchronizer")]
            G = _grounded_reference(powertrain(m, f, 4, vehicle="grounded").system, eng,
                                    op.engine_speed, 100.0, "synchronizer")
            worst = max(worst, float(np.max(np.abs(X - G) / np.abs(G))))
        # a relative difference of two responses (3e-5 to 1e-4): its round-off is
        # absolute, 4e-11 to 1.2e-10 relative per ulp on the members (measured 2026-12-17)
        assert metric[k] == pytest.approx(worst, rel=1e-9, abs=1e-12)
        assert holds[k] == (worst <= 1e-3)


def test_design_sweep_verdict_equals_design_sweep_per_member(members_and_files):
    from dctvib.linear.design_sweep import DesignSpace, Dimension, Scale, design_sweep

    members, files = members_and_files
    res = ef.design_sweep_verdict(members)
    op = operating_point()
    k1, c1 = op["K1_values_n_m_per_rad"], op["C1_values_n_m_s_per_rad"]
    space = DesignSpace((Dimension("K1", min(k1), max(k1), Scale.LOG),
                         Dimension("C1", min(c1), max(c1)), Dimension("i1", 0.69, 3.9)))
    metric = "synchronizer_acceleration_p2p_rad_s2"
    for k, f in enumerate(files[:2]):
        for m in MODELS:
            sw = design_sweep(m, space, ef.DESIGNS, params=f, seed=0)
            rho = sw.sensitivity(metric).set_index("parameter").abs_spearman_rho
            margin = rho["K1"] - max(rho["C1"], rho["i1"])
            h, mt = res[f"design_k1_strongest_{m}"]
            assert mt[k] == pytest.approx(margin, abs=1e-12)  # ranks: exact up to round-off
            assert h[k] == (margin > 0)


def test_phase_verdict_equals_phase_ranges_per_member(members_and_files):
    from dctvib.calibration.model_forms import phase_ranges

    members, files = members_and_files
    holds, metric = ef.phase_verdict(members)["phases_ranking_dual"]
    for k, f in enumerate(files):
        r = {(p.model, p.engine): p for p in phase_ranges(f, steps=ef.PHASE_STEPS)}
        ratios = []
        for m in MODELS:
            ratios += [r[m, "inline4"].min_rad / r[m, "inline6"].max_rad,
                       r[m, "inline6"].min_rad / r[m, "v8"].max_rad]
        ratios += [r["single", e].min_rad / r["dual", e].max_rad
                   for e in ("inline4", "inline6", "v8")]
        # exact peak-to-peak on both paths; 1e-9: phasor rotation vs re-solved variants
        assert metric[k] == pytest.approx(min(ratios), rel=1e-9)
        assert holds[k] == (min(ratios) > 1)


def test_shipped_set_is_one_member_of_the_same_code():
    """members {} evaluates the base set: equal to passing its own values as a member."""
    from dctvib.parameters import load_parameter_set

    ps = load_parameter_set("walker2014-table1-fit")
    own = {m: {"K1": np.array([ps.tables[m]["K1"].value])} for m in MODELS}
    for f in (ef.campbell_verdict, ef.phase_verdict, ef.simplification_verdict):
        a, b = f({}), f(own)
        # batch shape () against (1,): bit-identical today; the simplification metric (a
        # relative difference of two responses) moves 3.7e-12 to 8.5e-11 per ulp on K1
        tol = (dict(rtol=1e-9, atol=1e-12) if f is ef.simplification_verdict
               else dict(rtol=1e-12))
        for key in a:
            assert a[key][0].tolist() == b[key][0].tolist()
            np.testing.assert_allclose(a[key][1], b[key][1], **tol)


def test_physical_engine_verdict_equals_the_sections_fig7_per_member(members_and_files):
    from dctvib.reporting.sections.physical_engine import _fig7

    members, files = members_and_files
    res = ef.physical_engine_verdict(members)
    for k, f in enumerate(files[:2]):
        p = _fig7(f, operating_point())[0].set_index(["model", "engine"]).angle_p2p_rad
        ratio = min(min(p[m, "si-inline4"] / p[m, "si-inline6"],
                        p[m, "si-inline6"] / p[m, "si-v8"]) for m in MODELS)
        diff = abs(p["dual", "si-v8"] / p["single", "si-v8"] - p["dual", "v8"] / p["single",
                                                                                 "v8"])
        # the same steady-state solves in another batch layout: 1e-9
        assert res["physical_fig7_ranking"][1][k] == pytest.approx(ratio, rel=1e-9)
        assert res["physical_fig7c_same"][1][k] == pytest.approx(diff, rel=1e-6, abs=1e-12)
        assert res["physical_fig7_ranking"][0][k] == (ratio > 1)
