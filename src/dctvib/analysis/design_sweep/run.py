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
                 fixed: dict | None = None, store=None, resume: bool = False
                 ) -> SweepResult:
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
        Degree of freedom whose motion is the metric (default the synchronizer); its
        peak-to-peak alone is computed. ``"all"``: the peak-to-peak of every DOF.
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
    store : path, optional
        Folder of a chunk store (:mod:`.store`): every completed chunk is written there
        as it finishes, so a killed run loses no completed chunk.
    resume : bool
        Continue the sweep of an existing ``store`` (refused if it holds another sweep):
        its verified chunks are read, not recomputed, and only the missing (or corrupt)
        ones are evaluated. The result equals an uninterrupted run's exactly.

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
    chunk_store = None
    if store is not None:
        from .store import ChunkStore

        chunk_store = ChunkStore.open(store, _fingerprint(spec, space, n_samples, sampling,
                                                          seed, chunk_size, n),
                                      len(chunks), resume)
        for i, data in chunk_store.completed([len(next(iter(c.values()))) for c in chunks]
                                             ).items():
            parts[i] = data
    todo = [i for i in range(len(chunks)) if parts[i] is None]
    done = len(chunks) - len(todo)
    if progress and done:
        progress(done, len(chunks))

    def finish(i, data):
        nonlocal done
        if chunk_store is not None:
            chunk_store.write(i, data)
        parts[i] = data
        done += 1
        if progress:
            progress(done, len(chunks))

    if client is None:
        for i in todo:
            finish(i, evaluate_chunk(spec, chunks[i]))
    elif todo:
        from dask.distributed import as_completed

        futures = client.map(evaluate_chunk, [spec] * len(todo), [chunks[i] for i in todo],
                             pure=False)
        index = {f.key: i for i, f in zip(todo, futures, strict=True)}
        for fut in as_completed(futures):
            finish(index[fut.key], fut.result())
    metrics = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    meta = {"model": model, "gear": gear, "params": str(params), "engine": eng.name,
            "speed_rad_s": spec.speed_rad_s, "mean_torque_nm": spec.mean_torque_nm,
            "dof": dof, "sampling": Sampling(sampling).value, "seed": seed,
            "chunks": len(chunks), "scheduler": "local" if client is None else "dask",
            "scales": {d.symbol: d.scale.value for d in space.dimensions}}
    if speeds:
        meta["speed_range_rad_s"] = f"{speeds[0]:g}..{speeds[-1]:g} ({len(speeds)} speeds)"
    return SweepResult(values, metrics, meta)


def _fingerprint(spec: ChunkSpec, space: DesignSpace, n_samples, sampling, seed,
                 chunk_size, n_designs) -> dict:
    """What makes two sweeps the same (the identity of a chunk store)."""
    from ... import __version__
    from ...presets import powertrain

    eng = spec.engine
    values = powertrain(spec.model, spec.params, spec.gear, True).parameters.values
    return {
        "dctvib_version": __version__,
        "model": spec.model, "params": spec.params, "gear": spec.gear,
        "parameter_values": {k: float(v) for k, v in sorted(values.items())},
        "engine": {"name": eng.name, "orders": [float(x) for x in eng.orders],
                   "amplitudes": [float(x) for x in eng.amplitudes],
                   "phases": [float(x) for x in eng.phases]},
        "speed_rad_s": spec.speed_rad_s, "mean_torque_nm": spec.mean_torque_nm,
        "dof": spec.dof, "speed_range_rad_s": list(spec.speed_range_rad_s),
        "fixed": dict(spec.fixed),
        "space": [{"symbol": d.symbol, "low": d.low, "high": d.high,
                   "scale": d.scale.value} for d in space.dimensions],
        "samples": int(n_samples), "sampling": Sampling(sampling).value, "seed": seed,
        "chunk_size": int(chunk_size), "designs": int(n_designs),
    }
