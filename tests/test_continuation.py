"""Continuation over engine speed, folds and stability (Floquet) against time integration."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from dctvib.errors import InputError
from dctvib.excitation.engine import EngineModel, Harmonic
from dctvib.model import TorsionalNetwork, assemble
from dctvib.model.laws import CubicStiffness
from dctvib.nonlinear.harmonic_balance import continue_speed, periodic_response
from dctvib.nonlinear.harmonic_balance.condensation import nonlinear_system
from dctvib.nonlinear.harmonic_balance.fourier import evaluate
from dctvib.nonlinear.harmonic_balance.solver import forcing_for
from dctvib.nonlinear.harmonic_balance.time_reference import equation_of_motion
from dctvib.presets import powertrain
from dctvib.presets.dampers import damper, damper_system

GAMMA, C, F = 1.0, 0.05, 0.1
ENG = EngineModel("unit", (Harmonic(1.0, 1.0),))


@pytest.fixture(scope="module")
def duffing():
    net = (TorsionalNetwork(name="duffing").add_inertia("x", 1.0)
           .couple("k", "x", None, stiffness=1.0, damping=C, law=CubicStiffness(1.0, GAMMA))
           .add_input("engine", "x"))
    return assemble(net)


@pytest.fixture(scope="module")
def duffing_curve(duffing):
    return continue_speed(duffing, ENG, 0.5, 2.5, torque=F, n_points=60)


def test_hardening_duffing_folds_and_stability(duffing_curve):
    r = duffing_curve
    assert len(r.turning_points) == 2 and r.coexisting
    j1, j2 = r.turning_points
    sp = r.speed_rad_s
    assert sp[j1] > sp[j2]  # the upper fold lies at the higher speed (hardening)
    # three solutions between the folds: the middle branch (between the folds) is unstable
    assert r.stable[: j1 - 1].all() and r.stable[j2 + 2:].all()
    assert not r.stable[j1 + 2: j2 - 1].any()
    assert r.max_residual <= 1e-10


def test_duffing_peak_matches_first_harmonic_closed_form(duffing):
    """With one harmonic, the peak of the response lies on the backbone
    w^2 = 1 + 3/4 gamma a^2 where c w a = F (Nayfeh & Mook 1979, Sec. 4.1)."""
    r = continue_speed(duffing, ENG, 0.5, 2.5, torque=F, n_points=200, harmonics=1, stability=False)
    a_peak = brentq(lambda a: C * a * np.sqrt(1 + 0.75 * GAMMA * a ** 2) - F, 1e-6, 10)
    assert r.angle_p2p_rad[:, 0].max() / 2 == pytest.approx(a_peak, rel=1e-3)
    j = int(np.argmax(r.angle_p2p_rad[:, 0]))
    assert r.speed_rad_s[j] == pytest.approx(np.sqrt(1 + 0.75 * GAMMA * a_peak ** 2), rel=2e-3)


def _integrate_from(system, sol_speed, res, periods, perturb):
    ns = nonlinear_system(system)
    w, forcing = forcing_for(ENG, F, sol_speed)
    rhs, _ = equation_of_motion(ns, forcing, w)
    q0 = evaluate(res.angle_harmonics[0], 0.0)
    v0 = evaluate(res.velocity_harmonics[0], 0.0)
    T = 2 * np.pi / w
    sol = solve_ivp(rhs, (0, periods * T), [q0 * (1 + perturb), v0], method="DOP853",
                    rtol=1e-10, atol=1e-12, t_eval=np.arange(periods + 1) * T)
    return np.abs(sol.y[0] - q0)


def test_stability_agrees_with_time_integration(duffing, duffing_curve):
    """At a speed with three solutions, start time integration near each: the stable ones
    stay, the unstable one leaves."""
    r = duffing_curve
    j1, j2 = r.turning_points
    speed = 0.5 * (r.speed_rad_s[j1] + r.speed_rad_s[j2])
    # the three solutions at this speed: start Newton from the nearest curve point of each
    # branch (upper stable, middle unstable, lower stable)
    from dctvib.nonlinear.harmonic_balance.condensation import linear_part
    from dctvib.nonlinear.harmonic_balance.fourier import from_complex
    from dctvib.nonlinear.harmonic_balance.solver import assemble_result, newton_solve

    ns = nonlinear_system(duffing)
    w, forcing = forcing_for(ENG, F, speed)
    lp = linear_part(ns, w, r.harmonics, forcing)
    found = []
    for seg in (range(0, j1), range(j1, j2 + 1), range(j2, len(r.speed_rad_s))):
        k = min(seg, key=lambda i: abs(r.speed_rad_s[i] - speed))
        sol = newton_solve(ns, lp, r.harmonics, from_complex(r.twist_harmonics[k]))
        found.append(assemble_result(ns, sol, speed, 1, 0.0, {}))
    amps = sorted(f.angle_p2p_rad[0] for f in found)
    assert amps[0] < amps[1] < amps[2]  # three distinct solutions
    for res in found:
        drift = _integrate_from(duffing, speed, res, periods=150, perturb=1e-4)
        if res.stable:
            assert drift[-1] < 1e-3 * res.angle_p2p_rad[0]
        else:
            assert drift[-1] > 0.05 * res.angle_p2p_rad[0]
    assert [f.stable for f in sorted(found, key=lambda f: f.angle_p2p_rad[0])] == [
        True, False, True]


def test_powertrain_curve_ends_match_single_solutions():
    pt = powertrain("single", vehicle="grounded")
    system = damper_system(pt, damper("alt1", 4500.0))
    r = continue_speed(system, "inline4", 90.0, 110.0, torque=100.0, n_points=5, harmonics=64,
                       linear_system=pt.system)
    assert r.speed_rad_s[0] == 90.0 and r.speed_rad_s[-1] == pytest.approx(110.0)
    for j in (0, -1):
        p = periodic_response(system, "inline4", speed=r.speed_rad_s[j], torque=100.0, harmonics=64)
        np.testing.assert_allclose(r.angle_p2p_rad[j], p.angle_p2p_rad, rtol=1e-7)
        assert bool(r.stable[j]) == p.stable
    df = r.to_dataframe()
    assert {"speed_rad_s", "angle_p2p_rad", "acceleration_p2p_rad_s2", "stable"} <= set(
        df.columns)
    # linear comparison curve equals the linear periodic response
    lin = periodic_response(pt.system, "inline4", speed=100.0, torque=100.0)
    jl = int(np.argmin(np.abs(r.linear_speed_rad_s - 100.0)))
    assert r.linear_speed_rad_s[jl] == pytest.approx(100.0)
    assert r.linear_angle_p2p_rad[jl, 3] == pytest.approx(lin.angle_p2p_rad[3], rel=1e-10)


def test_linear_damper_curve_is_the_linear_response():
    pt = powertrain("dual", vehicle="grounded")
    r = continue_speed(pt.system, "inline4", 80.0, 120.0, torque=100.0, n_points=5)
    assert r.method == "linear" and not r.coexisting
    p = periodic_response(pt.system, "inline4", speed=90.0, torque=100.0)
    assert r.angle_p2p_rad[1, 3] == pytest.approx(p.angle_p2p_rad[3], rel=1e-10)


def test_bad_range():
    pt = powertrain("single", vehicle="grounded")
    with pytest.raises(InputError):
        continue_speed(pt.system, "inline4", 120.0, 80.0, torque=100.0)


def test_bilinear_oscillator_resonance_at_exact_free_frequency():
    """A lightly damped bilinear oscillator (stiffness k1 below neutral, k2 above) has the
    amplitude-independent free frequency 2 w1 w2 / (w1 + w2) (half a period on each
    spring; e.g. Shaw & Holmes, J. Sound Vib. 90 (1983) 129): its forced resonance peaks
    there."""
    from dctvib.model.laws import MultiStageStiffness

    w1, w2 = 1.0, 2.0
    net = (TorsionalNetwork(name="bilinear").add_inertia("x", 1.0)
           .couple("k", "x", None, stiffness=w1 ** 2, damping=0.004,
                   law=MultiStageStiffness((w1 ** 2, w2 ** 2), (0.0,), 0.002))
           .add_input("engine", "x"))
    r = continue_speed(assemble(net), ENG, 1.2, 1.5, torque=0.01, n_points=60, harmonics=64,
                       stability=False)
    j = int(np.argmax(r.angle_p2p_rad[:, 0]))
    assert r.speed_rad_s[j] == pytest.approx(2 * w1 * w2 / (w1 + w2), rel=2e-3)
    # not the linear resonance of either spring
    assert abs(r.speed_rad_s[j] - w1) > 0.2 and abs(r.speed_rad_s[j] - w2) > 0.5


def test_sweep_plot_marks_unstable_branch(duffing_curve):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = duffing_curve.plot(dof="x").axes[0]
    labels = [line.get_label() for line in ax.lines]
    assert "nonlinear, unstable" in labels and "linear damper" in labels
    plt.close("all")
