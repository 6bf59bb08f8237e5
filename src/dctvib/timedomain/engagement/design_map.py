"""``engagement_map``: Monte Carlo statistics of the engagement over a grid of designs
(the Cartesian product of coordinates: operating point, gear, damper, synchronizer
values, ...), one :func:`.run.monte_carlo` a cell, optionally on dask.distributed."""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence

from ...errors import InputError
from .inputs import prepare
from .result import EngagementMap
from .run import monte_carlo

__all__ = ["engagement_map"]


def engagement_map(grid: Mapping[str, Sequence], samples: int = 200, seed: int = 0, *,
                   scheduler: str | None = None, progress=False,
                   **fixed) -> EngagementMap:
    """Monte Carlo statistics over the Cartesian product of ``grid``.

    Parameters
    ----------
    grid : mapping
        Coordinate -> values. Coordinates: ``model``, ``gear``, ``engine``, ``speed``
        (rad/s), ``torque`` (N m), ``actuator_force`` (N), ``damper`` (``linear``,
        ``alt1``-``alt4``), ``K1`` (N m/rad), ``C1`` (N m s/rad), ``harmonics`` (bool),
        ``synchronizer_role`` (a synchronizer of the driveline), and any synchronizer
        value name.
    samples, seed
        Monte Carlo per cell (the same seed in every cell: common random numbers).
    scheduler : str, optional
        ``local`` (a LocalCluster here) or the address of a dask.distributed scheduler
        (``tcp://HOST:PORT``): cells are evaluated there.
    progress : bool or callable
        ``progress(done, total)`` (cells) as each cell finishes; True: a
        :class:`dctvib.progress.Progress` line on standard error.
    **fixed
        Values held fixed (same names as ``grid``, and ``powertrain``: a ready powertrain
        of any driveline, :func:`.inputs.prepare`).

    Returns
    -------
    EngagementMap
        One row per cell with ``premature_unblock_probability``, ``clash_probability``
        (and their 95 % Wilson interval ends ``..._low``, ``..._high``),
        ``sync_time_mean_s``, ``sync_time_p95_s``, ``friction_work_mean_j``, ...,
        ``min_cone_to_index_torque_ratio`` (the smallest lock ratio of the cell's
        engagements, signed: negative when the cone torque reversed and turned the ring
        toward unblocking, see :func:`.run.summarize`).
    """
    from ...validate import flag, integer
    from ...validate import seed as check_seed

    seed = check_seed(seed)
    samples = integer(samples, "samples", low=1, high=1_000_000)
    if not callable(progress):
        flag(progress, "progress")
    if scheduler is not None and not isinstance(scheduler, str):
        raise InputError("must be 'local' or a scheduler address (tcp://HOST:PORT)",
                         field="scheduler", value=scheduler)
    if not isinstance(grid, Mapping) or not grid:
        raise InputError("give a mapping of at least one coordinate to its values",
                         field="grid", value=grid)
    keys = list(grid)
    for k in keys:
        _check_grid_coord(k)
        if "powertrain" in fixed and k in ("model", "gear", "params", "vehicle"):
            raise InputError("the fixed powertrain sets it: vary it with powertrain "
                             "objects in separate maps", field="grid", value=k)
        v = grid[k]  # a list, tuple, range, array or Series of values
        if isinstance(v, str | bytes | Mapping) or not (hasattr(v, "__len__")
                                                         and hasattr(v, "__iter__")):
            raise InputError("must be a sequence of values", field=k, value=v)
        if len(grid[k]) == 0:
            raise InputError("needs at least one value", field=k, value=list(grid[k]))
    for k in fixed:
        _check_coord(k)
    cells = [dict(zip(keys, combo, strict=True)) for combo in
             itertools.product(*(list(grid[k]) for k in keys))]
    if len(cells) * samples > 5_000_000:
        raise InputError("more than 5 000 000 engagements; reduce the grid or samples",
                         field="samples", value=samples)
    from ...limits import check_work, estimate_engagements_work

    check_work("samples", f"{samples} x {len(cells)} cells",
               estimate_engagements_work(len(cells) * samples),
               "give fewer samples or cells")
    jobs = [(dict(fixed, **c), samples, seed) for c in cells]
    from contextlib import nullcontext

    from ...progress import Progress

    own = progress is True
    with (Progress("engage-map", len(jobs), "cells") if own else nullcontext()) as bar:
        report = bar if own else (progress or None)
        if scheduler:
            from ...cluster import client_for

            with client_for(scheduler, field="scheduler") as client:
                futures = client.map(_cell, jobs, pure=False)
                if report:  # in submission order (each future waited for in turn)
                    for k, f in enumerate(futures):
                        f.result()
                        report(k + 1, len(jobs))
                rows = client.gather(futures)
        else:
            rows = []
            for j in jobs:
                rows.append(_cell(j))
                if report:
                    report(len(rows), len(jobs))
    import pandas as pd

    table = pd.DataFrame([{**c, **r} for c, r in zip(cells, rows, strict=True)])
    return EngagementMap(table, {"coords": keys, "samples": samples, "seed": seed,
                                 "fixed": fixed})


_PREP = {"model", "gear", "engine", "speed", "torque", "target_gear", "vehicle", "damper",
         "powertrain", "synchronizer_role", "open_shaft"}
_SWITCH = {"harmonics", "drag"}


def _check_grid_coord(k):
    """A coordinate the grid may vary: a powertrain object is a fixed value only."""
    if k == "powertrain":
        raise InputError("a powertrain is a fixed value of the map (powertrain=...), not a "
                         "grid coordinate", field="grid", value=k)
    _check_coord(k)


def _check_coord(k):
    from ...synchronizer import SYNCHRONIZER_KEYS

    if k in _PREP or k in _SWITCH or k in ("actuator_force", "K1", "C1") or \
            k in SYNCHRONIZER_KEYS:
        return
    raise InputError("unknown map coordinate (model, gear, engine, speed, torque, "
                     "target_gear, vehicle, damper, synchronizer_role, powertrain, open_shaft, "
                     "harmonics, drag, actuator_force, K1, C1, or a synchronizer value)",
                     field="grid", value=k)


def _cell(job) -> dict:
    from ...synchronizer import SYNCHRONIZER_KEYS

    values, samples, seed = job
    kw = {k: v for k, v in values.items() if k in _PREP or k in _SWITCH}
    sync = {k: v for k, v in values.items() if k in SYNCHRONIZER_KEYS}
    if "actuator_force" in values:
        sync["actuator_force"] = values["actuator_force"]
    ov = {k: float(values[k]) for k in ("K1", "C1") if k in values}
    setup = prepare(**kw, sync_overrides=sync or None, overrides=ov or None)
    mc = monte_carlo(setup, samples, seed, compare=False)
    st = mc.statistics
    return {"premature_unblock_probability": st["premature_unblock_probability"],
            "premature_unblock_probability_low": st["premature_unblock_probability_ci95"][0],
            "premature_unblock_probability_high":
                st["premature_unblock_probability_ci95"][1],
            "clash_probability": st["clash_probability"],
            "clash_probability_low": st["clash_probability_ci95"][0],
            "clash_probability_high": st["clash_probability_ci95"][1],
            "sync_time_mean_s": st["sync_time_s"]["mean"],
            "sync_time_p95_s": st["sync_time_s"]["p95"],
            "friction_work_mean_j": st["friction_work_j"]["mean"],
            "friction_work_p95_j": st["friction_work_j"]["p95"],
            "dog_contact_slip_mean_rad_s": st["dog_contact_slip_rad_s"]["mean"],
            "min_cone_to_index_torque_ratio": st["min_lock_ratio"],
            "initial_slip_rad_s": float(setup.y0[setup.n + 3 + setup.n]
                                        - setup.y0[setup.n + 3 + setup.i4]),
            "target_inertia_kg_m2": setup.info["target_inertia_kg_m2"],
            "method": mc.info["method"]}

