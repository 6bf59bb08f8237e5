"""Exact propagation of the linear phases of an engagement: the operators.

Between events, once the sleeve force is constant (``t >= t_F``, the actuator's last
point), the engagement is a linear time-invariant system driven by constants and the
engine orders. With the augmented state

    Z = [p (N), p' (N), cos(w_h t + phi_h), sin(w_h t + phi_h) (per order h), 1, s_d, r,
         W_c],

(rad, rad/s, -, -, -, sign of the drag's reference speed, N m, J) the phase's equations
(:mod:`.kernel`: ``p'' = P f``, ``P = M^-1 + M^-1 B^T (A M^-1 B^T)^-1 (-A M^-1)``, applied
forces f affine in Z) read ``Z' = F Z`` and the state after a time s is exactly
``Z(t + s) = expm(F s) Z(t)`` (the free modes, the particular solutions of the engine
orders and of the constant torques at once; Van Loan 1978, matrix exponential of the
augmented system). The road load of a free vehicle (Eq. 13, ``T_V = r_s + r_d w_v |w_v|``)
enters linearised about the mean vehicle speed w_0 (``P["wroad"]``),

    T_V = r_s + r_d (w_0 |w_0| + 2 |w_0| (w_v - w_0)) + r,

and the remainder ``r = r_d (w_v |w_v| - w_0 |w_0| - 2 |w_0| (w_v - w_0))`` (N m,
``r_d (w_v - w_0)^2`` while w_v and w_0 share a sign) is a state held constant over each
exact step and set from the state at the step's start (:mod:`.propagate`): ``F Z`` is the
kernel's right-hand side exactly at the step's start, and the error over a step is that of
a zero-order hold of r, ``2 r_d |w_v - w_0| |w_v'| h`` at most (4e-9 N m at the
default; see docs/engagement.md). This module builds ``F`` for every phase it covers and the
exponentials ``expm(F h 2^-k)``, k = 0..K: a step h between event checks, and the
halvings of it that locate an event by bisection on the exact solution
(:mod:`.propagate`).

Covered phases (cone work ``W_c`` linear in Z): ``neutral``, ``first`` (the detent's
slide force a constant), ``at_stop`` (cone slipping or stuck), ``on_chamfer`` with the
cone stuck, ``swing``, ``free_fly``, ``indexing``, ``butting``, ``engaging``.
Not covered, left to the integrator: ``on_chamfer`` with the cone slipping (the chamfer's
contact force times the slip: quadratic in Z), any time before the force is constant, and
setups with a nonlinear term other than the road drag: a nonlinear damper law, a quadratic
drag on the target (``drag_quadratic != 0``). :func:`fast_path` says why not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .dynamics import _operator
from .layout import P
from .phases import Phase

if TYPE_CHECKING:  # an annotation only: inputs -> warmup -> integrate -> exact, no way back
    from .inputs import EngagementSetup

__all__ = ["ExactTables", "fast_path", "exact_tables", "augmented_operator",
           "no_configuration", "LEVELS"]

LEVELS = 46          # halvings of the step for the bisection (h 2^-45 < 1e-17 s)
STEPS_PER_PERIOD = 8  # event checks per period of the fastest mode or engine order


@dataclass(frozen=True)
class ExactTables:
    """The operators :mod:`.propagate` needs.

    Attributes
    ----------
    E : ndarray, shape (n_cfg, LEVELS, D, D)
        ``expm(F_c h 2^-k)`` of each covered phase configuration c.
    F : ndarray, shape (n_cfg, D, D)
        The operators ``F_c`` (for the Taylor series that refines an event's time).
    cfg : ndarray of int, shape (number of phases, 2, 2, 2, 2)
        Configuration index by (phase, cone stuck, ring side > 0, cone slip side > 0,
        dog side > 0); -1: not covered.
    h : float
        Step between event checks, s.
    t_const : float
        Time from which the sleeve force is constant, s.
    """

    E: np.ndarray
    F: np.ndarray
    cfg: np.ndarray
    h: float
    t_const: float


def fast_path(setup: EngagementSetup) -> str | None:
    """None if the exact propagation applies to ``setup``, else the reason (a sentence)."""
    pr = setup.pr
    if setup.lw[0] != 0.0:
        return "a nonlinear damper law"
    if pr[P["d2"]] != 0.0:
        return "a quadratic drag on the target"
    return None


def no_configuration() -> np.ndarray:
    """The configuration table with no phase covered (every phase of :class:`.Phase`)."""
    return -np.ones((len(Phase), 2, 2, 2, 2), dtype=np.int64)


def _configs():
    """(phase, stuck, sig, sgs, d) of each covered configuration; keys that do not enter
    the phase's equations share one configuration."""
    stop, chamfer, indexing = Phase.AT_STOP, Phase.ON_CHAMFER, Phase.INDEXING
    out = []
    for sig in (-1, 1):
        for sgs in (-1, 1):
            out.append(((stop, 0, sig, sgs, 1), [(stop, 0, sig, sgs, d) for d in (-1, 1)]))
        out.append(((stop, 1, sig, 1, 1),
                    [(stop, 1, sig, s, d) for s in (-1, 1) for d in (-1, 1)]))
        out.append(((chamfer, 1, sig, 1, 1),
                    [(chamfer, 1, sig, s, d) for s in (-1, 1) for d in (-1, 1)]))
    for ph in (Phase.NEUTRAL, Phase.FIRST, Phase.SWING, Phase.FREE_FLY, Phase.BUTTING,
               Phase.ENGAGING):
        out.append(((ph, 0, 1, 1, 1), [(ph, st, a, b, d) for st in (0, 1) for a in (-1, 1)
                                       for b in (-1, 1) for d in (-1, 1)]))
    for d in (-1, 1):
        out.append(((indexing, 0, 1, 1, d), [(indexing, st, a, b, d) for st in (0, 1)
                                             for a in (-1, 1) for b in (-1, 1)]))
    return out


def augmented_operator(setup: EngagementSetup, key) -> np.ndarray:
    """``F`` of ``Z' = F Z`` in configuration ``key = (phase, stuck, sig, sgs, d)``, with
    the sleeve force at its final value (see the module docstring for Z)."""
    n, i4 = setup.n, int(setup.i4)
    N = n + 3
    it, ir, ix = n, n + 1, n + 2
    H = setup.orders.size
    D = 2 * N + 2 * H + 4
    iu, isd, ires, iw = (2 * N + 2 * H + k for k in range(4))
    pr = setup.pr
    ph, stuck, sig, sgs, d = key
    md = np.array([ph, stuck, sig, sgs, d, 0], dtype=np.int64)
    A = np.zeros((3, N))
    Bm = np.zeros((3, N))
    MB = np.zeros((N, 3))
    R = np.zeros((3, N))
    Sinv = np.zeros((3, 3))
    _operator(md, pr, setup.Minv, A, Bm, MB, R, Sinv, n, i4)
    m = int(md[5])
    Pm = setup.Minv + MB[:, :m] @ R[:m]
    F_act = float(setup.actuator.force_n[-1])
    # applied forces f = Fz Z (kernel _deriv with the force constant)
    Fz = np.zeros((N, D))
    T0 = pr[P["T0"]]
    Fz[:n, iu] += setup.ge * T0 * pr[P["meanon"]]
    for h in range(H):
        Fz[:n, 2 * N + 2 * h + 1] += setup.ge * T0 * setup.amps[h]
    # road load linearised about w0, the remainder r held (module docstring)
    w0, rd = pr[P["wroad"]], pr[P["rd"]]
    Fz[:n, iu] -= setup.gv * (pr[P["rs"]] + rd * (w0 * abs(w0) - 2.0 * abs(w0) * w0))
    Fz[:n, N:N + n] -= 2.0 * rd * abs(w0) * np.outer(setup.gv, setup.gv)
    Fz[:n, ires] -= setup.gv
    Fz[:n, :n] -= setup.K
    Fz[:n, N:N + n] -= setup.C
    # drag Td = d0 s_d + d1 w, w = w_t + w_frame (housing) or w_t - w_4 (slip)
    wrow = np.zeros(D)
    wrow[N + it] = 1.0
    if pr[P["dref"]] == 0.0:
        wrow[iu] += pr[P["wframe"]]
    else:
        wrow[N + i4] -= 1.0
    Td = pr[P["d0"]] * np.eye(D)[isd] + pr[P["d1"]] * wrow
    Fz[it] -= Td
    if pr[P["dref"]] != 0.0:
        Fz[i4] += Td
    Fz[ix, iu] += F_act
    if ph == Phase.FIRST:
        Fz[ix, iu] -= pr[P["Fslide"]]
    if ph == Phase.AT_STOP:
        Fz[ir, iu] -= sig * pr[P["ki"]] * F_act
        Fz[i4, iu] += sig * pr[P["ki"]] * F_act
        if stuck == 0:
            Fz[ir, iu] += sgs * pr[P["kmud"]] * F_act
            Fz[it, iu] -= sgs * pr[P["kmud"]] * F_act
    Fm = np.zeros((D, D))
    Fm[:N, N:2 * N] = np.eye(N)
    Fm[N:2 * N] = Pm @ Fz
    for h in range(H):
        w = setup.orders[h] * pr[P["Om"]]
        Fm[2 * N + 2 * h, 2 * N + 2 * h + 1] = -w   # cos' = -w sin
        Fm[2 * N + 2 * h + 1, 2 * N + 2 * h] = w    # sin' = w cos
    if ph == Phase.AT_STOP and stuck == 0:
        # W_c' = -T_cone (w_t - w_r), T_cone = -sgs kappa mu_d F
        Fm[iw, N + it] += sgs * pr[P["kmud"]] * F_act
        Fm[iw, N + ir] -= sgs * pr[P["kmud"]] * F_act
    return Fm


def _expm_levels(Fm: np.ndarray, h: float, levels: int) -> np.ndarray:
    """``expm(Fm h 2^-k)``, k = 0..levels-1: ``Fm`` balanced (``scipy.linalg.
    matrix_balance``, a diagonal similarity: the states' units differ by orders of
    magnitude), a Taylor series where ``||Fm h 2^-k||_1 <= 1/16`` (truncated below
    round-off), squared up to the coarser levels (scaling and squaring, Higham 2005)."""
    from scipy.linalg import matrix_balance

    Fb, (sc, _) = matrix_balance(Fm, permute=False, separate=True)
    D = Fm.shape[0]
    out = np.empty((levels, D, D))
    nrm = float(np.linalg.norm(Fb, 1)) * h
    j = 0 if nrm <= 1 / 16 else min(levels - 1, math.ceil(math.log2(nrm * 16)))
    eye = np.eye(D)
    for k in range(j, levels):
        X = Fb * (h * 2.0 ** -k)
        x = nrm * 2.0 ** -k
        term = eye
        acc = eye.copy()
        for d in range(1, 30):
            term = term @ X / d
            acc += term
            x_d = x ** d / math.factorial(d)
            if x_d < 1e-18:
                break
        out[k] = acc
    for k in range(j - 1, -1, -1):
        out[k] = out[k + 1] @ out[k + 1]
    return sc[:, None] * out / sc[None, :]


def exact_tables(setup: EngagementSetup, steps_per_period: int = STEPS_PER_PERIOD
                 ) -> ExactTables:
    """Exponentials of every covered configuration and the step: ``steps_per_period``
    checks per period of the fastest mode (largest imaginary part of an eigenvalue of
    any covered ``F``) or engine order, at most 0.5 ms."""
    confs = _configs()
    ops = [augmented_operator(setup, key) for key, _ in confs]
    w_max = float(np.max(setup.orders * setup.pr[P["Om"]])) if setup.orders.size else 0.0
    for Fm in ops:
        ev = np.linalg.eigvals(Fm)
        w_max = max(w_max, float(np.max(np.abs(ev.imag))))
    h = 5e-4 if w_max <= 0 else min(5e-4, 2 * math.pi / w_max / steps_per_period)
    E = np.stack([_expm_levels(Fm, h, LEVELS) for Fm in ops])
    cfg = no_configuration()
    for c, (_, keys) in enumerate(confs):
        for ph, st, a, b, d in keys:
            cfg[ph, st, (a + 1) // 2, (b + 1) // 2, (d + 1) // 2] = c
    return ExactTables(E=E, F=np.stack(ops), cfg=cfg, h=h,
                       t_const=float(setup.actuator.time_s[-1]))
