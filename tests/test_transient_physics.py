"""Transient simulation (issue 4): physics checks of the integrator and the initial states."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dctvib.excitation import EngineModel, Harmonic, RoadLoad, engine
from dctvib.model import TorsionalNetwork, assemble
from dctvib.presets import powertrain
from dctvib.timedomain.transient import (
    ConstantTorque,
    EngineTorque,
    RoadLoadTorque,
    given,
    operating_point,
    powertrain_loads,
    simulate,
)

QUIET = EngineModel("quiet", (Harmonic(2.0, 0.0),), "no harmonics (test)")


@pytest.fixture(scope="module")
def single():
    return powertrain("single")


@pytest.fixture(scope="module")
def balanced(single):
    """Incline (rad) at which 100 N m at 100 rad/s balances the road load in 4th gear."""
    return operating_point(single, speed=100.0, torque=100.0).incline


def total_energy(r):
    return r.kinetic_energy_j + r.strain_energy_j


def test_energy_conserved_undamped_unloaded(single):
    """C1 = C5 = 0, no loads, random initial twist and speeds: KE + SE constant to 1e-8."""
    pt = powertrain("single", overrides={"C1": 0.0, "C5": 0.0})
    s = pt.system
    rng = np.random.default_rng(1)
    q0 = 1e-3 * rng.standard_normal(s.n)
    v0 = 0.5 * rng.standard_normal(s.n)
    # every mode strongly excited: at the default 1e-10 the drift is 5e-8, at 1e-12 7e-10
    r = simulate(s, [], 10.0, initial=given(s, q0, v0), sample_interval=1e-3, rtol=1e-12,
                 atol=1e-12)
    e = total_energy(r)
    # the same quadratic forms of the same start state (kinetic energy dominates, no
    # cancellation): a few ulp per term, 1e-14 relative is ~45 ulp
    assert abs(e[0] - (0.5 * v0 @ s.J @ v0 + 0.5 * q0 @ s.K @ q0)) <= 1e-14 * e[0]
    drift = np.max(np.abs(e - e[0])) / e[0]
    assert drift <= 1e-8, drift
    assert np.all(r.dissipated_j == 0.0)  # exact: C = 0, every dissipation term is 0 * v^2
    # the vibration really happened: the strain energy swings by a large fraction
    assert np.ptp(r.strain_energy_j) > 0.1 * e[0]


@pytest.mark.parametrize("method, duration", [("numba-dop853", 5.0), ("scipy-dop853", 0.3)])
def test_energy_balance_damped_loaded(single, method, duration):
    """Engine work = change of energy + dissipated energy + work against the road load."""
    loads = powertrain_loads(single, "inline4", speed=100.0, torque=100.0, incline=0.02)
    r = simulate(single.system, loads, duration, method=method, sample_interval=1e-3)
    i_e, i_r = r.loads.index("engine"), r.loads.index("road_load")
    w_engine = r.load_work_j[:, i_e]
    w_road = -r.load_work_j[:, i_r]  # work done against the road load (> 0)
    de = total_energy(r) - total_energy(r)[0]
    balance = w_engine - (de + r.dissipated_j + w_road)
    assert w_engine[-1] > 0 and w_road[-1] > 0 and r.dissipated_j[-1] > 0
    assert np.max(np.abs(balance)) <= 1e-6 * w_engine[-1], np.max(np.abs(balance))
    # the work states are integrals of the reported torques times speeds (trapezoid check)
    p_eng = r.engine_torque_nm * r.speed_rad_s[:, 0]
    trap = np.sum(0.5 * (p_eng[1:] + p_eng[:-1]) * np.diff(r.time_s))
    assert trap == pytest.approx(w_engine[-1], rel=1e-3)


def two_inertia(J1=0.2, J2=0.5, k=2000.0, c=1.5):
    net = (TorsionalNetwork(name="two inertias").add_inertia("a", J1).add_inertia("b", J2)
           .couple("k", "a", "b", k, c).add_input("drive", "a"))
    return assemble(net)


def test_two_inertia_chain_exact():
    """Free-free two-inertia chain from given initial conditions vs the closed form."""
    J1, J2, k, c = 0.2, 0.5, 2000.0, 1.5
    s = two_inertia(J1, J2, k, c)
    q0, v0 = np.array([0.01, -0.02]), np.array([3.0, -1.0])
    r = simulate(s, [], 1.0, initial=given(s, q0, v0), sample_interval=1e-3)
    t = r.time_s
    # centre of inertia moves uniformly; the twist x = qb - qa is a damped oscillator
    Jt, mu = J1 + J2, J1 * J2 / (J1 + J2)
    qc = (J1 * q0[0] + J2 * q0[1]) / Jt + (J1 * v0[0] + J2 * v0[1]) / Jt * t
    wn, zeta = math.sqrt(k / mu), c / (2 * math.sqrt(k * mu))
    wd = wn * math.sqrt(1 - zeta**2)
    x0, xd0 = q0[1] - q0[0], v0[1] - v0[0]
    x = np.exp(-zeta * wn * t) * (x0 * np.cos(wd * t) + (xd0 + zeta * wn * x0) / wd
                                  * np.sin(wd * t))
    qa, qb = qc - J2 / Jt * x, qc + J1 / Jt * x
    err = max(np.max(np.abs(r.angle_rad[:, 0] - qa)), np.max(np.abs(r.angle_rad[:, 1] - qb)))
    assert err <= 1e-9, err
    # coupling torque convention: k twist + c twist rate
    xd = np.gradient(x, t)
    assert np.allclose(r.coupling_torque_nm[:, 0], k * x + c * xd, atol=1e-2 * k * abs(x0))


def test_grounded_oscillator_forced_exact():
    """A grounded single inertia under a constant and an Eq. 15 engine torque (time form):
    exact solution = static deflection + steady harmonic + free transient."""
    J, k, c, T0, W = 0.3, 5.0e4, 2.0, 50.0, 90.0
    net = (TorsionalNetwork(name="one").add_inertia("engine", J).couple("k", "engine", None,
                                                                        k, c)
           .add_input("engine", "engine"))
    s = assemble(net)
    eng = EngineModel("one", (Harmonic(3.0, 0.4, 0.3),))
    r = simulate(s, [EngineTorque(eng, mean_torque=T0, speed=W)], 0.5, initial="rest",
                 sample_interval=5e-4)
    w = 3 * W
    F = 0.4 * T0 * np.exp(0.3j)
    X = F / (k - w**2 * J + 1j * w * c)
    t = r.time_s
    xp = T0 / k + np.imag(X * np.exp(1j * w * t))
    # transient from the mismatch at t = 0
    x0, v0 = -(T0 / k + np.imag(X)), -np.imag(1j * w * X)
    wn, zeta = math.sqrt(k / J), c / (2 * math.sqrt(k * J))
    wd = wn * math.sqrt(1 - zeta**2)
    xh = np.exp(-zeta * wn * t) * (x0 * np.cos(wd * t) + (v0 + zeta * wn * x0) / wd
                                   * np.sin(wd * t))
    assert np.max(np.abs(r.angle_rad[:, 0] - (xp + xh))) <= 1e-10


def test_pre_wound_steady_state_stays_steady(single, balanced):
    """Balanced loads, no harmonics: the pre-wound steady state is an exact equilibrium in
    rotation: speeds and coupling torques stay constant."""
    loads = powertrain_loads(single, QUIET, speed=100.0, torque=100.0, incline=balanced)
    r = simulate(single.system, loads, 2.0, sample_interval=1e-3)
    # the start speed is the operating speed passed through the rigid-mode coordinate
    # transform (a few floating-point operations), so it equals 100 rad/s to a few ulps,
    # not bit for bit (99.99999999999997 seen with numpy 2.4): 1e-12 relative is ~4500 ulp
    assert r.speed_rad_s[0, 0] == pytest.approx(100.0, rel=1e-12, abs=0.0)
    assert np.max(np.abs(r.speed_rad_s - r.speed_rad_s[0])) <= 1e-8 * 100
    torque = r.coupling_torque_nm
    assert np.max(np.abs(torque - torque[0])) <= 1e-7 * 440
    # the static distribution: 100 N m up to the lay-shaft (i1 = 1), 440 N m in the drive
    # shafts (i1 i2 = 4.4); sign: the driven side lags, so the twist b - a is negative
    assert torque[0] == pytest.approx([-100.0, -100.0, -100.0, -100.0, -440.0], rel=1e-9)


def test_pre_wind_accounts_for_acceleration(single):
    """Unbalanced loads, no harmonics: the inertia-corrected pre-wind (plus the slow twist
    rate of the speed-dependent road load) leaves the shafts without vibration. Ignoring
    the acceleration would leave each shaft a few N m (J a) off and ring at that level."""
    loads = powertrain_loads(single, QUIET, speed=100.0, torque=100.0, incline=0.0)
    r = simulate(single.system, loads, 2.0, sample_interval=1e-3)
    t = r.time_s
    for c in range(len(r.couplings)):
        tq = r.coupling_torque_nm[:, c]
        # slow drift only (the drag grows with speed): no oscillation at the shaft modes
        detr = tq - np.polyval(np.polyfit(t, tq, 4), t)
        assert np.max(np.abs(detr)) <= 5e-6 * abs(tq[0]), (r.couplings[c], detr)
    # every DOF starts at the rigid-body acceleration a r, a = r.f / (r J r)
    from dctvib.timedomain.transient import rigid_mode

    s = single.system
    rm = rigid_mode(s, s.B[:, 0])
    t_v = RoadLoad.from_parameters(single.parameters).torque(100.0 / 4.4)
    a = (100.0 - t_v / 4.4) / float(rm @ s.J @ rm)
    assert np.allclose(r.acceleration_rad_s2[0], a * rm, rtol=1e-6, atol=1e-6 * a)
    assert a > 5.0


@pytest.mark.slow
def test_launch_reaches_balance_speed(single):
    """From rest, the vehicle settles at the speed where the mean engine torque through the
    gear train equals the road load (Eq. 13), within 0.1 %. A high-drag vehicle (C_D = 30)
    makes the approach fast (time constant J / (a w*) about 7 s)."""
    road = RoadLoad(mV=1500.0, rT=0.3, CR=0.015, CD=30.0, AV=2.2)
    loads = [EngineTorque(engine("inline4"), mean_torque=100.0, speed=100.0), RoadLoadTorque(road,
                                                                                             0.0)]
    r = simulate(single.system, loads, 45.0, initial="rest", sample_interval=2e-3)
    op = operating_point(single, torque=100.0, road=road, incline=0.0, balance="speed")
    period = 2 * math.pi / (2 * 100.0)
    last = r.time_s >= r.time_s[-1] - 20 * period
    w_vehicle = np.mean(r.speed_rad_s[last, -1])
    assert w_vehicle == pytest.approx(op.wheel_speed, rel=1e-3)
    assert r.speed_rad_s[0, -1] == 0.0
    # and the engine at the gear-train speed, 1 / (i1 i2) = 1 / 4.4
    assert np.mean(r.speed_rad_s[last, 0]) == pytest.approx(4.4 * op.wheel_speed, rel=1e-3)


@pytest.mark.slow
def test_launch_shipped_vehicle_reaches_balance_speed(single):
    """The same with the parameter set's vehicle (C_D = 0.3): the approach is slow
    (w = w* tanh(t / tau), tau = J / (a w*) = 72 s), so 450 s are simulated (about 3 s)."""
    loads = powertrain_loads(single, "inline4", speed=100.0, torque=100.0, incline=0.0)
    r = simulate(single.system, loads, 450.0, initial="rest", sample_interval=0.01)
    op = operating_point(single, torque=100.0, incline=0.0, balance="speed")
    last = r.time_s >= r.time_s[-1] - 1.0
    assert np.mean(r.speed_rad_s[last, -1]) == pytest.approx(op.wheel_speed, rel=1e-3)
    assert op.wheel_speed > 150.0  # 187 rad/s at the wheel: far from the start


def test_numba_and_scipy_paths_agree(single, balanced):
    """Compiled kernel vs SciPy's DOP853 on the numpy right-hand side, both excitation forms."""
    for form in ("time", "angle"):
        loads = powertrain_loads(single, "inline4", speed=100.0, torque=100.0, incline=balanced,
                                 form=form)
        a = simulate(single.system, loads, 0.2, method="numba-dop853", rtol=1e-12,
                     atol=1e-12, sample_interval=1e-3)
        b = simulate(single.system, loads, 0.2, method="scipy-dop853", rtol=1e-12,
                     atol=1e-12, sample_interval=1e-3)
        assert np.max(np.abs(a.angle_rad - b.angle_rad)) <= 1e-9
        assert np.max(np.abs(a.speed_rad_s - b.speed_rad_s)) <= 1e-6
    # angle form follows theta_1
    e = engine("inline4")
    assert np.allclose(a.engine_torque_nm, e.torque_at_angle(a.angle_rad[:, 0], 100.0),
                       rtol=0, atol=1e-9)


def test_constant_torque_on_dof_and_result_stats(single):
    s = powertrain("single", vehicle="grounded").system
    r = simulate(s, [ConstantTorque(10.0, "synchronizer", "push")], 0.05, initial="rest")
    assert r.stats.method == "numba-dop853" and r.stats.n_steps > 0 and r.stats.nfev > 0
    assert r.rtol == 1e-10 and r.atol == 1e-10
    assert r.engine_torque_nm.max() == 0.0 and r.road_load_nm.max() == 0.0
    assert np.all(r.load_torque_nm == 10.0)
