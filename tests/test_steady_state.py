"""Linear steady state (Eqs. 14, 19): closed forms, time integration, energy, batching."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from dctvib import powertrain, undamped_modes
from dctvib.errors import ExcitationError, ModelError, ResonanceError
from dctvib.excitation import ENGINES, EngineModel, Harmonic
from dctvib.excitation.engine_batch import EngineBatch
from dctvib.linear.steady_state import steady_state
from dctvib.model import TorsionalNetwork, assemble

ONE = EngineModel("one", (Harmonic(1.0, 1.0),))  # a single sinusoid, amplitude T0


def oscillator(J=0.5, k=2000.0, c=3.0):
    net = (TorsionalNetwork(name="oscillator").add_inertia("m", J)
           .ground("k", "m", k, c).add_input("engine", "m"))
    return assemble(net)


def chain(J1=0.2, J2=0.7, k1=5000.0, c1=2.0, k2=800.0, c2=4.0):
    net = (TorsionalNetwork(name="chain").add_inertia("a", J1).add_inertia("b", J2)
           .couple("k1", "a", "b", k1, c1).ground("k2", "b", k2, c2)
           .add_input("engine", "a"))
    return assemble(net)


def test_single_inertia_closed_form():
    J, k, c = 0.5, 2000.0, 3.0
    sys = oscillator(J, k, c)
    speed, T0 = 37.0, 12.0
    r = steady_state(sys, ONE, speed, T0)
    w = speed
    X = T0 / (k - w**2 * J + 1j * w * c)
    assert r.angle_rad[0, 0] == pytest.approx(X, rel=1e-13)
    assert r.angle_p2p_rad[0] == pytest.approx(2 * abs(X), rel=1e-12)
    assert r.velocity_p2p_rad_s[0] == pytest.approx(2 * w * abs(X), rel=1e-12)
    assert r.acceleration_p2p_rad_s2[0] == pytest.approx(2 * w**2 * abs(X), rel=1e-12)
    # time history: x(t) = |X| sin(w t + arg X)
    h = r.time_history(revolutions=3, points=301)
    t = h.time_s
    np.testing.assert_allclose(h.angle_rad[:, 0], abs(X) * np.sin(w * t + np.angle(X)),
                               rtol=0, atol=1e-14)
    np.testing.assert_allclose(h.engine_torque_nm, T0 * np.sin(w * t), atol=1e-12)
    assert t[-1] == pytest.approx(3 * 2 * np.pi / speed)
    # coupling torque: (k + i w c) * (0 - X) for a grounded coupling (twist = T[a] = X)
    assert r.coupling_torque_nm[0, 0] == pytest.approx((k + 1j * w * c) * X, rel=1e-13)


def test_two_inertia_closed_form_every_order():
    J1, J2, k1, c1, k2, c2 = 0.2, 0.7, 5000.0, 2.0, 800.0, 4.0
    sys = chain(J1, J2, k1, c1, k2, c2)
    eng = EngineModel("e", (Harmonic(1.0, 0.5, 0.2), Harmonic(3.0, 0.25, -1.0)))
    speed, T0 = 50.0, 40.0
    r = steady_state(sys, eng, speed, T0)
    for k, h in enumerate(eng.harmonics):
        w = h.order * speed
        z1 = k1 + 1j * w * c1
        a11 = z1 - w**2 * J1
        a22 = z1 + k2 + 1j * w * c2 - w**2 * J2
        det = a11 * a22 - z1**2
        F = T0 * h.amplitude * np.exp(1j * h.phase)
        X1, X2 = F * a22 / det, F * z1 / det  # Cramer's rule, rhs (F, 0)
        np.testing.assert_allclose(r.angle_rad[k], [X1, X2], rtol=1e-12)
        assert r.frequency_hz[k] == pytest.approx(w / (2 * np.pi))
        assert r.torque_amplitude_nm[k] == pytest.approx(abs(F))


def test_single_harmonic_p2p_with_phase_convention():
    """p2p of a two-order signal vs brute force on a very fine grid."""
    sys = chain()
    eng = EngineModel("e", (Harmonic(2.0, 1.0), Harmonic(5.0, 0.6, 0.7)))
    r = steady_state(sys, eng, 30.0, 10.0)
    h = r.time_history(revolutions=1.0, points=200_001)  # 1 rev = 2 fundamental periods
    brute = h.angle_rad.max(axis=0) - h.angle_rad.min(axis=0)
    np.testing.assert_allclose(r.angle_p2p_rad, brute, rtol=1e-8)
    assert np.all(r.angle_p2p_rad >= brute)


@pytest.mark.parametrize("model", ["single", "dual"])
@pytest.mark.parametrize("name", list(ENGINES))
def test_energy_balance(model, name):
    """Mean engine power over a period equals mean damper dissipation."""
    sys = powertrain(model, vehicle="grounded").system
    r = steady_state(sys, name, 100.0, 100.0)
    p_in, p_out = r.mean_input_power_w(), r.mean_dissipated_power_w()
    assert p_in > 0
    assert p_in == pytest.approx(p_out, rel=1e-9)


@pytest.mark.parametrize("model", ["single", "dual"])
def test_element_equilibrium(model):
    """Coupling and inertia torques balance on elements 1 and 4 (Eqs. 1/7 and 4/10)."""
    sys = powertrain(model, vehicle="grounded").system
    r = steady_state(sys, "inline6", 100.0, 100.0)
    ct = {c: r.coupling_torque_nm[..., i] for i, c in enumerate(r.couplings)}
    # element 1: J1 t1'' = T_E + K1 torque on it (twist t2 - t1)
    np.testing.assert_allclose(r.inertia_torque_nm[..., 0], r.torque_nm + ct["K1"],
                               rtol=1e-10, atol=1e-9)
    j4 = r.synchronizer_inertia_torque_nm
    if model == "single":  # Eq. 4: J4 t4'' = K3 (t3B - t4) + K4 (i2 t5B - t4)
        np.testing.assert_allclose(j4, ct["K4"] - ct["K3"], rtol=1e-9, atol=1e-9)
    else:  # Eq. 10: J4 t4'' = K4 (i3 t5B - t4)
        np.testing.assert_allclose(j4, ct["K4"], rtol=1e-9, atol=1e-9)


def test_batched_equals_individual_calls():
    K1 = np.array([500.0, 4500.0, 20000.0])
    sys = powertrain("single", vehicle="grounded", overrides={"K1": K1}).system
    speeds = np.array([[60.0], [100.0]])  # (2, 1) x K1 (3,) -> (2, 3)
    r = steady_state(sys, "inline6", speeds, 90.0)
    assert r.batch_shape == (2, 3)
    for a in range(2):
        for b in range(3):
            one = steady_state(powertrain("single", vehicle="grounded",
                                          overrides={"K1": K1[b]}).system,
                               "inline6", speeds[a, 0], 90.0)
            np.testing.assert_allclose(r.angle_rad[a, b], one.angle_rad, rtol=1e-12)
            np.testing.assert_allclose(r.angle_p2p_rad[a, b], one.angle_p2p_rad, rtol=1e-10)
    v = r.variant((1, 2))
    assert v.batch_shape == ()
    np.testing.assert_allclose(v.angle_rad, r.angle_rad[1, 2])


def test_engine_batch_padding():
    sys = powertrain("dual", vehicle="grounded").system
    r = steady_state(sys, list(ENGINES), 100.0, 100.0)
    assert r.batch_shape == (3,) and r.n_orders == 3
    assert not r.order_mask[0, 2] and np.all(r.angle_rad[0, 2] == 0)
    for i, name in enumerate(ENGINES):
        one = steady_state(sys, name, 100.0, 100.0)
        np.testing.assert_allclose(r.angle_p2p_rad[i], one.angle_p2p_rad, rtol=1e-10)
    np.testing.assert_array_equal(r.fundamental_order, [2, 3, 4])
    # an index array chooses the engine per variant
    idx = np.array([2, 0, 0, 1])
    rb = steady_state(sys, EngineBatch.of(list(ENGINES), idx), 100.0, 100.0)
    np.testing.assert_allclose(rb.angle_p2p_rad, r.angle_p2p_rad[idx], rtol=1e-12)
    df = r.to_dataframe()
    assert len(df) == (2 + 3 + 3) * sys.n  # padding rows dropped
    assert {"angle_amplitude_rad", "frequency_hz", "torque_amplitude_nm",
            "angle_phase_rad", "engine"} <= set(df.columns)
    p2p = r.peak_to_peak_dataframe()
    assert len(p2p) == 3 * sys.n and "acceleration_p2p_rad_s2" in p2p
    ds = r.to_xarray()
    assert ds["angle_p2p_rad"].shape == (3, sys.n)


def test_resonance_raises_not_inf():
    J, k = 0.5, 2000.0
    sys = oscillator(J, k, 0.0)
    wn = np.sqrt(k / J)
    with pytest.raises(ResonanceError) as exc:
        steady_state(sys, ENGINES["inline4"], wn / 2.0, 100.0)
    assert exc.value.field == "speed"
    assert exc.value.value == pytest.approx(wn / 2.0)
    assert exc.value.order == 2.0
    # the same system away from resonance is fine and finite
    r = steady_state(sys, ENGINES["inline4"], 0.9 * wn / 2.0, 100.0)
    assert np.all(np.isfinite(r.angle_rad))


@pytest.mark.parametrize("model", ["single", "dual"])
def test_powertrain_resonance_without_damping(model):
    over = {"C1": 0.0, "C5": 0.0}
    sys = powertrain(model, vehicle="grounded", overrides=over).system
    f = undamped_modes(sys).frequency_hz
    speed = 2 * np.pi * f[2] / 4.0  # order 4 of the inline four on mode 3
    with pytest.raises(ResonanceError) as exc:
        steady_state(sys, "inline4", speed, 100.0)
    assert "order 4" in str(exc.value)
    # inside a batch too: the flagged variant is named
    with pytest.raises(ResonanceError) as exc:
        steady_state(sys, "inline4", np.array([50.0, speed, 300.0]), 100.0)
    assert exc.value.variant == (1,)


@pytest.mark.parametrize("kwargs, field", [
    ({"speed": -1.0}, "speed"),
    ({"speed": float("nan")}, "speed"),
    ({"speed": np.array([10.0, -3.0])}, "speed"),
    ({"mean_torque": float("nan")}, "mean_torque"),
    ({"mean_torque": float("inf")}, "mean_torque"),
    ({"mean_torque": np.array([1.0, np.nan])}, "mean_torque"),
])
def test_bad_input(kwargs, field):
    sys = powertrain("single", vehicle="grounded").system
    args = {"speed": 100.0, "mean_torque": 100.0} | kwargs
    with pytest.raises(ExcitationError) as exc:
        steady_state(sys, "inline4", args["speed"], args["mean_torque"])
    assert exc.value.field == field


def test_other_bad_input():
    sys = powertrain("single", vehicle="grounded").system
    with pytest.raises(ModelError):
        steady_state(sys, "inline4", 100.0, 100.0, input="nowhere")
    with pytest.raises(ExcitationError):
        steady_state(sys, "inline4", np.ones(3), np.ones(4))
    r = steady_state(sys, "inline4", 0.0, 100.0)  # static: finite, but no time history
    assert np.all(np.isfinite(r.angle_rad))
    with pytest.raises(ExcitationError):
        r.time_history()
    r = steady_state(sys, "inline4", 100.0, 100.0)
    with pytest.raises(ExcitationError):
        r.time_history(revolutions=0)
    with pytest.raises(ExcitationError):
        r.time_history(points=1)
    with pytest.raises(ExcitationError):
        r.peak_to_peak("jerk")


_SYS0 = powertrain("single", vehicle="grounded").system


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(speed=st.floats(5.0, 800.0), T0=st.floats(-500.0, 500.0),
       scale=st.floats(-20.0, 20.0))
def test_property_torque_scaling_is_linear(speed, T0, scale):
    a = steady_state(_SYS0, "inline6", speed, T0)
    b = steady_state(_SYS0, "inline6", speed, scale * T0)
    np.testing.assert_allclose(b.angle_rad, scale * a.angle_rad, rtol=1e-12,
                               atol=1e-300)
    np.testing.assert_allclose(b.angle_p2p_rad, abs(scale) * a.angle_p2p_rad, rtol=1e-9,
                               atol=1e-300)


_UNDAMPED = {m: powertrain(m, vehicle="grounded", overrides={"C1": 0.0, "C5": 0.0}).system
             for m in ("single", "dual")}
_WN = {m: 2 * np.pi * undamped_modes(s).frequency_hz for m, s in _UNDAMPED.items()}


@settings(max_examples=40, deadline=None)
@given(model=st.sampled_from(["single", "dual"]), speed=st.floats(1.0, 1000.0),
       phase=st.floats(-3.0, 3.0))
def test_property_undamped_response_in_or_out_of_phase(model, speed, phase):
    """With C = 0 every DOF moves in phase or in anti-phase with the force."""
    eng = EngineModel("e", (Harmonic(2.0, 1.0, phase),))
    w = 2.0 * speed
    assume(np.min(np.abs(w - _WN[model]) / _WN[model]) > 1e-3)
    r = steady_state(_UNDAMPED[model], eng, speed, 100.0)
    X, F = r.angle_rad[0], r.torque_nm[0]
    ratio = X * np.conj(F)
    assert np.all(np.abs(ratio.imag) <= 1e-9 * np.abs(ratio))


# -- frequency domain vs long time integration ----------------------------------------------
def _integrate(sys, eng, speed, T0, t_settle=15.0):
    from scipy.integrate import solve_ivp

    n = sys.n
    Ji = np.linalg.inv(sys.J)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Ji @ sys.K, -Ji @ sys.C]])
    bvec = Ji @ sys.B[:, sys.input_index("engine")]
    w = eng.orders * speed
    amp = eng.amplitudes * T0

    def rhs(t, x):
        out = A @ x
        out[n:] += bvec * np.sum(amp * np.sin(w * t + eng.phases))
        return out

    P = 2 * np.pi / (eng.fundamental_order() * speed)
    t_end = np.ceil(t_settle / P) * P
    sol = solve_ivp(rhs, (0.0, t_end), np.zeros(2 * n), method="DOP853", rtol=1e-10,
                    atol=1e-15, dense_output=True)
    assert sol.success
    return sol, t_end, P


@pytest.mark.slow
@pytest.mark.parametrize("model", ["single", "dual"])
@pytest.mark.parametrize("name", list(ENGINES))
def test_matches_time_integration(model, name):
    """15 s of DOP853 from rest (slowest mode decays as exp(-t / 0.7 s)); last period."""
    sys = powertrain(model, vehicle="grounded").system
    eng = ENGINES[name]
    speed, T0 = 100.0, 100.0
    r = steady_state(sys, eng, speed, T0)
    sol, t_end, P = _integrate(sys, eng, speed, T0)
    j = sys.dof_index("synchronizer")
    t = np.linspace(t_end - P, t_end, 40_001)
    y = sol.sol(t)[j]
    p2p_ode = y.max() - y.min()
    assert p2p_ode == pytest.approx(r.angle_p2p_rad[j], rel=1e-6)
    # the whole last period, not just its extremes: time origin shifted by whole periods
    hist_angle = np.imag(np.exp(1j * t[:, None] * r.omega_rad_s) @ r.angle_rad[:, j])
    assert np.max(np.abs(y - hist_angle)) <= 1e-6 * r.angle_p2p_rad[j]


def test_batched_solver_matches_lapack_with_pivoting():
    from dctvib.linear.linsolve import solve_batched

    rng = np.random.default_rng(7)
    A = rng.normal(size=(500, 5, 5)) + 1j * rng.normal(size=(500, 5, 5))
    A[:, 0, 0] = 0.0  # forces a row swap in every matrix
    A[:100, 1, 1] = 1e-14
    b = rng.normal(size=(500, 5)) + 1j * rng.normal(size=(500, 5))
    x, piv = solve_batched(A, b)
    ref = np.linalg.solve(A, b[..., None])[..., 0]
    np.testing.assert_allclose(x, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())
    assert np.all(piv > 0)
    S = A.copy()
    S[:3, :, 4] = S[:3, :, 3]  # singular matrices: a zero pivot, non-finite solution
    x, piv = solve_batched(S, b)
    assert np.all(piv[:3] < 1e-12 * np.abs(S[:3]).max())


def test_free_vehicle_model_is_finite_and_balanced():
    """The full model (rigid-body mode) has a bounded response for w > 0."""
    sys = powertrain("dual", vehicle="free").system
    r = steady_state(sys, "v8", 150.0, 100.0)
    assert np.all(np.isfinite(r.angle_rad))
    assert r.mean_input_power_w() == pytest.approx(r.mean_dissipated_power_w(), rel=1e-9)


@pytest.mark.parametrize("model", ["single", "dual"])
def test_lapack_and_vectorized_solvers_agree(model):
    K1 = np.geomspace(300.0, 60_000.0, 7)
    sys = powertrain(model, vehicle="grounded", overrides={"K1": K1}).system
    speeds = np.linspace(20.0, 500.0, 11)[:, None]
    a = steady_state(sys, "inline6", speeds, 100.0)
    b = steady_state(sys, "inline6", speeds, 100.0, solver="lapack")
    np.testing.assert_allclose(a.angle_rad, b.angle_rad, rtol=1e-10,
                               atol=1e-13 * np.abs(b.angle_rad).max())
    with pytest.raises(ExcitationError):
        steady_state(sys, "inline6", speeds, 100.0, solver="magic")
    sys0 = oscillator(0.5, 2000.0, 0.0)
    with pytest.raises(ResonanceError):
        steady_state(sys0, ONE, np.sqrt(2000.0 / 0.5), 1.0, solver="lapack")
