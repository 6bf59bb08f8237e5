"""Compiled (numba) adaptive DOP853 integrator for linear systems with engine and road load.

The right-hand side is Eq. 14 with the compiled loads of :mod:`.inputs`: constant torques,
the engine torque of Eq. 15 (time form, or crank-angle form following theta_1) and the road
load -T_V of Eq. 13. The stepper is the explicit Runge-Kutta method DOP853 of Dormand and
Prince (order 8, error estimators of orders 5 and 3, 7th-order dense output), with the step
size control of Hairer, Norsett & Wanner (Solving ODEs I, Sec. II.4 and II.10) as in SciPy.

Status codes returned by :func:`integrate_chunk`: 0 done, 1 step size below round-off,
2 non-finite state or error estimate, 3 step limit reached.
"""

from __future__ import annotations

import math

import numpy as np

from dctvib.analysis.stepper import tableau as tab
from dctvib.compiled import njit

__all__ = ["integrate_chunk", "initial_step", "rhs", "TABLEAU", "STATUS_TEXT"]

TABLEAU = (np.ascontiguousarray(tab.A), np.ascontiguousarray(tab.B),
           np.ascontiguousarray(tab.C), np.ascontiguousarray(tab.E3),
           np.ascontiguousarray(tab.E5), np.ascontiguousarray(tab.D))

STATUS_TEXT = {
    1: "step size fell below the round-off limit (stiff or singular dynamics)",
    2: "the state or its error estimate became non-finite (NaN or inf)",
    3: "the maximum number of steps was reached",
}

_SAFETY, _MIN_FACTOR, _MAX_FACTOR, _EXPONENT = 0.9, 0.2, 10.0, -1.0 / 8.0
_EPS = 2.220446049250313e-16


@njit(cache=True)
def rhs(t, y, out, P):
    """dy/dt of ``y = [q, q', W, E_d, W_law]`` (see :mod:`.dynamics`) into ``out``.

    ``P = (Minv, K, C, G, kind, value, scale, aux, orders, amps, phases, u, force)``;
    ``u`` (L) and ``force`` (n) are scratch space for load torques and forces (N m).
    """
    Minv, K, C, G, kind, value, scale, aux, orders, amps, phases, u, force = P
    n = K.shape[0]
    L = G.shape[1]
    for m in range(L):
        k = kind[m]
        if k == 0:
            u[m] = value[m]
        elif k == 1 or k == 2:
            if k == 1:
                arg = aux[m] * t
            else:
                arg = 0.0
                for i in range(n):
                    arg += G[i, m] * y[i]
            s = 0.0
            for h in range(orders.shape[0]):
                s += amps[h] * math.sin(orders[h] * arg + phases[h])
            u[m] = value[m] + scale[m] * s
        else:
            w = 0.0
            for i in range(n):
                w += G[i, m] * y[n + i]
            u[m] = -(value[m] + aux[m] * w * abs(w))
    diss = 0.0
    for i in range(n):
        out[i] = y[n + i]
        f = 0.0
        for m in range(L):
            f += G[i, m] * u[m]
        cv = 0.0
        for j in range(n):
            f -= K[i, j] * y[j]
            cv += C[i, j] * y[n + j]
        force[i] = f - cv
        diss += y[n + i] * cv
    for i in range(n):
        a = 0.0
        for j in range(n):
            a += Minv[i, j] * force[j]
        out[n + i] = a
    for m in range(L):
        p = 0.0
        for i in range(n):
            p += G[i, m] * y[n + i]
        out[2 * n + m] = u[m] * p
    out[2 * n + L] = diss
    out[2 * n + L + 1] = 0.0


@njit(cache=True)
def _rms(x, scale):
    s = 0.0
    for i in range(x.shape[0]):
        r = x[i] / scale[i]
        s += r * r
    return math.sqrt(s / x.shape[0])


@njit(cache=True)
def initial_step(t, y, f, rtol, atol, span, P):
    """First step size (s) by the algorithm of Hairer, Norsett & Wanner (Sec. II.4)."""
    N = y.shape[0]
    scale = np.empty(N)
    for i in range(N):
        scale[i] = atol[i] + abs(y[i]) * rtol
    d0 = _rms(y, scale)
    d1 = _rms(f, scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, span)
    y1 = y + h0 * f
    f1 = np.empty(N)
    rhs(t + h0, y1, f1, P)
    d2 = _rms(f1 - f, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100.0 * h0, h1, span)


@njit(cache=True)
def integrate_chunk(t, t_end, y, f, h_abs, t_out, y_out, i_out, rtol, atol, max_steps,
                    stats, P, A, B, Cn, E3, E5, Dd):
    """Integrate from ``t`` to ``t_end`` (s) with DOP853, in place.

    ``y`` (state) and ``f`` (its derivative) are updated; samples at the times ``t_out``
    (s, ascending) are written by dense output into rows ``i_out, ...`` of ``y_out``.
    ``stats = [accepted steps, rejected steps, rhs evaluations]`` is incremented.

    Returns
    -------
    status, t, h_abs, i_out
        Status code (0 done, see :data:`STATUS_TEXT`), time reached (s), next step size
        (s) and the next sample row.
    """
    N = y.shape[0]
    Ks = np.zeros((16, N))
    ytmp = np.empty(N)
    ynew = np.empty(N)
    F = np.empty((7, N))
    n_out = t_out.shape[0]
    while t < t_end:
        if stats[0] >= max_steps:
            return 3, t, h_abs, i_out
        min_step = 10.0 * _EPS * max(abs(t), 1e-300)
        rejected = False
        h_next = h_abs
        h = 0.0
        t_new = t
        while True:
            if h_abs < min_step:
                return 1, t, h_abs, i_out
            t_new = t + h_abs
            if t_new > t_end:
                t_new = t_end
            h = t_new - t
            h_abs = abs(h)
            for i in range(N):
                Ks[0, i] = f[i]
            for s in range(1, 12):
                for i in range(N):
                    acc = 0.0
                    for j in range(s):
                        acc += A[s, j] * Ks[j, i]
                    ytmp[i] = y[i] + h * acc
                rhs(t + Cn[s] * h, ytmp, Ks[s], P)
            for i in range(N):
                acc = 0.0
                for j in range(12):
                    acc += B[j] * Ks[j, i]
                ynew[i] = y[i] + h * acc
            rhs(t_new, ynew, Ks[12], P)
            stats[2] += 12
            e5 = 0.0
            e3 = 0.0
            finite = True
            for i in range(N):
                a5 = 0.0
                a3 = 0.0
                for j in range(13):
                    a5 += E5[j] * Ks[j, i]
                    a3 += E3[j] * Ks[j, i]
                sc = atol[i] + max(abs(y[i]), abs(ynew[i])) * rtol
                e5 += (a5 / sc) ** 2
                e3 += (a3 / sc) ** 2
                if not math.isfinite(ynew[i]):
                    finite = False
            if e5 == 0.0 and e3 == 0.0:
                err = 0.0
            else:
                err = h_abs * e5 / math.sqrt((e5 + 0.01 * e3) * N)
            if not finite or not math.isfinite(err):
                return 2, t, h_abs, i_out
            if err < 1.0:
                if err == 0.0:
                    factor = _MAX_FACTOR
                else:
                    factor = min(_MAX_FACTOR, _SAFETY * err ** _EXPONENT)
                if rejected:
                    factor = min(1.0, factor)
                h_next = h_abs * factor
                break
            h_abs *= max(_MIN_FACTOR, _SAFETY * err ** _EXPONENT)
            rejected = True
            stats[1] += 1
        # accepted step: samples inside (t, t_new] by the 7th-order dense output
        if i_out < n_out and t_out[i_out] <= t_new:
            for s in range(13, 16):
                for i in range(N):
                    acc = 0.0
                    for j in range(s):
                        acc += A[s, j] * Ks[j, i]
                    ytmp[i] = y[i] + h * acc
                rhs(t + Cn[s] * h, ytmp, Ks[s], P)
            stats[2] += 3
            for i in range(N):
                dy = ynew[i] - y[i]
                F[0, i] = dy
                F[1, i] = h * Ks[0, i] - dy
                F[2, i] = 2.0 * dy - h * (Ks[12, i] + Ks[0, i])
                for r in range(4):
                    acc = 0.0
                    for j in range(16):
                        acc += Dd[r, j] * Ks[j, i]
                    F[3 + r, i] = h * acc
            while i_out < n_out and t_out[i_out] <= t_new:
                x = (t_out[i_out] - t) / h
                for i in range(N):
                    v = 0.0
                    for k in range(7):
                        v += F[6 - k, i]
                        if k % 2 == 0:
                            v *= x
                        else:
                            v *= 1.0 - x
                    y_out[i_out, i] = v + y[i]
                i_out += 1
        t = t_new
        for i in range(N):
            y[i] = ynew[i]
            f[i] = Ks[12, i]
        h_abs = h_next
        stats[0] += 1
    return 0, t, h_abs, i_out
