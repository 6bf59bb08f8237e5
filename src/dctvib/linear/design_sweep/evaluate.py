"""Evaluation of a chunk of designs: grounded-model natural frequencies and the
steady-state response of one DOF, in one batched call per chunk.

Metrics (per design):

- ``mode<k>_frequency_hz``: damped natural frequencies of the grounded model, Hz.
- ``<dof>_angle_p2p_rad``, ``<dof>_velocity_p2p_rad_s``, ``<dof>_acceleration_p2p_rad_s2``:
  exact peak-to-peak steady-state motion at the operating speed (Eq. 19 forcing), for the
  one DOF asked for (``dof="all"``: every DOF).
- ``<element>_min_torque_nm`` and ``<element>_max_torque_nm`` for every coupling and gear
  mesh, and ``torque_reversals`` (how many of them reverse): the smallest and largest
  torque passed on over the cycle at the operating speed, mean (statics) plus oscillation
  (:meth:`~dctvib.linear.steady_result.SteadyStateResult.transmitted_torque`); where
  they differ in sign the mesh would separate and the linear result is outside its
  validity.
- with a speed range, ``<dof>_acceleration_bound_max_rad_s2`` and ``worst_speed_rad_s``:
  the largest over the range of ``2 sum_k |A_k|`` (acceleration amplitudes of the orders;
  an upper bound of the peak-to-peak, equal to it when one order dominates), and where.

A slider-crank engine (``si-inline4``, ...) is evaluated at the operating point
(``engine``) and, over a speed range, at every speed of it (``range_engines``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...presets import powertrain
from ..hubs import synchronizer_hub
from ..modal import modal_analysis
from ..steady_state import steady_state

__all__ = ["ChunkSpec", "evaluate_chunk", "ALL_DOFS"]

#: ``dof`` value asking for the peak-to-peak metrics of every DOF (the speed-range
#: envelope then stays on the synchronizer).
ALL_DOFS = "all"


@dataclass(frozen=True)
class ChunkSpec:
    """Everything a worker needs besides the sampled values (picklable)."""

    model: object  # "single", "dual" or a Driveline
    params: str
    gear: int
    engine: object  # preset name or EngineModel
    speed_rad_s: float
    mean_torque_nm: float
    dof: str
    speed_range_rad_s: tuple[float, ...] = ()
    fixed: tuple[tuple[str, float], ...] = ()
    #: One engine model per speed of the range (a slider-crank engine), or empty.
    range_engines: tuple = ()


def evaluate_chunk(spec: ChunkSpec, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Metrics of the designs ``values`` (symbol -> array of equal length)."""
    overrides = {**dict(spec.fixed), **{k: np.asarray(v, float) for k, v in values.items()}}
    pt = powertrain(spec.model, spec.params, spec.gear, "grounded", overrides)
    system = pt.system
    j = system.dof_index(synchronizer_hub(system) if spec.dof == ALL_DOFS else spec.dof)
    out: dict[str, np.ndarray] = {}
    modes = modal_analysis(system)
    for m in range(modes.n_modes):
        out[f"mode{m + 1}_frequency_hz"] = modes.frequency_hz[..., m]
    ss = steady_state(system, spec.engine, spec.speed_rad_s, spec.mean_torque_nm,
                      input=pt.roles.engine_input)
    # peak-to-peak only of the DOFs asked for (the synchronizer by default; "all": every one)
    names = system.dofs if spec.dof == ALL_DOFS else (spec.dof,)
    for quantity, unit in (("angle", "rad"), ("velocity", "rad_s"),
                           ("acceleration", "rad_s2")):
        p2p = ss.peak_to_peak(quantity, list(names))
        for i, d in enumerate(names):
            out[f"{d}_{quantity}_p2p_{unit}"] = p2p[..., i]
    tr = ss.transmitted_torque()
    for e, name in enumerate(tr.names):
        out[f"{name}_min_torque_nm"] = tr.min_torque_nm[..., e]
        out[f"{name}_max_torque_nm"] = tr.max_torque_nm[..., e]
    out["torque_reversals"] = tr.torque_reversal.sum(axis=-1)
    if spec.speed_range_rad_s:
        speeds = np.asarray(spec.speed_range_rad_s, float)
        batched = powertrain(spec.model, spec.params, spec.gear, "grounded",
                             {k: (v[:, None] if np.ndim(v) else v)
                              for k, v in overrides.items()}).system
        if spec.range_engines:  # one spectrum per speed
            sweep = steady_state(batched, list(spec.range_engines), speeds,
                                 spec.mean_torque_nm, engine_index=np.arange(speeds.size),
                                 input=pt.roles.engine_input)
        else:
            sweep = steady_state(batched, spec.engine, speeds, spec.mean_torque_nm,
                                 input=pt.roles.engine_input)
        acc = np.abs(sweep.acceleration_rad_s2[..., j])  # (designs, speeds, K)
        bound = 2.0 * np.where(sweep.order_mask, acc, 0.0).sum(axis=-1)
        k = np.argmax(bound, axis=-1)
        out[f"{system.dofs[j]}_acceleration_bound_max_rad_s2"] = np.take_along_axis(
            bound, k[:, None], axis=-1)[:, 0]
        out["worst_speed_rad_s"] = speeds[k]
    n = len(next(iter(values.values())))
    return {k: np.broadcast_to(v, (n,)).copy() for k, v in out.items()}
