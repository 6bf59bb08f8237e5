"""Exact stepping of a linear phase of an engagement and its events (compiled, numba).

``Z(t + h) = E_0 Z(t)`` with the exponentials of :mod:`.exact`; after each step the
phase's event functions (the kernel's ``_events`` on the contact forces of ``_deriv``) are
checked for a sign change, as the integrator checks them at the end of each step. A
fired event is located by bisection on the exact solution, ``Z(lo + h 2^-k) = E_k
Z(lo)``, down to the round-off of t; the state at the event is the exact one there.
"""

from __future__ import annotations

import math

from numba import njit

from .dynamics import _deriv, _events, _fires
from .layout import EPS
from .transitions import _track

__all__ = ["_walk"]


@njit(cache=True)
def _drag_sign(y, pr, n, i4):
    N = n + 3
    w = y[N + n] + pr[30] if pr[20] == 0.0 else y[N + n] - y[N + i4]
    return 1.0 if w > 0 else (-1.0 if w < 0 else 0.0)


@njit(cache=True)
def _trig(Z, t, orders, phases, pr, N):
    for h in range(orders.shape[0]):
        a = orders[h] * pr[22] * t + phases[h]
        Z[2 * N + 2 * h] = math.cos(a)
        Z[2 * N + 2 * h + 1] = math.sin(a)


@njit(cache=True)
def _mv(E, c, k, Z, out, D):
    for i in range(D):
        acc = 0.0
        for j in range(D):
            acc += E[c, k, i, j] * Z[j]
        out[i] = acc


@njit(cache=True)
def _to_y(Z, y, N, iw):
    for i in range(2 * N):
        y[i] = Z[i]
    y[2 * N + 3] = Z[iw]


@njit(cache=True)
def _walk(t, y, gp, md, pr, Minv, K, C, ge, gv, orders, amps, phases, at, af, MB, R, fs, n,
          i4, lw, dl, lam, diag, sm, E, cfg, h, Z, Zn, Zh, Zb, Zs, ytmp, fy, g, gt):
    """Step the phase in ``md`` exactly from ``(t, y)`` until an event fires.

    Returns ``(k, t, steps)``: the event fired (-1: none; the walk stopped before the
    time limit or before a change of the drag's sign, which the integrator takes), the
    time reached and the exact steps taken. ``y`` (speeds, angles, cone work) and ``gp``
    are left at that time; at an event, at the event.
    """
    N = n + 3
    H = orders.shape[0]
    D = 2 * N + 2 * H + 3
    iu, isd, iw = 2 * N + 2 * H, 2 * N + 2 * H + 1, 2 * N + 2 * H + 2
    c = cfg[md[0], md[1], (md[2] + 1) // 2, (md[3] + 1) // 2, (md[4] + 1) // 2]
    if c < 0:
        return -1, t, 0
    tlim = pr[25]
    for i in range(2 * N):
        Z[i] = y[i]
    _trig(Z, t, orders, phases, pr, N)
    Z[iu] = 1.0
    sd = _drag_sign(y, pr, n, i4)
    Z[isd] = sd
    Z[iw] = y[2 * N + 3]
    for i in range(y.shape[0]):
        ytmp[i] = y[i]
    steps = 0
    while True:
        if t + h > tlim:
            _to_y(Z, y, N, iw)
            return -1, t, steps
        _mv(E, c, 0, Z, Zn, D)
        _trig(Zn, t + h, orders, phases, pr, N)
        _to_y(Zn, ytmp, N, iw)
        if _drag_sign(ytmp, pr, n, i4) != sd:
            _to_y(Z, y, N, iw)
            return -1, t, steps
        _deriv(t + h, ytmp, fy, lam, diag, md, pr, Minv, K, C, ge, gv, orders, amps, phases,
               at, af, MB, R, fs, n, i4, lw, dl)
        _events(ytmp, lam, diag, md, pr, n, i4, g)
        any_fire = False
        for k in range(4):
            if _fires(gp[k], g[k]):
                any_fire = True
        if not any_fire:
            t += h
            for i in range(D):
                Z[i] = Zn[i]
            for k in range(4):
                gp[k] = g[k]
            _track(t, ytmp, md, pr, lam, diag, sm, n)
            steps += 1
            continue
        # locate the earliest event by bisection on the exact solution
        k_hit = -1
        t_hit = t + h
        for k in range(4):
            if not _fires(gp[k], g[k]):
                continue
            lo = 0.0
            hi = h
            for i in range(D):
                Zb[i] = Zn[i]
                Zh[i] = Z[i]    # Zh: the state at lo
            for lev in range(1, E.shape[1]):
                dt = h * 2.0 ** -lev
                if dt <= 4.0 * EPS * max(abs(t), 1e-12):
                    break
                _mv(E, c, lev, Zh, Zn, D)
                _trig(Zn, t + lo + dt, orders, phases, pr, N)
                _to_y(Zn, ytmp, N, iw)
                _deriv(t + lo + dt, ytmp, fy, lam, diag, md, pr, Minv, K, C, ge, gv, orders,
                       amps, phases, at, af, MB, R, fs, n, i4, lw, dl)
                _events(ytmp, lam, diag, md, pr, n, i4, gt)
                if _fires(gp[k], gt[k]):
                    hi = lo + dt
                    for i in range(D):
                        Zb[i] = Zn[i]
                else:
                    lo += dt
                    for i in range(D):
                        Zh[i] = Zn[i]
            if t + hi < t_hit or k_hit < 0:
                t_hit = t + hi
                k_hit = k
                for i in range(D):
                    Zs[i] = Zb[i]
        for i in range(D):
            Z[i] = Zs[i]
        _to_y(Z, y, N, iw)
        return k_hit, t_hit, steps + 1
