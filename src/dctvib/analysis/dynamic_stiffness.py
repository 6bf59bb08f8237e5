"""Batched solves of the dynamic stiffness ``Z = K - w^2 J + i w C`` (Eq. 19 per order),
with detection of forcing on an undamped resonance."""

from __future__ import annotations

import numpy as np

from .linsolve import solve_batch_last

__all__ = ["AMPLIFICATION_LIMIT", "CHUNK_ELEMENTS", "solve_chunk"]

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
