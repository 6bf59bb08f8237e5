"""Linear steady-state response to the engine orders (paper Eqs. 14, 15, 19).

The oscillating engine torque of Eq. 19 at constant speed Omega (rad/s),

    T_E(t) = sum_k A_k T_E0 sin(n_k Omega t + p_k) = Im( sum_k F_k exp(i w_k t) ),

with ``w_k = n_k Omega`` and ``F_k = A_k T_E0 exp(i p_k)`` (N m), drives
``J q'' + C q' + K q = b T_E(t)`` (Eq. 14; ``b`` the engine column of the input
matrix). The system is linear, so the steady state is the exact superposition
of one harmonic solution per order,

    (K - w_k^2 J + i w_k C) X_k = b F_k,   q(t) = Im( sum_k X_k exp(i w_k t) ),

solved for every order and every variant in one batched call: vectorised Gaussian
elimination over the stacked matrices (:mod:`dctvib.analysis.linsolve`), or
``numpy.linalg.solve`` on them with ``solver="lapack"``.
This is the paper's simplified (vehicle grounded) model of Eqs. 16-19 when
``system`` is ``powertrain(..., grounded=True).system``. Units: rad, rad/s,
rad/s^2, N m, s, Hz.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..errors import ExcitationError, ResonanceError
from ..excitation import check_torque
from ..model import AssembledSystem
from .engine_batch import EngineBatch
from .linsolve import solve_batch_last
from .periodic import evaluate, peak_to_peak

__all__ = ["SteadyStateResult", "SteadyStateHistory", "steady_state", "check_speeds",
           "AMPLIFICATION_LIMIT"]

#: A solve is declared on resonance when ``||Z||_1 ||X||_1 / ||b F||_1`` exceeds this (or a
#: pivot is exactly zero). The ratio estimates the condition number of the dynamic stiffness
#: Z (``||Z||_1`` taken as its bound ``||K|| + w^2 ||J|| + w ||C||``): above 1e11 the forcing
#: is within about 1e-11 (relative) of an undamped natural frequency and the floating-point
#: solution has few or no correct digits left.
AMPLIFICATION_LIMIT = 1e11

#: Bound on the complex numbers of one chunk of dynamic-stiffness matrices (memory).
_CHUNK_ELEMENTS = 500_000
_TWO_PI = 2.0 * np.pi


def check_speeds(speed, field: str = "speed") -> np.ndarray:
    """Engine speeds (rad/s) as a float array, each finite and >= 0.

    Raises
    ------
    ExcitationError
        Naming ``field`` and the first bad value.
    """
    try:
        arr = np.asarray(speed, dtype=float)
    except (TypeError, ValueError):
        raise ExcitationError("must be a number (rad/s)", field=field, value=speed) from None
    flat = arr.reshape(-1)
    bad = ~np.isfinite(flat) | (flat < 0)
    if bad.any():
        raise ExcitationError("must be a finite speed >= 0 rad/s", field=field,
                              value=float(flat[bad][0]))
    return arr


def _check_torques(torque, field: str = "mean_torque") -> np.ndarray:
    if np.ndim(torque) == 0:
        return np.asarray(check_torque(torque, field))
    try:
        arr = np.asarray(torque, dtype=float)
    except (TypeError, ValueError):
        raise ExcitationError("must be a number (N m)", field=field, value=torque) from None
    bad = ~np.isfinite(arr.reshape(-1))
    if bad.any():
        raise ExcitationError("must be a finite torque in N m", field=field,
                              value=float(arr.reshape(-1)[bad][0]))
    return arr


@dataclass(frozen=True)
class SteadyStateHistory:
    """The steady-state motion on a time grid (superposition of the orders, Eq. 19).

    Attributes
    ----------
    dofs : tuple of str
        Degree-of-freedom names.
    time_s : ndarray, shape (..., P)
        Times from 0, s (per variant: the speed may vary over the batch).
    angle_rad, velocity_rad_s, acceleration_rad_s2 : ndarray, shape (..., P, n)
        Oscillating angle (rad), velocity (rad/s) and acceleration (rad/s^2) per DOF.
    engine_torque_nm : ndarray, shape (..., P)
        Oscillating engine torque of Eq. 19, N m.
    mean_torque_nm : ndarray, shape (...)
        Mean engine torque T_E0, N m.
    couplings : tuple of str
        Coupling names (K1 ... K5 for the presets).
    coupling_torque_nm : ndarray, shape (..., P, nc)
        Oscillating torque carried by each coupling, ``k twist + c twist_rate``, N m.
    """

    dofs: tuple[str, ...]
    time_s: np.ndarray
    angle_rad: np.ndarray
    velocity_rad_s: np.ndarray
    acceleration_rad_s2: np.ndarray
    engine_torque_nm: np.ndarray
    mean_torque_nm: np.ndarray
    meta: dict = field(default_factory=dict)
    couplings: tuple[str, ...] = ()
    coupling_torque_nm: np.ndarray | None = None

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Shape of the variant batch."""
        return self.time_s.shape[:-1]

    def series(self) -> dict[str, np.ndarray]:
        """``{"<dof>_angle_rad": ..., "<dof>_velocity_rad_s": ..., ...}``, each (..., P)."""
        out = {}
        for j, d in enumerate(self.dofs):
            out[f"{d}_angle_rad"] = self.angle_rad[..., j]
            out[f"{d}_velocity_rad_s"] = self.velocity_rad_s[..., j]
            out[f"{d}_acceleration_rad_s2"] = self.acceleration_rad_s2[..., j]
        out["engine_torque_nm"] = self.engine_torque_nm
        if self.coupling_torque_nm is not None:
            for c, name in enumerate(self.couplings):
                out[f"{name}_torque_nm"] = self.coupling_torque_nm[..., c]
        return out

    def to_dataframe(self):
        """One row per (variant, time): ``time_s``, ``engine_torque_nm`` and the
        ``<dof>_angle_rad``, ``<dof>_velocity_rad_s``, ``<dof>_acceleration_rad_s2`` columns."""
        import pandas as pd

        P = self.time_s.shape[-1]
        data = {}
        if self.batch_shape:
            nb = int(np.prod(self.batch_shape))
            data["variant"] = np.repeat(np.arange(nb), P)
        data["time_s"] = self.time_s.reshape(-1)
        for k, v in self.series().items():
            data[k] = v.reshape(-1)
        return pd.DataFrame(data)

    def to_xarray(self):
        """An xarray Dataset with dims (variant dims..., time, dof)."""
        import xarray as xr

        bd = tuple(f"variant_{k}" for k in range(len(self.batch_shape)))
        return xr.Dataset(
            {"time_s": (bd + ("time",), self.time_s),
             "angle_rad": (bd + ("time", "dof"), self.angle_rad),
             "velocity_rad_s": (bd + ("time", "dof"), self.velocity_rad_s),
             "acceleration_rad_s2": (bd + ("time", "dof"), self.acceleration_rad_s2),
             "engine_torque_nm": (bd + ("time",), self.engine_torque_nm),
             **({"coupling_torque_nm": (bd + ("time", "coupling"), self.coupling_torque_nm)}
                if self.coupling_torque_nm is not None else {})},
            coords={"dof": list(self.dofs), "coupling": list(self.couplings)},
            attrs={k: str(v) for k, v in self.meta.items()})


@dataclass(frozen=True)
class SteadyStateResult:
    """Per-order steady-state response of a batch of systems (Eqs. 14, 19).

    The batch shape ``(...)`` is the broadcast of the system's parameter batch, the
    speed array, the engine batch and the mean-torque array. The order axis ``K``
    is padded to the engine with most harmonics; padding entries have
    ``order_mask`` False and zero amplitudes. Every quantity ``Q`` at order k is the
    sinusoid ``Im(Q_k exp(i w_k t))``: ``|Q_k|`` is its amplitude (half its
    peak-to-peak) and ``angle(Q_k)`` its phase in the sine convention.

    Attributes
    ----------
    dofs, labels : tuple of str
        DOF names and the paper's element numbers.
    couplings : tuple of str
        Coupling names (rows of the coupling arrays).
    input_name : str
        The input the engine torque acts on.
    speed_rad_s : ndarray, shape (...)
        Engine speed Omega, rad/s.
    mean_torque_nm : ndarray, shape (...)
        Mean engine torque T_E0, N m.
    orders : ndarray, shape (..., K)
        Harmonic orders n_k (per crankshaft revolution); padding 0.
    order_mask : ndarray of bool, shape (..., K)
        True for real harmonics.
    omega_rad_s : ndarray, shape (..., K)
        Excitation frequencies ``w_k = n_k Omega``, rad/s.
    torque_nm : ndarray, shape (..., K), complex
        Engine torque phasors ``F_k = A_k T_E0 exp(i p_k)``, N m.
    angle_rad : ndarray, shape (..., K, n), complex
        Angle phasors X_k per DOF, rad.
    coupling_D : ndarray, shape (..., nc, n)
        Relative-angle operator of the couplings (twist = ``D q``), -.
    coupling_k, coupling_c : ndarray, shape (..., nc)
        Coupling stiffness (N m/rad) and damping (N m s/rad). These three may carry
        the system's own batch shape, which broadcasts to ``(...)``.
    inertia_nm_s2 : ndarray, shape (..., n)
        Lumped (reflected) inertia of each DOF, ``diag(J)``, kg m^2.
    input_vector : ndarray, shape (..., n)
        Engine column ``b`` of the input matrix (-).
    fundamental_order : ndarray, shape (...)
        Lowest common order g of the engine; the response repeats every
        ``2 pi / (g Omega)`` s.
    engine_names : tuple of str
        The distinct engines; ``engine_index`` (shape ``(...)``) says which one.
    coords, meta : dict
        Parameter arrays varying over the batch, and a description.
    """

    dofs: tuple[str, ...]
    labels: tuple[str, ...]
    couplings: tuple[str, ...]
    input_name: str
    speed_rad_s: np.ndarray
    mean_torque_nm: np.ndarray
    orders: np.ndarray
    order_mask: np.ndarray
    omega_rad_s: np.ndarray
    torque_nm: np.ndarray
    angle_rad: np.ndarray
    coupling_D: np.ndarray
    coupling_k: np.ndarray
    coupling_c: np.ndarray
    inertia_nm_s2: np.ndarray
    input_vector: np.ndarray
    fundamental_order: np.ndarray
    engine_names: tuple[str, ...]
    engine_index: np.ndarray
    coords: dict = field(default_factory=dict)
    meta: dict = field(default_factory=dict)

    # -- shapes and derived phasors -------------------------------------------------------
    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Shape of the variant batch."""
        return self.speed_rad_s.shape

    @property
    def n_orders(self) -> int:
        """Length of the (padded) order axis."""
        return self.orders.shape[-1]

    @property
    def frequency_hz(self) -> np.ndarray:
        """Excitation frequencies ``n_k Omega / 2 pi``, Hz, shape (..., K)."""
        return self.omega_rad_s / _TWO_PI

    @property
    def torque_amplitude_nm(self) -> np.ndarray:
        """Engine torque amplitude per order ``|A_k T_E0|``, N m, shape (..., K)."""
        return np.abs(self.torque_nm)

    @cached_property
    def twist_rad(self) -> np.ndarray:
        """Coupling twist phasors ``D X_k``, rad, shape (..., K, nc)."""
        tw = self.angle_rad @ np.swapaxes(self.coupling_D, -1, -2)
        return np.broadcast_to(tw, self.batch_shape + tw.shape[-2:])

    @cached_property
    def coupling_torque_nm(self) -> np.ndarray:
        """Coupling torque phasors ``(k + i w c) D X_k``, N m, shape (..., K, nc)."""
        kc = (self.coupling_k[..., None, :]
              + 1j * self.omega_rad_s[..., :, None] * self.coupling_c[..., None, :])
        return kc * self.twist_rad

    @property
    def velocity_rad_s(self) -> np.ndarray:
        """Velocity phasors ``i w X``, rad/s, shape (..., K, n)."""
        return 1j * self.omega_rad_s[..., None] * self.angle_rad

    @property
    def acceleration_rad_s2(self) -> np.ndarray:
        """Acceleration phasors ``-w^2 X``, rad/s^2, shape (..., K, n)."""
        return -(self.omega_rad_s[..., None] ** 2) * self.angle_rad

    @property
    def inertia_torque_nm(self) -> np.ndarray:
        """Inertia torque phasors ``diag(J) * acceleration`` per DOF, N m, (..., K, n)."""
        return self.inertia_nm_s2[..., None, :] * self.acceleration_rad_s2

    @property
    def synchronizer_inertia_torque_nm(self) -> np.ndarray:
        """Inertia torque of the synchronizer ``J4 * t4''`` per order, N m, (..., K)."""
        return self.inertia_torque_nm[..., self.dof_index("synchronizer")]

    @property
    def period_s(self) -> np.ndarray:
        """Fundamental period ``2 pi / (g Omega)``, s, shape (...)."""
        with np.errstate(divide="ignore"):
            return _TWO_PI / (self.fundamental_order * self.speed_rad_s)

    def dof_index(self, name: str) -> int:
        """Index of DOF ``name``; raises ExcitationError naming the known DOFs."""
        if name not in self.dofs:
            raise ExcitationError(f"unknown degree of freedom (known: {', '.join(self.dofs)})",
                                  field="dof", value=name)
        return self.dofs.index(name)

    def _phasors(self, quantity: str) -> np.ndarray:
        if quantity == "angle":
            return self.angle_rad
        if quantity == "velocity":
            return self.velocity_rad_s
        if quantity == "acceleration":
            return self.acceleration_rad_s2
        raise ExcitationError("quantity must be angle, velocity or acceleration",
                              field="quantity", value=quantity)

    def _require_speed(self) -> None:
        if np.any(self.speed_rad_s <= 0):
            raise ExcitationError("a time history needs an engine speed > 0 rad/s",
                                  field="speed", value=float(np.min(self.speed_rad_s)))

    # -- peak-to-peak ---------------------------------------------------------------------
    def peak_to_peak(self, quantity: str = "angle") -> np.ndarray:
        """Peak-to-peak of ``quantity`` (angle, velocity, acceleration) per DOF over one
        fundamental period, in rad, rad/s or rad/s^2; shape (..., n).

        Exact to round-off: grid search polished by Newton steps (``periodic.py``).
        """
        self._require_speed()
        return peak_to_peak(self._phasors(quantity), self.omega_rad_s, self.period_s)

    @cached_property
    def angle_p2p_rad(self) -> np.ndarray:
        """Peak-to-peak angle per DOF, rad, shape (..., n)."""
        return self.peak_to_peak("angle")

    @cached_property
    def velocity_p2p_rad_s(self) -> np.ndarray:
        """Peak-to-peak velocity per DOF, rad/s, shape (..., n)."""
        return self.peak_to_peak("velocity")

    @cached_property
    def acceleration_p2p_rad_s2(self) -> np.ndarray:
        """Peak-to-peak acceleration per DOF, rad/s^2, shape (..., n)."""
        return self.peak_to_peak("acceleration")

    @cached_property
    def coupling_torque_p2p_nm(self) -> np.ndarray:
        """Peak-to-peak oscillating torque carried by each coupling, N m, shape (..., nc)."""
        self._require_speed()
        return peak_to_peak(self.coupling_torque_nm, self.omega_rad_s, self.period_s)

    def coupling_dataframe(self):
        """One row per (variant, coupling, order): ``torque_amplitude_nm``,
        ``torque_phase_rad`` (sine convention) and the coupling's ``torque_p2p_nm``."""
        import pandas as pd

        nc, K = len(self.couplings), self.n_orders
        cols = self._variant_columns()
        nb = len(cols["variant"])
        data = {k: np.repeat(v, nc * K) for k, v in cols.items()}
        data["coupling"] = np.tile(np.repeat(np.array(self.couplings, dtype=object), K), nb)
        data["order"] = np.broadcast_to(self.orders[..., None, :],
                                        self.batch_shape + (nc, K)).reshape(-1)
        z = np.swapaxes(self.coupling_torque_nm, -1, -2).reshape(-1)
        data["torque_amplitude_nm"] = np.abs(z)
        data["torque_phase_rad"] = np.where(np.abs(z) > 0, np.angle(z), 0.0)
        data["torque_p2p_nm"] = np.repeat(self.coupling_torque_p2p_nm.reshape(-1), K)
        keep = np.broadcast_to(self.order_mask[..., None, :],
                               self.batch_shape + (nc, K)).reshape(-1)
        return pd.DataFrame(data)[keep].reset_index(drop=True)

    # -- power balance --------------------------------------------------------------------
    def mean_input_power_w(self) -> np.ndarray:
        """Mean engine power over a period, ``sum_k Re(conj(b F_k) . i w_k X_k) / 2``, W."""
        v = self.velocity_rad_s
        f = self.torque_nm[..., None] * self.input_vector[..., None, :]
        return 0.5 * np.real(np.conj(f) * v).sum(axis=(-2, -1))

    def mean_dissipated_power_w(self) -> np.ndarray:
        """Mean power dissipated by the coupling dampers, ``sum_k w_k^2 c |D X_k|^2 / 2``,
        computed from the coupling torques and twist rates, W."""
        rate = 1j * self.omega_rad_s[..., None] * self.twist_rad
        return 0.5 * np.real(self.coupling_torque_nm * np.conj(rate)).sum(axis=(-2, -1))

    # -- time domain ----------------------------------------------------------------------
    def time_history(self, revolutions: float = 2.0, points: int = 721) -> SteadyStateHistory:
        """The steady-state motion over ``revolutions`` engine revolutions, ``points`` times.

        Parameters
        ----------
        revolutions : float
            Duration in crankshaft revolutions (> 0); ``2 pi revolutions / Omega`` s.
        points : int
            Number of times (>= 2), from 0 to the end inclusive.
        """
        self._require_speed()
        rev = float(revolutions)
        if not (np.isfinite(rev) and rev > 0):
            raise ExcitationError("must be a finite number > 0", field="revolutions",
                                  value=revolutions)
        if int(points) != points or int(points) < 2:
            raise ExcitationError("must be an integer >= 2", field="points", value=points)
        duration = _TWO_PI * rev / self.speed_rad_s
        t = duration[..., None] * np.linspace(0.0, 1.0, int(points))
        X = self.angle_rad
        w = self.omega_rad_s
        torque = evaluate(self.torque_nm[..., None], w, t)[..., 0]
        return SteadyStateHistory(
            dofs=self.dofs, time_s=t, angle_rad=evaluate(X, w, t),
            velocity_rad_s=evaluate(self.velocity_rad_s, w, t),
            acceleration_rad_s2=evaluate(self.acceleration_rad_s2, w, t),
            engine_torque_nm=torque, mean_torque_nm=self.mean_torque_nm, meta=dict(self.meta),
            couplings=self.couplings,
            coupling_torque_nm=evaluate(self.coupling_torque_nm, w, t))

    # -- selection and tables -------------------------------------------------------------
    def variant(self, index) -> SteadyStateResult:
        """The result of one variant of the batch (flat int or tuple index)."""
        if not self.batch_shape:
            return self
        idx = np.unravel_index(index, self.batch_shape) if np.isscalar(index) else index
        idx = tuple(idx)
        b = self.batch_shape
        return SteadyStateResult(
            self.dofs, self.labels, self.couplings, self.input_name,
            self.speed_rad_s[idx], self.mean_torque_nm[idx], self.orders[idx],
            self.order_mask[idx], self.omega_rad_s[idx], self.torque_nm[idx],
            self.angle_rad[idx],
            np.broadcast_to(self.coupling_D, b + self.coupling_D.shape[-2:])[idx],
            np.broadcast_to(self.coupling_k, b + self.coupling_k.shape[-1:])[idx],
            np.broadcast_to(self.coupling_c, b + self.coupling_c.shape[-1:])[idx],
            self.inertia_nm_s2[idx], self.input_vector[idx], self.fundamental_order[idx],
            self.engine_names, self.engine_index[idx],
            {k: np.broadcast_to(v, b)[idx] for k, v in self.coords.items()}, dict(self.meta))

    def _variant_columns(self) -> dict[str, np.ndarray]:
        """Per-variant label columns (flattened over the batch)."""
        cols = {}
        b = self.batch_shape
        nb = int(np.prod(b)) if b else 1
        cols["variant"] = np.arange(nb)
        for k, v in self.coords.items():
            cols[k] = np.broadcast_to(v, b).reshape(-1)
        cols["engine"] = np.array(self.engine_names, dtype=object)[self.engine_index.reshape(-1)]
        cols["speed_rad_s"] = self.speed_rad_s.reshape(-1)
        cols["mean_torque_nm"] = self.mean_torque_nm.reshape(-1)
        return cols

    def peak_to_peak_dataframe(self):
        """One row per (variant, DOF): ``angle_p2p_rad``, ``velocity_p2p_rad_s``,
        ``acceleration_p2p_rad_s2`` with the variant's labels."""
        import pandas as pd

        n = len(self.dofs)
        data = {k: np.repeat(v, n) for k, v in self._variant_columns().items()}
        nb = len(data["variant"]) // n
        data["dof"] = np.tile(np.array(self.dofs, dtype=object), nb)
        data["element"] = np.tile(np.array(self.labels, dtype=object), nb)
        data["angle_p2p_rad"] = self.angle_p2p_rad.reshape(-1)
        data["velocity_p2p_rad_s"] = self.velocity_p2p_rad_s.reshape(-1)
        data["acceleration_p2p_rad_s2"] = self.acceleration_p2p_rad_s2.reshape(-1)
        return pd.DataFrame(data)

    def to_dataframe(self):
        """One row per (variant, DOF, order) for the real harmonics: ``order``,
        ``frequency_hz``, ``torque_amplitude_nm``, ``angle_amplitude_rad``,
        ``angle_phase_rad``, ``velocity_amplitude_rad_s``, ``acceleration_amplitude_rad_s2``
        and ``inertia_torque_amplitude_nm``, with the variant's labels."""
        import pandas as pd

        n, K = len(self.dofs), self.n_orders
        data = {k: np.repeat(v, n * K) for k, v in self._variant_columns().items()}
        nb = len(data["variant"]) // (n * K)

        def per_order(a):  # (..., K) -> rows (variant, dof, order)
            return np.repeat(a.reshape(nb, 1, K), n, axis=1).reshape(-1)

        def per_dof(a):  # (..., K, n) -> rows (variant, dof, order)
            return np.swapaxes(a.reshape(nb, K, n), 1, 2).reshape(-1)

        data["dof"] = np.tile(np.repeat(np.array(self.dofs, dtype=object), K), nb)
        data["element"] = np.tile(np.repeat(np.array(self.labels, dtype=object), K), nb)
        data["order"] = per_order(self.orders)
        data["frequency_hz"] = per_order(self.frequency_hz)
        data["torque_amplitude_nm"] = per_order(self.torque_amplitude_nm)
        data["angle_amplitude_rad"] = per_dof(np.abs(self.angle_rad))
        data["angle_phase_rad"] = per_dof(np.angle(self.angle_rad))
        data["velocity_amplitude_rad_s"] = per_dof(np.abs(self.velocity_rad_s))
        data["acceleration_amplitude_rad_s2"] = per_dof(np.abs(self.acceleration_rad_s2))
        data["inertia_torque_amplitude_nm"] = per_dof(np.abs(self.inertia_torque_nm))
        keep = per_order(self.order_mask)
        return pd.DataFrame(data)[keep].reset_index(drop=True)

    def to_xarray(self):
        """An xarray Dataset, dims (variant dims..., order_slot, dof | coupling)."""
        import xarray as xr

        bd = tuple(f"variant_{k}" for k in range(len(self.batch_shape)))
        o, od, oc = bd + ("order_slot",), bd + ("order_slot", "dof"), bd + ("order_slot",
                                                                            "coupling")
        ds = xr.Dataset(
            {"speed_rad_s": (bd, self.speed_rad_s),
             "mean_torque_nm": (bd, self.mean_torque_nm),
             "order": (o, self.orders), "order_mask": (o, self.order_mask),
             "frequency_hz": (o, self.frequency_hz),
             "torque_amplitude_nm": (o, self.torque_amplitude_nm),
             "angle_amplitude_rad": (od, np.abs(self.angle_rad)),
             "angle_phase_rad": (od, np.angle(self.angle_rad)),
             "velocity_amplitude_rad_s": (od, np.abs(self.velocity_rad_s)),
             "acceleration_amplitude_rad_s2": (od, np.abs(self.acceleration_rad_s2)),
             "coupling_torque_amplitude_nm": (oc, np.abs(self.coupling_torque_nm)),
             "angle_p2p_rad": (bd + ("dof",), self.angle_p2p_rad),
             "velocity_p2p_rad_s": (bd + ("dof",), self.velocity_p2p_rad_s),
             "acceleration_p2p_rad_s2": (bd + ("dof",), self.acceleration_p2p_rad_s2)},
            coords={"dof": list(self.dofs), "coupling": list(self.couplings)},
            attrs={k: str(v) for k, v in self.meta.items()})
        for k, v in self.coords.items():
            ds = ds.assign_coords({k: (bd, np.broadcast_to(v, self.batch_shape))})
        return ds

    def plot(self, dof: str = "synchronizer", revolutions: float = 2.0, points: int = 721,
             axes=None, labels=None, title=None):
        """Angle, velocity and acceleration of ``dof`` over ``revolutions`` revolutions,
        one line per variant (see :func:`dctvib.plotting.steady_state.plot_response`)."""
        from ..plotting.steady_state import plot_response

        return plot_response(self, dof=dof, revolutions=revolutions, points=points,
                             axes=axes, labels=labels, title=title)


def _norm1(M):
    """1-norm (largest column sum) of (n, n, c) matrices, shape (c,)."""
    return np.abs(M).sum(axis=0).max(axis=0)


def _solve_chunk(Kc, Jc, Cc, w, bF, mask, solver="vectorized"):
    """Solve the dynamic-stiffness systems of one chunk of variants.

    Kc, Jc, Cc (n, n, c) real; w (c, K) rad/s; bF (n, c, K) complex right-hand sides;
    mask (c, K). Returns X (c, K, n) and a resonance flag (c, K). The norm of
    Z = K - w^2 J + i w C in the resonance test is its upper bound
    ``||K|| + w^2 ||J|| + w ||C||`` (1-norms), cheap per variant.
    """
    n, _, c = Kc.shape
    K = w.shape[1]
    M = c * K
    Z = np.empty((n, n, c, K), dtype=complex)
    np.multiply(Jc[..., None], -(w**2), out=Z.real)
    Z.real += Kc[..., None]
    np.multiply(Cc[..., None], w, out=Z.imag)
    Z = Z.reshape(n, n, M)
    pad = ~mask.reshape(-1)
    if pad.any():  # padding orders: identity, zero forcing
        Z[:, :, pad] = np.eye(n)[..., None]
    rhs = bF.reshape(n, M)
    normZ = (_norm1(Kc)[:, None] + w**2 * _norm1(Jc)[:, None]
             + np.abs(w) * _norm1(Cc)[:, None]).reshape(M)
    normZ[pad] = 1.0
    x = None
    if solver == "lapack":  # numpy.linalg.solve on the stacked matrices
        try:
            x = np.linalg.solve(np.moveaxis(Z, -1, 0), rhs.T[..., None])[..., 0].T
            min_pivot = np.full(M, np.inf)
        except np.linalg.LinAlgError:  # an exactly singular matrix: find it below
            x = None
    if x is None:
        x, min_pivot = solve_batch_last(Z, rhs)
    normX = np.abs(x).sum(axis=0)
    normF = np.abs(rhs).sum(axis=0)
    with np.errstate(invalid="ignore", over="ignore"):
        flag = (min_pivot == 0) | ~np.isfinite(x).all(axis=0) | (
            normZ * normX > AMPLIFICATION_LIMIT * normF)
    return x.reshape(n, c, K).transpose(1, 2, 0), (flag & ~pad).reshape(c, K)


def steady_state(system: AssembledSystem, engine, speed, mean_torque=100.0, *,
                 input: str = "engine", engine_index=None,
                 solver: str = "vectorized") -> SteadyStateResult:
    """Linear steady-state response to the engine orders (Eqs. 14, 19), batched.

    Parameters
    ----------
    system : AssembledSystem
        Normally ``powertrain(model, params, gear, grounded=True, overrides).system``,
        the paper's simplified model (Eqs. 16-18); may carry a parameter batch.
    engine : EngineModel, str, sequence of them, or EngineBatch
        Engine (``inline4``, ``inline6``, ``v8``, a TOML file, an EngineModel); a
        sequence adds an engine batch axis of its length.
    speed : float or array_like
        Engine speed Omega, rad/s (>= 0); an array adds batch axes.
    mean_torque : float or array_like
        Mean engine torque T_E0, N m (finite); sets the harmonic amplitudes A_k T_E0.
    input : str
        Input of ``system`` on which the engine torque acts.
    engine_index : array_like of int, optional
        Engine per variant, indexing ``engine`` (a sequence).
    solver : {"vectorized", "lapack"}
        ``"vectorized"`` (default): Gaussian elimination with threshold partial pivoting
        run as numpy operations over the whole batch (:mod:`dctvib.analysis.linsolve`),
        about 2-3 times faster than ``"lapack"``, which calls ``numpy.linalg.solve`` on
        the stacked matrices. Both agree to round-off.

    Returns
    -------
    SteadyStateResult
        Batch shape: broadcast of the system batch, ``speed``, the engine batch and
        ``mean_torque``.

    Raises
    ------
    ExcitationError
        For a negative or non-finite speed, a non-finite torque or a bad engine.
    ResonanceError
        If an order sits on an undamped resonance (singular dynamic stiffness).
    """
    if solver not in ("vectorized", "lapack"):
        raise ExcitationError("solver must be 'vectorized' or 'lapack'", field="solver",
                              value=solver)
    eb = EngineBatch.of(engine, engine_index)
    speeds = check_speeds(speed)
    T0 = _check_torques(mean_torque)
    col = system.input_index(input)
    S = system.batch_shape
    try:
        shape = np.broadcast_shapes(S, speeds.shape, eb.shape, T0.shape)
    except ValueError:
        raise ExcitationError("system batch, speed, engine and torque arrays do not "
                              "broadcast together", field="shapes",
                              value={"system": S, "speed": speeds.shape,
                                     "engine": eb.shape, "mean_torque": T0.shape}) from None
    n, K = system.n, eb.n_orders
    orders = np.broadcast_to(eb.orders(), shape + (K,))
    mask = np.broadcast_to(eb.mask(), shape + (K,))
    F = (np.asarray(T0)[..., None] * eb.amplitudes()) * np.exp(1j * eb.phases())
    F = np.broadcast_to(F, shape + (K,))
    spd = np.broadcast_to(speeds, shape)
    w = orders * spd[..., None]
    b = np.broadcast_to(system.B[..., :, col], shape + (n,))

    # flat batch (variant axis last for the solver), in memory-bounded chunks
    Nf = int(np.prod(shape)) if shape else 1

    def flat_last(M):  # (..., n, n) -> (n, n, Nf), contiguous
        return np.ascontiguousarray(
            np.moveaxis(np.broadcast_to(M, shape + (n, n)).reshape(Nf, n, n), 0, -1))

    Jt, Ct, Kt = flat_last(system.J), flat_last(system.C), flat_last(system.K)
    wf = w.reshape(Nf, K)
    bt = b.reshape(Nf, n).T  # (n, Nf)
    Ff = F.reshape(Nf, K)
    maskf = mask.reshape(Nf, K)
    X = np.empty((Nf, K, n), dtype=complex)
    step = max(1, _CHUNK_ELEMENTS // (K * n * n))
    for s in range(0, Nf, step):  # chunks bound the memory; each is one batched solve
        sl = slice(s, min(Nf, s + step))
        X[sl], flag = _solve_chunk(Kt[..., sl], Jt[..., sl], Ct[..., sl], wf[sl],
                                   bt[:, sl, None] * Ff[None, sl], maskf[sl], solver)
        if flag.any():
            i, k = np.argwhere(flag)[0]
            pos = np.unravel_index(s + i, shape) if shape else ()
            sp, order = float(spd[pos]), float(orders[pos + (k,)])
            err = ResonanceError(
                f"engine order {order:g} at {sp:g} rad/s ({order * sp / _TWO_PI:.6g} Hz) "
                "sits on an undamped resonance (a natural frequency): the steady-state "
                "response is unbounded (add damping or change the speed)",
                field="speed", value=sp)
            err.order, err.speed_rad_s, err.variant = order, sp, tuple(int(p) for p in pos)
            raise err
    X = X.reshape(shape + (K, n))
    jd = np.broadcast_to(np.diagonal(system.J, axis1=-2, axis2=-1), shape + (n,))
    return SteadyStateResult(
        dofs=system.dofs, labels=system.labels, couplings=system.couplings,
        input_name=input, speed_rad_s=np.array(spd), mean_torque_nm=np.array(
            np.broadcast_to(T0, shape)), orders=np.array(orders), order_mask=np.array(mask),
        omega_rad_s=w, torque_nm=np.array(F), angle_rad=X, coupling_D=system.D,
        coupling_k=system.k, coupling_c=system.c, inertia_nm_s2=np.array(jd),
        input_vector=np.array(b),
        fundamental_order=np.array(np.broadcast_to(eb.fundamental_order(), shape)),
        engine_names=eb.names(), engine_index=np.array(np.broadcast_to(eb.index, shape)),
        coords=dict(system.coords),
        meta=dict(system.meta, engines=", ".join(eb.names()), input=input))
