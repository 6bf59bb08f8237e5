"""Floquet multipliers and stability beyond the fold: negative real multipliers (period
doubling, the first instability tongue of a damped Mathieu oscillator) and complex ones
(Neimark-Sacker type, a damped or negatively damped linear oscillator), each against a
closed form or an independent integration of the variational equation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dctvib.nonlinear.harmonic_balance.condensation import NonlinearSystem
from dctvib.nonlinear.harmonic_balance.stability import (
    floquet_multipliers,
    is_stable,
    monodromy,
)


class _Law:
    """A one-coupling law with stiffness k0 (1 + eps * twist) and constant damping c_law:
    along the twist s(t) = cos(w t) the linearisation is the damped Mathieu equation
    x'' + (c + c_law) x' + k0 (1 + eps cos w t) x = 0 (J = 1)."""

    def __init__(self, k0, eps=0.0, c_law=0.0):
        self.k0, self.eps, self.c_law = k0, eps, c_law

    def torque(self, s, v):
        s = np.asarray(s, float)
        return self.k0 * (s + 0.5 * self.eps * s * s) + self.c_law * np.asarray(v, float)

    def stiffness(self, s, v):
        return self.k0 * (1.0 + self.eps * np.asarray(s, float)) + 0.0 * np.asarray(v, float)

    def damping(self, s, v):
        return np.full(np.broadcast(np.asarray(s), np.asarray(v)).shape, self.c_law)


def _oscillator(k0, c, eps=0.0, c_law=0.0, J=1.0):
    """One inertia J (kg m^2) on a spring to ground carrying the law; viscous c."""
    law = _Law(k0, eps, c_law)
    return NonlinearSystem(dofs=("x",), labels=("x",), J=np.array([[J]]),
                           C=np.array([[c]]), K_ref=np.array([[k0]]), D_nl=np.array([[1.0]]),
                           laws=(law,), k_ref=np.array([k0]), couplings=("k",),
                           b=np.array([1.0]), meta={})


# twist harmonics of s(t) = Re(1 * e^{i w t}) = cos(w t)
COS = np.array([[0.0, 1.0]], complex)


def _mathieu_monodromy_by_ode(k0, c, eps, w):
    """Independent: integrate y' = [[0, 1], [-k0 (1 + eps cos w t), -c]] y over one period
    from the two unit states (scipy DOP853, rtol 1e-12)."""
    T = 2 * np.pi / w

    def f(t, y):
        x, v = y
        return [v, -k0 * (1 + eps * np.cos(w * t)) * x - c * v]

    cols = [solve_ivp(f, (0.0, T), e, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
            for e in ([1.0, 0.0], [0.0, 1.0])]
    return np.array(cols).T


def test_damped_oscillator_multipliers_closed_form_complex():
    """Constant coefficients: mu = exp((-zeta wn +/- i wd) T), a complex pair of modulus
    exp(-zeta wn T) (stable)."""
    J, k, c = 0.5, 800.0, 1.2
    wn = math.sqrt(k / J)
    zeta = c / (2 * math.sqrt(k * J))
    wd = wn * math.sqrt(1 - zeta ** 2)
    w = 7.3  # base frequency, rad/s: T = 0.86 s, ~ 4.9 free oscillations per period
    T = 2 * np.pi / w
    mu = floquet_multipliers(_oscillator(k, c, J=J), w, 0.0 * COS)
    expected = np.exp((-zeta * wn + 1j * wd) * T)
    # |mu| from the closed form; constant coefficients make the sub-step product exact up
    # to the Taylor exponential's 1e-17 truncation times ~2^12 squarings: 1e-9 is generous
    np.testing.assert_allclose(np.abs(mu), abs(expected), rtol=1e-9)
    np.testing.assert_allclose(np.sort(np.angle(mu)), [-np.angle(expected), np.angle(expected)],
                               rtol=0, atol=1e-9)
    assert np.all(np.abs(mu.imag) > 0.1 * np.abs(mu))  # genuinely complex
    assert is_stable(mu)


def test_negatively_damped_oscillator_is_unstable_complex_pair():
    """Neimark-Sacker type: a complex pair outside the unit circle, |mu| = exp(+zeta wn T),
    with a negative real part (so max |Re mu| < 1 although |mu| > 1)."""
    k, c_neg = 400.0, 0.3  # J = 1: wn = 20 rad/s, the law's damping is -c_neg
    wn = 20.0
    zeta = c_neg / (2 * math.sqrt(k))
    wd = wn * math.sqrt(1 - zeta ** 2)
    T = 2.1 / wd  # wd T = 2.1 rad: Re(mu) = |mu| cos 2.1 < 0
    w = 2 * np.pi / T
    ns = _oscillator(k, 0.0, c_law=-c_neg)
    mu = floquet_multipliers(ns, w, 0.0 * COS)
    np.testing.assert_allclose(np.abs(mu), math.exp(zeta * wn * T), rtol=1e-9)
    np.testing.assert_allclose(np.abs(np.angle(mu)), 2.1, rtol=0, atol=1e-9)
    assert np.all(np.abs(mu) > 1.0) and np.all(mu.real < 0)
    assert not is_stable(mu)


@pytest.mark.parametrize("c_law, stable", [(0.0, True), (-1.2, False)])
def test_half_period_oscillator_has_negative_real_multipliers(c_law, stable):
    """Base frequency w = 2 wd (wd T = pi): both multipliers are -exp(-zeta wn T), a double
    negative real multiplier; with negative damping it is below -1 (unstable)."""
    k, c = 900.0, 0.6  # J = 1: wn = 30 rad/s
    wn = 30.0
    c_tot = c + c_law
    zeta = c_tot / (2 * wn)
    wd = wn * math.sqrt(1 - zeta ** 2)
    w = 2 * wd
    T = 2 * np.pi / w
    mu = floquet_multipliers(_oscillator(k, c, c_law=c_law), w, 0.0 * COS)
    expected = -math.exp(-zeta * wn * T)
    # a double eigenvalue of -r I: eig's error is ~sqrt(eps * |M|) ~ 1e-8 at worst
    np.testing.assert_allclose(mu, [expected, expected], rtol=0, atol=1e-6)
    assert is_stable(mu) is stable


def test_mathieu_first_tongue_period_doubling():
    """Damped Mathieu oscillator pumped at twice its natural frequency (first tongue):
    real negative multipliers, the critical one below -1 (period doubling, unstable);
    product exp(-c T) (Liouville) and both against an independent integration."""
    k0, c, eps, w = 1.0, 0.05, 0.4, 2.0
    T = 2 * np.pi / w
    ns = _oscillator(k0, c, eps=eps)
    mu = floquet_multipliers(ns, w, COS, n_steps=4096)
    ref = np.linalg.eigvals(_mathieu_monodromy_by_ode(k0, c, eps, w))
    ref = ref[np.argsort(-np.abs(ref))]
    assert np.all(np.abs(ref.imag) < 1e-9) and np.all(ref.real < 0)  # the premise
    # midpoint sub-steps are second order: (T / 4096)^2 * |A|^2 ~ 1e-6; 1e-4 leaves room
    np.testing.assert_allclose(mu, ref, rtol=1e-4, atol=1e-6)
    assert np.all(np.abs(mu.imag) <= 1e-6) and mu[0].real < -1.0 < mu[1].real < 0.0
    # Liouville: det M = exp(-int trace A dt) = exp(-c T) exactly for any eps
    assert np.prod(mu).real == pytest.approx(math.exp(-c * T), rel=1e-6)
    assert not is_stable(mu)
    # the monodromy matrix itself, from t = 0 (not a time-shifted, similar matrix): the
    # midpoint product is second order, (T / 4096)^2 |A|^2 ~ 1e-6 (3e-8 seen)
    M = monodromy(ns, w, COS, n_steps=4096)
    np.testing.assert_allclose(M, _mathieu_monodromy_by_ode(k0, c, eps, w), rtol=0, atol=1e-6)
    # it maps the period-doubled solution's state to minus itself (times |mu|)
    vals, vecs = np.linalg.eig(M)
    j = int(np.argmin(vals.real))
    np.testing.assert_allclose(M @ vecs[:, j], vals[j] * vecs[:, j], atol=1e-9)


def test_mathieu_outside_tongue_complex_pair_modulus_closed_form():
    """Pumped away from the tongues (w = 3 wn): a complex pair, each of modulus
    exp(-c T / 2) exactly (their product is exp(-c T), and they are conjugates); stable."""
    k0, c, eps, w = 1.0, 0.05, 0.4, 3.0
    T = 2 * np.pi / w
    mu = floquet_multipliers(_oscillator(k0, c, eps=eps), w, COS, n_steps=4096)
    ref = np.linalg.eigvals(_mathieu_monodromy_by_ode(k0, c, eps, w))
    assert np.all(np.abs(ref.imag) > 0.05)  # the premise: complex
    np.testing.assert_allclose(np.abs(mu), math.exp(-c * T / 2), rtol=1e-5)
    np.testing.assert_allclose(np.sort_complex(mu), np.sort_complex(ref), rtol=0, atol=1e-4)
    M = monodromy(_oscillator(k0, c, eps=eps), w, COS, n_steps=4096)
    np.testing.assert_allclose(M, _mathieu_monodromy_by_ode(k0, c, eps, w), rtol=0, atol=1e-6)
    assert is_stable(mu)


def test_is_stable_uses_the_modulus():
    """Direct classification of given multipliers: modulus, not real part."""
    assert not is_stable(np.array([-1.05, 0.3]))  # period doubling
    assert is_stable(np.array([-0.95, 0.3]))
    assert not is_stable(np.array([0.2 + 1.0j, 0.2 - 1.0j]))  # |mu| = 1.02, Re mu = 0.2
    assert is_stable(np.array([0.2 + 0.97j, 0.2 - 0.97j]))  # |mu| = 0.99
    assert not is_stable(np.array([0.6 + 0.8j, 0.6 - 0.8j]))  # on the circle: not asymptotic
