"""The steady-state motion on a time grid (superposition of the engine orders, Eq. 19)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["SteadyStateHistory"]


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
