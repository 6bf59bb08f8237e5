"""Slider-crank engine model: kinematics, inertia, pressure, firing, misfire, orders.

Expectations are independent of the code under test: the exact slider-crank geometry
and complex-step derivatives, the first law for the indicated work, superposition of
single-cylinder torques, FFTs of the directly evaluated torque, and the numbers of the
research notes (../shared/research/engine_torque.md, sections 5 and 6).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad, solve_ivp

from dctvib.errors import ExcitationError
from dctvib.excitation.slider_crank import (
    CylinderGeometry,
    Firing,
    PhysicalEngine,
    SingleZonePressure,
    TracePressure,
    WiebeCombustion,
    tdc_angles_deg,
)
from dctvib.excitation.slider_crank import kinematics as kin
from dctvib.excitation.slider_crank.presets import physical_engine

CYCLE = np.linspace(-2 * np.pi, 2 * np.pi, 2 ** 16, endpoint=False)


def fft_orders(values):
    """C_q for q = k/2 (k = 0, 1, ...) of samples on CYCLE (rectangle rule)."""
    shift = np.exp(1j * np.arange(values.shape[-1] // 2 + 1) / 2 * 2 * np.pi)  # theta0=-2pi
    return np.fft.rfft(values) / values.shape[-1] * shift


# -- kinematics ------------------------------------------------------------------------

@settings(max_examples=60, deadline=None)
@given(theta=st.floats(-20.0, 20.0), r=st.floats(0.01, 0.2), ratio=st.floats(0.05, 0.6))
def test_kinematics_against_exact_geometry(theta, r, ratio):
    """x from the crank-pin position; x', x'' against the beta forms and complex-step
    derivatives of x, to 1e-10 (relative to r)."""
    l = r / ratio
    y = r * np.cos(theta) + np.sqrt(l ** 2 - (r * np.sin(theta)) ** 2)  # pin to piston
    assert kin.piston_displacement(theta, r, l) == pytest.approx(r + l - y, abs=1e-10 * r)
    beta = np.arcsin(ratio * np.sin(theta))
    v_exact = r * np.sin(theta + beta) / np.cos(beta)
    a_exact = r * (np.cos(theta + beta) / np.cos(beta)
                   + ratio * np.cos(theta) ** 2 / np.cos(beta) ** 3)
    assert kin.piston_velocity_factor(theta, r, l) == pytest.approx(v_exact, abs=1e-10 * r)
    assert kin.piston_acceleration_factor(theta, r, l) == pytest.approx(a_exact,
                                                                        abs=1e-10 * r)
    h = 1e-30
    z = theta + 1j * h
    x_c = r * (1 - np.cos(z)) + l * (1 - np.sqrt(1 - (ratio * np.sin(z)) ** 2))
    assert np.imag(x_c) / h == pytest.approx(v_exact, abs=1e-10 * r)
    v_c = r * np.sin(z) * (1 + ratio * np.cos(z) / np.sqrt(1 - (ratio * np.sin(z)) ** 2))
    assert np.imag(v_c) / h == pytest.approx(a_exact, abs=1e-10 * r)


@pytest.mark.parametrize("lam", [1e-3, 1e-2])
def test_acceleration_series_coefficients(lam):
    """The published series A2, A4, A6 are the cosine coefficients of x''/r to 1e-10
    where the omitted lambda^7 terms are below that."""
    th = np.linspace(0, 2 * np.pi, 256, endpoint=False)
    c = np.fft.rfft(kin.piston_acceleration_factor(th, 1.0, 1.0 / lam)) * 2 / th.size
    series = kin.acceleration_series(lam)
    for k in range(1, 12):
        assert c[k].real == pytest.approx(series.get(k, 0.0), abs=1e-10)
        assert abs(c[k].imag) < 1e-12


def test_acceleration_series_notes_values():
    """Research notes sec. 1: FFT at lambda = 0.3007 gives 0.3078, 0.00729, 0.00019, and
    the cycle mean of J is m r^2 0.5118 (approximation 1/2 + lambda^2/8 = 0.5113)."""
    lam = 0.3007
    th = np.linspace(0, 2 * np.pi, 512, endpoint=False)
    c = np.fft.rfft(kin.piston_acceleration_factor(th, 1.0, 1.0 / lam)) * 2 / th.size
    assert c[2].real == pytest.approx(0.3078, abs=5e-5)
    assert -c[4].real == pytest.approx(0.00729, abs=5e-6)
    assert c[6].real == pytest.approx(0.00019, abs=5e-6)
    g = CylinderGeometry(0.1, 0.1, 0.05 / lam, 10, 1.0)
    assert g.mean_reciprocating_inertia() / (1.0 * 0.05 ** 2) == pytest.approx(0.5118,
                                                                               abs=5e-5)
    assert 0.5 + lam ** 2 / 8 == pytest.approx(0.5113, abs=5e-5)


# -- reciprocating inertia -------------------------------------------------------------

def test_inertia_torque_zero_mean_and_orders():
    """Zero mean; order 2 is -m r^2 w^2 / 2 sin 2theta within 0.1 %; orders 1, 3, 4 match
    lambda/4, -3 lambda/4, -lambda^2/4 within 5 % (research notes sec. 1, 6)."""
    r, l, m, w = 0.043, 0.143, 0.6, 300.0
    lam = r / l
    th = np.linspace(0, 2 * np.pi, 1024, endpoint=False)
    T = kin.inertia_torque(th, w, 0.0, r, l, m)
    c = np.fft.rfft(T) / th.size            # T = sum b_k sin k theta -> c_k = -i b_k / 2
    scale = m * r ** 2 * w ** 2
    assert abs(c[0]) < 1e-12 * scale
    b = -2 * c.imag / scale
    assert b[2] == pytest.approx(-0.5, rel=1e-3)
    assert b[1] == pytest.approx(lam / 4, rel=0.05)
    assert b[3] == pytest.approx(-3 * lam / 4, rel=0.05)
    assert b[4] == pytest.approx(-lam ** 2 / 4, rel=0.05)
    assert np.max(np.abs(c.real[1:])) < 1e-12 * scale       # pure sine series
    assert b[5] == pytest.approx(0.0046, abs=5e-5)          # notes: exact +0.0046


def test_varying_inertia_conserves_energy():
    """A free-spinning four-cylinder crank (no gas torque) with the varying-inertia torque
    keeps (J0 + sum J_j) theta'^2 / 2 constant over a cycle to 1e-9."""
    g = physical_engine("si-inline4").geometry
    r, l, m = g.crank_radius_m, g.conrod_m, g.reciprocating_mass_kg
    phis = Firing((1, 3, 4, 2)).angles_rad
    J0 = 4 * g.rotating_mass_kg * r ** 2 + 0.02

    def total_torque(th, w, a):
        return sum(kin.inertia_torque(th - p, w, a, r, l, m) for p in phis)

    def rhs(t, y):
        th, w = y
        t0 = total_torque(th, w, 0.0)                  # T_in is affine in theta''
        slope = total_torque(th, w, 1.0) - t0
        return [w, t0 / (J0 - slope)]

    sol = solve_ivp(rhs, (0, 4 * np.pi / 300.0 * 1.2), [0.1, 300.0], method="DOP853",
                    rtol=1e-13, atol=1e-13, dense_output=True)
    t = np.linspace(0, sol.t[-1], 2001)
    th, w = sol.sol(t)
    J = J0 + sum(kin.varying_inertia(th - p, r, l, m) for p in phis)
    ke = 0.5 * J * w ** 2
    assert th[-1] - th[0] > 4 * np.pi                     # a whole cycle
    assert np.ptp(w) > 1e-3 * w.mean()                    # the speed does vary
    assert np.max(np.abs(ke / ke[0] - 1)) < 1e-9


# -- pressure and indicated work -------------------------------------------------------

def _first_law_work(eng: PhysicalEngine, u: float) -> float:
    """Indicated work of one cylinder per cycle, J, from the first law (not from p dV):
    W = Q x_b(pi) - Q I / V_bdc^(gamma - 1) + (p_in - p_ex) V_d with
    I = integral V^(gamma - 1) dx_b; U = p V / (gamma - 1)."""
    g, p = eng.geometry, eng.pressure
    gam, comb = p.gamma, p.combustion
    if p.load_control == "intake":
        pin, Q = u, p.heat_per_charge * u * g.displacement_m3
    else:
        pin, Q = p.intake_pressure_pa, u
    I = quad(lambda t: g.volume(t) ** (gam - 1) * comb.burn_rate(t), comb.start_rad, np.pi,
             epsabs=0, epsrel=1e-13, limit=200)[0]
    vb = float(g.volume(np.pi))
    return (Q * float(comb.burnt_fraction(np.pi)) - Q * I / vb ** (gam - 1)
            + (pin - p.exhaust_pressure_pa) * g.displacement_m3)


@pytest.mark.parametrize("name, torque", [("si-inline4", 100.0), ("si-inline4", 180.0),
                                          ("si-v8", 250.0), ("diesel-inline6", 600.0)])
def test_mean_torque_equals_indicated_work(name, torque):
    """C_0 = N W / (4 pi) = N IMEP V_d / (4 pi) to 1e-9."""
    eng = physical_engine(name)
    s = eng.spectrum(150.0, torque)
    W = _first_law_work(eng, s.load_value)
    assert s.mean_torque_nm == pytest.approx(eng.n_cylinders * W / (4 * np.pi), rel=1e-9)
    assert s.imep_pa * eng.geometry.displacement_m3 == pytest.approx(W, rel=1e-9)
    # and the model's pressure at the end of expansion agrees with the first law
    g, p = eng.geometry, eng.pressure
    end = float(eng.cylinder_pressure(np.pi - 1e-12, torque))
    vb = float(g.volume(np.pi))
    Q = (p.heat_per_charge * s.load_value * g.displacement_m3
         if p.load_control == "intake" else s.load_value)
    pin = s.load_value if p.load_control == "intake" else p.intake_pressure_pa
    I = quad(lambda t: g.volume(t) ** (p.gamma - 1) * p.combustion.burn_rate(t),
             p.combustion.start_rad, np.pi, epsabs=0, epsrel=1e-13, limit=200)[0]
    assert end == pytest.approx(pin + (p.gamma - 1) * Q * I / vb ** p.gamma, rel=1e-9)


def test_motored_cycle():
    """Q = 0 and p_in = p_ex: IMEP 0 and p_max = p_in CR^gamma (20.0 bar at CR 10)."""
    g = CylinderGeometry(0.086, 0.086, 0.143, 10.0, 0.6)
    p = SingleZonePressure(WiebeCombustion(-0.2, 0.8), 1.3, "fuel", 1e5,
                           intake_pressure_pa=1e5)
    P0, _ = p.basis(g, np.array([0.0]))
    assert P0[0] == pytest.approx(1e5 * 10 ** 1.3, rel=1e-12)
    assert 1e5 * 10 ** 1.3 == pytest.approx(20.0e5, rel=0.005)
    eng = PhysicalEngine("m", g, p, Firing((1,)))
    _, G0, _, _ = eng._coefficients
    assert abs(G0[0]) < 1e-12 * 1e5 * g.displacement_m3


def _within(value, ref, decimals):
    """5 % of the notes' number, or half a unit of its last printed digit."""
    assert abs(value - ref) <= max(0.05 * abs(ref), 0.5 * 10 ** -decimals), (value, ref)


def test_si_inline4_matches_research_notes():
    """Research notes sec. 5: I4 at 100 N m (IMEP 6.29 bar, p_in 0.56 bar, p_max 30 bar):
    gas-only orders 2/4/6/8 = 1.72/0.75/0.32/0.15; with inertia at 100 rad/s
    1.50/0.75, at 400 rad/s 1.84/0.62; peak/mean 3.41 at 100 rad/s. Full load (IMEP
    12.0 bar, 190 N m): p_max 53 bar, gas orders 1.65/0.71, peak/mean 3.34."""
    eng = physical_engine("si-inline4")
    gas = eng.spectrum(0.0, 100.0)
    _within(gas.imep_pa / 1e5, 6.29, 2)
    _within(gas.load_value / 1e5, 0.56, 2)
    _within(gas.peak_pressure_pa / 1e5, 30.0, 0)
    for q, ref in ((2, 1.72), (4, 0.75), (6, 0.32), (8, 0.15)):
        _within(gas.amplitude(q) / 100.0, ref, 2)
    for speed, refs in ((100.0, ((2, 1.50), (4, 0.75))), (400.0, ((2, 1.84), (4, 0.62)))):
        s = eng.spectrum(speed, 100.0)
        for q, ref in refs:
            _within(s.amplitude(q) / 100.0, ref, 2)
    th = np.linspace(-2 * np.pi, 2 * np.pi, 14400, endpoint=False)
    _within(eng.torque(th, 100.0, 100.0).torque_nm.max() / 100.0, 3.41, 2)
    full = 12.0e5 * eng.displacement_m3 / (4 * np.pi)
    _within(full, 190.0, 0)
    s = eng.spectrum(0.0, full)
    _within(s.peak_pressure_pa / 1e5, 53.0, 0)
    _within(s.amplitude(2) / full, 1.65, 2)
    _within(s.amplitude(4) / full, 0.71, 2)
    _within(eng.torque(th, 100.0, full).torque_nm.max() / full, 3.34, 2)
    # the inertia order 2 at 400 rad/s is 355 N m and opposes the gas order 2
    s4 = eng.spectrum(400.0, full)
    _within(abs(s4.inertia_coefficient_nm[3]) * 2, 355.0, 0)
    assert s4.amplitude(2) < 0.35 * full      # notes: nearly cancelled (0.24)


@pytest.mark.parametrize("name, refs", [
    ("si-inline6", ((3, 1.07), (6, 0.32), (9, 0.11))),
    ("si-v8", ((4, 0.75), (8, 0.15), (12, 0.04), (16, 0.01))),
])
def test_same_cylinder_engines_match_research_notes(name, refs):
    """Notes sec. 5: the same cylinder at IMEP 6.29 bar and 100 rad/s."""
    eng = physical_engine(name)
    T0 = 6.29e5 * eng.displacement_m3 / (4 * np.pi)
    s = eng.spectrum(100.0, T0)
    for q, ref in refs:
        _within(s.amplitude(q) / T0, ref, 2)


# -- firing, cancellation, misfire -----------------------------------------------------

@pytest.mark.parametrize("name, major", [("si-inline4", 2.0), ("si-inline6", 3.0),
                                         ("si-v8", 4.0), ("diesel-inline6", 3.0)])
def test_even_firing_cancels_minor_orders(name, major):
    """Only multiples of N/2 survive even firing, the rest vanish to round-off."""
    eng = physical_engine(name)
    s = eng.spectrum(250.0, 120.0, max_order=24)
    minor = np.abs(np.mod(s.orders / major + 0.5, 1.0) - 0.5) > 1e-9
    assert np.max(s.amplitude_nm[minor]) < 1e-10 * s.mean_torque_nm
    assert np.all(s.amplitude_nm[~minor][:4] > 1e-3 * s.mean_torque_nm)


@settings(max_examples=8, deadline=None)
@given(data=st.data())
def test_even_firing_any_order_cancels(data):
    """Any firing order with even intervals: orders that are not multiples of N/2 vanish,
    the others are N times the single cylinder's (same load)."""
    n = data.draw(st.integers(2, 8))
    rest = data.draw(st.permutations(list(range(2, n + 1))))
    base = physical_engine("si-inline4")
    one = dataclasses.replace(base, firing=Firing((1,)), cylinder_scale=None,
                              cylinder_shift_rad=None)
    eng = dataclasses.replace(base, firing=Firing((1, *rest)), cylinder_scale=None,
                              cylinder_shift_rad=None)
    u = 0.6e5
    s = eng.spectrum(180.0, float(eng.mean_torque_for_load(u)), max_order=12)
    s1 = one.spectrum(180.0, float(one.mean_torque_for_load(u)), max_order=12)
    major = np.isclose(np.mod(2 * s.orders / n + 0.5, 1.0), 0.5)
    assert np.max(s.amplitude_nm[~major], initial=0.0) < 1e-10 * s.mean_torque_nm
    np.testing.assert_allclose(s.coefficient_nm[major], n * s1.coefficient_nm[major],
                               rtol=1e-10, atol=1e-10 * s.mean_torque_nm)


def test_order_ratios_do_not_depend_on_cylinder_count():
    """Identical cylinders at the same IMEP and speed: the same a_q / C_0 for an order
    that survives in the I4, I6 and V8 (12), and for order 4 in the I4 and V8 (Table 2's
    0.7 against 0.9 cannot both hold)."""
    ratios = {}
    for name in ("si-inline4", "si-inline6", "si-v8"):
        eng = physical_engine(name)
        T0 = 8e5 * eng.displacement_m3 / (4 * np.pi)
        ratios[name] = eng.spectrum(200.0, T0, max_order=24)
    for q in (12.0, 24.0):
        r = [ratios[n].amplitude(q) / ratios[n].mean_torque_nm for n in ratios]
        assert r == pytest.approx([r[0]] * 3, rel=1e-9)
    r4 = [ratios[n].amplitude(4) / ratios[n].mean_torque_nm for n in ("si-inline4", "si-v8")]
    assert r4[0] == pytest.approx(r4[1], rel=1e-9)


@pytest.mark.parametrize("cyl", [1, 3])
def test_misfire_restores_minor_orders_as_predicted(cyl):
    """One misfire: the engine's C_q for a cancelled order is -dC_q exp(-i q phi_m), dC
    the spectrum of the missing combustion torque (FFT of its own torque curve at the
    same load), and the torque curve's FFT gives the same spectrum."""
    base = physical_engine("si-inline4")
    eng = base.with_misfire(cyl)
    s = eng.spectrum(100.0, 100.0, max_order=12)
    u = s.load_value
    g = eng.geometry
    P0f, P1f = eng.pressure.basis(g, CYCLE, 1.0)
    P0m, P1m = eng.pressure.basis(g, CYCLE, 0.0)
    dT = ((P0f + u * P1f) - (P0m + u * P1m)) * g.volume_derivative(CYCLE)
    dC = fft_orders(dT)[1:25]
    phi = eng.firing.angles_rad[cyl - 1]
    minor = np.mod(s.orders, 2.0) != 0
    pred = -dC * np.exp(-1j * s.orders * phi)
    np.testing.assert_allclose(s.coefficient_nm[minor], pred[minor], rtol=1e-6,
                               atol=1e-6 * abs(dC).max())
    assert s.amplitude(0.5) > 0.05 * s.mean_torque_nm          # restored, not small
    direct = fft_orders(eng.torque(CYCLE, 100.0, 100.0).torque_nm)[1:25]
    np.testing.assert_allclose(s.coefficient_nm, direct, rtol=1e-6,
                               atol=1e-6 * abs(direct).max())
    assert s.mean_torque_nm == pytest.approx(100.0, rel=1e-12)  # load raised to hold it
    assert u > base.spectrum(100.0, 100.0).load_value


def test_cylinder_scale_interpolates_and_phase_shift_delays():
    """Scale 0.5 on one cylinder is halfway between its fired and motored pressure at the
    same load; a shift delays that cylinder's combustion."""
    eng = physical_engine("si-inline4")
    half = eng.with_variation(scale=(1, 0.5, 1, 1))
    u = 0.7e5
    T0 = float(half.mean_torque_for_load(u))
    th = np.linspace(-np.pi, np.pi, 721)
    p_half = half.cylinder_pressure(th, T0, cylinder=2)
    P0f, P1f = eng.pressure.basis(eng.geometry, th, 1.0)
    P0m, P1m = eng.pressure.basis(eng.geometry, th, 0.0)
    np.testing.assert_allclose(p_half, 0.5 * (P0f + u * P1f + P0m + u * P1m), rtol=1e-12)
    late = eng.with_variation(shift_rad=(0, 0, 0.1, 0))
    s = late.spectrum(100.0, 100.0)
    assert s.amplitude(0.5) > 1e-3 * 100.0
    p_late = late.cylinder_pressure(th, 100.0, cylinder=3)
    p_nom = late.cylinder_pressure(th, 100.0, cylinder=1)
    assert th[np.argmax(p_late)] > th[np.argmax(p_nom)]


def test_uneven_v_twin():
    """A 45 deg V-twin on one pin fires at 0 and 315 deg: its spectrum is the single
    cylinder's times (1 + exp(-i q 315 deg)), half orders included."""
    cyl = physical_engine("si-inline4")
    one = dataclasses.replace(cyl, firing=Firing((1,)), cylinder_scale=None,
                              cylinder_shift_rad=None)
    firing = Firing((1, 2), (315.0, 405.0))
    firing.check_layout(tdc_angles_deg([0.0], [1, 1], [0, 1], -45.0))
    with pytest.raises(ExcitationError) as exc:
        firing.check_layout(tdc_angles_deg([0.0], [1, 1], [0, 1], 45.0))
    assert exc.value.field == "firing_order"
    twin = dataclasses.replace(one, firing=firing, cylinder_scale=None,
                               cylinder_shift_rad=None)
    s2 = twin.spectrum(200.0, 40.0, max_order=12)
    s1 = one.spectrum(200.0, 20.0, max_order=12)
    assert s2.load_value == pytest.approx(s1.load_value, rel=1e-12)
    np.testing.assert_allclose(s2.coefficient_nm,
                               s1.coefficient_nm * (1 + np.exp(-1j * s1.orders
                                                               * np.radians(315.0))),
                               rtol=1e-10, atol=1e-10 * abs(s1.coefficient_nm).max())
    assert s2.amplitude(0.5) > 0.1 * 40.0
    assert list(firing.angles_deg) == [0.0, 315.0]
    assert Firing.from_angles_deg([0.0, 315.0]) == firing


def test_v8_layout_from_crank_throws_fires_evenly():
    eng = physical_engine("si-v8")
    assert eng.firing.is_even
    assert sorted(eng.firing.angles_deg) == pytest.approx(np.arange(0, 720, 90))


# -- spectra, batching, EngineModel ----------------------------------------------------

@settings(max_examples=15, deadline=None)
@given(speeds=st.lists(st.floats(0.0, 700.0), min_size=1, max_size=4),
       torques=st.lists(st.floats(5.0, 185.0), min_size=1, max_size=3))
def test_batched_spectra_equal_single_points(speeds, torques):
    eng = physical_engine("si-inline4")
    b = eng.spectra(speeds, torques, max_order=12)
    for i, w in enumerate(speeds):
        for j, T in enumerate(torques):
            s = eng.spectrum(w, T, max_order=12)
            np.testing.assert_allclose(b.coefficient_nm[i, j], s.coefficient_nm,
                                       rtol=1e-12, atol=1e-12 * T)
    assert b.amplitude_ratio.shape == (len(speeds), len(torques), 24)


def test_spectrum_rebuilds_torque_with_phases_from_cylinder1_tdc():
    """EngineModel from the spectrum (orders to 48): T_E0 (1 + sum A sin(q theta + p))
    reproduces the directly evaluated torque (RMS error < 0.5 % of the mean)."""
    eng = physical_engine("si-inline4").with_misfire(2)
    model = eng.spectrum(150.0, 90.0, max_order=48).engine_model()
    th = np.linspace(-2 * np.pi, 2 * np.pi, 4001)
    direct = eng.torque(th, 150.0, 90.0).torque_nm
    err = model.torque_at_angle(th, 90.0) - direct
    assert np.sqrt(np.mean(err ** 2)) < 0.005 * 90.0
    assert model.fundamental_order() == 0.5


def test_trace_pressure_round_trip(tmp_path):
    """A CSV trace sampled from the Wiebe model at 0.5 deg gives nearly the same orders;
    its mean torque equals the p dV integral of the interpolated trace."""
    eng = physical_engine("si-inline4")
    deg = np.arange(-360.0, 360.0, 0.5)
    p = eng.cylinder_pressure(np.radians(deg), 100.0)
    f = tmp_path / "p.csv"
    f.write_text("crank_angle_deg,pressure_pa\n" + "\n".join(
        f"{a:.6f},{v:.9g}" for a, v in zip(deg, p, strict=True)))
    tr = dataclasses.replace(eng, pressure=TracePressure.from_csv(f))
    s = tr.spectrum(100.0)
    ref = eng.spectrum(100.0, 100.0)
    assert s.mean_torque_nm == pytest.approx(100.0, rel=2e-4)
    for q in (2, 4, 6):
        assert s.amplitude(q) == pytest.approx(ref.amplitude(q), rel=2e-3)
    g = eng.geometry
    pts = np.radians(deg)
    W = sum(quad(lambda t: (tr.pressure.measured(t) - g.crankcase_pressure_pa)
                 * g.volume_derivative(t), a, b, epsabs=0, epsrel=1e-12)[0]
            for a, b in zip(pts, np.append(pts[1:], 2 * np.pi), strict=True))
    assert s.mean_torque_nm == pytest.approx(4 * W / (4 * np.pi), rel=1e-9)
    # scaled to another load, and misfire motors the cylinder
    assert tr.spectrum(100.0, 60.0).mean_torque_nm == pytest.approx(60.0, rel=1e-12)
    assert tr.with_misfire(1).spectrum(100.0, 60.0).amplitude(0.5) > 1.0


# -- bad input -------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, field", [
    ({"bore_m": 0.0}, "bore_m"), ({"stroke_m": -0.1}, "stroke_m"),
    ({"conrod_m": 0.04}, "conrod_m"), ({"reciprocating_mass_kg": 0.0},
                                       "reciprocating_mass_kg"),
    ({"rotating_mass_kg": -1.0}, "rotating_mass_kg"), ({"compression_ratio": 1.0},
                                                       "compression_ratio"),
    ({"bore_m": float("nan")}, "bore_m"), ({"crankcase_pressure_pa": -1.0},
                                           "crankcase_pressure_pa"),
])
def test_bad_geometry(kwargs, field):
    base = dict(bore_m=0.086, stroke_m=0.086, conrod_m=0.143, compression_ratio=10.0,
                reciprocating_mass_kg=0.6)
    with pytest.raises(ExcitationError) as exc:
        CylinderGeometry(**(base | kwargs))
    assert exc.value.field == field


@pytest.mark.parametrize("order, intervals, field", [
    ((1, 2, 2, 4), None, "firing_order"), ((1, 3, 2), (180, 180, 180), "firing_intervals_deg"),
    ((0, 1, 2), None, "firing_order"), ((), None, "firing_order"),
    ((1, 2), (360.0, 300.0), "firing_intervals_deg"), ((1, 2), (720.0, 0.0),
                                                       "firing_intervals_deg"),
])
def test_bad_firing(order, intervals, field):
    with pytest.raises(ExcitationError) as exc:
        Firing(order, intervals)
    assert exc.value.field == field


@pytest.mark.parametrize("rows, field", [
    ([(0, 1e5), (10, 2e5), (5, 1e5)], "crank_angle_deg"),          # non-monotone
    ([(a, 1e5) for a in np.arange(0, 360, 1.0)], "crank_angle_deg"),  # gap: half a cycle
    ([(a, -5.0 if a == 90 else 1e5) for a in np.arange(-360, 360, 2.0)], "pressure_pa"),
])
def test_bad_trace(tmp_path, rows, field):
    f = tmp_path / "p.csv"
    f.write_text("crank_angle_deg,pressure_pa\n" + "\n".join(f"{a},{p}" for a, p in rows))
    with pytest.raises(ExcitationError) as exc:
        TracePressure.from_csv(f)
    assert exc.value.field == field


def test_bad_operating_point():
    eng = physical_engine("si-inline4")
    for T in (0.0, -10.0, 500.0):
        with pytest.raises(ExcitationError) as exc:
            eng.spectrum(100.0, T)
        assert exc.value.field == "mean_torque"
    with pytest.raises(ExcitationError) as exc:
        eng.with_misfire(5)
    assert exc.value.field == "misfire"
    with pytest.raises(ExcitationError):
        eng.with_misfire(1, 2, 3, 4)
