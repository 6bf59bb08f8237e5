"""Engine torque against time (paper Eqs. 15 and 19, Table 2), checked against the formula
written out by hand with the paper's numbers, never against the engine object's own
methods; and the same torque where the nonlinear and linear response JSON carries it."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dctvib.excitation import ENGINES, EngineModel, Harmonic
from dctvib.nonlinear.harmonic_balance.condensation import forcing_harmonics

# Table 2, typed in from the paper: orders per crankshaft revolution, amplitudes as a
# fraction of the mean torque
TABLE2 = {
    "inline4": ((2.0, 1.8), (4.0, 0.7)),
    "inline6": ((3.0, 1.2), (6.0, 0.5), (9.0, 0.2)),
    "v8": ((4.0, 0.9), (8.0, 0.15), (16.0, 0.03)),
}
T0, OMEGA = 85.0, 157.3  # N m, rad/s: not round, so n * Omega cannot hide a factor of 2
# 5 crankshaft revolutions, 4001 times: every order's sine sampled > 12 times a period
TIMES = np.linspace(0.0, 5 * 2 * np.pi / OMEGA, 4001)


def eq15(t, rows, T0, Omega, phases=None):
    """T(t) = T0 (1 + sum_k A_k sin(n_k Omega t + p_k)), N m, written out term by term."""
    phases = phases or [0.0] * len(rows)
    total = np.ones_like(t)
    for (n, A), p in zip(rows, phases, strict=True):
        total = total + A * np.sin(n * Omega * t + p)
    return T0 * total


# |T| <= T0 (1 + sum A) <= 3.5 T0 ~ 300 N m; sin of arguments up to 16 * 5 * 2 pi ~ 500 rad
# loses ~ 500 * eps ~ 1e-13 rad: 1e-11 N m absolute is ~100x that, a wrong frequency
# (n Omega / 2, Omega) is off by O(T0) = 85 N m
ATOL = 1e-11


@pytest.mark.parametrize("name", list(TABLE2))
def test_torque_against_time_is_eq15_with_table2(name):
    e = ENGINES[name]
    expected = eq15(TIMES, TABLE2[name], T0, OMEGA)
    np.testing.assert_allclose(e.torque(TIMES, T0, OMEGA), expected, rtol=0, atol=ATOL)
    # Eq. 19: the oscillating part alone
    np.testing.assert_allclose(e.oscillating_torque(TIMES, T0, OMEGA), expected - T0, rtol=0,
                               atol=ATOL)
    # the excitation frequencies themselves, n_k Omega in rad/s
    np.testing.assert_allclose(e.order_frequencies(OMEGA),
                               [n * OMEGA for n, _ in TABLE2[name]], rtol=1e-15)
    # crank-angle form at theta = Omega t is the same curve (constant speed)
    np.testing.assert_allclose(e.torque_at_angle(OMEGA * TIMES, T0), expected, rtol=0,
                               atol=ATOL)


def test_torque_with_phases_and_a_half_order():
    rows = ((0.5, 0.3), (1.5, 0.2), (3.0, 0.6))
    phases = [0.4, -1.1, 2.0]
    e = EngineModel("mine", tuple(Harmonic(n, A, p)
                                  for (n, A), p in zip(rows, phases, strict=True)))
    np.testing.assert_allclose(e.torque(TIMES, -40.0, 90.0),
                               eq15(TIMES, rows, -40.0, 90.0, phases), rtol=0, atol=ATOL)


@pytest.mark.parametrize("name", list(TABLE2))
def test_harmonic_balance_forcing_is_eq19(name):
    """The forcing the harmonic balance and the time reference integrate:
    Re sum_h F_h e^{i h w t} with w = g Omega (g the fundamental order) must be Eq. 19."""
    g = {"inline4": 2.0, "inline6": 3.0, "v8": 4.0}[name]  # lowest common order, by hand
    w = g * OMEGA
    F = forcing_harmonics(ENGINES[name], T0, OMEGA, w)
    assert sorted(F) == [int(n / g) for n, _ in TABLE2[name]]
    series = np.zeros_like(TIMES)
    for h, f in F.items():
        series += np.real(f * np.exp(1j * h * w * TIMES))
    np.testing.assert_allclose(series, eq15(TIMES, TABLE2[name], T0, OMEGA) - T0, rtol=0,
                               atol=ATOL)
    # with the mean torque (Eq. 15): an extra constant term T0 at h = 0
    F15 = forcing_harmonics(ENGINES[name], T0, OMEGA, w, include_mean=True)
    assert F15[0] == T0  # the mean torque itself, no arithmetic


@pytest.mark.parametrize("args, name", [
    (("--damper", "alt4", "--method", "hbm", "--engine", "inline4"), "inline4"),
    (("--damper", "alt1", "--method", "hbm", "--engine", "v8"), "v8"),
    (("--engine", "inline6"), "inline6"),  # the linear response's JSON
])
def test_response_json_engine_torque_series(run_cli, args, name):
    """``dctvib response ... --format json``: ``series.engine_torque_nm`` at ``time_s`` is
    Eq. 19 (oscillating part; the response is about the mean) with Table 2's numbers."""
    speed, torque = 113.0, 70.0
    r = run_cli("response", "--vehicle", "grounded", "--model", "single", "--speed", speed,
                "--torque", torque,
                "--revolutions", "3", "--points", "901", "--format", "json", *args)
    assert r.code == 0, r.err
    d = json.loads(r.out)
    t = np.asarray(d["time_s"])
    # the time axis itself: 3 revolutions at 113 rad/s
    assert t[0] == 0.0 and t[-1] == pytest.approx(3 * 2 * np.pi / speed, rel=1e-12)
    got = np.asarray(d["series"]["engine_torque_nm"])
    # Eq. 19 values up to ~2.5 T0 = 175 N m: 1e-10 N m is ~1e4 ulp and far below a wrong
    # frequency's O(70 N m)
    np.testing.assert_allclose(got, eq15(t, TABLE2[name], torque, speed) - torque, rtol=0,
                               atol=1e-10)
    # and the per-order torque amplitudes A_k T0 and frequencies n_k Omega / (2 pi)
    for o, (n, A) in zip(d["orders"], TABLE2[name], strict=True):
        assert o["order"] == n
        assert o["torque_amplitude_nm"] == pytest.approx(A * torque, rel=1e-14)
        assert o["frequency_hz"] == pytest.approx(n * speed / (2 * np.pi), rel=1e-14)
