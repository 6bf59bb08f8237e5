"""Batched solution of many small complex linear systems, vectorised over the batch.

``numpy.linalg.solve`` on a stack of 5 x 5 matrices spends most of its time in
per-matrix overhead. Here Gaussian elimination with partial pivoting runs as
numpy operations over the whole batch, with Python loops only over the ``n``
columns (never over the variants). Used for the dynamic stiffness
``K - w^2 J + i w C`` of the steady-state response (Eq. 19).
"""

from __future__ import annotations

import numpy as np

__all__ = ["solve_batched", "solve_batch_last", "PIVOT_THRESHOLD"]

#: Threshold partial pivoting: rows are swapped only where the diagonal entry is below this
#: fraction of the largest entry of its column (multipliers bounded by 1 / 0.5 = 2).
PIVOT_THRESHOLD = 0.5


def solve_batched(A: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Solve ``A x = b`` for every matrix of a flat batch ``A`` (N, n, n), ``b`` (N, n).

    Returns ``x`` (N, n), complex, and the smallest pivot magnitude per matrix (N,);
    see :func:`solve_batch_last`.
    """
    x, piv = solve_batch_last(np.moveaxis(np.asarray(A, dtype=complex), 0, -1),
                              np.asarray(b, dtype=complex).T)
    return x.T, piv


def solve_batch_last(A: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Solve ``A[:, :, m] x[:, m] = b[:, m]`` for every m, batch axis last.

    Gaussian elimination with threshold partial pivoting; the batch-last layout makes every
    operation run on contiguous vectors of length N.

    Parameters
    ----------
    A : ndarray, shape (n, n, N), complex
        Matrices; overwritten (pass a copy to keep it).
    b : ndarray, shape (n, N)
        Right-hand sides (not modified).

    Returns
    -------
    x : ndarray, shape (n, N), complex
        Solutions; non-finite where a pivot was exactly zero.
    min_pivot : ndarray, shape (N,)
        Smallest pivot magnitude of the LU factorisation (a singular matrix gives 0).
    """
    n, _, N = A.shape
    U = A if (A.dtype == complex and A.flags.c_contiguous) else np.ascontiguousarray(
        A, dtype=complex)
    x = np.array(b, dtype=complex)
    min_pivot = np.full(N, np.inf)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for k in range(n):  # columns, not variants
            mag = np.abs(U[k:, k, :])  # (n-k, N)
            p = k + np.argmax(mag, axis=0)
            # threshold pivoting: keep the diagonal unless it is below PIVOT_THRESHOLD times
            # the column's largest entry (multipliers stay <= 1 / PIVOT_THRESHOLD)
            need = np.nonzero(mag[0] < PIVOT_THRESHOLD * mag.max(axis=0))[0]
            if need.size:  # swap rows k and p of the few matrices that need it
                pk = p[need]
                row_k, x_k = U[k][:, need], x[k][need]
                U[k][:, need] = U[pk, :, need].T
                x[k][need] = x[pk, need]
                U[pk, :, need] = row_k.T
                x[pk, need] = x_k
            piv = U[k, k]
            min_pivot = np.minimum(min_pivot, np.abs(piv))
            if k + 1 < n:
                lk = U[k + 1:, k] / piv  # (n-k-1, N)
                U[k + 1:, k + 1:] -= lk[:, None, :] * U[k, k + 1:][None, :, :]
                x[k + 1:] -= lk * x[k]
        for k in range(n - 1, -1, -1):
            s = x[k]
            if k + 1 < n:
                s = s - np.sum(U[k, k + 1:] * x[k + 1:], axis=0)
            x[k] = s / U[k, k]
    return x, min_pivot
