"""Compiled (numba) event-driven integrator of a synchronizer engagement.

Coordinates ``p = [q (n powertrain DOFs), theta_t (target), theta_r (ring), x (sleeve)]``
(rad, rad, rad, m). Each phase (:class:`.phases.Phase`) holds a set of linear velocity
constraints ``A p' = 0`` with contact forces along ``B^T lambda``; within a phase the
accelerations follow from

    p'' = M^-1 (f + B^T lambda),   A p'' = 0   =>   lambda = -(A M^-1 B^T)^-1 A M^-1 f,

with f the applied forces: powertrain (engine Eq. 15, road load Eq. 13, springs and
dampers, Eq. 14), oil drag on the target, the actuator on the sleeve, the cone friction
``T_c = kappa mu F_a`` (kappa = n R / sin(alpha)) and the index torque ``T_i = k_i F_a``.
The constraints of a phase are constant, so ``A p'' = 0`` holds exactly. Phase changes
are events located on the 7th-order dense output of DOP853 by bisection to round-off;
at a contact the velocities are projected onto the new constraints (a perfectly plastic
impact) and the kinetic energy lost is booked.

Constraint rows (velocity form):
    RH ring with hub        w_r - w_4 = 0
    SF sleeve fixed         x' = 0
    CS cone stuck           w_t - w_r = 0
    CH ring chamfer         w_r - w_4 + (sigma / L_r) x' = 0, force B = -sigma L_r A
                            (+ sigma_s kappa mu_d (e_r - e_t) while the cone slips)
    DC dog chamfer          w_t - w_4 - (d / L_d) x' = 0,     force B = d L_d A
    TH dogs engaged         w_t - w_4 = 0
Chamfers slide without friction; chamfer friction enters through the index torque
``T_i`` of the blocking test (research notes section 1).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..law_kernel import LAW_SIZE, law_torque
from ..transient.kernel import TABLEAU

__all__ = ["run", "P", "S", "N_ACC", "N_DIAG", "TABLEAU", "STATUS_TEXT", "law_torque",
           "LAW_SIZE"]

# float parameter slots
P = dict(Jt=0, Jr=1, ms=2, kmud=3, kmus=4, ki=5, Lr=6, phic=7, xring=8, xpass=9, xdog=10,
         xend=11, Fpeak=12, Fslide=13, Ld=14, gap=15, psi0=16, d0=17, d1=18, d2=19,
         dref=20, T0=21, Om=22, rs=23, rd=24, tlim=25, stol=26, area=27, hubfixed=28,
         pitch=29, wframe=30, meanon=31)
N_PAR = 32
# summary slots
S = dict(t_contact=0, slip_contact=1, t_sync=2, w_contact=3, w_sync=4, min_lr=5,
         premature=6, t_premature=7, pass_slip=8, t_pass=9, slip_pass=10, t_dog=11,
         slip_dog=12, v_dog=13, dog_impulse=14, bump=15, t_done=16, w_impact=17, e0=18,
         e1=19, status=20, n_events=21, peak_power=22, n_release=23, n_reblock=24,
         aligned=25, t_end=26, t_engaged=27, dog_lost=28, steps=29, w_cone_total=30)
N_SUM = 31
N_ACC = 9   # W_engine, W_road, W_damp, W_cone, W_drag, W_actuator, W_detent, W_frame,
#             W_law (work into a nonlinear damper law: its spring energy + hysteresis loss)
N_DIAG = 7  # F, cone torque on target, index torque, contact force, drag, T_E, phase
STATUS_TEXT = {1: "step size fell below the round-off limit", 2: "non-finite state",
               3: "step limit reached", 4: "time limit reached before the end stop",
               5: "event limit reached (chattering contact)"}

NEUTRAL, FIRST, AT_STOP, ON_CHAMFER, SWING, FREE_FLY, INDEXING, ENGAGING, COMPLETE = range(9)
_EPS = 2.220446049250313e-16


@njit(cache=True)
def _actuator(t, at, af):
    if t <= at[0]:
        return af[0]
    m = at.shape[0]
    if t >= at[m - 1]:
        return af[m - 1]
    lo = 0
    hi = m - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if at[mid] <= t:
            lo = mid
        else:
            hi = mid
    w = (t - at[lo]) / (at[hi] - at[lo])
    return af[lo] + w * (af[hi] - af[lo])



@njit(cache=True)
def _operator(md, pr, Minv, A, Bm, MB, R, Sinv, n, i4):
    """Constraint rows of the phase in ``md`` and the acceleration operator."""
    N = n + 3
    it, ir, ix = n, n + 1, n + 2
    ph, stuck, sig, sgs, d = md[0], md[1], md[2], md[3], md[4]
    for r in range(3):
        for j in range(N):
            A[r, j] = 0.0
            Bm[r, j] = 0.0
    m = 0
    if ph == NEUTRAL or ph == FIRST or ph == AT_STOP or ph == FREE_FLY or ph == INDEXING \
            or ph == ENGAGING or ph == COMPLETE:
        A[m, ir] = 1.0
        A[m, i4] -= 1.0
        m += 1
    if ph == NEUTRAL or ph == AT_STOP or ph == COMPLETE:
        A[m, ix] = 1.0
        m += 1
    if ph == ON_CHAMFER:
        A[m, ir] = 1.0
        A[m, i4] -= 1.0
        A[m, ix] = sig / pr[6]
        for j in range(N):
            Bm[m, j] = -sig * pr[6] * A[m, j]
        if stuck == 0:
            Bm[m, ir] += sgs * pr[3]
            Bm[m, it] -= sgs * pr[3]
        m += 1
    if stuck == 1 and (ph == AT_STOP or ph == ON_CHAMFER):
        A[m, it] = 1.0
        A[m, ir] = -1.0
        m += 1
    if ph == INDEXING:
        A[m, it] = 1.0
        A[m, i4] -= 1.0
        A[m, ix] = -d / pr[14]
        for j in range(N):
            Bm[m, j] = d * pr[14] * A[m, j]
        m += 1
    if ph == ENGAGING or ph == COMPLETE:
        A[m, it] = 1.0
        A[m, i4] -= 1.0
        m += 1
    for r in range(m):
        if not (ph == ON_CHAMFER and r == 0) and not (ph == INDEXING and r == 1):
            for j in range(N):
                Bm[r, j] = A[r, j]
    md[5] = m
    if m == 0:
        return
    # MB = Minv B^T (N x m); Sm = A MB (m x m)
    for i in range(N):
        for r in range(m):
            acc = 0.0
            for j in range(N):
                acc += Minv[i, j] * Bm[r, j]
            MB[i, r] = acc
    Sm = np.zeros((m, m))
    for a in range(m):
        for b in range(m):
            acc = 0.0
            for j in range(N):
                acc += A[a, j] * MB[j, b]
            Sm[a, b] = acc
    Si = np.linalg.inv(Sm)
    for a in range(m):
        for b in range(m):
            Sinv[a, b] = Si[a, b]
    # R = -Sinv A Minv  (m x N)
    AM = np.zeros((m, N))
    for a in range(m):
        for j in range(N):
            acc = 0.0
            for k in range(N):
                acc += A[a, k] * Minv[k, j]
            AM[a, j] = acc
    for a in range(m):
        for j in range(N):
            acc = 0.0
            for b in range(m):
                acc -= Si[a, b] * AM[b, j]
            R[a, j] = acc


@njit(cache=True)
def _deriv(t, y, out, lam, diag, md, pr, Minv, K, C, ge, gv, orders, amps, phases, at, af,
           MB, R, f, n, i4, lw, dl):
    """dy/dt into ``out``; contact forces into ``lam``; diagnostics into ``diag``."""
    N = n + 3
    it, ir, ix = n, n + 1, n + 2
    ph, stuck, sig, sgs = md[0], md[1], md[2], md[3]
    m = md[5]
    # engine torque (Eq. 15) and road load (Eq. 13)
    s = 0.0
    for h in range(orders.shape[0]):
        s += amps[h] * math.sin(orders[h] * pr[22] * t + phases[h])
    TE = pr[21] * (pr[31] + s)
    wv = 0.0
    we = 0.0
    for i in range(n):
        wv += gv[i] * y[N + i]
        we += ge[i] * y[N + i]
    TV = pr[23] + pr[24] * wv * abs(wv)
    diss = 0.0
    for i in range(n):
        fi = ge[i] * TE - gv[i] * TV
        cv = 0.0
        for j in range(n):
            fi -= K[i, j] * y[j]
            cv += C[i, j] * y[N + j]
        f[i] = fi - cv
        diss += y[N + i] * cv
    Tlaw = 0.0
    sd = 0.0
    if lw[0] != 0.0:
        s_law = 0.0
        for i in range(n):
            s_law += dl[i] * y[i]
            sd += dl[i] * y[N + i]
        Tlaw = law_torque(s_law, sd, lw)
        for i in range(n):
            f[i] -= dl[i] * Tlaw
    w4 = y[N + i4]
    wt = y[N + it]
    wr = y[N + ir]
    v = y[N + ix]
    # drag on the target (reference: housing or the synchronizer slip)
    w = wt + pr[30] if pr[20] == 0.0 else wt - w4
    sg = 1.0 if w > 0 else (-1.0 if w < 0 else 0.0)
    Td = pr[17] * sg + pr[18] * w + pr[19] * w * abs(w)
    f[it] = -Td
    if pr[20] != 0.0:
        f[i4] += Td
    f[ir] = 0.0
    F = _actuator(t, at, af)
    f[ix] = F
    if ph == FIRST:
        f[ix] -= pr[13]
    Tcone = 0.0
    Fax = 0.0
    if ph == AT_STOP:
        Fax = F
        f[ir] -= sig * pr[5] * F
        f[i4] += sig * pr[5] * F
        if stuck == 0:
            Tc = pr[3] * F
            f[ir] += sgs * Tc
            f[it] -= sgs * Tc
            Tcone = -sgs * Tc
    for r in range(m):
        acc = 0.0
        for j in range(N):
            acc += R[r, j] * f[j]
        lam[r] = acc
    for i in range(N):
        out[i] = y[N + i]
        acc = 0.0
        for j in range(N):
            acc += Minv[i, j] * f[j]
        for r in range(m):
            acc += MB[i, r] * lam[r]
        out[N + i] = acc
    if ph == ON_CHAMFER:
        Fax = lam[0]
        if stuck == 0:
            Tcone = -sgs * pr[3] * Fax
    if stuck == 1 and (ph == AT_STOP or ph == ON_CHAMFER):
        Tcone = lam[m - 1]
    dog = 0.0
    if ph == INDEXING:
        dog = lam[1]
    a0 = 2 * N
    out[a0 + 0] = TE * we
    out[a0 + 1] = -TV * wv
    out[a0 + 2] = diss
    # -T_cone (w_t - w_r) >= 0 while slipping: smooth through the slip's zero
    out[a0 + 3] = -Tcone * (wt - wr) if stuck == 0 else 0.0
    out[a0 + 4] = Td * w
    out[a0 + 5] = F * v
    out[a0 + 6] = pr[13] * v if ph == FIRST else 0.0
    # the drag's power to the rotating frame of a grounded model (0 on a free one)
    out[a0 + 7] = Td * pr[30] if pr[20] == 0.0 else 0.0
    out[a0 + 8] = Tlaw * sd
    diag[0] = F
    diag[1] = Tcone
    diag[2] = pr[5] * Fax
    diag[3] = Fax if ph != INDEXING else dog
    diag[4] = -Td
    diag[5] = TE
    diag[6] = ph


@njit(cache=True)
def _events(y, lam, diag, md, pr, n, i4, g):
    """Event functions of the phase (fire when crossing from < 0 to >= 0)."""
    N = n + 3
    it, ir, ix = n, n + 1, n + 2
    ph, stuck, sig, sgs = md[0], md[1], md[2], md[3]
    for k in range(4):
        g[k] = -1.0
    x = y[ix]
    sc = y[N + it] - y[N + ir]
    if ph == NEUTRAL:
        g[0] = diag[0] - pr[12]
    elif ph == FIRST:
        g[0] = x - pr[8]
    elif ph == AT_STOP:
        if stuck == 0:
            g[0] = -sgs * sc
        else:
            g[0] = abs(lam[2]) - pr[4] * diag[0]
        g[1] = sig * lam[0]
    elif ph == ON_CHAMFER:
        if stuck == 0:
            g[0] = -sgs * sc
        else:
            g[0] = abs(lam[1]) - pr[4] * lam[0]
        g[1] = -lam[0]
        g[2] = pr[8] - x
        g[3] = x - pr[9]
    elif ph == SWING:
        phi = y[ir] - y[i4]
        allow = pr[7] - (x - pr[8]) / pr[6]
        g[0] = phi - allow
        g[1] = -phi - allow
        g[2] = x - pr[9]
    elif ph == FREE_FLY:
        g[0] = x - pr[10]
    elif ph == INDEXING:
        g[0] = x - (pr[10] + pr[14] * max(0.0, abs(pr[16]) - pr[15]))
        g[1] = -lam[1]
    elif ph == ENGAGING:
        g[0] = x - pr[11]


@njit(cache=True)
def _fires(gp, gn):
    return (gp < 0.0 and gn >= 0.0) or (gp == 0.0 and gn > 0.0)


@njit(cache=True)
def _energy(y, J, K, pr, n):
    N = n + 3
    e = 0.0
    for i in range(n):
        for j in range(n):
            e += 0.5 * (y[N + i] * J[i, j] * y[N + j] + y[i] * K[i, j] * y[j])
    e += 0.5 * (pr[0] * y[N + n] ** 2 + pr[1] * y[N + n + 1] ** 2 + pr[2] * y[N + n + 2] ** 2)
    return e


@njit(cache=True)
def _project(y, md, A, MB, Sinv, J, K, pr, n):
    """Plastic impact: velocities onto the constraints of the phase; returns KE lost (J)."""
    N = n + 3
    m = md[5]
    if m == 0:
        return 0.0
    e0 = _energy(y, J, K, pr, n)
    Av = np.zeros(m)
    for r in range(m):
        acc = 0.0
        for j in range(N):
            acc += A[r, j] * y[N + j]
        Av[r] = acc
    for r in range(m):
        lamr = 0.0
        for b in range(m):
            lamr -= Sinv[r, b] * Av[b]
        for i in range(N):
            y[N + i] += MB[i, r] * lamr
    return e0 - _energy(y, J, K, pr, n)


@njit(cache=True)
def run(y, pr, Minv, J, K, C, ge, gv, orders, amps, phases, at, af, i4, rtol, atol,
        t_out, y_out, d_out, log_ph, log_t, sm, max_steps, max_events, lw, dl):
    """Integrate one engagement from ``t = 0`` and state ``y`` (modified in place).

    Samples at ``t_out`` go to ``y_out`` and ``d_out`` (diagnostics); phase entries to
    ``log_ph``/``log_t``; the summary to ``sm`` (slots :data:`S`). Returns the status
    (0 complete, see :data:`STATUS_TEXT`).
    """
    A_, B_, C_, E3, E5, Dd = TABLEAU
    n = K.shape[0]
    N = n + 3
    NY = 2 * N + N_ACC
    A = np.zeros((3, N))
    Bm = np.zeros((3, N))
    MB = np.zeros((N, 3))
    R = np.zeros((3, N))
    Sinv = np.zeros((3, 3))
    lam = np.zeros(3)
    diag = np.zeros(N_DIAG)
    fs = np.zeros(N)
    md = np.zeros(6, dtype=np.int64)
    md[2] = 1
    md[3] = 1
    md[4] = 1
    g = np.zeros(4)
    gp = np.zeros(4)
    gt = np.zeros(4)
    Ks = np.zeros((16, NY))
    ytmp = np.empty(NY)
    ynew = np.empty(NY)
    Fd = np.empty((7, NY))
    fy = np.empty(NY)
    scratch = np.empty(NY)
    for k in range(sm.shape[0]):
        sm[k] = 0.0
    sm[5] = 1e300
    sm[0] = -1.0
    sm[2] = -1.0
    sm[7] = -1.0
    sm[9] = -1.0
    sm[11] = -1.0
    sm[16] = -1.0
    sm[27] = -1.0
    n_log = 0
    i_out = 0
    n_out = t_out.shape[0]
    t = 0.0
    tlim = pr[25]
    _operator(md, pr, Minv, A, Bm, MB, R, Sinv, n, i4)
    sm[17] += _project(y, md, A, MB, Sinv, J, K, pr, n)
    sm[18] = _energy(y, J, K, pr, n)
    if n_log < log_ph.shape[0]:
        log_ph[n_log] = md[0]
        log_t[n_log] = 0.0
        n_log += 1
    _deriv(t, y, fy, lam, diag, md, pr, Minv, K, C, ge, gv, orders, amps, phases, at, af,
           MB, R, fs, n, i4, lw, dl)
    _events(y, lam, diag, md, pr, n, i4, gp)
    need_check = True
    h_abs = 1e-5
    status = 4
    steps = 0
    n_events = 0
    while True:
        # ---- immediate transitions at the current state (entry conditions) --------------
        if need_check:
            for _rep in range(12):
                fired = -1
                for k in range(4):
                    if gp[k] > 1e-9:
                        fired = k
                        break
                if fired < 0:
                    break
                n_events += 1
                done = _transition(fired, t, y, md, pr, Minv, A, Bm, MB, R, Sinv, J, K, n,
                                   i4, lam, diag, sm, fs, C, ge, gv, orders, amps, phases, at,
                                   af, fy, lw, dl)
                if n_log < log_ph.shape[0]:
                    log_ph[n_log] = md[0] + 16 * md[1]
                    log_t[n_log] = t
                    n_log += 1
                if done:
                    break
                _deriv(t, y, fy, lam, diag, md, pr, Minv, K, C, ge, gv, orders, amps, phases,
                       at, af, MB, R, fs, n, i4, lw, dl)
                _events(y, lam, diag, md, pr, n, i4, gp)
            for k in range(4):
                if abs(gp[k]) <= 1e-12:
                    gp[k] = 0.0
            need_check = False
            _track(t, y, md, pr, lam, diag, sm, n)
        if md[0] == COMPLETE:
            status = 0
            break
        if t >= tlim:
            status = 4
            break
        if steps >= max_steps:
            status = 3
            break
        if n_events >= max_events:
            status = 5
            break
        # ---- one DOP853 step ---------------------------------------------------------
        rejected = False
        t_new = t
        h = 0.0
        h_next = h_abs
        while True:
            min_step = 10.0 * _EPS * max(abs(t), 1e-300)
            if h_abs < min_step:
                status = 1
                break
            t_new = min(t + h_abs, tlim)
            h = t_new - t
            h_abs = abs(h)
            for i in range(NY):
                Ks[0, i] = fy[i]
            for s in range(1, 12):
                for i in range(NY):
                    acc = 0.0
                    for j in range(s):
                        acc += A_[s, j] * Ks[j, i]
                    ytmp[i] = y[i] + h * acc
                _deriv(t + C_[s] * h, ytmp, Ks[s], lam, diag, md, pr, Minv, K, C, ge, gv,
                       orders, amps, phases, at, af, MB, R, fs, n, i4, lw, dl)
            for i in range(NY):
                acc = 0.0
                for j in range(12):
                    acc += B_[j] * Ks[j, i]
                ynew[i] = y[i] + h * acc
            _deriv(t_new, ynew, Ks[12], lam, diag, md, pr, Minv, K, C, ge, gv, orders, amps,
                   phases, at, af, MB, R, fs, n, i4, lw, dl)
            e5 = 0.0
            e3 = 0.0
            finite = True
            for i in range(2 * N):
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
                err = h_abs * e5 / math.sqrt((e5 + 0.01 * e3) * (2 * N))
            if not finite or not math.isfinite(err):
                status = 2
                break
            if err < 1.0:
                factor = 10.0 if err == 0.0 else min(10.0, 0.9 * err ** (-1.0 / 8.0))
                if rejected:
                    factor = min(1.0, factor)
                h_next = h_abs * factor
                status = -1
                break
            h_abs *= max(0.2, 0.9 * err ** (-1.0 / 8.0))
            rejected = True
        if status != -1:
            break
        steps += 1
        # ---- events inside (t, t_new] ----------------------------------------------------
        _events(ynew, lam, diag, md, pr, n, i4, g)
        any_fire = False
        for k in range(4):
            if _fires(gp[k], g[k]):
                any_fire = True
        if not any_fire:
            # lam and diag are those of Ks[12], the state at t_new
            _track(t_new, ynew, md, pr, lam, diag, sm, n)
        need_dense = any_fire or (i_out < n_out and t_out[i_out] <= t_new)
        if need_dense:
            for s in range(13, 16):
                for i in range(NY):
                    acc = 0.0
                    for j in range(s):
                        acc += A_[s, j] * Ks[j, i]
                    ytmp[i] = y[i] + h * acc
                _deriv(t + C_[s] * h, ytmp, Ks[s], lam, diag, md, pr, Minv, K, C, ge, gv,
                       orders, amps, phases, at, af, MB, R, fs, n, i4, lw, dl)
            for i in range(NY):
                dy = ynew[i] - y[i]
                Fd[0, i] = dy
                Fd[1, i] = h * Ks[0, i] - dy
                Fd[2, i] = 2.0 * dy - h * (Ks[12, i] + Ks[0, i])
                for r in range(4):
                    acc = 0.0
                    for j in range(16):
                        acc += Dd[r, j] * Ks[j, i]
                    Fd[3 + r, i] = h * acc
        t_hit = t_new
        k_hit = -1
        theta_hit = 1.0
        if any_fire:
            for k in range(4):
                if not _fires(gp[k], g[k]):
                    continue
                lo = 0.0
                hi = 1.0
                for _it in range(60):
                    mid = 0.5 * (lo + hi)
                    _dense(Fd, y, mid, scratch, NY)
                    _deriv(t + mid * h, scratch, ytmp, lam, diag, md, pr, Minv, K, C, ge, gv,
                           orders, amps, phases, at, af, MB, R, fs, n, i4, lw, dl)
                    _events(scratch, lam, diag, md, pr, n, i4, gt)
                    if _fires(gp[k], gt[k]):
                        hi = mid
                    else:
                        lo = mid
                    if (hi - lo) * h <= 4.0 * _EPS * max(abs(t), 1e-12):
                        break
                th = t + hi * h
                if th < t_hit or k_hit < 0:
                    t_hit = th
                    k_hit = k
                    theta_hit = hi
        # samples up to the hit
        while i_out < n_out and t_out[i_out] <= t_hit:
            _dense(Fd, y, (t_out[i_out] - t) / h, scratch, NY)
            for i in range(NY):
                y_out[i_out, i] = scratch[i]
            _deriv(t_out[i_out], scratch, ytmp, lam, diag, md, pr, Minv, K, C, ge, gv,
                   orders, amps, phases, at, af, MB, R, fs, n, i4, lw, dl)
            for k in range(N_DIAG):
                d_out[i_out, k] = diag[k]
            i_out += 1
        if k_hit >= 0:
            _dense(Fd, y, theta_hit, scratch, NY)
            for i in range(NY):
                y[i] = scratch[i]
            t = t_hit
            _deriv(t, y, fy, lam, diag, md, pr, Minv, K, C, ge, gv, orders, amps, phases, at,
                   af, MB, R, fs, n, i4, lw, dl)
            _track(t, y, md, pr, lam, diag, sm, n)
            n_events += 1
            done = _transition(k_hit, t, y, md, pr, Minv, A, Bm, MB, R, Sinv, J, K, n, i4,
                               lam, diag, sm, fs, C, ge, gv, orders, amps, phases, at, af, fy,
                               lw, dl)
            if n_log < log_ph.shape[0]:
                log_ph[n_log] = md[0] + 16 * md[1]
                log_t[n_log] = t
                n_log += 1
            _deriv(t, y, fy, lam, diag, md, pr, Minv, K, C, ge, gv, orders, amps, phases, at,
                   af, MB, R, fs, n, i4, lw, dl)
            _events(y, lam, diag, md, pr, n, i4, gp)
            need_check = True
            h_abs = max(h_next, 1e-9)
            if done:
                status = 0
                break
        else:
            t = t_new
            for i in range(NY):
                y[i] = ynew[i]
                fy[i] = Ks[12, i]
            for k in range(4):
                gp[k] = g[k]
            h_abs = h_next
    sm[19] = _energy(y, J, K, pr, n)
    sm[30] = y[2 * N + 3]
    sm[20] = status
    sm[21] = n_events
    sm[26] = t
    sm[29] = steps
    return status, i_out, n_log


@njit(cache=True)
def _dense(Fd, y, x, out, NY):
    for i in range(NY):
        v = 0.0
        for k in range(7):
            v += Fd[6 - k, i]
            if k % 2 == 0:
                v *= x
            else:
                v *= 1.0 - x
        out[i] = v + y[i]


@njit(cache=True)
def _track(t, y, md, pr, lam, diag, sm, n):
    """Running extremes: lock ratio during speed synchronization, peak cone power."""
    N = n + 3
    ph = md[0]
    insync = sm[0] >= 0.0 and sm[2] < 0.0
    if insync and (ph == AT_STOP or ph == ON_CHAMFER):
        ti = diag[2]
        if ti > 0.0:
            lr = md[2] * (-diag[1]) / ti
            if lr < sm[5]:
                sm[5] = lr
    if ph == INDEXING and diag[3] > sm[15]:
        sm[15] = diag[3]
    if md[1] == 0 and (ph == AT_STOP or ph == ON_CHAMFER):
        p = abs(diag[1]) * abs(y[N + n] - y[N + n + 1]) / pr[27]
        if p > sm[22]:
            sm[22] = p


@njit(cache=True)
def _transition(k, t, y, md, pr, Minv, A, Bm, MB, R, Sinv, J, K, n, i4, lam, diag, sm, fs,
                C, ge, gv, orders, amps, phases, at, af, fy, lw, dl):
    """Apply the phase change of event ``k``; returns True when the engagement ends."""
    N = n + 3
    it, ir, ix = n, n + 1, n + 2
    ph = md[0]
    stol = pr[26]
    slip = y[N + it] - y[N + i4]
    wcone = y[2 * N + 3]
    if ph == NEUTRAL:
        md[0] = FIRST
    elif ph == FIRST:
        # presynchronization indexes the ring to the blocking side of the slip
        sig = 1 if slip >= 0 else -1
        md[2] = sig
        md[3] = sig
        md[1] = 0
        y[ir] = y[i4] + sig * pr[7]
        md[0] = AT_STOP
        sm[0] = t
        sm[1] = slip
        sm[3] = wcone
        if abs(slip) <= stol:
            md[1] = 1
    elif ph == AT_STOP or ph == ON_CHAMFER:
        if k == 0 and md[1] == 0:
            # slip through zero: stick if the static friction holds
            md[1] = 1
            _operator(md, pr, Minv, A, Bm, MB, R, Sinv, n, i4)
            _deriv(t, y, fy, lam, diag, md, pr, Minv, K, C, ge, gv, orders, amps, phases, at,
                   af, MB, R, fs, n, i4, lw, dl)
            m = md[5]
            cap = pr[4] * (diag[0] if ph == AT_STOP else lam[0])
            if abs(lam[m - 1]) <= cap:
                if sm[2] < 0.0:
                    sm[2] = t
                    sm[4] = wcone
            else:
                md[1] = 0
                md[3] = -md[3]
        elif k == 0 and md[1] == 1:
            m = md[5]
            md[3] = -1 if lam[m - 1] > 0 else 1
            md[1] = 0
        elif ph == AT_STOP and k == 1:
            md[0] = ON_CHAMFER
            if md[1] == 0 and abs(slip) > stol:
                sm[23] += 1
                if sm[6] == 0.0 and sm[2] < 0.0:
                    sm[6] = 1.0
                    sm[7] = t
        elif ph == ON_CHAMFER and k == 1:
            md[0] = SWING
            md[1] = 0
        elif ph == ON_CHAMFER and k == 2:
            md[0] = AT_STOP
            sm[24] += 1
        elif ph == ON_CHAMFER and k == 3:
            _passed(t, y, md, sm, slip, stol, wcone, y[N + it] - y[N + ir])
    elif ph == SWING:
        if k == 0 or k == 1:
            md[2] = 1 if k == 0 else -1
            md[0] = ON_CHAMFER
            sc = y[N + it] - y[N + ir]
            md[1] = 0
            md[3] = 1 if sc >= 0 else -1
        else:
            _passed(t, y, md, sm, slip, stol, wcone, y[N + it] - y[N + ir])
    elif ph == FREE_FLY:
        sm[11] = t
        sm[12] = slip
        sm[13] = y[N + ix]
        off = abs(pr[16])
        if off <= pr[15]:
            sm[25] = 1.0
            md[0] = ENGAGING
            sm[27] = t
        else:
            md[4] = -1 if pr[16] > 0 else 1
            md[0] = INDEXING
    elif ph == INDEXING:
        if k == 0:
            md[0] = ENGAGING
            sm[27] = t
        else:
            sm[28] = 1.0
            md[0] = ENGAGING
            sm[27] = t
    elif ph == ENGAGING:
        md[0] = COMPLETE
        sm[16] = t
    _operator(md, pr, Minv, A, Bm, MB, R, Sinv, n, i4)
    if md[0] == INDEXING and ph == FREE_FLY:
        # impulse of the dog impact along the chamfer constraint (N s of axial force)
        v0 = y[N + ix]
        loss = _project(y, md, A, MB, Sinv, J, K, pr, n)
        sm[14] = pr[2] * (v0 - y[N + ix])
        sm[17] += loss
    else:
        sm[17] += _project(y, md, A, MB, Sinv, J, K, pr, n)
    return md[0] == COMPLETE


@njit(cache=True)
def _passed(t, y, md, sm, slip, stol, wcone, cone_slip):
    """The sleeve has passed the ring. Premature if the cone was still slipping then
    (slipping on the chamfer, or the ring swinging free while target and hub still
    slip): the ring let the sleeve through before the speeds matched."""
    ph, stuck = md[0], md[1]
    premature = (ph == ON_CHAMFER and stuck == 0 and abs(cone_slip) > stol) or \
        (ph == SWING and abs(slip) > stol) or (sm[2] < 0.0 and abs(slip) > stol and
                                             stuck == 0)
    md[0] = FREE_FLY
    md[1] = 0
    sm[9] = t
    sm[10] = slip
    if premature:
        sm[8] = 1.0
        if sm[6] == 0.0:
            sm[6] = 1.0
            sm[7] = t
    if sm[2] < 0.0:
        sm[2] = t
        sm[4] = wcone
