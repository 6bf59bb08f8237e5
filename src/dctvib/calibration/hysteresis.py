"""Alternative readings of the paper's garbled Eq. 21 (damper hysteresis), as coupling laws.

Eq. 21 lost its operators in the source; :class:`dctvib.model.laws.Hysteresis` is dctvib's
default reading (level set by the sign of the twist: H1/2 for ``x > phi1``, H2/2 for
``x < -phi2``). Two further readings, each following the coupling-law protocol, with
``v = twist_rate`` (rad/s), ``x = -twist`` (rad) and ``s = tanh(v / v_e)``:

``drive-coast`` (asymmetric friction depending on the relative velocity only)::

    T_H = s [H1 (1 + s) + H2 (1 - s)] / 4

  ``+H1/2`` while the damper winds up (v > 0, drive), ``-H2/2`` while it unwinds
  (v < 0, coast): the loop height, the torque jump on a velocity reversal, is
  ``(H1 + H2) / 2``.

``stage`` (stage-dependent hysteresis, as in multistage clutch-damper models)::

    T_H = s [H1 / 2 + (H2 - H1) / 2 * sigma(x)],
    sigma(x) = (1 + tanh((x^2 - phi^2) / (2 phi x_e))) / 2

  level ``H1/2`` inside the stage angles ``|x| < phi``, ``H2/2`` outside: loop height
  ``H1`` inside, ``H2`` outside.

In every reading ``T_H v = s v L >= 0`` with a level ``L >= 0``: the law only dissipates;
the energy per cycle, ``oint T_H d(twist)``, is >= 0 for any motion.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError

__all__ = ["DriveCoastHysteresis", "StageHysteresis", "READINGS", "hysteresis_reading"]

READINGS = ("sign", "drive-coast", "stage")
#: Assumed stage angle of the ``stage`` reading, rad (about the damper's twist amplitude
#: at the paper's operating point, so that the oscillation runs through both levels).
STAGE_ANGLE_RAD = 0.02


def _check(name, v, positive=False):
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or (
            v <= 0 if positive else v < 0):
        raise ParameterError(f"must be {'> 0' if positive else '>= 0'} and finite",
                             field=name, value=v)
    return float(v)


@dataclass(frozen=True)
class DriveCoastHysteresis:
    """Drive/coast friction: ``+H1/2`` for v > 0, ``-H2/2`` for v < 0 (N m), smoothed by
    ``tanh(v / v_e)``; loop height ``(H1 + H2) / 2``."""

    H1: float
    H2: float
    velocity_smoothing: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "H1", _check("H1", self.H1))
        object.__setattr__(self, "H2", _check("H2", self.H2))
        object.__setattr__(self, "velocity_smoothing",
                           _check("velocity_smoothing", self.velocity_smoothing, True))

    def torque(self, twist, twist_rate):
        """T_H, N m."""
        x, v = np.broadcast_arrays(np.asarray(twist, float), np.asarray(twist_rate, float))
        s = np.tanh(v / self.velocity_smoothing)
        return s * (self.H1 * (1 + s) + self.H2 * (1 - s)) / 4.0

    def stiffness(self, twist, twist_rate):
        """d T_H / d twist = 0, N m/rad."""
        x, v = np.broadcast_arrays(np.asarray(twist, float), np.asarray(twist_rate, float))
        return np.zeros_like(x)

    def damping(self, twist, twist_rate):
        """d T_H / d twist_rate, N m s/rad."""
        x, v = np.broadcast_arrays(np.asarray(twist, float), np.asarray(twist_rate, float))
        s = np.tanh(v / self.velocity_smoothing)
        ds = (1 - s**2) / self.velocity_smoothing
        return ds * (self.H1 * (1 + 2 * s) + self.H2 * (1 - 2 * s)) / 4.0


@dataclass(frozen=True)
class StageHysteresis:
    """Level ``H1/2`` inside the stage angles ``|x| < phi``, ``H2/2`` outside (N m)."""

    H1: float
    H2: float
    stage_angle: float = STAGE_ANGLE_RAD
    velocity_smoothing: float = 1.0
    displacement_smoothing: float = 2e-3

    def __post_init__(self):
        for name in ("H1", "H2"):
            object.__setattr__(self, name, _check(name, getattr(self, name)))
        for name in ("stage_angle", "velocity_smoothing", "displacement_smoothing"):
            object.__setattr__(self, name, _check(name, getattr(self, name), True))

    def _sigma(self, x):
        p, e = self.stage_angle, self.displacement_smoothing
        return 0.5 * (1 + np.tanh((x**2 - p**2) / (2 * p * e)))

    def _dsigma(self, x):
        p, e = self.stage_angle, self.displacement_smoothing
        t = np.tanh((x**2 - p**2) / (2 * p * e))
        return 0.5 * (1 - t**2) * x / (p * e)

    def level(self, twist):
        """Friction level L (N m): the torque magnitude deep in the sliding regime."""
        x = -np.asarray(twist, float)
        return self.H1 / 2 + (self.H2 - self.H1) / 2 * self._sigma(x)

    def torque(self, twist, twist_rate):
        """T_H, N m."""
        x, v = np.broadcast_arrays(np.asarray(twist, float), np.asarray(twist_rate, float))
        return np.tanh(v / self.velocity_smoothing) * self.level(x)

    def stiffness(self, twist, twist_rate):
        """d T_H / d twist, N m/rad."""
        x, v = np.broadcast_arrays(np.asarray(twist, float), np.asarray(twist_rate, float))
        return -np.tanh(v / self.velocity_smoothing) * (self.H2 - self.H1) / 2 * self._dsigma(-x)

    def damping(self, twist, twist_rate):
        """d T_H / d twist_rate, N m s/rad."""
        x, v = np.broadcast_arrays(np.asarray(twist, float), np.asarray(twist_rate, float))
        s = np.tanh(v / self.velocity_smoothing)
        return (1 - s**2) / self.velocity_smoothing * self.level(x)


def hysteresis_reading(reading: str, H1: float, H2: float):
    """The hysteresis law of ``reading`` (``sign``: dctvib's default Hysteresis)."""
    from ..model.laws import Hysteresis

    if reading == "sign":
        return Hysteresis(H1, H2)
    if reading == "drive-coast":
        return DriveCoastHysteresis(H1, H2)
    if reading == "stage":
        return StageHysteresis(H1, H2)
    raise ParameterError(f"reading must be one of {', '.join(READINGS)}", field="reading",
                         value=reading)
