"""One cylinder's geometry and masses (validated), with its volume against crank angle.

    A_p = pi B^2 / 4,  V_d = A_p S,  V_c = V_d / (CR - 1),  V(theta) = V_c + A_p x(theta)

B bore, S stroke = 2 r, CR compression ratio, x the piston travel from TDC
(:mod:`.kinematics`). SI units: m, m^2, m^3, kg, Pa.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import ExcitationError
from .kinematics import piston_displacement, piston_velocity_factor

__all__ = ["CylinderGeometry", "positive"]


def positive(value, field: str, unit: str, allow_zero: bool = False) -> float:
    """``value`` as a finite float > 0 (>= 0 with ``allow_zero``), else ExcitationError."""
    try:
        if isinstance(value, bool | str | bytes):
            raise TypeError
        v = float(value)
    except (TypeError, ValueError):
        raise ExcitationError(f"must be a number ({unit})", field=field, value=value) from None
    ok = math.isfinite(v) and (v >= 0 if allow_zero else v > 0)
    if not ok:
        raise ExcitationError(f"must be a finite number {'>=' if allow_zero else '>'} 0 "
                              f"({unit})", field=field, value=value)
    return v


@dataclass(frozen=True)
class CylinderGeometry:
    """Bore, stroke, con-rod, compression ratio and the masses of one cylinder.

    Attributes
    ----------
    bore_m, stroke_m, conrod_m : float
        Bore B, stroke S = 2 r and con-rod length l (centre to centre), m; l > r.
    compression_ratio : float
        CR = (V_d + V_c) / V_c, > 1.
    reciprocating_mass_kg : float
        Piston group plus the con-rod's small-end share, kg (> 0).
    rotating_mass_kg : float
        Crank-pin, big-end share and counterweight mass reduced to the crank radius, kg
        (>= 0); a constant inertia m_rot r^2 that makes no torque at constant speed.
    crankcase_pressure_pa : float
        Pressure under the piston, Pa (>= 0).
    """

    bore_m: float
    stroke_m: float
    conrod_m: float
    compression_ratio: float
    reciprocating_mass_kg: float
    rotating_mass_kg: float = 0.0
    crankcase_pressure_pa: float = 1.0e5

    def __post_init__(self):
        for name, unit in (("bore_m", "m"), ("stroke_m", "m"), ("conrod_m", "m"),
                           ("reciprocating_mass_kg", "kg")):
            object.__setattr__(self, name, positive(getattr(self, name), name, unit))
        for name, unit in (("rotating_mass_kg", "kg"), ("crankcase_pressure_pa", "Pa")):
            object.__setattr__(self, name, positive(getattr(self, name), name, unit, True))
        cr = positive(self.compression_ratio, "compression_ratio", "-")
        if cr <= 1.0:
            raise ExcitationError("must be > 1", field="compression_ratio", value=cr)
        object.__setattr__(self, "compression_ratio", cr)
        if self.conrod_m <= self.crank_radius_m:
            raise ExcitationError(f"con-rod must be longer than the crank radius "
                                  f"{self.crank_radius_m:g} m", field="conrod_m",
                                  value=self.conrod_m)

    @property
    def crank_radius_m(self) -> float:
        """r = S / 2, m."""
        return 0.5 * self.stroke_m

    @property
    def rod_ratio(self) -> float:
        """lambda = r / l (-)."""
        return self.crank_radius_m / self.conrod_m

    @property
    def piston_area_m2(self) -> float:
        """A_p = pi B^2 / 4, m^2."""
        return math.pi * self.bore_m ** 2 / 4.0

    @property
    def displacement_m3(self) -> float:
        """Swept volume V_d = A_p S of one cylinder, m^3."""
        return self.piston_area_m2 * self.stroke_m

    @property
    def clearance_volume_m3(self) -> float:
        """V_c = V_d / (CR - 1), m^3."""
        return self.displacement_m3 / (self.compression_ratio - 1.0)

    def volume(self, theta):
        """Cylinder volume V(theta), m^3; theta in rad from TDC."""
        return self.clearance_volume_m3 + self.piston_area_m2 * piston_displacement(
            theta, self.crank_radius_m, self.conrod_m)

    def volume_derivative(self, theta):
        """dV/dtheta = A_p x'(theta), m^3/rad."""
        return self.piston_area_m2 * piston_velocity_factor(theta, self.crank_radius_m,
                                                            self.conrod_m)

    def mean_reciprocating_inertia(self) -> float:
        """Cycle mean of J(theta) = m x'^2, kg m^2 (exact, by quadrature)."""
        x, w = np.polynomial.legendre.leggauss(64)
        th = np.pi * (x + 1.0)
        xp = piston_velocity_factor(th, self.crank_radius_m, self.conrod_m)
        return float(self.reciprocating_mass_kg * np.sum(w * xp ** 2) / 2.0)
