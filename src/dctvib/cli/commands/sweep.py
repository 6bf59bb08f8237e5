"""``dctvib sweep``: thousands of designs through the grounded model, batched, with
rank-correlation sensitivities; optionally on a dask.distributed cluster."""

from __future__ import annotations

import math
from pathlib import Path

import click

from ...errors import InputError
from ...linear.design_sweep import DesignSpace, Dimension, Sampling, design_sweep
from ...parameters import DEFAULT_SET
from ...progress import Progress
from ..options import driveline_into_model, format_option, parse_range, parse_sets, quiet_option
from ..output import atomic_write_bytes, check_output_path, emit_json, emit_table, plot_to_file
from ..units import SPEED
from ..vehicle_option import grounded_only_vehicle_option
from .response import engine_option, torque_option


def _gear_parameter(model) -> str:
    """The parameter the engaged gear sets (the paper's i1)."""
    if isinstance(model, str):
        return "i1"
    return model.roles.gear_ratio or (model.gears.parameter if model.gears else "i1")


def _gear_ratio_name(model, gear: int) -> str | None:
    """The parameter holding gear ``gear``'s ratio in the gear table (the paper's
    ``gear4``, a driveline's ``[gears] ratios`` entry); None for a number there."""
    table = None if isinstance(model, str) else model.gears
    if table is None:
        return f"gear{gear}"
    ratio = table.ratios[gear - 1]
    return ratio if isinstance(ratio, str) else None


def sweep_label(gear: int, fixed: dict, space: DesignSpace, ratio_key: str = "i1",
                gear_key: str | None = None) -> str:
    """What the header says about the gear: ``gear 4`` unless the gear's parameter
    ``ratio_key`` (the paper's i1) or the gear table's ratio ``gear_key`` of that gear
    (:func:`_gear_ratio_name`: the paper's gear4, a driveline's own name) is varied
    (``varying K1, i1``) or fixed by --set (``i1 = 2 (custom)``); the varied parameters
    are always named."""
    varied = list(space.symbols)
    gkey = gear_key
    ratio = next((k for k in (ratio_key, gkey) if k is not None and k in varied), None)
    if ratio is not None:
        head = f"{ratio} varied (gear {gear} not used)"
    elif ratio_key in fixed or gkey in fixed:
        v = fixed.get(ratio_key, fixed.get(gkey))
        head = f"{ratio_key} = {float(v):g} (custom)"
    else:
        head = f"gear {gear}"
    return f"{head}, varying {', '.join(varied)}"


@click.command()
@click.option("--model", type=click.Choice(["single", "dual"]), default="single",
              show_default=True, help="Transmission: single or dual lay-shaft.")
@click.option("--driveline", "driveline", default=None, metavar="FILE",
              help="A driveline file or shipped name (dctvib driveline list) instead of "
                   "--model: --vary and --set then name its values as in the file (a "
                   "[parameters] name, its gear parameter, a [vehicle] symbol given as "
                   "a number; an unknown name is refused listing them).")
@click.option("--params", default=None,
              help=f"Parameter set name or TOML file (values not varied; default "
                   f"{DEFAULT_SET}; refused with a --driveline that carries its own "
                   "values).")
@click.option("--gear", type=int, default=4, show_default=True,
              help="Engaged gear, 1-6; with --driveline a gear of its table (default: its "
                   "default gear).")
@grounded_only_vehicle_option
@click.option("--set", "sets", multiple=True, metavar="KEY=VALUE",
              help="Fix one parameter (SI units) for every design.")
@click.option("--vary", "vary", multiple=True, required=True,
              metavar="SYMBOL=LOW:HIGH[:log]",
              help="A varied parameter and its range (SI units), e.g. --vary "
                   "K1=500:50000:log; with --driveline a value named in the file.")
@click.option("--samples", type=click.IntRange(min=1), default=10_000, show_default=True,
              help="Number of designs (points per dimension with --sampling grid).")
@click.option("--sampling", type=click.Choice([s.value for s in Sampling]), default="lhs",
              show_default=True, help="Sampling plan.")
@click.option("--seed", type=int, default=0, show_default=True, help="Random seed.")
@engine_option
@click.option("--speed", type=SPEED, default=100.0, show_default=True, metavar="RAD_S|Nrpm",
              help="Operating engine speed, rad/s.")
@torque_option
@click.option("--speed-range", "speed_range", default=None, metavar="LOW:HIGH[:N]",
              help="Also the worst case over this engine speed range (rad/s).")
@click.option("--dof", default=None,
              help="Degree of freedom whose motion is the metric ('all': the "
                   "peak-to-peak of every DOF; default metric then on the synchronizer). "
                   "Default: the synchronizer (with --driveline: its first synchronizer's "
                   "hub, else its last DOF).")
@click.option("--metric", default=None,
              help="Metric to rank and plot (default: <dof>_acceleration_p2p_rad_s2).")
@click.option("--chunk", "chunk", type=click.IntRange(min=1), default=2048, show_default=True,
              help="Designs per batched call.")
@click.option("--scheduler", default=None, metavar="local|ADDRESS",
              help="Run chunks on dask.distributed: 'local' starts a local cluster, "
                   "otherwise the address of a running scheduler (tcp://host:8786).")
@click.option("--out", "out", default=None, metavar="FILE.csv|FILE.nc",
              help="Write every design and metric (CSV or netCDF).")
@click.option("--plot", "plot", default=None, metavar="FILE.png",
              help="Scatter of the metric against each varied parameter.")
@click.option("--store", "store", default=None, metavar="DIR",
              help="Write every completed chunk to this folder as it finishes (Parquet "
                   "files), so a killed run can be continued with --resume.")
@click.option("--resume", "resume", is_flag=True,
              help="Continue the sweep stored in --store DIR: verified chunks are read, "
                   "missing or corrupt ones computed (refused for another sweep's store).")
@format_option(choices=("table", "json"))
@quiet_option
@driveline_into_model
def sweep(model, params, gear, sets, vary, samples, sampling, seed, engine_name, speed,
          torque, speed_range, dof, metric, chunk, scheduler, out, plot, store, resume, fmt,
          quiet):
    """Sweep a design space: natural frequencies and the steady-state motion of a DOF."""
    driveline = None if isinstance(model, str) else model
    if params is None:
        params = DEFAULT_SET
    space = DesignSpace(tuple(Dimension.parse(v, driveline) for v in vary))
    fixed = parse_sets(sets)
    if driveline is not None:
        for key, value in fixed.items():
            driveline.check_value(key, value)
    hub = "synchronizer"
    if driveline is not None:
        from ...presets import powertrain
        from .simulate import hub_dof

        pt = powertrain(driveline, params, gear, "grounded", fixed)
        hub = hub_dof(pt, pt.system.dofs)
    dof = hub if dof is None else dof
    overlap = set(fixed) & set(space.symbols)
    if overlap:
        raise InputError("a parameter is both fixed (--set) and varied (--vary)",
                         field="--set", value=sorted(overlap)[0])
    speeds = parse_range(speed_range, "--speed-range", 40) if speed_range else None
    check_output_path(out, "--out", (".csv", ".nc"))
    check_output_path(plot, "--plot", (".png", ".pdf", ".svg"))
    if resume and not store:
        raise InputError("--resume needs --store DIR", field="--resume", value=True)
    bar = Progress("sweep", unit="chunk", quiet=quiet)

    def progress(done, total):
        bar.update(done, total)

    client = None
    cluster = None
    ok = False
    try:
        if scheduler:  # a checked address; one line if distributed is not installed
            from ...cluster import connect

            client, cluster = connect(scheduler, local_workers=None)
        result = design_sweep(model, space, samples, params=params, gear=gear,
                              engine=engine_name, speed=speed, torque=torque,
                              dof=dof, speed_range=speeds, sampling=sampling, seed=seed,
                              chunk_size=chunk, client=client, progress=progress,
                              fixed=fixed, store=store, resume=resume)
        ok = True
    finally:
        bar.close(failed=not ok)
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    metric = metric or f"{hub if dof == 'all' else dof}_acceleration_p2p_rad_s2"
    sens = result.sensitivity(metric)
    if out:
        if Path(out).suffix.lower() == ".csv":  # as check_output_path: x.CSV is a CSV
            atomic_write_bytes(out, result.to_dataframe().to_csv(index=False).encode(),
                               field="--out")
        else:
            atomic_write_bytes(out, result.to_xarray().to_netcdf(), field="--out")
    if plot:
        plot_to_file(lambda: result.plot(metric), plot)
    label = sweep_label(gear, fixed, space, _gear_parameter(model),
                        _gear_ratio_name(model, gear))
    if fmt == "json":
        df = result.to_dataframe()
        emit_json({"meta": dict(result.meta, gear_label=label,
                                varied=list(space.symbols)),
                   "n_designs": result.n_designs, "metric": metric,
                   "sensitivity": sens.to_dict(orient="records"),
                   "summary": {c: {"min": float(df[c].min()), "max": float(df[c].max()),
                                   "median": float(df[c].median())} for c in df.columns},
                   "best": result.best(metric, 5).to_dict(orient="records"),
                   "torque_reversal": _reversal_summary(result)})
        return
    what = f"{model} lay-shaft" if driveline is None else (driveline.label or driveline.name)
    click.echo(f"{result.n_designs} designs, {what}, {label}; "
               f"{result.meta['engine']} at {speed:g} rad/s ({speed * 30 / math.pi:.0f} "
               f"rpm), {torque:g} N m ({result.meta['chunks']} chunks, "
               f"{result.meta['scheduler']})")
    rev = _reversal_summary(result)
    if rev["designs_with_reversal"]:
        click.echo(f"torque reversal in {rev['designs_with_reversal']} of {result.n_designs} "
                   "designs (" + ", ".join(f"{k}: {v}" for k, v in rev["designs"].items()
                                           if v) + "): the mesh would separate; the "
                   "linear result is outside its validity there")
    click.echo(f"\nRank correlation with {metric}:")
    emit_table(sens[["parameter", "spearman_rho"]], floatfmt="{:+.3f}")
    click.echo(f"\nFive designs with the smallest {metric}:")
    emit_table(result.best(metric, 5))


def _reversal_summary(result) -> dict:
    """How many designs reverse torque, overall and per coupling or mesh (from the
    ``<element>_min_torque_nm`` and ``_max_torque_nm`` metrics: a change of sign)."""
    m = result.metrics
    per = {k[:-len("_min_torque_nm")]: int(((v < 0) & (m[k.replace("_min_", "_max_")] > 0))
                                           .sum())
           for k, v in m.items() if k.endswith("_min_torque_nm")}
    n = result.metrics.get("torque_reversals")
    return {"designs_with_reversal": int((n > 0).sum()) if n is not None else 0,
            "designs": per}
