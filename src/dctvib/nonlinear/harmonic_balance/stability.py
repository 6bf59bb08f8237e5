"""Stability of a periodic solution: Floquet multipliers of the monodromy matrix.

Linearising the equation of motion about the periodic solution (coupling-law
stiffness ``k(t) = dT/d twist`` and damping ``c(t) = dT/d twist_rate`` along the orbit)
gives ``y' = A(t) y`` for ``y = [dq, dq']`` with

    A(t) = [[0, I], [-J^-1 (K_lin + D^T k(t) D), -J^-1 (C + D^T c(t) D)]].

The monodromy matrix over one period T (s) is approximated by the product of
``expm(A(t_j + dt/2) dt)`` (batched Taylor exponential) over M sub-steps (second
order in dt, exact for piecewise-constant coefficients); its eigenvalues are the
Floquet multipliers. The
solution is asymptotically stable if every multiplier has modulus < 1.
"""

from __future__ import annotations

import numpy as np

from .fourier import samples

__all__ = ["floquet_multipliers", "is_stable", "monodromy", "batched_expm"]


def monodromy(ns, omega: float, twist_h: np.ndarray, n_steps: int | None = None
              ) -> np.ndarray:
    """Monodromy matrix (2n x 2n) of the solution with twist harmonics ``twist_h``.

    Parameters
    ----------
    ns : NonlinearSystem
        The split system.
    omega : float
        Base frequency w of the solution, rad/s (period 2 pi / w).
    twist_h : ndarray, complex, shape (m, H+1)
        Complex amplitudes of the nonlinear couplings' twists (rad).
    n_steps : int, optional
        Sub-steps per period (rounded up to a power of two; default: enough for the fastest
        mode and the harmonics).
    """
    n = ns.n
    T = 2.0 * np.pi / omega
    Jinv = np.linalg.inv(ns.J)
    H = twist_h.shape[-1] - 1
    if n_steps is None:
        wmax = np.sqrt(np.max(np.abs(np.linalg.eigvals(Jinv @ ns.K_ref))))
        n_steps = int(max(256, 8 * H, 4 * wmax * T))
    n_steps = 1 << int(np.ceil(np.log2(max(int(n_steps), 2))))
    from ...limits import check_memory, estimate_monodromy

    check_memory("speed", f"base frequency {omega:g} rad/s (period {T:g} s)",
                 estimate_monodromy(n_steps, 2 * n), f"the stability over one period needs "
                 f"{n_steps} sub-steps: give a higher speed or no stability check")
    # samples at the mid-points of the sub-steps: shift by half a step
    h = np.arange(H + 1)
    shift = np.exp(1j * h * np.pi / n_steps)
    s = samples(twist_h * shift, n_steps)
    v = samples(1j * h * omega * twist_h * shift, n_steps)
    k, c = ns.law_derivatives(s, v)  # (m, M)
    Kt = ns.K_linear[None] + np.einsum("ci,cM,cj->Mij", ns.D_nl, k, ns.D_nl)
    Ct = ns.C[None] + np.einsum("ci,cM,cj->Mij", ns.D_nl, c, ns.D_nl)
    # similarity-scaled state z = [w_s q, q'] keeps |A dt| small (same multipliers)
    ws = max(float(np.sqrt(np.max(np.abs(np.linalg.eigvals(Jinv @ ns.K_ref))))), 1e-6)
    A = np.zeros((n_steps, 2 * n, 2 * n))
    A[:, :n, n:] = ws * np.eye(n)
    A[:, n:, :n] = -(Jinv @ Kt) / ws
    A[:, n:, n:] = -Jinv @ Ct
    A *= T / n_steps
    norm = float(np.max(np.abs(A).sum(axis=-2)))
    # ordered product steps[M-1] @ ... @ steps[0] by pairwise reduction, in chunks of
    # _CHUNK consecutive steps that stay in the processor's cache (the same pairs as one
    # reduction of all steps: n_steps and _CHUNK are powers of two)
    parts = []
    for c in range(0, n_steps, _CHUNK):
        steps = batched_expm(A[c:c + _CHUNK], norm=norm)
        while steps.shape[0] > 1:
            steps = steps[1::2] @ steps[0::2]
        parts.append(steps[0])
    steps = np.array(parts)
    while steps.shape[0] > 1:
        steps = steps[1::2] @ steps[0::2]
    return steps[0]


#: Sub-steps per chunk of :func:`monodromy` (a power of two; 256 x 16 x 16 floats is
#: 512 KiB for the 8-DOF presets).
_CHUNK = 256


def batched_expm(B: np.ndarray, order: int = 12, norm: float | None = None) -> np.ndarray:
    """Matrix exponentials of a stack (..., k, k): the Taylor polynomial of the smallest
    degree ``d <= order`` whose next term falls below 1e-17 (from the largest 1-norm, or
    ``norm`` if given: a bound for a larger stack this is part of), with scaling and
    squaring so that the scaled 1-norm is <= 1/4; the polynomial is evaluated by
    Paterson-Stockmeyer (about ``2 sqrt(d)`` matrix products instead of ``d``)."""
    if norm is None:
        norm = float(np.max(np.abs(B).sum(axis=-2))) if B.size else 0.0
    sq = max(0, int(np.ceil(np.log2(norm / 0.25)))) if norm > 0.25 else 0
    Bs = B / (2.0 ** sq)
    ns = norm / 2.0 ** sq
    d = order
    for j in range(1, order + 1):
        if ns ** (j + 1) < 1e-17 * _fact(j + 1):
            d = j
            break
    coef = [1.0 / _fact(j) for j in range(d + 1)]
    s = max(1, int(np.ceil(np.sqrt(d))))
    powers = [None, Bs]  # B^1 .. B^s (B^0 = I is added on the diagonal)
    for _ in range(2, s + 1):
        powers.append(powers[-1] @ Bs)
    diag = np.arange(B.shape[-1])

    def block(i):  # sum_j c_{i s + j} B^j for j < s (the last block: up to degree d)
        top = d - i * s + 1 if i * s + s > d else s
        out = np.zeros(B.shape) if top == 1 else coef[i * s + 1] * powers[1]
        for j in range(2, top):
            out += coef[i * s + j] * powers[j]
        out[..., diag, diag] += coef[i * s]
        return out

    r = d // s  # blocks 0..r; the last holds the degrees r s .. d (at most s of them)
    out = block(r)
    for i in range(r - 1, -1, -1):
        out = out @ powers[s]
        out += block(i)
    for _ in range(sq):
        out = out @ out
    return out


def floquet_multipliers(ns, omega: float, twist_h: np.ndarray, n_steps: int | None = None
                        ) -> np.ndarray:
    """Floquet multipliers (eigenvalues of :func:`monodromy`), sorted by decreasing modulus."""
    mu = np.linalg.eigvals(monodromy(ns, omega, twist_h, n_steps))
    return mu[np.argsort(-np.abs(mu))]


def is_stable(multipliers: np.ndarray, margin: float = 1e-9) -> bool:
    """True if every Floquet multiplier lies inside the unit circle (|mu| < 1 - margin)."""
    return bool(np.max(np.abs(multipliers)) < 1.0 - margin)


def _fact(j: int) -> float:
    out = 1.0
    for i in range(2, j + 1):
        out *= i
    return out
