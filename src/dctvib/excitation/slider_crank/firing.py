"""Firing order and firing angles of a multi-cylinder four-stroke engine.

Cylinder j (1-based) reaches its firing TDC at crank angle phi_j (rad), counted from
cylinder 1's firing TDC (phi_1 = 0); its own crank angle is theta - phi_j. Engine
torque and order coefficients (q in half orders per revolution)::

    T(theta) = sum_j T_j(theta - phi_j),   C_q = sum_j C_q,j exp(-i q phi_j)

Even firing (phi at multiples of 720/N deg in firing order) leaves only the orders
that are multiples of N/2. Uneven firing is given by the intervals between successive
firings. For a V engine the crank throws and the bank angle fix each cylinder's TDC
modulo 360 deg; :meth:`Firing.check_layout` verifies the firing angles against them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import ExcitationError

__all__ = ["Firing", "tdc_angles_deg"]

_TOL_DEG = 1e-6


def _int_list(values, field):
    out = []
    for v in values if isinstance(values, list | tuple | np.ndarray) else [values]:
        if isinstance(v, bool) or not float(v).is_integer():
            raise ExcitationError("must be a list of cylinder numbers", field=field,
                                  value=list(values))
        out.append(int(v))
    return tuple(out)


def tdc_angles_deg(crank_throw_deg, cylinder_throw, cylinder_bank, bank_angle_deg):
    """Crank angle (deg, modulo 360) at which each cylinder's piston is at TDC.

    Parameters
    ----------
    crank_throw_deg : sequence of float
        Angle of each crank throw: the crank angle at which throw t points along the
        first bank's cylinder axis, deg (throw 1 at 0).
    cylinder_throw : sequence of int
        Throw (1-based) that drives each cylinder.
    cylinder_bank : sequence of int
        Bank (0 or 1) of each cylinder; bank 1's TDC lags bank 0's by the bank angle.
    bank_angle_deg : float
        Angle between the banks, deg (0 for an inline engine).
    """
    throws = np.asarray(crank_throw_deg, dtype=float)
    ct = np.asarray(_int_list(cylinder_throw, "cylinder_throw"))
    cb = np.asarray(_int_list(cylinder_bank, "cylinder_bank"))
    if ct.size != cb.size:
        raise ExcitationError("needs one bank per cylinder", field="cylinder_bank",
                              value=cb.tolist())
    if ct.min() < 1 or ct.max() > throws.size:
        raise ExcitationError(f"throws are numbered 1..{throws.size}",
                              field="cylinder_throw", value=ct.tolist())
    if not set(cb.tolist()) <= {0, 1}:
        raise ExcitationError("banks are 0 and 1", field="cylinder_bank", value=cb.tolist())
    return np.mod(throws[ct - 1] + cb * float(bank_angle_deg), 360.0)


@dataclass(frozen=True)
class Firing:
    """Firing order and the crank-angle intervals between successive firings.

    Attributes
    ----------
    order : tuple of int
        Cylinder numbers in firing order, a permutation of 1..N.
    intervals_deg : tuple of float
        Crank angle from each firing to the next in ``order`` (the last back to the
        first), deg; each > 0, summing to 720.
    """

    order: tuple[int, ...]
    intervals_deg: tuple[float, ...] | None = None

    def __post_init__(self):
        try:
            order = _int_list(self.order, "firing_order")
        except (TypeError, ValueError):
            raise ExcitationError("must be a list of cylinder numbers", field="firing_order",
                                  value=self.order) from None
        n = len(order)
        if n == 0 or sorted(order) != list(range(1, n + 1)):
            raise ExcitationError(f"must be a permutation of the cylinders 1..{max(n, 1)}",
                                  field="firing_order", value=list(order))
        object.__setattr__(self, "order", order)
        iv = self.intervals_deg
        if iv is None:
            iv = (720.0 / n,) * n
        try:
            iv = tuple(float(x) for x in iv)
        except (TypeError, ValueError):
            raise ExcitationError("must be a list of angles (deg)",
                                  field="firing_intervals_deg", value=iv) from None
        if len(iv) != n or not all(math.isfinite(x) and x > 0 for x in iv):
            raise ExcitationError(f"must be {n} finite angles > 0 deg",
                                  field="firing_intervals_deg", value=list(iv))
        if abs(sum(iv) - 720.0) > 1e-9 * 720.0:
            raise ExcitationError("must sum to 720 deg (one four-stroke cycle)",
                                  field="firing_intervals_deg", value=list(iv))
        object.__setattr__(self, "intervals_deg", iv)

    @classmethod
    def from_angles_deg(cls, angles_deg) -> Firing:
        """From each cylinder's firing angle (deg, cylinder 1 first and at 0)."""
        a = np.asarray(angles_deg, dtype=float).reshape(-1)
        if a.size == 0 or not np.all(np.isfinite(a)) or a[0] != 0.0:
            raise ExcitationError("one finite angle per cylinder, cylinder 1 at 0 deg",
                                  field="firing_angles_deg", value=a.tolist())
        w = np.mod(a, 720.0)
        if np.unique(np.round(w, 9)).size != a.size:
            raise ExcitationError("two cylinders cannot fire at the same angle",
                                  field="firing_angles_deg", value=a.tolist())
        order = np.argsort(w, kind="stable")
        iv = np.diff(np.append(w[order], 720.0))
        return cls(tuple(int(k) + 1 for k in order), tuple(float(x) for x in iv))

    @property
    def n_cylinders(self) -> int:
        """N."""
        return len(self.order)

    @property
    def angles_deg(self) -> np.ndarray:
        """Firing angle phi_j of cylinders 1..N, deg in [0, 720), cylinder 1 at 0."""
        cum = np.concatenate([[0.0], np.cumsum(self.intervals_deg[:-1])])
        out = np.empty(self.n_cylinders)
        out[np.asarray(self.order) - 1] = cum
        return np.mod(out - out[0], 720.0)

    @property
    def angles_rad(self) -> np.ndarray:
        """Firing angle phi_j of cylinders 1..N, rad in [0, 4 pi)."""
        return np.radians(self.angles_deg)

    @property
    def is_even(self) -> bool:
        """True if all intervals equal 720/N deg."""
        return bool(np.allclose(self.intervals_deg, 720.0 / self.n_cylinders, rtol=0,
                                atol=_TOL_DEG))

    def check_layout(self, tdc_deg) -> None:
        """Raise ExcitationError unless each cylinder fires at one of its TDCs
        (``tdc_deg`` from :func:`tdc_angles_deg`, relative to cylinder 1's)."""
        tdc = np.asarray(tdc_deg, dtype=float)
        if tdc.size != self.n_cylinders:
            raise ExcitationError(f"needs {self.n_cylinders} cylinders",
                                  field="cylinder_throw", value=tdc.size)
        rel = np.mod(tdc - tdc[0], 360.0)
        diff = np.mod(self.angles_deg - rel + 180.0, 360.0) - 180.0
        bad = np.abs(diff) > _TOL_DEG
        if bad.any():
            j = int(np.argmax(bad))
            raise ExcitationError(
                f"cylinder {j + 1} would fire at {self.angles_deg[j]:g} deg but its piston "
                f"is at TDC at {rel[j]:g} deg (+ k 360) by the crank throws and bank angle",
                field="firing_order", value=list(self.order))
