"""Results of a slider-crank engine: torque against crank angle and order spectra.

Order coefficients C_q (N m, complex) with q in half orders per crankshaft revolution
and theta from cylinder 1's firing TDC::

    C_q = (1 / 4 pi) integral_{-2 pi}^{2 pi} T(theta) exp(-i q theta) dtheta
    T(theta) = C_0 + sum_{q > 0} a_q sin(q theta + p_q),  a_q = 2 |C_q|,
    p_q = arg(C_q) + pi / 2

(the phase convention of :class:`dctvib.excitation.EngineModel`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...errors import ExcitationError
from ..engine import EngineModel, Harmonic

__all__ = ["OrderSpectrum", "SpectrumBatch", "CrankTorque", "amplitude_phase"]


def amplitude_phase(coeff):
    """(a_q, p_q) from C_q: amplitude 2|C_q| (N m) and sine phase in (-pi, pi] (rad)."""
    coeff = np.asarray(coeff)
    amp = 2.0 * np.abs(coeff)
    ph = np.angle(coeff) + np.pi / 2
    ph = np.where(amp > 0, np.pi - np.mod(np.pi - ph, 2 * np.pi), 0.0)
    return amp, ph


@dataclass(frozen=True)
class OrderSpectrum:
    """The order spectrum of an engine at one speed and mean torque.

    Attributes
    ----------
    engine : str
        Engine name.
    speed_rad_s, mean_torque_nm : float
        Operating point: crank speed (rad/s) and mean torque C_0 (N m).
    orders : ndarray, shape (Q,)
        0.5, 1, 1.5, ... (per revolution).
    coefficient_nm, gas_coefficient_nm, inertia_coefficient_nm : ndarray of complex
        C_q of the total, gas and reciprocating-inertia torque, N m.
    load_name : str
        The load variable (``intake_pressure_pa``, ``heat_release_j``, ``trace_scale``).
    load_value : float
        Its value at this operating point (unit in its name).
    imep_pa : float
        Mean indicated pressure of the engine, Pa (4 pi C_0 / (N V_d)).
    peak_pressure_pa : float
        Highest cylinder pressure of any cylinder, Pa.
    meta : dict
        Engine description, cylinders, firing angles, variation.
    """

    engine: str
    speed_rad_s: float
    mean_torque_nm: float
    orders: np.ndarray
    coefficient_nm: np.ndarray
    gas_coefficient_nm: np.ndarray
    inertia_coefficient_nm: np.ndarray
    load_name: str
    load_value: float
    imep_pa: float
    peak_pressure_pa: float
    meta: dict = field(default_factory=dict)

    @property
    def amplitude_nm(self) -> np.ndarray:
        """a_q = 2 |C_q|, N m."""
        return amplitude_phase(self.coefficient_nm)[0]

    @property
    def phase_rad(self) -> np.ndarray:
        """p_q in a_q sin(q theta + p_q), rad."""
        return amplitude_phase(self.coefficient_nm)[1]

    @property
    def amplitude_ratio(self) -> np.ndarray:
        """a_q / C_0 (-), the form of Table 2."""
        return self.amplitude_nm / self.mean_torque_nm

    def amplitude(self, order: float) -> float:
        """a_q (N m) of one order."""
        k = np.flatnonzero(np.isclose(self.orders, order))
        if not k.size:
            raise ExcitationError("not an order of the spectrum", field="order", value=order)
        return float(self.amplitude_nm[k[0]])

    def engine_model(self, max_order: float | None = None,
                     rel_tol: float = 1e-9) -> EngineModel:
        """This spectrum as an :class:`EngineModel` (amplitudes a_q / C_0, phases p_q),
        dropping orders below ``rel_tol`` times the largest (round-off of cancelled
        orders) and above ``max_order``."""
        amp, ph = self.amplitude_nm, self.phase_rad
        keep = amp > rel_tol * amp.max()
        if max_order is not None:
            keep &= self.orders <= max_order + 1e-12
        if not keep.any():
            raise ExcitationError("the engine torque has no harmonics at this operating "
                                  "point", field="engine", value=self.engine)
        T0 = self.mean_torque_nm
        hs = tuple(Harmonic(float(q), float(a / T0), float(p))
                   for q, a, p in zip(self.orders[keep], amp[keep], ph[keep], strict=True))
        return EngineModel(self.engine, hs,
                           f"{self.meta.get('description', self.engine)}; slider-crank "
                           f"model at {self.speed_rad_s:g} rad/s and {T0:g} N m "
                           f"(phases from cylinder 1's firing TDC)")

    def to_dataframe(self):
        """One row per order: order, amplitude_nm, phase_rad, amplitude_ratio,
        gas_amplitude_nm, inertia_amplitude_nm."""
        import pandas as pd

        return pd.DataFrame({
            "order": self.orders, "amplitude_nm": self.amplitude_nm,
            "phase_rad": self.phase_rad, "amplitude_ratio": self.amplitude_ratio,
            "gas_amplitude_nm": amplitude_phase(self.gas_coefficient_nm)[0],
            "inertia_amplitude_nm": amplitude_phase(self.inertia_coefficient_nm)[0]})

    def plot(self, axes=None, **kwargs):
        """Bar chart of a_q / C_0 against order (:mod:`dctvib.plotting.engine_model`).
        Returns the :class:`matplotlib.figure.Figure` drawn on, as every result's
        ``plot()`` does (its axes: ``fig.axes``)."""
        from ...plotting.engine_model import plot_spectrum

        return plot_spectrum(self, axes=axes, **kwargs).figure


@dataclass(frozen=True)
class SpectrumBatch:
    """Order spectra over a grid of speeds and mean torques.

    Attributes
    ----------
    engine : str
    speed_rad_s : ndarray, shape (S,)
    mean_torque_nm : ndarray, shape (L,)
    orders : ndarray, shape (Q,)
    coefficient_nm : ndarray of complex, shape (S, L, Q)
        C_q, N m.
    load_value : ndarray, shape (L,)
        The load variable per mean torque (unit in ``load_name``).
    load_name : str
    peak_pressure_pa : ndarray, shape (L,)
        Highest cylinder pressure per mean torque, Pa.
    """

    engine: str
    speed_rad_s: np.ndarray
    mean_torque_nm: np.ndarray
    orders: np.ndarray
    coefficient_nm: np.ndarray
    load_value: np.ndarray
    load_name: str
    peak_pressure_pa: np.ndarray

    @property
    def amplitude_nm(self) -> np.ndarray:
        """a_q, N m, shape (S, L, Q)."""
        return 2.0 * np.abs(self.coefficient_nm)

    @property
    def phase_rad(self) -> np.ndarray:
        """p_q, rad, shape (S, L, Q)."""
        return amplitude_phase(self.coefficient_nm)[1]

    @property
    def amplitude_ratio(self) -> np.ndarray:
        """a_q / C_0 (-), shape (S, L, Q)."""
        return self.amplitude_nm / self.mean_torque_nm[None, :, None]

    def to_xarray(self):
        """Dataset with amplitude_nm, phase_rad, amplitude_ratio over (speed_rad_s,
        mean_torque_nm, order)."""
        import xarray as xr

        coords = {"speed_rad_s": self.speed_rad_s, "mean_torque_nm": self.mean_torque_nm,
                  "order": self.orders}
        dims = ("speed_rad_s", "mean_torque_nm", "order")
        return xr.Dataset({"amplitude_nm": (dims, self.amplitude_nm),
                           "phase_rad": (dims, self.phase_rad),
                           "amplitude_ratio": (dims, self.amplitude_ratio),
                           self.load_name: (("mean_torque_nm",), self.load_value),
                           "peak_pressure_pa": (("mean_torque_nm",), self.peak_pressure_pa)},
                          coords=coords, attrs={"engine": self.engine})

    def to_dataframe(self):
        """Long table: speed_rad_s, mean_torque_nm, order, amplitude_nm, phase_rad,
        amplitude_ratio."""
        return self.to_xarray().drop_vars([self.load_name, "peak_pressure_pa"]).to_dataframe(
        ).reset_index()


@dataclass(frozen=True)
class CrankTorque:
    """Engine torque against crank angle at one operating point.

    Attributes
    ----------
    engine : str
    speed_rad_s, mean_torque_nm : float
    crank_angle_rad : ndarray, shape (n,)
        From cylinder 1's firing TDC.
    torque_nm, gas_torque_nm, inertia_torque_nm : ndarray, shape (n,)
        Total, gas and reciprocating-inertia torque on the crank, N m.
    cylinder_torque_nm : ndarray, shape (N, n)
        Each cylinder's total torque, N m.
    cylinder_pressure_pa : ndarray, shape (N, n)
        Each cylinder's pressure, Pa.
    """

    engine: str
    speed_rad_s: float
    mean_torque_nm: float
    crank_angle_rad: np.ndarray
    torque_nm: np.ndarray
    gas_torque_nm: np.ndarray
    inertia_torque_nm: np.ndarray
    cylinder_torque_nm: np.ndarray
    cylinder_pressure_pa: np.ndarray

    def to_dataframe(self):
        """crank_angle_rad, crank_angle_deg, torque_nm, gas_torque_nm, inertia_torque_nm
        and cylinder_<j>_pressure_pa."""
        import pandas as pd

        cols = {"crank_angle_rad": self.crank_angle_rad,
                "crank_angle_deg": np.degrees(self.crank_angle_rad),
                "torque_nm": self.torque_nm, "gas_torque_nm": self.gas_torque_nm,
                "inertia_torque_nm": self.inertia_torque_nm}
        for j, p in enumerate(self.cylinder_pressure_pa):
            cols[f"cylinder_{j + 1}_pressure_pa"] = p
        return pd.DataFrame(cols)

    def plot(self, axes=None, **kwargs):
        """Torque against crank angle (:mod:`dctvib.plotting.engine_model`). Returns the
        :class:`matplotlib.figure.Figure` drawn on, as every result's ``plot()`` does."""
        from ...plotting.engine_model import plot_crank_torque

        return plot_crank_torque(self, axes=axes, **kwargs).figure
