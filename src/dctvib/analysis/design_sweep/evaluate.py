"""Evaluation of a chunk of designs: grounded-model natural frequencies and the
steady-state response of one DOF, in one batched call per chunk.

Metrics (per design):

- ``mode<k>_frequency_hz``: damped natural frequencies of the grounded model, Hz.
- ``<dof>_angle_p2p_rad``, ``<dof>_velocity_p2p_rad_s``, ``<dof>_acceleration_p2p_rad_s2``:
  exact peak-to-peak steady-state motion at the operating speed (Eq. 19 forcing).
- with a speed range, ``<dof>_acceleration_bound_max_rad_s2`` and ``worst_speed_rad_s``:
  the largest over the range of ``2 sum_k |A_k|`` (acceleration amplitudes of the orders;
  an upper bound of the peak-to-peak, equal to it when one order dominates), and where.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...presets import powertrain
from ..modal import modal_analysis
from ..steady_state import steady_state

__all__ = ["ChunkSpec", "evaluate_chunk"]


@dataclass(frozen=True)
class ChunkSpec:
    """Everything a worker needs besides the sampled values (picklable)."""

    model: str
    params: str
    gear: int
    engine: object  # preset name or EngineModel
    speed_rad_s: float
    mean_torque_nm: float
    dof: str
    speed_range_rad_s: tuple[float, ...] = ()
    fixed: tuple[tuple[str, float], ...] = ()


def evaluate_chunk(spec: ChunkSpec, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Metrics of the designs ``values`` (symbol -> array of equal length)."""
    overrides = {**dict(spec.fixed), **{k: np.asarray(v, float) for k, v in values.items()}}
    pt = powertrain(spec.model, spec.params, spec.gear, True, overrides)
    system = pt.system
    j = system.dof_index(spec.dof)
    out: dict[str, np.ndarray] = {}
    modes = modal_analysis(system)
    for m in range(modes.n_modes):
        out[f"mode{m + 1}_frequency_hz"] = modes.frequency_hz[..., m]
    ss = steady_state(system, spec.engine, spec.speed_rad_s, spec.mean_torque_nm)
    out[f"{spec.dof}_angle_p2p_rad"] = ss.angle_p2p_rad[..., j]
    out[f"{spec.dof}_velocity_p2p_rad_s"] = ss.velocity_p2p_rad_s[..., j]
    out[f"{spec.dof}_acceleration_p2p_rad_s2"] = ss.acceleration_p2p_rad_s2[..., j]
    if spec.speed_range_rad_s:
        speeds = np.asarray(spec.speed_range_rad_s, float)
        batched = powertrain(spec.model, spec.params, spec.gear, True,
                             {k: (v[:, None] if np.ndim(v) else v)
                              for k, v in overrides.items()}).system
        sweep = steady_state(batched, spec.engine, speeds, spec.mean_torque_nm)
        acc = np.abs(sweep.acceleration_rad_s2[..., j])  # (designs, speeds, K)
        bound = 2.0 * np.where(sweep.order_mask, acc, 0.0).sum(axis=-1)
        k = np.argmax(bound, axis=-1)
        out[f"{spec.dof}_acceleration_bound_max_rad_s2"] = np.take_along_axis(
            bound, k[:, None], axis=-1)[:, 0]
        out["worst_speed_rad_s"] = speeds[k]
    n = len(next(iter(values.values())))
    return {k: np.broadcast_to(v, (n,)).copy() for k, v in out.items()}
