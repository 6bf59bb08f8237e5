"""Backlash: a clearance (dead zone) in a gear mesh or coupling, with contact stiffness
and damping when closed.

With the twist ``s`` (rad, referred to the mesh's first-named gear, or ``b - a`` of a
coupling), total clearance ``g`` (rad) and half-gap ``h = g / 2``, the penetrations are
``p+ = r(s - h)`` and ``p- = r(-s - h)`` with the ramp ``r(u) = max(u, 0)``, and

    T = k (p+ - p-) + c s' (H(s - h) + H(-s - h))                          (N m)

(a spring-dashpot contact on either flank, zero torque inside the gap). Its potential is
``V = k (p+^2 + p-^2) / 2``. With ``smoothing = e > 0`` (rad) the ramp becomes
``e log(1 + exp(u / e))`` and the step ``H`` the logistic ``1 / (1 + exp(-u / e))``: a
smooth form for the harmonic balance, which tends to the exact one as ``e -> 0`` (the
torque differs by at most ``k e log 2``). Time integration uses ``smoothing = 0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from .laws import _finite, _sigmoid, _softplus

__all__ = ["Backlash"]


@dataclass(frozen=True)
class Backlash:
    """Clearance with contact stiffness and damping (see the module docstring).

    Parameters
    ----------
    clearance : float
        Total free angle ``g``, rad, >= 0 (0: a permanent contact, a linear spring).
    contact_stiffness : float
        Contact stiffness ``k`` when closed, N m/rad, > 0.
    contact_damping : float
        Contact damping ``c`` when closed, N m s/rad, >= 0.
    smoothing : float
        Regularisation width ``e``, rad, >= 0 (0: exact, non-smooth).
    """

    clearance: float
    contact_stiffness: float
    contact_damping: float = 0.0
    smoothing: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "clearance", _finite("clearance", self.clearance,
                                                      nonnegative=True))
        object.__setattr__(self, "contact_stiffness", _finite(
            "contact_stiffness", self.contact_stiffness, positive=True))
        object.__setattr__(self, "contact_damping", _finite(
            "contact_damping", self.contact_damping, nonnegative=True))
        object.__setattr__(self, "smoothing", _finite("smoothing", self.smoothing,
                                                      nonnegative=True))
        if self.smoothing > self.clearance > 0:
            raise ParameterError(f"wider than the clearance ({self.clearance:g} rad)",
                                 field="smoothing", value=self.smoothing)

    @property
    def half_gap(self) -> float:
        """h = clearance / 2, rad."""
        return 0.5 * self.clearance

    def _ramp(self, u):
        e = self.smoothing
        return np.maximum(u, 0.0) if e == 0 else e * _softplus(u / e)

    def _step(self, u):
        e = self.smoothing
        return (u > 0).astype(float) if e == 0 else _sigmoid(u / e)

    def contact(self, twist) -> np.ndarray:
        """+1 on the positive flank, -1 on the negative one, 0 in the gap (exact test)."""
        s = np.asarray(twist, float)
        h = self.half_gap
        return np.where(s > h, 1, np.where(s < -h, -1, 0))

    def torque(self, twist, twist_rate):
        """Contact torque T, N m."""
        s, v = np.broadcast_arrays(np.asarray(twist, float), np.asarray(twist_rate, float))
        h = self.half_gap
        return (self.contact_stiffness * (self._ramp(s - h) - self._ramp(-s - h))
                + self.contact_damping * v * (self._step(s - h) + self._step(-s - h)))

    def stiffness_at(self, twist):
        """dT/ds without the damping term, N m/rad."""
        s = np.asarray(twist, float)
        h = self.half_gap
        return self.contact_stiffness * (self._step(s - h) + self._step(-s - h))

    def stiffness(self, twist, twist_rate):
        """dT/ds, N m/rad (the damping term's derivative through the smoothed step
        included)."""
        s, v = np.broadcast_arrays(np.asarray(twist, float), np.asarray(twist_rate, float))
        h = self.half_gap
        out = self.stiffness_at(s)
        e = self.smoothing
        if e > 0 and self.contact_damping:
            d = lambda u: _sigmoid(u / e) * (1 - _sigmoid(u / e)) / e  # noqa: E731
            out = out + self.contact_damping * v * (d(s - h) - d(-s - h))
        return out

    def damping(self, twist, twist_rate):
        """dT/ds', N m s/rad."""
        s = np.asarray(twist, float) + 0.0 * np.asarray(twist_rate, float)
        h = self.half_gap
        return self.contact_damping * (self._step(s - h) + self._step(-s - h))

    def potential(self, twist) -> np.ndarray:
        """Elastic energy in the contact, J (exact form)."""
        s = np.asarray(twist, float)
        h = self.half_gap
        pen = np.maximum(s - h, 0) ** 2 + np.maximum(-s - h, 0) ** 2
        return 0.5 * self.contact_stiffness * pen

    @property
    def reference_stiffness(self) -> float:
        """The contact stiffness, N m/rad: linear analyses assume a closed mesh."""
        return self.contact_stiffness
