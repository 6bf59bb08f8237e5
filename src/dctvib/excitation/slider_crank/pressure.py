"""Cylinder pressure against crank angle: single-zone Wiebe cycle or a measured trace.

Both models are affine in one load variable u, ``p(theta) = P0(theta) + u P1(theta)``
(Pa), so that the load that gives a wanted mean torque is found exactly and spectra
over many loads are one multiply-add.

Single zone, closed from intake BDC (theta = -pi) to exhaust BDC (+pi), constant
gamma, heat loss lumped into the released heat Q (J per cylinder and cycle)::

    dp/dtheta = (gamma - 1)/V dQ/dtheta - gamma p/V dV/dtheta

has the exact solution (multiply by V^gamma)::

    p V^gamma = p_in V(-pi)^gamma + (gamma - 1) Q integral_{-pi}^{theta} V^(gamma-1) dx_b

with the Wiebe burnt fraction x_b = 1 - exp(-a ((theta - theta_s)/dtheta)^(m+1))
(Heywood's form; a = 5, m = 2 is Ferguson & Kirkpatrick's exp(-a z^n) with n = 3).
Intake stroke (-2 pi, -pi) at p_in, exhaust stroke (pi, 2 pi) at p_ex.

Load control: ``intake`` (throttled spark ignition: u = p_in, Pa, the heat scales with
the trapped charge, Q = q* p_in V_d) or ``fuel`` (diesel: u = Q, J, p_in fixed).

A measured trace p_m(theta) (CSV, linearly interpolated, period 4 pi) is used as
``p = p_mot + u (p_m - p_mot)`` with the motored pressure p_mot equal to p_m on the
open strokes and p_m(-pi) (V(-pi)/V)^gamma on the closed part; u = 1 is the trace.

Per cylinder, ``scale`` multiplies the combustion part (0: misfire, the cylinder is
motored) and ``shift`` (rad) delays it (Wiebe: start of combustion; trace: the
increment p_m - p_mot).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path

import numpy as np

from ...errors import ExcitationError
from .geometry import CylinderGeometry, positive
from .quadrature import cumulative_integral

__all__ = ["LoadControl", "WiebeCombustion", "SingleZonePressure", "TracePressure",
           "MIN_PEAK_PRESSURE_PA", "MAX_PEAK_PRESSURE_PA", "wrap_cycle"]


def wrap_cycle(theta):
    """Crank angle wrapped into one cycle [-2 pi, 2 pi), rad."""
    return np.mod(np.asarray(theta, dtype=float) + 2 * np.pi, 4 * np.pi) - 2 * np.pi


class LoadControl(StrEnum):
    """How the load variable u sets the torque."""

    INTAKE = "intake"   # u = intake pressure p_in, Pa (throttled SI, Q = q* p_in V_d)
    FUEL = "fuel"       # u = heat released per cylinder and cycle Q, J (diesel)
    TRACE = "trace"     # u = scale of a measured trace's combustion part (1 = as measured)


@dataclass(frozen=True)
class WiebeCombustion:
    """Wiebe heat release: start theta_s (rad from firing TDC), duration dtheta (rad),
    efficiency parameter a and form factor m (x_b = 1 - exp(-a z^(m+1)))."""

    start_rad: float
    duration_rad: float
    efficiency: float = 5.0
    form_factor: float = 2.0

    def __post_init__(self):
        try:
            s = float(self.start_rad)
        except (TypeError, ValueError):
            s = math.nan
        if not (math.isfinite(s) and -np.pi < s < np.pi):
            raise ExcitationError("must be inside the closed part (-pi, pi) rad",
                                  field="combustion_start_rad", value=self.start_rad)
        object.__setattr__(self, "start_rad", s)
        object.__setattr__(self, "duration_rad",
                           positive(self.duration_rad, "combustion_duration_rad", "rad"))
        object.__setattr__(self, "efficiency",
                           positive(self.efficiency, "wiebe_efficiency", "-"))
        object.__setattr__(self, "form_factor",
                           positive(self.form_factor, "wiebe_form_factor", "-", True))

    def burnt_fraction(self, theta, shift: float = 0.0):
        """x_b(theta) (-)."""
        z = np.clip((np.asarray(theta, float) - self.start_rad - shift) / self.duration_rad,
                    0.0, None)
        return 1.0 - np.exp(-self.efficiency * z ** (self.form_factor + 1.0))

    def burn_rate(self, theta, shift: float = 0.0):
        """dx_b/dtheta, 1/rad."""
        z = np.clip((np.asarray(theta, float) - self.start_rad - shift) / self.duration_rad,
                    0.0, None)
        a, m = self.efficiency, self.form_factor
        return a * (m + 1.0) / self.duration_rad * z ** m * np.exp(-a * z ** (m + 1.0))


@dataclass(frozen=True)
class SingleZonePressure:
    """Single-zone closed cycle with Wiebe heat release (module docstring).

    Attributes
    ----------
    combustion : WiebeCombustion
    gamma : float
        Ratio of specific heats, > 1.
    load_control : LoadControl
        ``intake`` or ``fuel``.
    exhaust_pressure_pa : float
        p_ex, Pa.
    intake_pressure_pa : float
        p_in, Pa (used with ``fuel`` control; with ``intake`` it is the load variable).
    heat_per_charge : float
        q* = Q / (p_in V_d) (-), with ``intake`` control.
    max_load : float or None
        Largest u (Pa or J): the full load.
    """

    combustion: WiebeCombustion
    gamma: float
    load_control: LoadControl
    exhaust_pressure_pa: float
    intake_pressure_pa: float = 1.0e5
    heat_per_charge: float = 0.0
    max_load: float | None = None

    def __post_init__(self):
        g = positive(self.gamma, "gamma", "-")
        if g <= 1.0:
            raise ExcitationError("must be > 1", field="gamma", value=g)
        object.__setattr__(self, "gamma", g)
        try:
            lc = LoadControl(self.load_control)
        except ValueError:
            raise ExcitationError("must be 'intake' or 'fuel'", field="load_control",
                                  value=self.load_control) from None
        if lc is LoadControl.TRACE:
            raise ExcitationError("must be 'intake' or 'fuel'", field="load_control",
                                  value=self.load_control)
        object.__setattr__(self, "load_control", lc)
        object.__setattr__(self, "exhaust_pressure_pa",
                           positive(self.exhaust_pressure_pa, "exhaust_pressure_pa", "Pa"))
        object.__setattr__(self, "intake_pressure_pa",
                           positive(self.intake_pressure_pa, "intake_pressure_pa", "Pa"))
        if lc is LoadControl.INTAKE:
            object.__setattr__(self, "heat_per_charge",
                               positive(self.heat_per_charge, "heat_per_charge", "-"))
        if self.max_load is not None:
            object.__setattr__(self, "max_load", positive(self.max_load, "max_load",
                                                          "Pa or J"))

    @property
    def load_unit(self) -> str:
        """Unit of u."""
        return "Pa" if self.load_control is LoadControl.INTAKE else "J"

    @property
    def load_name(self) -> str:
        """What u is."""
        return ("intake_pressure_pa" if self.load_control is LoadControl.INTAKE
                else "heat_release_j")

    def breaks(self, shift: float = 0.0) -> list[float]:
        """Crank angles (rad) where the pressure is not smooth."""
        return [-np.pi, np.pi, self.combustion.start_rad + shift]

    def _check_shift(self, shift):
        s = self.combustion.start_rad + shift
        if not -np.pi < s < np.pi:
            raise ExcitationError("moves the start of combustion out of the closed part "
                                  "(-pi, pi) rad", field="cylinder_shift_rad", value=shift)

    def basis(self, geom: CylinderGeometry, theta, scale: float = 1.0, shift: float = 0.0):
        """(P0, P1), Pa per unit u, at crank angles ``theta`` in [-2 pi, 2 pi)."""
        self._check_shift(shift)
        theta = np.asarray(theta, dtype=float)
        g = self.gamma
        closed = (theta >= -np.pi) & (theta < np.pi)
        intake = theta < -np.pi
        exhaust = theta >= np.pi
        tc = np.where(closed, theta, 0.0)
        V = geom.volume(tc)
        vbdc = geom.volume(np.pi)
        compression = (vbdc / V) ** g
        start = self.combustion.start_rad + shift
        edges = np.append(np.arange(start, np.pi, np.radians(4.0)), np.pi)

        def integrand(t):
            return geom.volume(t) ** (g - 1.0) * self.combustion.burn_rate(t, shift)

        F = cumulative_integral(integrand, start, tc, edges) if scale != 0.0 else 0.0 * tc
        heat_shape = np.where(closed, (g - 1.0) * scale * F / V ** g, 0.0)
        P0 = np.where(exhaust, self.exhaust_pressure_pa, 0.0)
        if self.load_control is LoadControl.INTAKE:
            q = self.heat_per_charge * geom.displacement_m3
            P1 = np.where(intake, 1.0, 0.0) + np.where(closed, compression, 0.0) + q * heat_shape
        else:
            pin = self.intake_pressure_pa
            P0 = P0 + pin * (np.where(intake, 1.0, 0.0) + np.where(closed, compression, 0.0))
            P1 = heat_shape
        return P0, P1


#: Plausible peak of a measured firing cylinder pressure, Pa (ASSUMED range): 5 bar is
#: below the compression alone of a throttled gasoline engine at idle (p_in 0.3 bar x
#: CR 10^1.3 = 6 bar); 300 bar is twice the 141-152 bar measured on the MWM diesel behind
#: ``diesel-inline6`` (Aalto-Arotor/openTorsion, after Mendes et al., Proc. IMechE K 2008)
#: and above the 200-250 bar of current heavy-duty diesels (engineering judgement). The
#: shipped engines peak at 30-152 bar. A trace in bar, kPa or MPa under a ``pressure_pa``
#: header peaks below 5 bar.
MIN_PEAK_PRESSURE_PA = 5e5
MAX_PEAK_PRESSURE_PA = 3e7


@dataclass(frozen=True)
class TracePressure:
    """A measured pressure against crank angle from the firing TDC (module docstring).

    Attributes
    ----------
    angles_rad : ndarray
        Strictly increasing crank angles within one cycle, rad.
    pressures_pa : ndarray
        Pressure at those angles, Pa (>= 0).
    gamma : float
        Polytropic exponent of the motored curve (misfire and load scaling), > 1.
    source : str
        Where the trace came from.
    max_gap_rad : float
        Largest spacing accepted between successive points (also across the cycle end).
    """

    angles_rad: np.ndarray
    pressures_pa: np.ndarray
    gamma: float = 1.3
    source: str = ""
    max_gap_rad: float = np.radians(5.0)

    load_control = LoadControl.TRACE
    load_unit = "-"
    load_name = "trace_scale"
    max_load = None

    def __post_init__(self):
        a = np.asarray(self.angles_rad, dtype=float).reshape(-1)
        p = np.asarray(self.pressures_pa, dtype=float).reshape(-1)
        if a.size != p.size or a.size < 2:
            raise ExcitationError("a pressure trace needs one pressure per crank angle and "
                                  "at least 16 points", field="pressure_trace",
                                  value=int(a.size))
        if not np.all(np.isfinite(a)):
            raise ExcitationError("crank angles must be finite", field="crank_angle_deg",
                                  value=float(a[~np.isfinite(a)][0]))
        d = np.diff(a)
        if np.any(d <= 0):
            k = int(np.argmax(d <= 0)) + 1
            raise ExcitationError(f"crank angles must increase strictly (row {k + 1})",
                                  field="crank_angle_deg", value=float(np.degrees(a[k])))
        if a.size < 16:
            raise ExcitationError("a pressure trace needs at least 16 points",
                                  field="pressure_trace", value=int(a.size))
        span = a[-1] - a[0]
        if span >= 4 * np.pi:
            raise ExcitationError("the trace must cover one cycle (< 720 deg)",
                                  field="crank_angle_deg", value=float(np.degrees(span)))
        gaps = np.append(d, 4 * np.pi - span)
        if gaps.max() > self.max_gap_rad * (1 + 1e-9):
            k = int(np.argmax(gaps))
            raise ExcitationError(f"gap of {np.degrees(gaps[k]):.6g} deg after this angle "
                                  f"(at most {np.degrees(self.max_gap_rad):g} deg; the "
                                  f"trace must cover the whole 720 deg cycle)",
                                  field="crank_angle_deg", value=float(np.degrees(a[k])))
        bad = ~np.isfinite(p) | (p < 0)
        if bad.any():
            k = int(np.argmax(bad))
            raise ExcitationError(f"pressure must be finite and >= 0 Pa (row {k + 1})",
                                  field="pressure_pa", value=float(p[k]))
        peak = float(p.max())
        if not MIN_PEAK_PRESSURE_PA <= peak <= MAX_PEAK_PRESSURE_PA:
            raise ExcitationError(
                f"peak cylinder pressure {peak / 1e5:.4g} bar is outside the "
                f"{MIN_PEAK_PRESSURE_PA / 1e5:g}-{MAX_PEAK_PRESSURE_PA / 1e5:g} bar of a "
                "firing engine: is the trace in Pa (not bar, kPa or MPa)?",
                field="pressure_pa", value=peak)
        g = positive(self.gamma, "gamma", "-")
        if g <= 1.0:
            raise ExcitationError("must be > 1", field="gamma", value=g)
        w = wrap_cycle(a)
        order = np.argsort(w, kind="stable")
        object.__setattr__(self, "angles_rad", w[order])
        object.__setattr__(self, "pressures_pa", p[order])
        object.__setattr__(self, "gamma", g)

    @classmethod
    def from_csv(cls, path: str | Path, gamma: float = 1.3) -> TracePressure:
        """Read columns ``crank_angle_deg`` (from the firing TDC) and ``pressure_pa``."""
        import io

        from ...files import read_text_limited

        label = str(path)
        try:  # a regular file of limited size (never a FIFO or a device)
            text = read_text_limited(path, "pressure_trace")
            with io.StringIO(text, newline="") as fh:
                rows = list(csv.DictReader(fh))
        except FileNotFoundError:
            raise ExcitationError("no such pressure file", field="pressure_trace",
                                  value=label) from None
        except (OSError, UnicodeDecodeError, csv.Error) as exc:
            raise ExcitationError(f"cannot read pressure file: {exc}", field="pressure_trace",
                                  value=label) from None
        if not rows or not {"crank_angle_deg", "pressure_pa"} <= set(rows[0]):
            raise ExcitationError("needs a header with columns crank_angle_deg and "
                                  "pressure_pa", field="pressure_trace", value=label)
        vals = {}
        for col in ("crank_angle_deg", "pressure_pa"):
            out = []
            for k, row in enumerate(rows):
                try:
                    out.append(float(row[col]))
                except (TypeError, ValueError):
                    raise ExcitationError(f"not a number (row {k + 2} of {label})",
                                          field=col, value=row[col]) from None
            vals[col] = np.array(out)
        return cls(np.radians(vals["crank_angle_deg"]), vals["pressure_pa"], gamma,
                   f"pressure trace {label}")

    def measured(self, theta):
        """The interpolated trace p_m(theta), Pa (linear, periodic over 4 pi)."""
        return np.interp(wrap_cycle(theta), self.angles_rad, self.pressures_pa,
                         period=4 * np.pi)

    def motored(self, geom: CylinderGeometry, theta):
        """p_mot(theta), Pa: the trace on the open strokes, polytropic on the closed part."""
        theta = wrap_cycle(theta)
        closed = (theta >= -np.pi) & (theta < np.pi)
        p0 = self.measured(-np.pi)
        poly = p0 * (geom.volume(-np.pi) / geom.volume(np.where(closed, theta, 0.0))) ** \
            self.gamma
        return np.where(closed, poly, self.measured(theta))

    def breaks(self, shift: float = 0.0) -> list[float]:
        """Crank angles (rad) where the pressure is not smooth: every point and +-pi."""
        return list(wrap_cycle(self.angles_rad + shift)) + [-np.pi, np.pi,
                                                            float(wrap_cycle(-np.pi + shift)),
                                                            float(wrap_cycle(np.pi + shift))]

    def basis(self, geom: CylinderGeometry, theta, scale: float = 1.0, shift: float = 0.0):
        """(P0, P1), Pa, at crank angles ``theta``: p_mot and the shifted, scaled
        combustion part."""
        theta = np.asarray(theta, dtype=float)
        ts = wrap_cycle(theta - shift)
        return (self.motored(geom, theta),
                scale * (self.measured(ts) - self.motored(geom, ts)))
