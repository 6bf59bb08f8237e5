"""The per-order amplitudes and phases of every degree of freedom in the nonlinear response
JSON (``dctvib response --damper ... --method hbm --format json``) against an independent
computation: the equation of motion with the damper law, written out in this test from the
assembled matrices and the engine torque of Eq. 19 with Table 2's numbers, integrated over
one period by scipy from the JSON's own state at t = 0, then Fourier-transformed here.

If the JSON reports the wrong harmonic for an order, a wrong phase convention or scale, or
a harmonic balance that is not a periodic solution, the integrated period disagrees."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dctvib.presets import powertrain
from dctvib.presets.dampers import damper, damper_system

TABLE2 = {"inline4": ((2.0, 1.8), (4.0, 0.7)), "inline6": ((3.0, 1.2), (6.0, 0.5), (9.0, 0.2))}
FUNDAMENTAL = {"inline4": 2.0, "inline6": 3.0}  # lowest common order, by hand


def _reference_period(system, eng, T0, speed, y0, n_samples, mean=False):
    """Integrate J q'' + C q' + K_lin q + D_nl^T T_law(D_nl q, D_nl q') = b T_E(t) over one
    fundamental period 2 pi / (g Omega) from y0 = [q, q'] (rad, rad/s); T_E(t) =
    T0 sum_k A_k sin(n_k Omega t) (Eq. 19), plus T0 itself with ``mean`` (Eq. 15, the
    default for dampers with stages). Returns the samples (t, q, q', q'')."""
    n = system.n
    J = np.asarray(system.J, float)
    C = np.asarray(system.C, float)
    K_lin = np.asarray(system.stiffness_matrix(exclude_laws=True), float)
    idx = np.flatnonzero(system.law_mask)
    D = np.asarray(system.D)[idx]
    laws = [system.laws[i] for i in idx]
    b = np.asarray(system.B)[:, system.input_index("engine")]
    Jinv = np.linalg.inv(J)

    def torque_e(t):
        return T0 * (float(mean) + sum(A * np.sin(order * speed * t)
                                       for order, A in TABLE2[eng]))

    def acc(t, q, v):
        s, sd = D @ q, D @ v
        law = np.array([lw.torque(s[i], sd[i]) for i, lw in enumerate(laws)])
        return Jinv @ (b * torque_e(t) - C @ v - K_lin @ q - D.T @ law)

    def f(t, y):
        return np.concatenate([y[n:], acc(t, y[:n], y[n:])])

    T = 2 * np.pi / (FUNDAMENTAL[eng] * speed)
    t = T * np.arange(n_samples + 1) / n_samples
    scale = np.concatenate([np.full(n, np.abs(y0[:n]).max()), np.full(n, np.abs(y0[n:]).max())])
    sol = solve_ivp(f, (0.0, T), y0, method="DOP853", t_eval=t, rtol=1e-11,
                    atol=1e-11 * scale)
    assert sol.success
    q, v = sol.y[:n], sol.y[n:]
    a = np.column_stack([acc(tk, q[:, k], v[:, k]) for k, tk in enumerate(t)])
    return t, q, v, a


def _per_harmonic(x, h):
    """Complex amplitude of harmonic h of one period of samples (endpoint excluded):
    x(t) ~ Re(c e^{i h w t}); returned as (|c|, phase p with |c| sin(h w t + p))."""
    N = x.shape[-1] - 1
    c = 2.0 * np.fft.rfft(x[..., :N], axis=-1)[..., h] / N
    return np.abs(c), np.angle(c) + np.pi / 2  # Re(c e^{i th}) = |c| sin(th + arg c + pi/2)


def _wrap(p):
    return (p + np.pi) % (2 * np.pi) - np.pi


@pytest.mark.parametrize("model, eng, kind, speed, torque", [
    ("single", "inline4", "alt4", 100.0, 100.0),
    ("dual", "inline6", "alt1", 140.0, 80.0),
])
def test_hbm_json_per_order_amplitudes_and_phases(run_cli, model, eng, kind, speed, torque):
    r = run_cli("response", "--vehicle", "grounded", "--model", model, "--engine", eng, "--speed",
                speed, "--torque",
                torque, "--damper", kind, "--method", "hbm", "--revolutions", "1",
                "--points", "25", "--format", "json")
    assert r.code == 0, r.err
    d = json.loads(r.out)
    assert d["method"] == "hbm" and d["damper"] == kind
    pt = powertrain(model, vehicle="grounded")
    system = damper_system(pt, damper(kind, float(pt.parameters.values["K1"])))
    dofs = list(system.dofs)
    assert list(d["dofs"]) == dofs
    # the state at t = 0 as the JSON reports it
    q0 = np.array([d["series"][f"{k}_angle_rad"][0] for k in dofs])
    v0 = np.array([d["series"][f"{k}_velocity_rad_s"][0] for k in dofs])
    N = 1024  # samples of the period: harmonics up to 511, the response's are ~1e-8 by 40
    t, q, v, a = _reference_period(system, eng, torque, speed, np.concatenate([q0, v0]), N,
                                   mean=d["include_mean"])
    # it is a periodic solution: one period returns to the start (HBM truncated at its
    # converged H, htol 1e-5; 1e-4 of the largest value leaves room, a wrong state does not)
    assert np.abs(q[:, -1] - q0).max() <= 1e-4 * np.abs(q).max()
    assert np.abs(v[:, -1] - v0).max() <= 1e-4 * np.abs(v).max()
    g = FUNDAMENTAL[eng]
    w = g * speed
    for j, name in enumerate(dofs):
        entry = d["dofs"][name]
        # peak-to-peak over the period (1024 samples of a smooth curve: 1e-3 relative)
        assert entry["angle_p2p_rad"] == pytest.approx(np.ptp(q[j]), rel=1e-3)
        assert entry["acceleration_p2p_rad_s2"] == pytest.approx(np.ptp(a[j]), rel=1e-3)
        assert [o["order"] for o in entry["orders"]] == [n for n, _ in TABLE2[eng]]
        for o, (n, _) in zip(entry["orders"], TABLE2[eng], strict=True):
            h = int(n / g)
            for key, x in (("angle", q[j]), ("velocity", v[j]), ("acceleration", a[j])):
                amp, phase = _per_harmonic(x, h)
                unit = {"angle": "rad", "velocity": "rad_s", "acceleration": "rad_s2"}[key]
                # amplitudes to 1e-4 of this DOF's largest order (HBM truncation error)
                big = max(_per_harmonic(x, int(m / g))[0] for m, _ in TABLE2[eng])
                assert o[f"{key}_amplitude_{unit}"] == pytest.approx(amp, rel=1e-4,
                                                                     abs=1e-4 * big), (
                    name, n, key)
                if key == "angle":
                    # and the amplitude relations |v| = h w |q|, |a| = (h w)^2 |q|
                    assert o["velocity_amplitude_rad_s"] == pytest.approx(
                        h * w * amp, rel=1e-4, abs=1e-4 * big * h * w)
                    # phase of |X| sin(n Omega t + phase): 1e-3 rad where the order is
                    # not negligible (a wrong convention is off by pi/2 or pi)
                    if amp > 1e-3 * big:
                        tol = 1e-3 + 1e-4 * big / amp
                        assert abs(_wrap(o["angle_phase_rad"] - phase)) < tol, (
                            name, n, o["angle_phase_rad"], phase)
