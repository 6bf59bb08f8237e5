"""The shared DOP853 stepper alone (timedomain/stepper/dop853.py) on y' = A y, a damped
oscillator, against its exact solution expm(A t) y0: accuracy, order, dense output,
step rejection, the error norm's states and the failure statuses."""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest
from scipy.linalg import expm

from dctvib.timedomain.stepper import dense_eval, make_stepper
from dctvib.timedomain.stepper.dop853 import STATUS_TEXT


@numba.njit
def _linear(t, y, out, M):
    """out = M y (the stepper's ``args = (M,)``)."""
    for i in range(M.shape[0]):
        s = 0.0
        for j in range(M.shape[1]):
            s += M[i, j] * y[j]
        out[i] = s


@numba.njit
def _blows_up(t, y, out, _M):
    """A derivative that is infinite away from the start."""
    for i in range(y.shape[0]):
        out[i] = np.inf if t > 0.0 else 1.0


STEP = make_stepper(_linear)


def _oscillator(f_hz=1.0, zeta=0.05):
    """[x, v]' = [[0, 1], [-w^2, -2 zeta w]] [x, v] (w = 2 pi f, rad/s)."""
    w = 2.0 * math.pi * f_hz
    return np.array([[0.0, 1.0], [-w * w, -2.0 * zeta * w]])


def _work(n):
    return np.zeros((16, n)), np.empty(n), np.empty(n), np.empty((7, n))


def _integrate(M, y0, t_end, rtol, atol):
    """Steps from 0 to t_end (s); returns the final state and every step's (t, h, y)."""
    n = y0.size
    atol = np.full(n, atol)
    K, ytmp, ynew, _ = _work(n)
    y = y0.copy()
    f = M @ y
    t = 0.0
    h_abs = STEP.initial_step(t, y, f, rtol, atol, t_end, (M,))
    steps, rejected = [], 0
    while t < t_end:
        status, t_new, h, h_abs, h_next, rej = STEP.step(t, t_end, y, f, h_abs, n, rtol,
                                                         atol, (M,), K, ytmp, ynew)
        assert status == 0, STATUS_TEXT[status]
        rejected += rej
        steps.append((t, h, y.copy()))
        t, y, f, h_abs = t_new, ynew.copy(), K[12].copy(), h_next
    return y, steps, rejected


def test_a_damped_oscillator_matches_its_matrix_exponential():
    """20 periods at rtol 1e-12: the state within 1e-10 of expm(A t) y0 (relative to the
    amplitude; DOP853's global error at this tolerance is ~1e-11 here)."""
    M = _oscillator()
    y0 = np.array([1.0, 0.0])
    t_end = 20.0
    y, steps, _ = _integrate(M, y0, t_end, 1e-12, 1e-14)
    exact = expm(M * t_end) @ y0
    scale = np.max(np.abs(expm(M * 0.25) @ y0)) * np.array([1.0, 2.0 * math.pi])
    assert np.max(np.abs(y - exact) / scale) < 1e-10
    assert len(steps) > 20  # it did step (the oscillation limits the step)


def test_the_steps_are_scipys_dop853_steps():
    """SciPy's DOP853 (the same method, error norm and step-size control, written
    independently in numpy) from the same first step takes the same steps: as many,
    at times equal to 1e-7 relative. The error estimate is a sum of stages cancelling
    down to ~rtol of the state, so its round-off (the sums are ordered differently) is
    ~eps / rtol = 1e-8 relative, the step's (err^(-1/8)) ~1e-9, measured 2e-8 at most;
    an error coefficient off by a factor changes the steps by percent."""
    from scipy.integrate import DOP853

    M = _oscillator(f_hz=3.0, zeta=0.1)
    y0 = np.array([1.0, -2.0])
    rtol, atol = 1e-8, 1e-10
    _, steps, rejected = _integrate(M, y0, 2.0, rtol, atol)
    ours = np.array([t for t, _, _ in steps[1:]] + [2.0])
    first = steps[0][1]
    solver = DOP853(lambda t, y: M @ y, 0.0, y0, 2.0, rtol=rtol, atol=atol, first_step=first)
    theirs = []
    while solver.status == "running":
        solver.step()
        theirs.append(solver.t)
    assert len(ours) > 20
    assert len(theirs) == len(ours)
    np.testing.assert_allclose(theirs, ours, rtol=1e-7, atol=0.0)


@pytest.mark.parametrize("h", [0.1, 0.05])
def test_the_local_error_is_of_order_nine(h):
    """One step of h and of h/2 from the same state (tolerances so loose the first try
    is accepted): the local error of an 8th-order method scales as h^9, so halving h
    divides it by 2^9 = 512 (log2 of the ratio 8.7 and 8.9 measured at these h, nearing
    9 as h shrinks; the band [8.5, 9.5] is what order 8 allows, order 7 or 9 fails)."""
    M = _oscillator()
    y0 = np.array([1.0, 0.0])
    f0 = M @ y0
    K, ytmp, ynew, _ = _work(2)
    errs = []
    for step in (h, h / 2):
        status, t_new, hh, _, _, rej = STEP.step(0.0, 10.0, y0, f0, step, 2, 1e3,
                                                 np.full(2, 1e3), (M,), K, ytmp, ynew)
        assert (status, rej, t_new, hh) == (0, 0, step, step)
        errs.append(np.max(np.abs(ynew - expm(M * step) @ y0)))
    assert 8.5 < math.log2(errs[0] / errs[1]) < 9.5


def test_dense_output_matches_the_exact_solution_between_steps():
    """On every step of a run at rtol 1e-12, the 7th-order dense output at nine points
    inside the step is within 1e-10 of expm(A (t_n + x h)) y0, and at x = 0 it is the
    step's start exactly (every term carries a factor x)."""
    M = _oscillator(f_hz=2.0, zeta=0.1)
    y0 = np.array([0.3, -1.0])
    _, steps, _ = _integrate(M, y0, 2.0, 1e-12, 1e-14)
    K, ytmp, ynew, F = _work(2)
    out = np.empty(2)
    worst = 0.0
    for t, h, y in steps[::5]:
        f = M @ y
        status, _, hh, _, _, _ = STEP.step(t, t + h, y, f, h, 2, 1e3, np.full(2, 1e3),
                                            (M,), K, ytmp, ynew)
        assert status == 0 and hh == h
        STEP.dense(t, h, y, ynew, K, ytmp, F, (M,))
        dense_eval(F, y, 0.0, out)
        assert np.array_equal(out, y)
        for x in np.linspace(0.1, 0.9, 9):
            dense_eval(F, y, x, out)
            worst = max(worst, np.max(np.abs(out - expm(M * (t + x * h)) @ y0)))
        dense_eval(F, y, 1.0, out)
        assert np.allclose(out, ynew, rtol=1e-14, atol=1e-14)  # round-off of the sums
    assert worst < 1e-10


def test_a_step_too_long_for_a_fast_mode_is_rejected_and_shrunk():
    """A 1 kHz oscillator tried with h = 10 ms (10 periods; DOP853's stability bound is
    about 6 / w = 1 ms): the step is rejected and shrunk until its error norm is below
    1; right after a rejection the next step may not grow (Hairer et al. II.4); the
    accepted step is accurate to its tolerance."""
    M = _oscillator(f_hz=1000.0, zeta=0.02)
    y0 = np.array([1e-3, 0.0])
    f0 = M @ y0
    rtol, atol = 1e-8, np.array([1e-12, 1e-8])
    K, ytmp, ynew, _ = _work(2)
    status, t_new, h, h_abs, h_next, rej = STEP.step(0.0, 1.0, y0, f0, 1e-2, 2, rtol, atol,
                                                     (M,), K, ytmp, ynew)
    assert status == 0
    assert rej >= 2
    assert h < 6.0 / (2.0 * math.pi * 1000.0)
    assert h_abs == h and h_next <= h_abs
    err = np.abs(ynew - expm(M * h) @ y0)
    assert np.all(err < 10.0 * (atol + rtol * np.abs(ynew)))


def test_the_error_norm_covers_only_the_first_n_err_states():
    """A slow (1 Hz) and a fast (1 kHz) oscillator, uncoupled, the fast one last (as the
    kernels put the energy accumulators last): a 10 ms step is accepted when the norm
    covers the slow states only (n_err = 2) and rejected when it covers all four."""
    M = np.zeros((4, 4))
    M[:2, :2] = _oscillator(1.0)
    M[2:, 2:] = _oscillator(1000.0)
    y0 = np.array([1.0, 0.0, 1e-3, 0.0])
    f0 = M @ y0
    atol = np.full(4, 1e-9)
    K, ytmp, ynew, _ = _work(4)
    slow = STEP.step(0.0, 1.0, y0, f0, 0.01, 2, 1e-6, atol, (M,), K, ytmp, ynew)
    every = STEP.step(0.0, 1.0, y0, f0, 0.01, 4, 1e-6, atol, (M,), K, ytmp, ynew)
    assert slow[0] == 0 and slow[5] == 0 and slow[2] == 0.01
    assert every[0] == 0 and every[5] >= 1 and every[2] < 0.01


def test_the_initial_step_is_hairers_and_stays_in_the_span():
    """Hairer et al. II.4 written out for y' = A y from (1, 0): h0 = 0.01 d0 / d1,
    h1 = (0.01 / max(d1, d2))^(1/8), the step min(100 h0, h1, span); a short span
    caps it."""
    M = _oscillator()
    y0 = np.array([1.0, 0.0])
    f0 = M @ y0
    rtol, atol = 1e-6, np.full(2, 1e-9)
    sc = atol + np.abs(y0) * rtol
    d0 = np.sqrt(np.mean((y0 / sc) ** 2))
    d1 = np.sqrt(np.mean((f0 / sc) ** 2))
    h0 = 0.01 * d0 / d1
    d2 = np.sqrt(np.mean(((M @ (y0 + h0 * f0) - f0) / sc) ** 2)) / h0
    expected = min(100.0 * h0, (0.01 / max(d1, d2)) ** 0.125, 10.0)
    got = STEP.initial_step(0.0, y0, f0, rtol, atol, 10.0, (M,))
    assert got == pytest.approx(expected, rel=1e-12)
    assert STEP.initial_step(0.0, y0, f0, rtol, atol, 1e-9, (M,)) == 1e-9


def test_failures_report_their_status():
    """A step below round-off of t (status 1) and a non-finite derivative (status 2)."""
    M = _oscillator()
    y0 = np.array([1.0, 0.0])
    K, ytmp, ynew, _ = _work(2)
    status, *_ = STEP.step(1.0, 2.0, y0, M @ y0, 1e-17, 2, 1e-6, np.full(2, 1e-9), (M,), K,
                           ytmp, ynew)
    assert status == 1
    bad = make_stepper(_blows_up)
    status, *_ = bad.step(0.0, 1.0, y0, np.ones(2), 0.1, 2, 1e-6, np.full(2, 1e-9), (M,),
                          K, ytmp, ynew)
    assert status == 2
    assert set(STATUS_TEXT) == {1, 2, 3}
