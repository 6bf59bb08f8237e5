"""``dctvib rattle``: gear rattle of meshes with backlash, by event-located time
integration, next to the linear model's torque-reversal check."""

from __future__ import annotations

import math

import click

from ...errors import InputError
from ...files import atomic_write
from ...progress import Progress
from ..engine_names import ENGINE_METAVAR, engine_help
from ..mesh_option import mesh_option, parse_meshes
from ..options import format_option, model_options, parse_sets, quiet_option
from ..output import check_output_path, emit_csv, emit_json, emit_table, plot_to_file
from ..units import SPEED

__all__ = ["rattle_cmd"]


@click.command("rattle")
@model_options(grounded_flag=False)
@mesh_option
@click.option("--engine", "engine_name", default="inline4", show_default=True,
              metavar=ENGINE_METAVAR,
              help=engine_help("its order spectrum at --speed and --torque"))
@click.option("--speed", "speed", type=SPEED, default=100.0, show_default=True,
              metavar="RAD_S|Nrpm", help="Engine speed Omega, rad/s (or 1500rpm).")
@click.option("--torque", "torque", type=float, default=100.0, show_default=True,
              metavar="NM", help="Mean engine torque T_E0, N m.")
@click.option("--duration", "duration", type=float, default=1.0, show_default=True,
              metavar="S", help="Simulated time, s.")
@click.option("--settle", "settle", type=float, default=0.5, show_default=True,
              metavar="S", help="Metrics from this time on, s (the start transient left out;"
                                " at least one period of the lowest engine order before "
                                "--duration).")
@click.option("--out", "out", default=None, metavar="FILE.csv",
              help="Write the time series (twist, contact state), atomically.")
@click.option("--plot", "plot", default=None, metavar="FILE.png",
              help="Plot the relative mesh displacement against the clearance.")
@format_option(choices=("table", "json", "csv"))
@quiet_option
def rattle_cmd(model, params, gear, sets, meshes, engine_name, speed, torque, duration,
               settle, out, plot, fmt, quiet):
    """Rattle of the meshes given --mesh NAME:backlash=RAD (vehicle free, road load at
    the incline that balances the mean torque)."""

    from ...analysis.rattle import rattle
    from ...analysis.torque_reversal import torque_reversal
    from ...analysis.transient import operating_point, powertrain_loads
    from ...presets import powertrain

    check_output_path(out, "--out", (".csv",))
    check_output_path(plot, "--plot", (".png", ".pdf", ".svg"))
    if not (math.isfinite(duration) and duration > 0):
        raise InputError("must be finite and > 0 s", field="--duration", value=duration)
    if not (math.isfinite(settle) and 0 <= settle < duration):
        raise InputError("must be >= 0 and below --duration", field="--settle", value=settle)
    specs = parse_meshes(meshes)
    if not any(isinstance(s, dict) and s.get("backlash", 0) > 0 for s in specs.values()):
        raise InputError("give at least one mesh with backlash, e.g. --mesh i1:backlash=0.001",
                         field="--mesh", value=list(meshes))
    pt = powertrain(model, params, gear, "free", parse_sets(sets), specs)
    op = operating_point(pt, speed=speed, torque=torque, balance="incline")
    loads = powertrain_loads(pt, engine_name, speed=speed, torque=torque, incline=op.incline)
    _check_window(engine_name, speed, torque, duration, settle)
    with Progress("rattle", duration, "s simulated", quiet=quiet) as bar:
        res = rattle(pt.system, loads, duration, initial="periodic",
                     sample_interval=min(2e-4, duration / 2000), progress=bar)
    metrics = res.metrics(t_from=settle)
    lin = torque_reversal(powertrain(model, params, gear, "grounded", parse_sets(sets)),
                          engine_name, speed, torque)
    if out is not None:
        df = res.to_dataframe()
        atomic_write(out, lambda tmp: df.to_csv(tmp, index=False), field="--out")
    if plot is not None:
        plot_to_file(res.plot, plot)
    payload = {"model": model, "gear": gear, "engine": engine_name, "speed_rad_s": speed,
               "mean_torque_nm": torque, "duration_s": duration, "settle_s": settle,
               "incline_rad": op.incline, "meshes": metrics.to_dict(orient="records"),
               "linear_torque_reversal": lin.as_dict(), "solver": res.stats}
    if fmt == "json":
        emit_json(payload)
    elif fmt == "csv":
        emit_csv(metrics)
    else:
        click.echo(f"{pt.description}, gear {gear}, {engine_name}, {torque:g} N m, "
                   f"{speed:g} rad/s, {duration:g} s (metrics from {settle:g} s)")
        emit_table(metrics)
        rev = lin.reversing
        click.echo("linear model (rigid meshes): torque reverses in " + (
            ", ".join(rev) if rev else "no coupling or mesh"))



def _check_window(engine_name, speed: float, torque: float, duration: float,
                  settle: float) -> None:
    """:func:`dctvib.analysis.rattle.result.check_metrics_window` of the engine's orders
    at ``speed`` (rad/s) and ``torque`` (N m)."""
    from ...analysis.rattle.result import check_metrics_window
    from ...excitation import engine

    orders = engine(engine_name, speed=speed, torque=torque).orders
    check_metrics_window(orders, speed, duration, settle, ("--duration", "--settle"))
