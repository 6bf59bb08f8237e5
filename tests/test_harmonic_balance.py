"""Periodic steady state by harmonic balance: against linear theory, time integration and
closed forms (paper Eqs. 19-21)."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.errors import ConvergenceError, InputError, SolverError
from dctvib.excitation import engine
from dctvib.excitation.engine import EngineModel, Harmonic
from dctvib.model import TorsionalNetwork, assemble
from dctvib.model.laws import CombinedLaw, CubicStiffness, Hysteresis, MultiStageStiffness
from dctvib.nonlinear.harmonic_balance import periodic_response
from dctvib.nonlinear.harmonic_balance.balance import evaluate_balance
from dctvib.nonlinear.harmonic_balance.condensation import linear_part, nonlinear_system
from dctvib.nonlinear.harmonic_balance.fourier import basis
from dctvib.nonlinear.harmonic_balance.solver import forcing_for
from dctvib.parameters import operating_point
from dctvib.presets import powertrain
from dctvib.presets.dampers import DamperKind, damper, damper_system

OP = operating_point()
SPEED, TORQUE = OP["engine_speed_rad_s"], OP["mean_torque_nm"]


def _system(model, kind, **kw):
    pt = powertrain(model, vehicle="grounded")
    return pt, damper_system(pt, damper(kind, float(pt.parameters.values["K1"]), **kw))


def _direct_linear(system, eng, torque, speed):
    """(K - w^2 J + i w C) X = F per engine order, by np.linalg.solve; X[order, dof]."""
    b = system.B[:, system.input_index("engine")]
    out = []
    for n, F in zip(eng.orders, eng.complex_amplitudes(torque), strict=True):
        w = n * speed
        Z = system.K - w ** 2 * system.J + 1j * w * system.C
        out.append(np.linalg.solve(Z, b * (-1j * F)))  # Re(X e^{iwt}) convention
    return np.array(out)


@pytest.mark.parametrize("model", ["single", "dual"])
def test_nonlinearities_off_equal_linear_solution(model):
    """A law with every nonlinearity switched off (equal stages, zero hysteresis) gives the
    linear frequency-domain solution to 1e-10."""
    pt = powertrain(model, vehicle="grounded")
    K1 = float(pt.parameters.values["K1"])
    law = CombinedLaw((MultiStageStiffness((K1, K1), (0.0,), 0.002), Hysteresis(0.0, 0.0)))
    system = assemble(pt.network.with_coupling("K1", law=law), meta=pt.system.meta)
    eng = engine("inline4")
    res = periodic_response(system, eng, speed=SPEED, torque=TORQUE, method="hbm")
    ref = _direct_linear(pt.system, eng, TORQUE, SPEED)
    g = eng.fundamental_order()
    for k, n in enumerate(eng.orders):
        h = int(round(n / g))
        np.testing.assert_allclose(res.angle_harmonics[:, h], ref[k], rtol=0,
                                   atol=1e-10 * np.abs(ref).max())
    others = np.delete(res.angle_harmonics, [int(round(n / g)) for n in eng.orders], axis=1)
    assert np.abs(others).max() <= 1e-10 * np.abs(ref).max()
    lin = periodic_response(pt.system, eng, speed=SPEED, torque=TORQUE)
    np.testing.assert_allclose(res.angle_p2p_rad, lin.angle_p2p_rad, rtol=1e-10)
    assert res.method == "hbm" and res.residual <= 1e-10 and res.stable


def test_jacobian_is_exact():
    """The AFT Jacobian equals finite differences of the residual."""
    _, system = _system("single", "alt4")
    ns = nonlinear_system(system)
    w, forcing = forcing_for(engine("inline4"), TORQUE, SPEED)
    H = 12
    lp = linear_part(ns, w, H, forcing, derivative=True)
    fb = basis(H)
    rng = np.random.default_rng(3)
    U = lp.U0 + 0.01 * rng.standard_normal(lp.U0.shape)
    Phi, dPhi, dw, _ = evaluate_balance(ns, fb, lp, U, omega_derivative=True)
    eps = 1e-7
    fd = np.empty_like(dPhi)
    for j in range(U.size):
        dU = np.zeros(U.size)
        dU[j] = eps
        fd[:, j] = (evaluate_balance(ns, fb, lp, U + dU.reshape(U.shape), False)[0]
                    - evaluate_balance(ns, fb, lp, U - dU.reshape(U.shape), False)[0]) / (2 * eps)
    assert np.abs(dPhi - fd).max() <= 1e-6 * np.abs(fd).max()
    dwe = 1e-4
    lpp = linear_part(ns, w + dwe, H, forcing)
    lpm = linear_part(ns, w - dwe, H, forcing)
    fdw = (evaluate_balance(ns, fb, lpp, U, False)[0]
           - evaluate_balance(ns, fb, lpm, U, False)[0]) / (2 * dwe)
    assert np.abs(dw - fdw).max() <= 1e-5 * np.abs(fdw).max()


def _duffing(k3=1.0, c=0.05):
    net = (TorsionalNetwork(name="duffing").add_inertia("x", 1.0)
           .couple("k", "x", None, stiffness=1.0, damping=c, law=CubicStiffness(1.0, k3))
           .add_input("engine", "x"))
    return assemble(net), EngineModel("unit", (Harmonic(1.0, 1.0),))


@pytest.mark.parametrize("w", [0.6, 0.9, 1.1, 1.3, 2.0])
def test_duffing_first_harmonic_frequency_amplitude_relation(w):
    """HBM with one harmonic obeys the Duffing frequency-response relation
    [(w0^2 - w^2 + 3/4 gamma a^2)^2 + (c w)^2] a^2 = F^2 (Nayfeh & Mook, Nonlinear
    Oscillations, 1979, Sec. 4.1; unit inertia), whose c = 0, F = 0 limit is the
    backbone w^2 = w0^2 + 3/4 gamma a^2."""
    gamma, c, F = 0.5, 0.05, 0.1
    system, eng = _duffing(gamma, c)
    res = periodic_response(system, eng, speed=w, torque=F, harmonics=1)
    a = abs(res.angle_harmonics[0, 1])
    lhs = ((1.0 - w ** 2 + 0.75 * gamma * a ** 2) ** 2 + (c * w) ** 2) * a ** 2
    assert lhs == pytest.approx(F ** 2, rel=1e-8)
    assert res.harmonics == 1


def test_duffing_converged_harmonics_against_time_integration():
    system, eng = _duffing(1.0, 0.1)
    hb = periodic_response(system, eng, speed=1.4, torque=0.5)
    td = periodic_response(system, eng, speed=1.4, torque=0.5, method="time")
    assert hb.harmonics >= 4 and hb.harmonic_change <= 1e-5
    assert hb.angle_p2p_rad[0] == pytest.approx(td.angle_p2p_rad[0], rel=1e-6)
    assert hb.acceleration_p2p_rad_s2[0] == pytest.approx(td.acceleration_p2p_rad_s2[0],
                                                          rel=1e-5)


@pytest.mark.slow
@pytest.mark.parametrize("model", ["single", "dual"])
@pytest.mark.parametrize("kind", [k.value for k in DamperKind if k is not DamperKind.LINEAR])
def test_hbm_equals_time_integration_at_operating_point(model, kind):
    """Each alternative, both models, paper's operating point: HBM against the periodic
    state by time integration (DOP853, shooting, successive periods agreeing) to 1e-4 in
    element 4's peak-to-peak angle and acceleration."""
    _, system = _system(model, kind)
    hb = periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, method="hbm")
    td = periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, method="time")
    k = hb.dof("synchronizer")
    assert td.method == "time" and td.residual <= 1e-8
    assert hb.angle_p2p_rad[k] == pytest.approx(td.angle_p2p_rad[k], rel=1e-4)
    assert hb.acceleration_p2p_rad_s2[k] == pytest.approx(td.acceleration_p2p_rad_s2[k],
                                                          rel=1e-4)
    assert hb.stable == td.stable


def test_result_fields_units_and_dataframe():
    _, system = _system("dual", "alt3")
    res = periodic_response(system, "inline4", speed=SPEED, torque=TORQUE)
    df = res.to_dataframe()
    assert {"angle_p2p_rad", "velocity_p2p_rad_s", "acceleration_p2p_rad_s2", "method",
            "harmonics", "residual", "stable"} <= set(df.columns)
    assert np.all(np.isfinite(df.select_dtypes("number").to_numpy()))
    t, q, v, a = res.time_history(256)
    k = res.dof("4")
    assert q[k].max() - q[k].min() == pytest.approx(res.angle_p2p_rad[k], rel=1e-3)
    # a period of the engine's lowest common order: inline 4 -> order 2
    assert res.period_s == pytest.approx(2 * np.pi / (2 * SPEED))
    s, sd, T = res.coupling_history("K1")
    assert s.shape == T.shape
    tdf = res.time_dataframe(64)
    assert "synchronizer_acceleration_rad_s2" in tdf.columns


def test_mean_torque_winds_up_the_damper():
    """With include_mean the static part of Eq. 15 deflects the damper: theta_1 - theta_2
    = T0 / K1 for the linear spring."""
    pt = powertrain("single", vehicle="grounded")
    K1 = float(pt.parameters.values["K1"])
    law = CombinedLaw((MultiStageStiffness((K1, K1), (0.0,)), Hysteresis(0.0, 0.0)))
    system = assemble(pt.network.with_coupling("K1", law=law))
    res = periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, include_mean=True)
    K1 = float(pt.parameters.values["K1"])
    assert -res.twist_harmonics[0, 0].real == pytest.approx(TORQUE / K1, rel=1e-6)


def test_subharmonic_request_returns_same_orbit_when_none_exists():
    _, system = _system("single", "alt1")
    r1 = periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, stability=False)
    r2 = periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, subharmonic=2,
                           stability=False)
    assert r2.base_frequency_rad_s == pytest.approx(r1.base_frequency_rad_s / 2)
    assert r2.angle_p2p_rad[3] == pytest.approx(r1.angle_p2p_rad[3], rel=1e-6)


def test_unconverged_raises_convergence_error_naming_speed_and_residual():
    _, system = _system("single", "alt2", velocity_smoothing=1e-3)
    with pytest.raises(ConvergenceError) as exc:
        periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, method="hbm",
                          max_harmonics=16)
    assert "100 rad/s" in str(exc.value) and exc.value.residual is not None
    assert np.isfinite(exc.value.residual)


def test_bad_inputs():
    _, system = _system("single", "alt1")
    with pytest.raises(InputError):
        periodic_response(system, "inline4", speed=0.0, torque=TORQUE)
    with pytest.raises(InputError):
        periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, method="magic")
    with pytest.raises(InputError):
        periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, subharmonic=0)
    free = powertrain("single", vehicle="free")
    with pytest.raises(SolverError):
        periodic_response(damper_system(free, damper("alt1", 4500.0)), "inline4", speed=SPEED,
                          torque=TORQUE)


def test_plots_return_axes():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dctvib.plotting.nonlinear import plot_damper_law

    _, system = _system("single", "alt4")
    res = periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, harmonics=32, htol=1.0)
    axes = res.plot().axes
    assert len(axes) == 3 and len(axes[0].lines) == 1
    ax = plot_damper_law(damper("alt3", 4500.0).law, 0.05, label="alt3")
    assert len(ax.lines) == 1
    plt.close("all")


def test_plain_time_integration_until_periods_agree():
    """The plain (non-shooting) reference: integrate period after period until successive
    periods agree; same periodic state as HBM."""
    system, eng = _duffing(1.0, 0.2)
    hb = periodic_response(system, eng, speed=1.2, torque=0.3)
    td = periodic_response(system, eng, speed=1.2, torque=0.3, method="time", shooting=False,
                           tol=1e-9)
    assert td.meta["periods_integrated"] > 20
    assert td.residual <= 1e-8
    assert hb.angle_p2p_rad[0] == pytest.approx(td.angle_p2p_rad[0], rel=1e-6)
    assert td.stable


# -- the default for dampers with stages: the mean torque acts (Eq. 15) ------------------

def test_default_applies_mean_torque_only_for_dampers_with_stages():
    """alt1 and alt4 have Eq. 20's two stages: the mean torque is applied by default; the
    linear damper and the hysteresis-only alternatives keep Eq. 19 alone."""
    from dctvib.nonlinear.harmonic_balance.mean_torque import has_stages

    expected = {"linear": False, "alt1": True, "alt2": False, "alt3": False, "alt4": True}
    for kind, stages in expected.items():
        _, system = _system("single", kind)
        assert has_stages(system) is stages
    _, system = _system("single", "alt1")
    res = periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, stability=False)
    assert res.meta["include_mean"] is True
    # equal stages are no stages
    pt = powertrain("single", vehicle="grounded")
    K1 = float(pt.parameters.values["K1"])
    flat = assemble(pt.network.with_coupling("K1", law=MultiStageStiffness((K1, K1), (0.0,))))
    assert not has_stages(flat)


def test_default_static_wind_up_is_mean_torque_over_stage_stiffness():
    """With a small oscillation the damper stays in the stage its static wind-up selects:
    the mean of theta_1 - theta_2 is T0 / k1a (k1a = K1 acts for theta_1 - theta_2 >= 0,
    where a positive engine torque winds it). Exact for the exact-corner law (no
    smoothing) as long as the oscillation stays within the stage; 1e-8 covers the Newton
    tolerance."""
    pt = powertrain("single", vehicle="grounded")
    K1 = float(pt.parameters.values["K1"])
    law = MultiStageStiffness.eq20(K1, K1 / 2, smoothing=0.0)
    system = assemble(pt.network.with_coupling("K1", law=law))
    small = EngineModel("small", (Harmonic(2.0, 0.01),))  # 1 N m at order 2
    res = periodic_response(system, small, speed=SPEED, torque=TORQUE, stability=False)
    s, _, _ = res.coupling_history("K1", 512)
    assert s.max() < 0  # theta_1 - theta_2 = -twist > 0 over the whole cycle: stage k1a
    assert -res.twist_harmonics[0, 0].real == pytest.approx(TORQUE / K1, rel=1e-8)
    old = periodic_response(system, small, speed=SPEED, torque=TORQUE, include_mean=False,
                            stability=False)
    # Eq. 19 alone: about neutral, only the asymmetric stages' small rectified drift
    assert abs(old.twist_harmonics[0, 0]) < 1e-2 * TORQUE / K1


def test_default_mean_damper_torque_equals_mean_engine_torque():
    """Whatever stages the oscillation crosses (alt1 at the paper's point), the period-mean
    of the damper's spring torque carries T0 to the grounded driveline (the mean of
    J q'' and of every viscous torque is zero over a period); 1e-6 relative: the period
    mean from 4096 samples of a converged harmonic-balance solution."""
    _, system = _system("single", "alt1")
    res = periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, stability=False)
    s, _, T = res.coupling_history("K1", 4096)
    assert s.min() < 0 < s.max()  # the cycle runs through both stages
    assert -T.mean() == pytest.approx(TORQUE, rel=1e-6)
    old = periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, include_mean=False,
                            stability=False)
    _, _, T0 = old.coupling_history("K1", 4096)
    assert abs(T0.mean()) < 1e-6 * TORQUE


def test_bad_include_mean_is_refused():
    _, system = _system("single", "alt1")
    with pytest.raises(InputError, match="include_mean"):
        periodic_response(system, "inline4", speed=SPEED, torque=TORQUE, include_mean="yes")
