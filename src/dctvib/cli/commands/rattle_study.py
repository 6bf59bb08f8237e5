"""``dctvib rattle-study``: rattle of the paper's powertrains over engine speed (gears,
engines, dampers), with the change of element 4's response where the linear model's
torque reverses."""

from __future__ import annotations

import click

from ...errors import InputError
from ...progress import Progress
from ..options import format_option, parse_range, quiet_option
from ..output import check_output_path, emit_csv, emit_json, emit_table

__all__ = ["rattle_study_cmd"]

_MODELS = ("single", "dual")
_ENGINES = ("inline4", "inline6", "v8")
_DAMPERS = ("linear", "alt1", "alt2", "alt3", "alt4")


def _names(text: str, known: tuple[str, ...], field: str) -> tuple[str, ...]:
    out = tuple(t.strip() for t in text.split(",") if t.strip())
    bad = [t for t in out if t not in known]
    if not out or bad:
        raise InputError(f"expected a comma-separated list of {', '.join(known)}",
                         field=field, value=text)
    return out


def _gears(text: str, n: int = 6) -> tuple[int, ...]:
    try:
        out = tuple(int(t) for t in text.split(",") if t.strip())
    except ValueError:
        out = ()
    if not out or any(g < 1 or g > n for g in out):
        raise InputError(f"expected gears 1-{n}, comma-separated", field="--gears", value=text)
    return out


def _driveline_grid(driveline, params, gears, dampers):
    """(driveline, models, gears, dampers, params) of a --driveline study: refused with
    --models or --params (a driveline with its own values) given; its gears by default."""
    from ...driveline import load_driveline

    ctx = click.get_current_context()
    given = {k for k in ("models", "params", "gears", "dampers")
             if ctx.get_parameter_source(k) is click.core.ParameterSource.COMMANDLINE}
    if "models" in given:
        raise InputError("give --models or --driveline, not both", field="--driveline",
                         value=driveline)
    d = load_driveline(driveline)
    if "params" in given and d.parameter_set is None:
        raise InputError("the driveline carries its own values ([parameters])",
                         field="--params", value=params)
    n = max(d.n_gears, 1)
    out_gears = _gears(gears, n) if "gears" in given else tuple(range(1, n + 1))
    out_dampers = _names(dampers, _DAMPERS, "--dampers") if "dampers" in given else \
        ("linear",)
    if d.parameter_set is None:
        from ...parameters import DEFAULT_SET

        params = DEFAULT_SET  # its own values
    return d, (d.name,), out_gears, out_dampers, params


def _records(df) -> list[dict]:
    """Rows of ``df`` for JSON, NaN (a summary's median over no reversing point) as null."""
    return df.astype(object).where(df.notna(), None).to_dict(orient="records")


@click.command("rattle-study")
@click.option("--params", "params", default="walker2014-table1-fit", show_default=True,
              help="Shipped parameter set name or a TOML file.")
@click.option("--models", "models", default="single,dual", show_default=True,
              help="Transmissions, comma-separated.")
@click.option("--engines", "engines", default="inline4,inline6,v8", show_default=True,
              help="Table 2 engines, comma-separated.")
@click.option("--gears", "gears", default="1,2,3,4,5,6", show_default=True,
              help="Engaged gears, comma-separated.")
@click.option("--dampers", "dampers", default="linear,alt1,alt2,alt3,alt4",
              show_default=True, help="Dampers (Eqs. 20-21), comma-separated.")
@click.option("--speed-range", "speed_range", default=None, metavar="LOW:HIGH[:N]",
              help="Engine speeds, rad/s (or rpm); default ten speeds from 60 to 600 rad/s.")
@click.option("--driveline", "driveline", default=None, metavar="FILE",
              help="Study a driveline file or shipped name instead of --models: its gears "
                   "(all by default), the linear damper unless --dampers names others "
                   "(on its damper role), its meshes with backlash unless --meshes.")
@click.option("--meshes", "meshes", default=None, metavar="NAME,...",
              help="Meshes given the clearance (default: i1, on the dual also i3; with "
                   "--driveline its meshes with backlash).")
@click.option("--backlash", "backlash", type=float, default=None, metavar="RAD",
              help="Total clearance of each mesh, rad (ASSUMED; default 0.001, with "
                   "--driveline each mesh's own in the file).")
@click.option("--torque", "torque", type=float, default=100.0, show_default=True,
              metavar="NM", help="Mean engine torque T_E0, N m.")
@click.option("--duration", "duration", type=float, default=0.5, show_default=True,
              metavar="S", help="Simulated time per point, s.")
@click.option("--settle", "settle", type=float, default=0.2, show_default=True,
              metavar="S", help="Metrics from this time on, s.")
@click.option("--workers", "workers", type=click.IntRange(min=1, max=64), default=1,
              show_default=True, help="Worker processes.")
@click.option("--out", "out", default=None, metavar="FILE.csv",
              help="Write the study (CSV with a JSON header line), atomically.")
@format_option(choices=("table", "json", "csv"))
@quiet_option
def rattle_study_cmd(params, models, engines, gears, dampers, speed_range, driveline, meshes,
                     backlash, torque, duration, settle, workers, out, fmt, quiet):
    """Rattle over engine speed: meshes with a clearance (i1; dual also i3; or a
    --driveline's meshes), both transmissions (or the driveline), the engines, gears and
    dampers asked for; per point the contact-loss fraction, impacts/s, largest impact
    speed (rad/s), rattle index (W) and the first synchronizer hub's (element 4's) speed
    peak-to-peak with the clearance and with the meshes closed (rad/s), next to the
    linear model's minimum mesh torque (N m). Vehicle free at the balancing incline.
    """
    from ...timedomain.rattle.study import (
        RattleStudyGrid,
        rattle_study,
        study_meshes,
        write_study,
    )

    kw = {}
    if speed_range is not None:
        kw["speeds_rad_s"] = tuple(float(w) for w in parse_range(speed_range, "--speed-range",
                                                                  default_n=10))
    d = None
    if driveline is not None:
        d, model_names, gear_list, damper_list, params = _driveline_grid(
            driveline, params, gears, dampers)
    else:
        model_names = _names(models, _MODELS, "--models")
        gear_list, damper_list = _gears(gears), _names(dampers, _DAMPERS, "--dampers")
    if backlash is None and d is None:
        backlash = 1e-3
    if meshes is not None:
        kw["meshes"] = tuple(t.strip() for t in meshes.split(",") if t.strip())
    try:
        grid = RattleStudyGrid(models=model_names,
                               engines=_names(engines, _ENGINES, "--engines"),
                               gears=gear_list, dampers=damper_list,
                               backlash_rad=backlash, mean_torque_nm=torque,
                               duration_s=duration, settle_s=settle, **kw)
        for m in (d,) if d is not None else model_names:  # before any simulation
            study_meshes(m, grid)
    except InputError as e:
        options = {"backlash_rad": "--backlash", "mean_torque_nm": "--torque",
                   "duration_s": "--duration", "settle_s": "--settle", "meshes": "--meshes"}
        message = e.message
        for name, option in options.items():  # the metrics window names both
            message = message.replace(f" {name} ", f" {option} ")
        raise InputError(message, field=options.get(e.field, e.field), value=e.value) from None
    check_output_path(out, "--out", (".csv",))
    n = len(grid.cases())
    with Progress("rattle-study", float(n), "points", quiet=quiet) as bar:
        res = rattle_study(params, grid, workers=workers, progress=bar, driveline=d)
    if out:
        write_study(res, out)
    table = res.to_dataframe()
    if fmt == "json":
        emit_json({"params": res.params, "grid": grid.as_dict(),
                   "fingerprint": res.info["fingerprint"],
                   "points": _records(table), "summary": _records(res.summary())})
        return
    if fmt == "csv":
        emit_csv(table)
        return
    gap = "each mesh's own" if backlash is None else f"{backlash:g} rad"
    click.echo(f"Rattle study: {n} points ({d.name if d is not None else res.params}), "
               f"clearance {gap}, "
               f"{torque:g} N m; metrics from {settle:g} s to {duration:g} s")
    emit_table(res.summary())
