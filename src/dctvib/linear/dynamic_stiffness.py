"""Batched solves of the dynamic stiffness ``Z = K - w^2 J + i w C`` (Eq. 19 per order),
with detection of forcing on an undamped resonance."""

from __future__ import annotations

import numpy as np

from .linsolve import solve_batch_last

__all__ = ["AMPLIFICATION_LIMIT", "CHUNK_ELEMENTS", "solve_chunk", "overflow_cause"]

#: A solve is declared on resonance when ``||Z||_1 ||X||_1 / ||b F||_1`` exceeds this (or a
#: pivot is exactly zero). The ratio estimates the condition number of the dynamic stiffness
#: Z (``||Z||_1`` taken as its bound ``||K|| + w^2 ||J|| + w ||C||``): above 1e11 the forcing
#: is within about 1e-11 (relative) of an undamped natural frequency and the floating-point
#: solution has few or no correct digits left.
AMPLIFICATION_LIMIT = 1e11

#: Bound on the complex numbers of one chunk of dynamic-stiffness matrices (memory).
CHUNK_ELEMENTS = 500_000

def _norm1(M):
    """1-norm (largest column sum) of (n, n, c) matrices, shape (c,)."""
    return np.abs(M).sum(axis=0).max(axis=0)


def solve_chunk(Kc, Jc, Cc, w, bF, mask, solver="vectorized"):
    """Solve the dynamic-stiffness systems of one chunk of variants.

    Kc, Jc, Cc (n, n, c) real; w (c, K) rad/s; bF (n, c, K) complex right-hand sides;
    mask (c, K). Returns X (c, K, n) and a resonance flag (c, K). The norm of
    Z = K - w^2 J + i w C in the resonance test is its upper bound
    ``||K|| + w^2 ||J|| + w ||C||`` (1-norms), cheap per variant.
    """
    n, _, c = Kc.shape
    K = w.shape[1]
    M = c * K
    Z = np.empty((n, n, c, K), dtype=complex)
    np.multiply(Jc[..., None], -(w**2), out=Z.real)
    Z.real += Kc[..., None]
    np.multiply(Cc[..., None], w, out=Z.imag)
    Z = Z.reshape(n, n, M)
    pad = ~mask.reshape(-1)
    if pad.any():  # padding orders: identity, zero forcing
        Z[:, :, pad] = np.eye(n)[..., None]
    rhs = bF.reshape(n, M)
    normZ = (_norm1(Kc)[:, None] + w**2 * _norm1(Jc)[:, None]
             + np.abs(w) * _norm1(Cc)[:, None]).reshape(M)
    normZ[pad] = 1.0
    x = None
    if solver == "lapack":  # numpy.linalg.solve on the stacked matrices
        try:
            x = np.linalg.solve(np.moveaxis(Z, -1, 0), rhs.T[..., None])[..., 0].T
            min_pivot = np.full(M, np.inf)
        except np.linalg.LinAlgError:  # an exactly singular matrix: find it below
            x = None
    if x is None:
        x, min_pivot = solve_batch_last(Z, rhs)
    normX = np.abs(x).sum(axis=0)
    normF = np.abs(rhs).sum(axis=0)
    with np.errstate(invalid="ignore", over="ignore"):
        flag = (min_pivot == 0) | ~np.isfinite(x).all(axis=0) | (
            normZ * normX > AMPLIFICATION_LIMIT * normF)
    return x.reshape(n, c, K).transpose(1, 2, 0), (flag & ~pad).reshape(c, K)


def overflow_cause(K, J, C, w: float, bF) -> str | None:
    """Why one flagged solve failed: ``None`` for a singular dynamic stiffness (forcing on
    an undamped resonance), else the input whose values overflow.

    K, J, C (n, n) real; ``w`` the forcing frequency, rad/s; ``bF`` (n,) complex forcing.
    Scale-free: ``Z = K - w^2 J + i w C`` is divided by the bound ``||K|| + w^2 ||J|| +
    w ||C||`` of the resonance test (not by ``||Z||``, which cancels at a resonance) and
    the forcing by its norm; if that normalised system is well conditioned (solution
    finite, amplification at most :data:`AMPLIFICATION_LIMIT`) the failure was the size of
    the values, not a resonance. Returns ``"system"`` (non-finite or overflowing
    matrices, or a response too large because the dynamic stiffness is tiny),
    ``"speed"`` (``w^2 J`` overflows) or ``"mean_torque"`` (the forcing is non-finite or
    too large for its response to be represented).
    """
    K, J, C = (np.asarray(a, dtype=float) for a in (K, J, C))
    bF = np.asarray(bF, dtype=complex)
    if not (np.isfinite(K).all() and np.isfinite(J).all() and np.isfinite(C).all()):
        return "system"
    if not np.isfinite(w):
        return "speed"
    if not np.isfinite(bF).all():
        return "mean_torque"
    with np.errstate(all="ignore"):
        bound = (np.abs(K).sum(axis=0).max() + w**2 * np.abs(J).sum(axis=0).max()
                 + abs(w) * np.abs(C).sum(axis=0).max())
        Z = K - w**2 * J + 1j * w * C
        if not (np.isfinite(Z).all() and np.isfinite(bound)):
            return "speed"
        nb = np.abs(bF).sum()
        if bound == 0 or nb == 0:
            return None
        try:
            xs = np.linalg.solve(Z / bound, bF / nb)
        except np.linalg.LinAlgError:
            return None  # exactly singular: a resonance
        amp = np.abs(xs).sum()
    if not np.isfinite(amp) or amp > AMPLIFICATION_LIMIT:
        return None
    # well conditioned: |x| ~ amp nb / bound does not fit in a double
    return "mean_torque" if nb >= 1.0 / bound else "system"
