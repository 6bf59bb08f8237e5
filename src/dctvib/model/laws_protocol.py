"""The protocol every nonlinear coupling law follows (torsional dampers, paper Eqs. 20-21).

A coupling whose ``law`` is not None contributes, in time-domain and harmonic-balance
analyses, the torque ``law.torque(twist, twist_rate)`` (N m) in place of its linear spring
``k * twist``; its linear viscous damping ``c * twist_rate`` stays. ``twist = D[c] @ q`` (rad)
and ``twist_rate = D[c] @ q'`` (rad/s) are the coupling's relative angle and its rate; the
generalized force on the degrees of freedom is ``-D[c] * torque``. All methods take and
return numpy arrays of any (equal, broadcastable) shape, element by element.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

__all__ = ["CouplingLaw"]


@runtime_checkable
class CouplingLaw(Protocol):
    """A nonlinear torque-twist (and twist-rate) law of one coupling.

    Methods
    -------
    torque(twist, twist_rate)
        Torque transmitted by the law, N m (replaces ``k * twist``).
    stiffness(twist, twist_rate)
        d torque / d twist, N m/rad (for Jacobians and linearisation).
    damping(twist, twist_rate)
        d torque / d twist_rate, N m s/rad.
    """

    def torque(self, twist: np.ndarray, twist_rate: np.ndarray) -> np.ndarray:
        """Torque (N m) at twist (rad) and twist rate (rad/s), vectorised."""
        ...

    def stiffness(self, twist: np.ndarray, twist_rate: np.ndarray) -> np.ndarray:
        """d torque / d twist (N m/rad), vectorised."""
        ...

    def damping(self, twist: np.ndarray, twist_rate: np.ndarray) -> np.ndarray:
        """d torque / d twist_rate (N m s/rad), vectorised."""
        ...
