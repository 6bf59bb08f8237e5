"""Residual of the condensed harmonic balance and its exact Jacobian (AFT).

Unknowns: the real Fourier coefficients ``U`` (m x (2H+1), rad) of the twists of the
nonlinear couplings. With the AFT (alternating frequency-time) evaluation

    s = U E^T,  s' = w (U Dtau^T) E^T,  r = T_law(s, s') - k_ref s,  R = r P^T,

the balance of every harmonic reads (see :mod:`.condensation`)

    Phi(U) = U - U0 + G R(U) = 0.

Its Jacobian follows exactly from the laws' derivatives ``k = dT/ds`` (N m/rad) and
``c = dT/ds'`` (N m s/rad) through the same transforms:

    dR_i/dU_i = P diag(k_i - k_ref_i) E + w P diag(c_i) E Dtau,
    dPhi/dU   = I + G blockdiag_i(dR_i/dU_i),

and, for continuation in w, ``dPhi/dw = -dU0/dw + dG/dw R + G P (c s'/w)``.
``P diag(g) E`` is built in O(H^2) from the discrete Fourier coefficients of the
sampled ``g`` (a Toeplitz matrix in the exponential basis, exact for N > 4H), never
as a dense product over the samples.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from .condensation import apply_G
from .fourier import analyse, synthesise

__all__ = ["evaluate_balance", "multiplication_matrix"]


def multiplication_matrix(g: np.ndarray, H: int) -> np.ndarray:
    """``P diag(g) E`` for samples ``g`` (..., N) of one period: shape (..., 2H+1, 2H+1).

    In the exponential basis the product with ``g`` is the Toeplitz matrix
    ``M[p, q] = g_(p-q)`` of g's DFT coefficients (p, q = -H..H); the real basis
    ``[a_0, a_h, b_h]`` maps to it by ``c_0 = a_0``, ``c_(+-h) = (a_h -+ i b_h) / 2``
    and back by ``a_0 = c_0``, ``a_h = c_h + c_-h``, ``b_h = i (c_h - c_-h)``.
    """
    N = g.shape[-1]
    gh = np.fft.fft(g, axis=-1) / N  # g_n, n mod N
    Mc = gh[..., _toeplitz_index(H, N)]  # (..., 2H+1, 2H+1), rows p, cols q
    c0 = H  # index of q = 0
    h = np.arange(1, H + 1)
    pos, neg = c0 + h, c0 - h
    # columns: real basis -> exponential coefficients
    cols = np.empty(Mc.shape, complex)
    cols[..., :, 0] = Mc[..., :, c0]
    cols[..., :, 1::2] = 0.5 * (Mc[..., :, pos] + Mc[..., :, neg])
    cols[..., :, 2::2] = 0.5 * (-1j * Mc[..., :, pos] + 1j * Mc[..., :, neg])
    out = np.empty(Mc.shape, float)
    out[..., 0, :] = cols[..., c0, :].real
    out[..., 1::2, :] = (cols[..., pos, :] + cols[..., neg, :]).real
    out[..., 2::2, :] = (1j * (cols[..., pos, :] - cols[..., neg, :])).real
    return out


@cache
def _toeplitz_index(H: int, N: int) -> np.ndarray:
    p = np.arange(-H, H + 1)
    idx = (p[:, None] - p[None, :]) % N
    idx.setflags(write=False)
    return idx


def evaluate_balance(ns, fb, lp, U: np.ndarray, jacobian: bool = True,
                     omega_derivative: bool = False):
    """Residual ``Phi`` (flat, rad), Jacobian ``dPhi/dU`` and optionally ``dPhi/dw``.

    Parameters
    ----------
    ns : NonlinearSystem
    fb : FourierBasis
    lp : LinearPart
        At base frequency ``lp.omega`` (rad/s); with ``dG``/``dU0`` for
        ``omega_derivative``.
    U : ndarray, shape (m, 2H+1)
        Twist coefficients, rad.

    Returns
    -------
    Phi : ndarray, shape (M,)
        M = m (2H+1).
    dPhi : ndarray, shape (M, M) or None
    dPhi_dw : ndarray, shape (M,) or None
        Per rad/s.
    R : ndarray, shape (m, 2H+1)
        Coefficients of the nonlinear torque remainder r (N m).
    """
    m, M1, H = ns.m, fb.E.shape[1], fb.H
    w = lp.omega
    Ud = _dtau(U)
    s = synthesise(U, fb.N)
    v = w * synthesise(Ud, fb.N)
    T = ns.law_torque(s, v)
    r = T - ns.k_ref[:, None] * s
    R = analyse(r, H)
    Phi = (U - lp.U0 + apply_G(lp.G, R)).ravel()
    dPhi = dw = None
    if jacobian or omega_derivative:
        k, c = ns.law_derivatives(s, v)
    if jacobian:
        kk = k - ns.k_ref[:, None]
        blocks = w * _times_dtau(multiplication_matrix(c, H))  # dR_i/dU_i
        if np.any(kk):
            blocks += multiplication_matrix(kk, H)
        full = np.zeros((m, M1, m, M1))
        for i in range(m):
            full[i, :, i, :] = blocks[i]
        dPhi = np.eye(m * M1) + apply_G(lp.G, full).reshape(m * M1, m * M1)
    if omega_derivative:
        dR = analyse(c * (v / w), H)
        dw = (-lp.dU0 + apply_G(lp.dG, R) + apply_G(lp.G, dR)).ravel()
    return Phi, dPhi, dw, R


def _dtau(U: np.ndarray) -> np.ndarray:
    """d/dtau of real coefficient arrays (..., 2H+1): a_h' = h b_h, b_h' = -h a_h."""
    out = np.zeros_like(U)
    h = np.arange(1, (U.shape[-1] - 1) // 2 + 1)
    out[..., 1::2] = h * U[..., 2::2]
    out[..., 2::2] = -h * U[..., 1::2]
    return out


def _times_dtau(M: np.ndarray) -> np.ndarray:
    """``M @ Dtau`` for the derivative matrix Dtau, by column operations."""
    out = np.zeros_like(M)
    h = np.arange(1, (M.shape[-1] - 1) // 2 + 1)
    # (M D)[:, 2h-1] = M[:, 2h] * (-h);  (M D)[:, 2h] = M[:, 2h-1] * h
    out[..., 1::2] = -h * M[..., 2::2]
    out[..., 2::2] = h * M[..., 1::2]
    return out
