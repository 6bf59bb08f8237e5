"""Running a design sweep in chunks, locally or on a dask.distributed cluster."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from ...deprecation import renamed
from ...errors import InputError
from ...excitation import check_speed, check_torque
from ...excitation import engine as engine_preset
from ...excitation.engine_speeds import engine_for_speeds, is_speed_dependent
from ...parameters import DEFAULT_SET, check_gear, check_model
from .evaluate import ChunkSpec, evaluate_chunk
from .result import SweepResult
from .space import DesignSpace, Sampling

__all__ = ["design_sweep"]


@renamed(engine_name="engine", mean_torque="torque")
def design_sweep(model, space: DesignSpace, n_samples: int, *,
                 params: str = DEFAULT_SET, gear: int | None = None, engine="inline4",
                 speed: float = 100.0, torque: float = 100.0, dof: str = "synchronizer",
                 speed_range=None, sampling: Sampling = Sampling.LHS, seed: int = 0,
                 chunk_size: int = 2048, client=None,
                 progress: Callable[[int, int], None] | None = None,
                 fixed: dict | None = None, store=None, resume: bool = False
                 ) -> SweepResult:
    """Sample ``space`` and evaluate every design on the grounded model (Eqs. 16-19).

    Parameters
    ----------
    model : {"single", "dual"} or Driveline
        Transmission, or a driveline (:func:`dctvib.load_driveline`): then ``space``
        names its values (``Dimension.parse("k_d=3000:9000", driveline)``), ``gear`` is
        one of its table (None: its default) and ``params`` stays the default for a
        driveline with values of its own.
    space : DesignSpace
        Varied parameters and ranges.
    n_samples : int
        Number of designs (points per dimension for ``Sampling.GRID``).
    params, gear : str, int
        Parameter set and gear for the parameters not varied (gear None: the paper's
        gear 4, a driveline's default gear).
    engine : str or EngineModel
        Engine (Table 2 preset, TOML file or model).
    speed : float or str
        Operating engine speed, rad/s, or a string with its unit (``"2000rpm"``).
    torque : float
        Mean engine torque T_E0, N m.
    dof : str
        Degree of freedom whose motion is the metric (default the synchronizer; on a
        driveline without a node of that name its first synchronizer's hub); its
        peak-to-peak alone is computed. ``"all"``: the peak-to-peak of every DOF.
    speed_range : array_like, optional
        Engine speeds (rad/s; a list of strings carries its unit, ``["1000rpm", ...]``)
        for the worst-case envelope over speed.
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
    from ... import validate
    from ...driveline import Driveline

    if isinstance(model, Driveline):
        gear = model.default_gear if gear is None else model.check_gear(gear)
    else:
        model = check_model(model)
        gear = check_gear(4 if gear is None else gear)
    if not isinstance(space, DesignSpace):
        raise InputError("must be a DesignSpace", field="space", value=type(space).__name__)
    space.check_model(model)
    if isinstance(model, Driveline):
        _check_used_driveline(model, space, gear)
        syncs = model.roles.synchronizers
        if dof == "synchronizer" and syncs and "synchronizer" not in {
                i.name for i in model.inertias}:
            dof = syncs[0].hub  # the paper's synchronizer is its hub: the driveline's
    else:
        _check_used(space, gear)
    seed = validate.seed(seed, "seed", optional=False)
    chunk_size = validate.integer(chunk_size, "chunk_size", low=1)
    # a slider-crank engine's spectrum at the operating point (Table 2: fixed ratios)
    eng = engine_preset(engine, speed=check_speed(speed),
                         torque=check_torque(torque, "torque"))
    speeds = ()
    if speed_range is not None:
        from ...units import speeds_rad_s

        speeds = tuple(check_speed(s, "speed_range") for s in
                       np.asarray(speeds_rad_s(speed_range, "speed_range"), float))
        if speeds and min(speeds) <= 0:  # as campbell: at 0 the 'harmonics' are static
            raise InputError("engine speeds must be > 0 rad/s", field="speed_range",
                             value=min(speeds))
        if len(speeds) < 2:
            raise InputError("a speed range needs at least two speeds", field="speed_range",
                             value=speeds)
    if not (isinstance(chunk_size, int) and chunk_size >= 1):
        raise InputError("must be a positive integer", field="chunk_size", value=chunk_size)
    range_engines = ()
    if speeds and is_speed_dependent(engine):
        range_engines = engine_for_speeds(engine, np.asarray(speeds), torque).engine
    spec = ChunkSpec(model, str(params), gear, eng, check_speed(speed),
                     check_torque(torque, "torque"), dof, speeds,
                     tuple(sorted((fixed or {}).items())), tuple(range_engines))
    chunk_size = _bounded_chunk(space, n_samples, sampling, chunk_size, spec)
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
        for fut in as_completed(futures, loop=client.loop):  # client need not be the default
            finish(index[fut.key], fut.result())
    from ...presets.powertrain import values_name

    metrics = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    meta = {"model": model if isinstance(model, str) else model.name, "gear": gear,
            "params": values_name(model, params), "engine": eng.name,
            "speed_rad_s": spec.speed_rad_s, "mean_torque_nm": spec.mean_torque_nm,
            "dof": dof, "sampling": Sampling(sampling).value, "seed": seed,
            "chunks": len(chunks), "scheduler": "local" if client is None else "dask",
            "scales": {d.symbol: d.scale.value for d in space.dimensions}}
    if speeds:
        meta["speed_range_rad_s"] = f"{speeds[0]:g}..{speeds[-1]:g} ({len(speeds)} speeds)"
    return SweepResult(values, metrics, meta)


def _check_used(space: DesignSpace, gear: int) -> None:
    """Refuse a varied parameter the sweep's grounded model (Eqs. 16-18) does not use: the
    vehicle's (mV, rT, ...) and the ratios of the gears not engaged."""
    from ...parameters.symbols import VEHICLE_SYMBOLS

    for d in space.dimensions:
        unused = d.symbol in VEHICLE_SYMBOLS or (
            d.symbol.startswith("gear") and d.symbol != f"gear{gear}")
        if unused:
            raise InputError(f"the sweep's model (vehicle grounded, gear {gear}) does not "
                             "use this parameter", field="--vary", value=d.symbol)


def _check_used_driveline(d, space: DesignSpace, gear: int) -> None:
    """Refuse a varied value of driveline ``d`` that its grounded model (vehicle node
    held, Eq. 16) does not use: the road load's, the vehicle's inertia, the ratios of
    the gears not engaged, parameters no element names."""
    vehicle = d.roles.vehicle
    used = set()
    for i in d.inertias:
        if i.name != vehicle:
            used.add(i.inertia)
    for e in (*d.shafts, *d.meshes):
        used.update(vars(e).values())
    if d.gears:
        used.add(d.gears.parameter)
        used.add(d.gears.ratios[gear - 1])
    for dim in space.dimensions:
        if dim.symbol not in used:
            raise InputError(f"the sweep's model (vehicle grounded, gear {gear}) does not "
                             f"use this value of driveline {d.name!r}", field="--vary",
                             value=dim.symbol)


def _bounded_chunk(space: DesignSpace, n_samples, sampling, chunk_size: int,
                   spec: ChunkSpec) -> int:
    """Refuse a sweep whose design table is above the memory limit
    (:mod:`dctvib.limits`), and lower ``chunk_size`` so that one chunk's speed-range
    solve stays within half of it (results do not depend on the chunking)."""
    from ...limits import check_memory, estimate_designs, estimate_steady_state, memory_limit_bytes
    from ...presets import powertrain

    if isinstance(n_samples, bool) or not isinstance(n_samples, int | np.integer) \
            or n_samples < 1:
        raise InputError("must be a positive integer", field="samples", value=n_samples)
    d = len(space.dimensions)
    n_designs = float(n_samples) ** d if Sampling(sampling) is Sampling.GRID else n_samples
    what = (f"{n_samples} (grid: {n_samples}^{d} = {n_designs:.3g} designs)"
            if Sampling(sampling) is Sampling.GRID and d > 1 else n_samples)
    check_memory("samples", what, estimate_designs(n_designs, d + 40),
                 "give fewer samples")
    from ...excitation.engine_batch import EngineBatch
    from ...limits import check_work, estimate_design_sweep_work

    n = powertrain(spec.model, spec.params, spec.gear, "grounded").system.n
    S = len(spec.speed_range_rad_s)
    eb = EngineBatch.of(spec.engine, None)
    M = max(int(round(max(e.orders) / e.fundamental_order())) for e in eb.engines)
    check_work("samples", what, estimate_design_sweep_work(n_designs, 1 + S, eb.n_orders,
                                                           n, M),
               "give fewer samples" + (" or speeds" if S else ""))
    if not spec.speed_range_rad_s:
        return chunk_size
    from ...limits import estimate_extremes_grid

    # per design: its solves and trigonometric coefficients; once per chunk: the largest
    # chunk of the peak-to-peak grid
    per_design = estimate_steady_state(S, eb.n_orders, n, M) - estimate_extremes_grid(S * n, M)
    fixed = estimate_extremes_grid(float("inf"), M)
    budget = 0.5 * memory_limit_bytes() - fixed
    check_memory("speed_range", f"{S} speeds", 2.0 * (per_design + fixed),
                 "give fewer speeds")
    return int(max(1, min(chunk_size, budget // per_design)))


#: The sources a sweep's metrics depend on beyond its inputs (folders: their ``*.py``).
_CODE = ("model", "parameters", "presets", "excitation", "results", "linear", "linear/design_sweep",
         "limits.py")


def _fingerprint(spec: ChunkSpec, space: DesignSpace, n_samples, sampling, seed,
                 chunk_size, n_designs) -> dict:
    """What makes two sweeps the same (the identity of a chunk store and of its chunks):
    the inputs, the dctvib version and a SHA-256 of the code that computes the metrics
    (``_CODE``; the store's own file left out, it does not change a number)."""
    from ... import __version__
    from ...files import source_fingerprint
    from ...presets import powertrain

    eng = spec.engine
    values = powertrain(spec.model, spec.params, spec.gear, "grounded").parameters.values
    model, file = spec.model, {}
    if not isinstance(model, str):  # a driveline: its file and a hash of its content
        import hashlib

        from ...driveline import export_driveline

        digest = hashlib.sha256(export_driveline(model).encode()).hexdigest()
        # the file's name, not its path (the refusal's line stays short enough to name it)
        name = Path(model.origin).name if model.origin else model.name
        file = {"driveline": f"{name} (content sha256 {digest[:16]})"}
        model = model.name
    return {
        "dctvib_version": __version__,
        "code": source_fingerprint(_CODE, skip=("store.py",)),
        "model": model, **file, "params": spec.params, "gear": spec.gear,
        "parameter_values": {k: float(v) for k, v in sorted(values.items())},
        "engine": {"name": eng.name, "orders": [float(x) for x in eng.orders],
                   "amplitudes": [float(x) for x in eng.amplitudes],
                   "phases": [float(x) for x in eng.phases]},
        "speed_rad_s": spec.speed_rad_s, "mean_torque_nm": spec.mean_torque_nm,
        "dof": spec.dof, "speed_range_rad_s": list(spec.speed_range_rad_s),
        "range_engines": [[float(a) for a in e.amplitudes] + [float(p) for p in e.phases]
                          for e in spec.range_engines],
        "fixed": dict(spec.fixed),
        "space": [{"symbol": d.symbol, "low": d.low, "high": d.high,
                   "scale": d.scale.value} for d in space.dimensions],
        "samples": int(n_samples), "sampling": Sampling(sampling).value, "seed": seed,
        "chunk_size": int(chunk_size), "designs": int(n_designs),
    }
