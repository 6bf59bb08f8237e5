"""Composite Gauss-Legendre quadrature over one engine cycle, split at the kinks.

The cylinder torque is smooth between known crank angles (the valve events at
+-pi where the pressure jumps, the start of combustion, the points of a measured
pressure trace) and only there loses smoothness. Integrating piece by piece with
Gauss-Legendre nodes makes the cycle means and order coefficients accurate to
round-off, where a uniform-grid FFT would converge only as the square of the step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["CycleQuadrature", "cycle_quadrature", "cumulative_integral"]

#: One four-stroke cycle in crank angle from the firing TDC: [-2 pi, 2 pi), rad.
CYCLE_START = -2.0 * np.pi
CYCLE_END = 2.0 * np.pi


@dataclass(frozen=True)
class CycleQuadrature:
    """Nodes and weights over ``[-2 pi, 2 pi)`` (rad); ``sum(w f(theta))`` = integral."""

    theta: np.ndarray
    weights: np.ndarray

    def mean(self, values) -> np.ndarray:
        """Cycle mean (1 / 4 pi) integral of ``values`` (last axis = nodes)."""
        return np.asarray(values) @ self.weights / (CYCLE_END - CYCLE_START)

    def order_coefficients(self, values, orders) -> np.ndarray:
        """C_q = (1 / 4 pi) integral f(theta) exp(-i q theta) dtheta for each order q
        (per revolution, half orders allowed); shape ``values.shape[:-1] + (Q,)``."""
        basis = np.exp(-1j * np.outer(self.theta, np.asarray(orders, dtype=float)))
        return (np.asarray(values) * self.weights) @ basis / (CYCLE_END - CYCLE_START)


def _pieces(breaks, max_width: float):
    b = np.unique(np.concatenate([[CYCLE_START, CYCLE_END], np.asarray(breaks, float)]))
    b = b[(b >= CYCLE_START) & (b <= CYCLE_END)]
    edges = []
    for lo, hi in zip(b[:-1], b[1:], strict=True):
        n = max(1, int(np.ceil((hi - lo) / max_width - 1e-12)))
        edges.append(np.linspace(lo, hi, n + 1)[:-1])
    edges.append([b[-1]])
    return np.concatenate(edges)


def cycle_quadrature(breaks=(), n_gauss: int = 12,
                     max_width: float = np.radians(4.0)) -> CycleQuadrature:
    """Composite rule with pieces no wider than ``max_width`` (rad), split at ``breaks``
    (rad, wrapped into the cycle by the caller)."""
    edges = _pieces(breaks, max_width)
    x, w = np.polynomial.legendre.leggauss(n_gauss)
    lo, hi = edges[:-1, None], edges[1:, None]
    theta = 0.5 * (hi + lo) + 0.5 * (hi - lo) * x
    weights = 0.5 * (hi - lo) * w
    return CycleQuadrature(theta.reshape(-1), weights.reshape(-1))


def cumulative_integral(f, start: float, theta, edges, n_gauss: int = 16) -> np.ndarray:
    """F(theta) = integral of the smooth ``f`` from ``start`` to ``theta`` (0 below).

    ``edges`` are increasing piece boundaries from ``start`` (rad); on each piece the
    integral to ``theta`` uses a Gauss rule mapped to [edge, theta], so F is accurate
    to round-off wherever ``f`` is smooth on the pieces.
    """
    theta = np.asarray(theta, dtype=float)
    edges = np.asarray(edges, dtype=float)
    x, w = np.polynomial.legendre.leggauss(n_gauss)
    lo, hi = edges[:-1, None], edges[1:, None]
    full = np.sum(0.5 * (hi - lo) * w * f(0.5 * (hi + lo) + 0.5 * (hi - lo) * x), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(full)])
    t = np.clip(theta, edges[0], edges[-1])
    k = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, len(edges) - 2)
    a = edges[k][..., None]
    b = t[..., None]
    part = np.sum(0.5 * (b - a) * w * f(0.5 * (b + a) + 0.5 * (b - a) * x), axis=-1)
    out = cum[k] + part
    out = np.where(theta > edges[-1], cum[-1], out)
    return np.where(theta <= start, 0.0, out)
