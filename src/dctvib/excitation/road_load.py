"""Vehicle road load, paper Eq. 13.

    T_V = (C_R m_V g cos(phi) + m_V g sin(phi) + 0.5 C_D rho A_V (t6' r_T)^2) r_T

``t6'`` is the wheel speed (rad/s), ``t6' r_T`` the vehicle speed (m/s), phi the
incline (rad). T_V is in N m at the wheel and acts against the vehicle (Eqs. 6, 12).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ExcitationError, ParameterError

__all__ = ["RoadLoad"]


@dataclass(frozen=True)
class RoadLoad:
    """Rolling resistance, grade and aerodynamic drag at the wheel (Eq. 13).

    Parameters
    ----------
    mV : float
        Vehicle mass, kg.
    rT : float
        Tyre radius, m.
    CR, CD : float
        Rolling resistance and drag coefficients, dimensionless.
    AV : float
        Frontal area, m^2.
    rho : float
        Air density, kg/m^3.
    g : float
        Gravitational acceleration, m/s^2.
    phi : float
        Road incline, rad, in (-pi/2, pi/2).
    """

    mV: float
    rT: float
    CR: float
    CD: float
    AV: float
    rho: float = 1.2
    g: float = 9.81
    phi: float = 0.0

    def __post_init__(self):
        for name in ("mV", "rT", "g"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ParameterError("must be > 0", field=name, value=v)
        for name in ("CR", "CD", "AV", "rho"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ParameterError("must be >= 0", field=name, value=v)
        check_incline(self.phi)

    @classmethod
    def from_parameters(cls, params, phi: float | None = None) -> RoadLoad:
        """Build from resolved :class:`~dctvib.parameters.Parameters` (vehicle symbols)."""
        names = ("mV", "rT", "CR", "CD", "AV", "rho", "g", "phi")
        vals = {n: float(params[n]) for n in names}
        if phi is not None:
            vals["phi"] = phi
        return cls(**vals)

    @property
    def drag_coefficient(self) -> float:
        """a in T_V = T0 + a w^2: 0.5 C_D rho A_V r_T^3, N m s^2/rad^2."""
        return 0.5 * self.CD * self.rho * self.AV * self.rT**3

    def static_torque(self, phi: float | None = None) -> float:
        """Speed-independent part (C_R m g cos phi + m g sin phi) r_T, N m."""
        p = self.phi if phi is None else check_incline(phi)
        return (self.CR * self.mV * self.g * math.cos(p) + self.mV * self.g * math.sin(p)) * self.rT

    def torque(self, wheel_speed, phi: float | None = None):
        """T_V (N m) at wheel speed ``wheel_speed`` (rad/s), Eq. 13.

        The drag term is written ``a w |w|`` so that it always opposes motion.
        """
        w = np.asarray(wheel_speed, dtype=float)
        out = self.static_torque(phi) + self.drag_coefficient * w * np.abs(w)
        return float(out) if out.ndim == 0 else out

    def dtorque_dspeed(self, wheel_speed):
        """d T_V / d w (N m s/rad), for Jacobians."""
        w = np.asarray(wheel_speed, dtype=float)
        out = 2.0 * self.drag_coefficient * np.abs(w)
        return float(out) if out.ndim == 0 else out

    def balance_speed(self, wheel_torque: float, phi: float | None = None) -> float:
        """Wheel speed (rad/s) at which T_V equals ``wheel_torque`` (N m).

        Raises
        ------
        ExcitationError
            If the drive torque cannot overcome the static part of the load.
        """
        excess = wheel_torque - self.static_torque(phi)
        if excess <= 0 or self.drag_coefficient == 0:
            raise ExcitationError("drive torque at the wheel does not exceed the static road "
                                  f"load {self.static_torque(phi):.1f} N m (or no drag)",
                                  field="wheel_torque", value=wheel_torque)
        return math.sqrt(excess / self.drag_coefficient)

    def balance_incline(self, wheel_torque: float, wheel_speed: float) -> float:
        """Incline phi (rad) at which T_V at ``wheel_speed`` (rad/s) equals ``wheel_torque``.

        Solves C_R cos(phi) + sin(phi) = s for the root in (-pi/2, pi/2).
        """
        s = (wheel_torque / self.rT - self.drag_coefficient * wheel_speed**2 / self.rT) / (
            self.mV * self.g)
        r = math.hypot(1.0, self.CR)
        if abs(s) > r:
            raise ExcitationError("no incline balances this torque", field="wheel_torque",
                                  value=wheel_torque)
        # CR cos p + sin p = r sin(p + a), a = atan2(CR, 1)
        phi = math.asin(s / r) - math.atan2(self.CR, 1.0)
        return check_incline(phi)


def check_incline(phi: float) -> float:
    """Return phi (rad) if it lies in (-pi/2, pi/2), else raise ExcitationError."""
    if not (math.isfinite(phi) and -math.pi / 2 < phi < math.pi / 2):
        raise ExcitationError("incline must lie in (-pi/2, pi/2) rad", field="incline",
                              value=phi)
    return float(phi)
