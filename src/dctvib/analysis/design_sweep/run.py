"""Running a design sweep in chunks, locally or on a dask.distributed cluster."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ...errors import InputError
from ...excitation import check_speed, check_torque, engine
from ...parameters import DEFAULT_SET, check_gear, check_model
from .evaluate import ChunkSpec, evaluate_chunk
from .result import SweepResult
from .space import DesignSpace, Sampling

__all__ = ["design_sweep"]


def design_sweep(model: str, space: DesignSpace, n_samples: int, *,
                 params: str = DEFAULT_SET, gear: int = 4, engine_name="inline4",
                 speed: float = 100.0, mean_torque: float = 100.0, dof: str = "synchronizer",
                 speed_range=None, sampling: Sampling = Sampling.LHS, seed: int = 0,
                 chunk_size: int = 2048, client=None,
                 progress: Callable[[int, int], None] | None = None,
                 fixed: dict | None = None) -> SweepResult:
    """Sample ``space`` and evaluate every design on the grounded model (Eqs. 16-19).

    Parameters
    ----------
    model : {"single", "dual"}
        Transmission.
    space : DesignSpace
        Varied parameters and ranges.
    n_samples : int
        Number of designs (points per dimension for ``Sampling.GRID``).
    params, gear : str, int
        Parameter set and gear for the parameters not varied.
    engine_name : str or EngineModel
        Engine (Table 2 preset, TOML file or model).
    speed : float
        Operating engine speed, rad/s.
    mean_torque : float
        Mean engine torque T_E0, N m.
    dof : str
        Degree of freedom whose motion is the metric (default the synchronizer).
    speed_range : array_like, optional
        Engine speeds (rad/s) for the worst-case envelope over speed.
    sampling, seed : Sampling, int
        Sampling plan and random seed.
    chunk_size : int
        Designs per batched call (bounds memory; the unit of distribution).
    client : dask.distributed.Client, optional
        Evaluate chunks on this cluster (``client.map``) instead of in-process.
    progress : callable, optional
        ``progress(done_chunks, total_chunks)``.
    fixed : dict, optional
        Symbol -> value (SI units) held for every design (like ``--set``).

    Returns
    -------
    SweepResult
    """
    model = check_model(model)
    gear = check_gear(gear)
    space.check_model(model)
    eng = engine(engine_name)
    speeds = ()
    if speed_range is not None:
        speeds = tuple(check_speed(s, "speed_range") for s in np.asarray(speed_range, float))
        if len(speeds) < 2:
            raise InputError("a speed range needs at least two speeds", field="speed_range",
                             value=speeds)
    if not (isinstance(chunk_size, int) and chunk_size >= 1):
        raise InputError("must be a positive integer", field="chunk_size", value=chunk_size)
    spec = ChunkSpec(model, str(params), gear, eng, check_speed(speed),
                     check_torque(mean_torque, "mean_torque"), dof, speeds,
                     tuple(sorted((fixed or {}).items())))
    values = space.sample(n_samples, sampling, seed)
    n = len(next(iter(values.values())))
    starts = list(range(0, n, chunk_size))
    chunks = [{k: v[s:s + chunk_size] for k, v in values.items()} for s in starts]
    # fail fast, in this process, on a bad DOF or parameter before any distribution
    evaluate_chunk(spec, {k: v[:1] for k, v in values.items()})
    parts: list[dict] = [None] * len(chunks)
    if client is None:
        for i, ch in enumerate(chunks):
            parts[i] = evaluate_chunk(spec, ch)
            if progress:
                progress(i + 1, len(chunks))
    else:
        from dask.distributed import as_completed

        futures = client.map(evaluate_chunk, [spec] * len(chunks), chunks, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for done, fut in enumerate(as_completed(futures), start=1):
            parts[index[fut.key]] = fut.result()
            if progress:
                progress(done, len(chunks))
    metrics = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    meta = {"model": model, "gear": gear, "params": str(params), "engine": eng.name,
            "speed_rad_s": spec.speed_rad_s, "mean_torque_nm": spec.mean_torque_nm,
            "dof": dof, "sampling": Sampling(sampling).value, "seed": seed,
            "chunks": len(chunks), "scheduler": "local" if client is None else "dask",
            "scales": {d.symbol: d.scale.value for d in space.dimensions}}
    if speeds:
        meta["speed_range_rad_s"] = f"{speeds[0]:g}..{speeds[-1]:g} ({len(speeds)} speeds)"
    return SweepResult(values, metrics, meta)
