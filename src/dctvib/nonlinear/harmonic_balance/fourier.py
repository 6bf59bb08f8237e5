"""Fourier bases of the harmonic balance: the AFT grid, derivatives, peak-to-peak values.

A periodic signal of base frequency ``w`` (rad/s) with ``H`` harmonics is held as the
real coefficient vector ``u = [a_0, a_1, b_1, ..., a_H, b_H]`` of

    s(tau) = a_0 + sum_{h=1}^{H} a_h cos(h tau) + b_h sin(h tau),   tau = w t,

or, equivalently, as complex amplitudes ``X_h`` with ``s = Re sum_h X_h e^{i h tau}``
(``X_0 = a_0``, ``X_h = a_h - i b_h``). Time samples ``s = E u`` on ``N > 2H`` equally
spaced phases; ``u = P s`` is the exact inverse for trigonometric polynomials (the
discrete Fourier transform of the alternating frequency-time method).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

from ...linear.periodic import trig_peak_to_peak

__all__ = ["FourierBasis", "basis", "to_complex", "from_complex", "peak_to_peak",
           "evaluate", "samples",
           "analyse", "synthesise"]


@dataclass(frozen=True)
class FourierBasis:
    """The AFT matrices for ``H`` harmonics on ``N`` samples per period.

    Attributes
    ----------
    H, N : int
        Harmonics and time samples (N > 2H).
    tau : ndarray, shape (N,)
        Phases ``2 pi j / N``, rad.
    E : ndarray, shape (N, 2H+1)
        Synthesis: samples = E @ u.
    P : ndarray, shape (2H+1, N)
        Analysis: u = P @ samples (exact for trigonometric polynomials of degree <= H).
    Dtau : ndarray, shape (2H+1, 2H+1)
        d/dtau on coefficient vectors (multiply by w for d/dt).
    orders : ndarray, shape (2H+1,)
        Harmonic number of each coefficient (0, 1, 1, 2, 2, ...).
    """

    H: int
    N: int
    tau: np.ndarray
    E: np.ndarray
    P: np.ndarray
    Dtau: np.ndarray
    orders: np.ndarray


@cache
def basis(H: int, N: int | None = None) -> FourierBasis:
    """The :class:`FourierBasis` for ``H`` harmonics; ``N`` defaults to a power of two
    >= 8 H (and >= 64), oversampled to keep aliasing of the nonlinear torques small."""
    H = int(H)
    if N is None:
        N = max(64, 1 << int(np.ceil(np.log2(8 * H + 2))))
    if N <= 2 * H:
        raise ValueError("N must exceed 2H")
    tau = 2.0 * np.pi * np.arange(N) / N
    h = np.arange(1, H + 1)
    E = np.empty((N, 2 * H + 1))
    E[:, 0] = 1.0
    E[:, 1::2] = np.cos(np.outer(tau, h))
    E[:, 2::2] = np.sin(np.outer(tau, h))
    P = E.T * (2.0 / N)
    P[0] = 1.0 / N
    D = np.zeros((2 * H + 1, 2 * H + 1))
    # d/dtau (a cos + b sin) = (h b) cos + (-h a) sin
    D[2 * h - 1, 2 * h] = h
    D[2 * h, 2 * h - 1] = -h
    orders = np.concatenate([[0], np.repeat(h, 2)])
    for a in (tau, E, P, D, orders):
        a.setflags(write=False)
    return FourierBasis(H, N, tau, E, P, D, orders)


def to_complex(u: np.ndarray) -> np.ndarray:
    """Real coefficients (..., 2H+1) -> complex amplitudes (..., H+1), X_h = a_h - i b_h."""
    u = np.asarray(u, float)
    out = np.empty(u.shape[:-1] + ((u.shape[-1] + 1) // 2,), complex)
    out[..., 0] = u[..., 0]
    out[..., 1:] = u[..., 1::2] - 1j * u[..., 2::2]
    return out


def from_complex(X: np.ndarray) -> np.ndarray:
    """Complex amplitudes (..., H+1) -> real coefficients (..., 2H+1)."""
    X = np.asarray(X, complex)
    out = np.empty(X.shape[:-1] + (2 * X.shape[-1] - 1,))
    out[..., 0] = X[..., 0].real
    out[..., 1::2] = X[..., 1:].real
    out[..., 2::2] = -X[..., 1:].imag
    return out


def evaluate(X: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """``Re sum_h X_h e^{i h tau}`` at phases ``tau`` (rad); X shape (..., H+1)."""
    X = np.asarray(X, complex)
    h = np.arange(X.shape[-1])
    return np.real(X @ np.exp(1j * np.multiply.outer(h, np.asarray(tau, float))))


def samples(X: np.ndarray, N: int) -> np.ndarray:
    """N equally spaced samples over one period of ``Re sum_h X_h e^{i h tau}``."""
    X = np.asarray(X, complex)
    H = X.shape[-1] - 1
    c = np.zeros(X.shape[:-1] + (N // 2 + 1,), complex)
    m = min(H, N // 2 - 1)
    c[..., 0] = X[..., 0].real * N
    c[..., 1:m + 1] = X[..., 1:m + 1] * (N / 2)
    return np.fft.irfft(c, n=N, axis=-1)


def analyse(x: np.ndarray, H: int) -> np.ndarray:
    """Real coefficients (..., 2H+1) of samples ``x`` (..., N) of one period (N > 2H), by
    FFT; equal to ``x @ P.T``."""
    N = x.shape[-1]
    c = np.fft.rfft(x, axis=-1)[..., :H + 1] / N
    c[..., 1:] *= 2.0
    return from_complex(c)


def synthesise(u: np.ndarray, N: int) -> np.ndarray:
    """N samples over one period from real coefficients (..., 2H+1), by inverse FFT;
    equal to ``u @ E.T``."""
    return samples(to_complex(u), N)


def peak_to_peak(X: np.ndarray, n_grid: int | None = None, newton_steps: int = 6
                 ) -> np.ndarray:
    """Peak-to-peak value (max - min over a period) of ``Re sum_h X_h e^{i h tau}``.

    The extremes of the trigonometric polynomial are found by
    :func:`dctvib.linear.periodic.trig_peak_to_peak` (a grid of ``8 H`` points, then
    safeguarded Newton steps on the derivative from the best grid point and from every
    other grid extreme the grid's error bound cannot rule out), exact to rounding for
    the given harmonics and batched over all leading axes. With ``n_grid`` given, the
    previous search (a grid of ``n_grid`` points and ``newton_steps`` Newton steps from
    the best grid point) is used instead. X has shape (..., H+1); returns shape (...).
    """
    X = np.asarray(X, complex)
    if n_grid is None:
        return trig_peak_to_peak(X)
    H = X.shape[-1] - 1
    flat = X.reshape(-1, H + 1)
    s = samples(flat, n_grid)
    h = np.arange(H + 1)
    ext = []
    for j, best in ((np.argmax(s, axis=1), np.max(s, axis=1)),
                    (np.argmin(s, axis=1), np.min(s, axis=1))):
        t = 2 * np.pi * j / n_grid
        for _ in range(newton_steps):
            e = np.exp(1j * np.outer(t, h))
            d1 = np.real(1j * h * flat * e).sum(axis=1)
            d2 = np.real(-(h ** 2) * flat * e).sum(axis=1)
            step = np.where(d2 != 0, -d1 / np.where(d2 != 0, d2, 1.0), 0.0)
            step = np.clip(step, -np.pi / n_grid, np.pi / n_grid)
            t = t + step
        val = np.real(flat * np.exp(1j * np.outer(t, h))).sum(axis=1)
        ext.append((val, best))
    (vmax, smax), (vmin, smin) = ext
    out = np.maximum(vmax, smax) - np.minimum(vmin, smin)
    return out.reshape(X.shape[:-1])
