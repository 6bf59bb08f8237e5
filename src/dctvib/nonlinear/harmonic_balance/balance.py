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

    With g's DFT coefficients ``g_n = R(n) + i I(n)`` (``R`` even, ``I`` odd in n), the
    product in the real basis ``[a_0, a_1, b_1, ...]`` is Toeplitz-plus-Hankel (p, q >= 1):

        [a_p, a_q] = R(p-q) + R(p+q)     [a_p, b_q] = I(p-q) - I(p+q)
        [b_p, a_q] = -(I(p-q) + I(p+q))  [b_p, b_q] = R(p-q) - R(p+q)

    and ``[a_0, a_q] = R(q)``, ``[a_0, b_q] = -I(q)``, ``[x, a_0]`` the ``q = 0`` case of
    the first column pair. Exact for N > 4H; built by four real gathers.
    """
    N = g.shape[-1]
    gh = np.fft.fft(g, axis=-1) / N  # g_n, n mod N
    gr, gi = np.ascontiguousarray(gh.real), np.ascontiguousarray(gh.imag)
    d, s = _toeplitz_hankel_index(H, N)  # (H+1, H+1): (p - q) mod N, (p + q) mod N
    Rd, Rs, Id, Is = gr[..., d], gr[..., s], gi[..., d], gi[..., s]
    out = np.empty(g.shape[:-1] + (2 * H + 1, 2 * H + 1))
    out[..., 0, 0] = Rd[..., 0, 0]
    out[..., 0, 1::2] = Rd[..., 0, 1:]  # R(q) (R(-q) = R(q))
    out[..., 0, 2::2] = -Is[..., 0, 1:]  # -I(q)
    out[..., 1::2, 0] = 2.0 * Rd[..., 1:, 0]
    out[..., 2::2, 0] = -2.0 * Id[..., 1:, 0]
    out[..., 1::2, 1::2] = Rd[..., 1:, 1:] + Rs[..., 1:, 1:]
    out[..., 1::2, 2::2] = Id[..., 1:, 1:] - Is[..., 1:, 1:]
    out[..., 2::2, 1::2] = -(Id[..., 1:, 1:] + Is[..., 1:, 1:])
    out[..., 2::2, 2::2] = Rd[..., 1:, 1:] - Rs[..., 1:, 1:]
    return out


@cache
def _toeplitz_hankel_index(H: int, N: int) -> tuple[np.ndarray, np.ndarray]:
    p = np.arange(H + 1)
    d = (p[:, None] - p[None, :]) % N
    s = (p[:, None] + p[None, :]) % N
    d.setflags(write=False)
    s.setflags(write=False)
    return d, s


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
