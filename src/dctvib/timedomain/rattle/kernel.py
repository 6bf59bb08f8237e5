"""Compiled (numba) event-driven DOP853 for linear powertrains with backlash contacts.

Between contact changes the system is linear: the transient kernel's right-hand side
(Eq. 14 with the engine, Eq. 15, and the road load, Eq. 13; in the integrator's
coordinates ``z = V^T q``) plus, for each backlash coupling j in contact on flank
``s_j = +-1``, the torque ``T_j = k_j (delta_j - s_j h_j) + c_j delta_j'`` on the twist
``delta_j = D_j q``. The flank angles ``delta_j = +-h_j`` are events located on the
7th-order dense output of the shared DOP853 stepper (:mod:`..stepper.dop853`) by
bisection to round-off; at each the contact state changes, an
entry is logged as an impact with its twist rate.

Status codes: 0 done, 1 step size below round-off, 2 non-finite state, 3 step limit,
5 event limit.
"""

from __future__ import annotations

import numpy as np

from ...compiled import njit
from ..law_kernel import law_torque
from ..stepper.dop853 import dense_eval, make_stepper
from ..stepper.events import fires as _fires
from ..stepper.events import make_locator
from ..transient.kernel import rhs

__all__ = ["integrate_rattle", "rattle_rhs"]


@njit(cache=True)
def rattle_rhs(t, y, out, P, Dz, MD, kb, cb, hb, sig, n, L, lw, dlz, mdl):
    """dy/dt: the linear transient right-hand side plus the backlash torques and, when
    ``lw`` is active, a damper law (Eqs. 20-21) on the twist ``dlz . z``."""
    rhs(t, y, out, P)
    wl = 0.0
    if lw[0] != 0.0:
        s = 0.0
        sd = 0.0
        for i in range(n):
            s += dlz[i] * y[i]
            sd += dlz[i] * y[n + i]
        T = law_torque(s, sd, lw)
        for i in range(n):
            out[n + i] -= mdl[i] * T
        wl += T * sd
    for j in range(Dz.shape[0]):
        if sig[j] == 0:
            continue
        d = 0.0
        dd = 0.0
        for i in range(n):
            d += Dz[j, i] * y[i]
            dd += Dz[j, i] * y[n + i]
        T = kb[j] * (d - sig[j] * hb[j]) + cb[j] * dd
        for i in range(n):
            out[n + i] -= MD[j, i] * T
        wl += T * dd
    out[2 * n + L + 1] = wl


@njit(cache=True)
def _events(y, Dz, hb, sig, n, g):
    for j in range(Dz.shape[0]):
        d = 0.0
        for i in range(n):
            d += Dz[j, i] * y[i]
        if sig[j] == 0:
            g[2 * j] = d - hb[j]         # touches the positive flank
            g[2 * j + 1] = -d - hb[j]    # touches the negative flank
        elif sig[j] == 1:
            g[2 * j] = hb[j] - d         # leaves the positive flank
            g[2 * j + 1] = -1.0
        else:
            g[2 * j] = -1.0
            g[2 * j + 1] = d + hb[j]     # leaves the negative flank


@njit(cache=True)
def _events_args(t, x, g, P, Dz, MD, kb, cb, hb, sig, n, L, lw, dlz, mdl):
    """:func:`_events` in the locator's form (the arguments of :func:`rattle_rhs`)."""
    _events(x, Dz, hb, sig, n, g)


_STEPPER = make_stepper(rattle_rhs)
_step = _STEPPER.step
_dense = _STEPPER.dense
_locate = make_locator(_events_args)


@njit(cache=True)
def integrate_rattle(t, t_end, y, h_abs, t_out, y_out, s_out, rtol, atol, P, Dz, MD, kb,
                     cb, hb, sig, n, L, ev_t, ev_j, ev_s, ev_v, max_steps, stats, lw, dlz,
                     mdl):
    """Integrate from ``t`` to ``t_end`` (s); samples at ``t_out`` into ``y_out`` (states)
    and ``s_out`` (contact states); contact changes into ``ev_*`` (time s, coupling,
    new state, twist rate rad/s). ``stats = [steps, rejected, rhs calls, events]``.

    Returns ``(status, t, i_out)``.
    """
    NY = y.shape[0]
    nb = Dz.shape[0]
    Ks = np.zeros((16, NY))
    ytmp = np.empty(NY)
    ynew = np.empty(NY)
    scratch = np.empty(NY)
    Fd = np.empty((7, NY))
    fy = np.empty(NY)
    g = np.empty(2 * nb)
    gp = np.empty(2 * nb)
    gt = np.empty(2 * nb)
    a = (P, Dz, MD, kb, cb, hb, sig, n, L, lw, dlz, mdl)
    rattle_rhs(t, y, fy, *a)
    _events(y, Dz, hb, sig, n, gp)
    n_out = t_out.shape[0]
    i_out = 0
    max_ev = ev_t.shape[0]
    while i_out < n_out and t_out[i_out] <= t:
        for i in range(NY):
            y_out[i_out, i] = y[i]
        for j in range(nb):
            s_out[i_out, j] = sig[j]
        i_out += 1
    while t < t_end:
        if stats[0] >= max_steps:
            return 3, t, i_out
        status, t_new, h, h_abs, h_next, rejected = _step(t, t_end, y, fy, h_abs, 2 * n, rtol,
                                                          atol, a, Ks, ytmp, ynew)
        stats[1] += rejected
        if status != 0:
            return status, t, i_out
        stats[2] += 12 * (rejected + 1)
        stats[0] += 1
        _events(ynew, Dz, hb, sig, n, g)
        fire = False
        for k in range(2 * nb):
            if _fires(gp[k], g[k]):
                fire = True
        if fire or (i_out < n_out and t_out[i_out] <= t_new):
            _dense(t, h, y, ynew, Ks, ytmp, Fd, a)
            stats[2] += 3
        k_hit = -1
        th_hit = 1.0
        if fire:
            for k in range(2 * nb):
                if not _fires(gp[k], g[k]):
                    continue
                hi = _locate(k, gp[k], Fd, y, t, h, scratch, gt, a)
                if k_hit < 0 or hi < th_hit:
                    th_hit = hi
                    k_hit = k
        t_hit = t + th_hit * h if k_hit >= 0 else t_new
        while i_out < n_out and t_out[i_out] <= t_hit:
            dense_eval(Fd, y, (t_out[i_out] - t) / h, scratch)
            for i in range(NY):
                y_out[i_out, i] = scratch[i]
            for j in range(nb):
                s_out[i_out, j] = sig[j]
            i_out += 1
        if k_hit >= 0:
            dense_eval(Fd, y, th_hit, scratch)
            for i in range(NY):
                y[i] = scratch[i]
            t = t_hit
            j = k_hit // 2
            dd = 0.0
            for i in range(n):
                dd += Dz[j, i] * y[n + i]
            if sig[j] == 0:
                sig[j] = 1 if k_hit % 2 == 0 else -1
            else:
                sig[j] = 0
            m = int(stats[3])
            if m < max_ev:
                ev_t[m] = t
                ev_j[m] = j
                ev_s[m] = sig[j]
                ev_v[m] = dd
            stats[3] += 1
            if stats[3] >= 50 * max_ev:
                return 5, t, i_out
            rattle_rhs(t, y, fy, *a)
            _events(y, Dz, hb, sig, n, gp)
            for k in range(2 * nb):
                if abs(gp[k]) <= 1e-15:
                    gp[k] = 0.0
            h_abs = h_next
        else:
            t = t_new
            for i in range(NY):
                y[i] = ynew[i]
                fy[i] = Ks[12, i]
            for k in range(2 * nb):
                gp[k] = g[k]
            h_abs = h_next
    return 0, t, i_out
