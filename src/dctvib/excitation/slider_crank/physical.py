"""A multi-cylinder slider-crank engine: gas and reciprocating-inertia torque, orders.

Cylinder j at its own crank angle theta_j = theta - phi_j (rad from its firing TDC)::

    T_gas,j = (p_j(theta_j) - p_cc) A_p x'(theta_j)                             [N m]
    T_in,j  = -J(theta_j) theta'' - (1/2) J'(theta_j) theta'^2,  J = m_rec x'^2
            = -m_rec omega^2 x'(theta_j) x''(theta_j)     at constant speed omega

T = sum_j (T_gas,j + T_in,j). The pressure is affine in the load variable u
(:mod:`.pressure`), so ``C_q = G0_q + u G1_q + omega^2 H_q`` with G0, G1, H computed
once per engine; the load u that gives the wanted mean torque C_0 = T_E0 follows
from the zero order, and a grid of speeds and loads costs one multiply-add.
The mean torque is the indicated torque, N IMEP V_d / (4 pi) (no friction).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ...errors import ExcitationError
from ..engine import check_speed, check_torque
from .firing import Firing
from .geometry import CylinderGeometry
from .kinematics import inertia_torque
from .pressure import SingleZonePressure, TracePressure, wrap_cycle
from .quadrature import cycle_quadrature
from .spectrum import CrankTorque, OrderSpectrum, SpectrumBatch

__all__ = ["PhysicalEngine", "MAX_ORDER"]

#: Highest order (per revolution) the order coefficients are computed to.
MAX_ORDER = 48.0


@dataclass(frozen=True)
class PhysicalEngine:
    """A slider-crank engine of N identical cylinders.

    Attributes
    ----------
    name : str
    geometry : CylinderGeometry
    pressure : SingleZonePressure or TracePressure
    firing : Firing
    cylinder_scale : tuple of float
        Per cylinder, the factor on its combustion part (1 nominal, 0 misfire); >= 0.
    cylinder_shift_rad : tuple of float
        Per cylinder, the delay of its combustion, rad.
    description : str
    provenance : dict
        Source of every parameter (from the preset file).
    """

    name: str
    geometry: CylinderGeometry
    pressure: SingleZonePressure | TracePressure
    firing: Firing
    cylinder_scale: tuple[float, ...] | None = None
    cylinder_shift_rad: tuple[float, ...] | None = None
    description: str = ""
    provenance: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self):
        n = self.firing.n_cylinders
        for name, default, lo in (("cylinder_scale", 1.0, 0.0),
                                  ("cylinder_shift_rad", 0.0, -math.inf)):
            vals = getattr(self, name)
            vals = (default,) * n if vals is None else vals
            try:
                vals = tuple(float(v) for v in vals)
            except (TypeError, ValueError):
                raise ExcitationError("must be a list of numbers", field=name,
                                      value=vals) from None
            if len(vals) != n or not all(math.isfinite(v) and v >= lo for v in vals):
                raise ExcitationError(f"needs {n} finite values"
                                      + (" >= 0" if lo == 0.0 else ""), field=name,
                                      value=list(vals))
            object.__setattr__(self, name, vals)
        if all(s == 0.0 for s in self.cylinder_scale):
            raise ExcitationError("at least one cylinder must fire", field="misfire",
                                  value=[j + 1 for j in range(n)])
        for s in self.cylinder_shift_rad:
            self.pressure.basis(self.geometry, np.zeros(1), 1.0, s)  # validates the shift

    @property
    def n_cylinders(self) -> int:
        """N."""
        return self.firing.n_cylinders

    @property
    def displacement_m3(self) -> float:
        """Total swept volume N V_d, m^3."""
        return self.n_cylinders * self.geometry.displacement_m3

    @property
    def mean_inertia_kg_m2(self) -> float:
        """Cycle-mean crank inertia of the cylinders' masses, N (m_rot r^2 + mean m_rec
        x'^2), kg m^2: part of the engine inertia J1 (the torque model treats it as
        included there, its varying part enters as the inertia torque)."""
        g = self.geometry
        return self.n_cylinders * (g.rotating_mass_kg * g.crank_radius_m ** 2
                                   + g.mean_reciprocating_inertia())

    def with_misfire(self, *cylinders: int) -> PhysicalEngine:
        """The same engine with ``cylinders`` (1-based) not firing (motored)."""
        scale = list(self.cylinder_scale)
        for c in cylinders:
            if isinstance(c, bool) or not float(c).is_integer() or not (
                    1 <= int(c) <= self.n_cylinders):
                raise ExcitationError(f"must be a cylinder number 1..{self.n_cylinders}",
                                      field="misfire", value=c)
            scale[int(c) - 1] = 0.0
        return dataclasses.replace(self, cylinder_scale=tuple(scale))

    def with_variation(self, scale=None, shift_rad=None) -> PhysicalEngine:
        """The same engine with per-cylinder combustion ``scale`` and ``shift_rad``."""
        return dataclasses.replace(
            self, cylinder_scale=self.cylinder_scale if scale is None else tuple(scale),
            cylinder_shift_rad=(self.cylinder_shift_rad if shift_rad is None
                                else tuple(shift_rad)))

    # -- per-cylinder torques in the cylinder's own angle ------------------------------
    def _gas_basis(self, theta, j):
        g = self.geometry
        P0, P1 = self.pressure.basis(g, theta, self.cylinder_scale[j],
                                     self.cylinder_shift_rad[j])
        dv = g.volume_derivative(theta)
        return (P0 - g.crankcase_pressure_pa) * dv, P1 * dv, P0, P1

    def _inertia_unit(self, theta):
        """-m_rec x' x'' (N m per (rad/s)^2)."""
        g = self.geometry
        return inertia_torque(theta, 1.0, 0.0, g.crank_radius_m, g.conrod_m,
                              g.reciprocating_mass_kg)

    @cached_property
    def _coefficients(self):
        """G0, G1, H (complex, shape (K,)) of the whole engine for orders k/2, k = 0..2
        MAX_ORDER."""
        orders = np.arange(0, int(2 * MAX_ORDER) + 1) / 2.0
        phi = self.firing.angles_rad
        G0 = np.zeros(orders.size, complex)
        G1 = np.zeros(orders.size, complex)
        H = np.zeros(orders.size, complex)
        quad_in = cycle_quadrature()
        h_cyl = quad_in.order_coefficients(self._inertia_unit(quad_in.theta), orders)
        cache = {}
        for j in range(self.n_cylinders):
            key = (self.cylinder_scale[j], self.cylinder_shift_rad[j])
            if key not in cache:
                quad = cycle_quadrature(wrap_cycle(self.pressure.breaks(key[1])))
                t0, t1, _, _ = self._gas_basis(quad.theta, j)
                cache[key] = quad.order_coefficients(np.stack([t0, t1]), orders)
            c = cache[key]
            rot = np.exp(-1j * orders * phi[j])
            G0 += c[0] * rot
            G1 += c[1] * rot
            H += h_cyl * rot
        return orders, G0, G1, H

    def load_for_torque(self, mean_torque) -> np.ndarray:
        """The load variable u (unit in ``pressure.load_name``) that gives the mean
        torque(s) ``mean_torque`` (N m).

        Raises
        ------
        ExcitationError
            If the torque is not > 0, or needs u <= 0 or above the full load.
        """
        T0 = np.asarray(mean_torque, dtype=float)
        if not np.all(np.isfinite(T0)) or np.any(T0 <= 0):
            bad = T0.reshape(-1)[~(np.isfinite(T0.reshape(-1)) & (T0.reshape(-1) > 0))][0]
            raise ExcitationError("a slider-crank engine needs a mean torque > 0 N m (its "
                                  "orders are fractions of it)", field="mean_torque",
                                  value=float(bad))
        _, G0, G1, _ = self._coefficients
        u = (T0 - G0[0].real) / G1[0].real
        if np.any(u <= 0):
            raise ExcitationError(f"below what the engine makes at the lowest load "
                                  f"({G0[0].real:.6g} N m)", field="mean_torque",
                                  value=float(T0.reshape(-1)[np.argmax(u.reshape(-1) <= 0)]))
        umax = self.pressure.max_load
        if umax is not None and np.any(u > umax * (1 + 1e-12)):
            full = G0[0].real + umax * G1[0].real
            raise ExcitationError(f"above the engine's full-load torque {full:.6g} N m "
                                  f"({self.pressure.load_name} <= {umax:g})",
                                  field="mean_torque",
                                  value=float(T0.reshape(-1)[np.argmax(u.reshape(-1) > umax)]))
        return u

    def mean_torque_for_load(self, load) -> np.ndarray:
        """Mean torque (N m) at the load variable ``load`` (unit in
        ``pressure.load_name``): the inverse of :meth:`load_for_torque`."""
        _, G0, G1, _ = self._coefficients
        return G0[0].real + np.asarray(load, dtype=float) * G1[0].real

    def torque_for_imep(self, imep_pa) -> np.ndarray:
        """Mean torque N IMEP V_d / (4 pi), N m, for a mean indicated pressure in Pa."""
        return np.asarray(imep_pa, dtype=float) * self.displacement_m3 / (4 * np.pi)

    def full_load_torque_nm(self) -> float | None:
        """Mean torque at the full load, N m (None if the model has no full load)."""
        umax = self.pressure.max_load
        if umax is None:
            return None
        _, G0, G1, _ = self._coefficients
        return float(G0[0].real + umax * G1[0].real)

    def _default_torque(self, mean_torque):
        if mean_torque is not None:
            return check_torque(mean_torque, "mean_torque")
        if isinstance(self.pressure, TracePressure):  # the trace's own load
            _, G0, G1, _ = self._coefficients
            return float(G0[0].real + G1[0].real)
        raise ExcitationError("give the mean torque (N m) of the operating point",
                              field="mean_torque", value=None)

    def spectrum(self, speed, mean_torque=None, max_order: float = 16.0) -> OrderSpectrum:
        """Order spectrum at ``speed`` (rad/s) and ``mean_torque`` (N m; default for a
        measured trace: its own), orders 0.5 .. ``max_order`` in half-order steps."""
        w = check_speed(speed, "speed")
        T0 = self._default_torque(mean_torque)
        if not (0.5 <= float(max_order) <= MAX_ORDER):
            raise ExcitationError(f"must be in [0.5, {MAX_ORDER:g}]", field="max_order",
                                  value=max_order)
        orders, G0, G1, H = self._coefficients
        u = float(self.load_for_torque(T0))
        k = slice(1, int(round(2 * float(max_order))) + 1)
        gas = G0 + u * G1
        inert = w ** 2 * H
        return OrderSpectrum(
            engine=self.name, speed_rad_s=w, mean_torque_nm=float((gas[0] + inert[0]).real),
            orders=orders[k], coefficient_nm=(gas + inert)[k], gas_coefficient_nm=gas[k],
            inertia_coefficient_nm=inert[k], load_name=self.pressure.load_name,
            load_value=u, imep_pa=float(4 * np.pi * T0 / self.displacement_m3),
            peak_pressure_pa=self._peak_pressure(u), meta=self._meta())

    def spectra(self, speeds, mean_torques, max_order: float = 16.0) -> SpectrumBatch:
        """Order spectra over every speed (rad/s, shape (S,)) and mean torque (N m,
        shape (L,)) at once: C (S, L, Q) = G0 + u(T0) G1 + omega^2 H."""
        w = np.asarray(speeds, dtype=float).reshape(-1)
        if not np.all(np.isfinite(w)) or np.any(w < 0):
            raise ExcitationError("speeds must be finite and >= 0 rad/s", field="speed",
                                  value=w[:4].tolist())
        T0 = np.asarray(mean_torques, dtype=float).reshape(-1)
        u = self.load_for_torque(T0)
        orders, G0, G1, H = self._coefficients
        k = slice(1, int(round(2 * float(max_order))) + 1)
        C = (G0[k] + u[:, None] * G1[k])[None, :, :] + (w ** 2)[:, None, None] * H[k]
        return SpectrumBatch(self.name, w, T0, orders[k], C, u, self.pressure.load_name,
                             self.peak_pressure(u))

    def engine_model(self, speed, mean_torque=None, max_order: float = 16.0):
        """:class:`~dctvib.excitation.EngineModel` at this operating point (orders to
        ``max_order``, amplitudes as fractions of the mean torque)."""
        return self.spectrum(speed, mean_torque, max_order).engine_model()

    def torque(self, theta, speed, mean_torque=None) -> CrankTorque:
        """Torque against crank angle ``theta`` (rad from cylinder 1's firing TDC) at
        ``speed`` (rad/s) and ``mean_torque`` (N m), evaluated directly (not from orders)."""
        w = check_speed(speed, "speed")
        T0 = self._default_torque(mean_torque)
        u = float(self.load_for_torque(T0))
        theta = np.asarray(theta, dtype=float).reshape(-1)
        gas = np.zeros((self.n_cylinders, theta.size))
        inert = np.zeros_like(gas)
        pres = np.zeros_like(gas)
        for j, phi in enumerate(self.firing.angles_rad):
            tj = wrap_cycle(theta - phi)
            t0, t1, P0, P1 = self._gas_basis(tj, j)
            gas[j] = t0 + u * t1
            pres[j] = P0 + u * P1
            inert[j] = w ** 2 * self._inertia_unit(tj)
        return CrankTorque(self.name, w, T0, theta, (gas + inert).sum(0), gas.sum(0),
                           inert.sum(0), gas + inert, pres)

    def cylinder_pressure(self, theta, mean_torque=None, cylinder: int = 1):
        """Pressure of ``cylinder`` at its own crank angle ``theta`` (rad), Pa."""
        u = float(self.load_for_torque(self._default_torque(mean_torque)))
        P0, P1 = self.pressure.basis(self.geometry, wrap_cycle(theta),
                                     self.cylinder_scale[cylinder - 1],
                                     self.cylinder_shift_rad[cylinder - 1])
        return P0 + u * P1

    @cached_property
    def _pressure_grid(self):
        """(P0, P1) on a 0.1 deg grid of the closed part for each distinct cylinder."""
        th = np.linspace(-np.pi, np.pi, 3601)
        keys = sorted(set(zip(self.cylinder_scale, self.cylinder_shift_rad, strict=True)))
        return [self.pressure.basis(self.geometry, th, sc, sh) for sc, sh in keys]

    def peak_pressure(self, load) -> np.ndarray:
        """Highest pressure of any cylinder over the cycle, Pa, at the load variable(s)
        ``load`` (0.1 deg grid of the closed part)."""
        u = np.asarray(load, dtype=float)
        return np.max([np.max(P0 + u[..., None] * P1, axis=-1)
                       for P0, P1 in self._pressure_grid], axis=0)

    def _peak_pressure(self, u: float) -> float:
        return float(self.peak_pressure(u))

    def _meta(self) -> dict:
        return {"description": self.description, "n_cylinders": self.n_cylinders,
                "firing_order": list(self.firing.order),
                "firing_angles_rad": self.firing.angles_rad.tolist(),
                "cylinder_scale": list(self.cylinder_scale),
                "cylinder_shift_rad": list(self.cylinder_shift_rad)}
