"""``dctvib driveline draw``: the topology of a driveline as a stick diagram.

SOURCE is one of the paper's presets (``single``, ``dual``: :func:`dctvib.powertrain`),
a shipped driveline name or a driveline file (:func:`dctvib.load_driveline`);
the drawing is :func:`dctvib.plotting.driveline.draw_driveline`. The command is not
registered on its own: the ``driveline`` group adds it.
"""

from __future__ import annotations

import click

from ..vehicle_option import grounded_alias_option, resolve_vehicle, vehicle_option

__all__ = ["draw", "resolve_source", "SOURCES"]

#: The drivelines SOURCE names (the paper's presets, Walker & Zhang 2014 Figs. 4-5).
SOURCES = ("single", "dual")

#: Output formats of ``--out``, by file suffix.
SUFFIXES = (".png", ".svg", ".pdf")


def resolve_source(source: str, vehicle: str | None):
    """The network and roles of SOURCE: the paper's ``single`` / ``dual``, a shipped
    driveline name (``dctvib driveline list``) or a driveline file (vehicle held fixed
    with ``vehicle="grounded"``).

    Raises
    ------
    InputError
        If SOURCE names no driveline (one line naming it, with the shipped names).
    """
    from ...driveline import load_driveline, shipped_drivelines
    from ...errors import DctvibError, InputError
    from ...presets import powertrain

    if source in SOURCES:
        pt = powertrain(source, vehicle=vehicle or "free")
        return pt.network, pt.roles
    try:
        d = load_driveline(source)
    except DctvibError as exc:
        if "no such driveline" not in str(exc.message):
            raise  # a file that exists but is wrong: its own line (key, file, line)
        raise InputError("no such driveline (known: " + ", ".join(
            (*SOURCES, *shipped_drivelines())) + ", or a driveline file)", field="SOURCE",
            value=source) from None
    pt = d.powertrain(vehicle=vehicle or "free")
    return pt.network, pt.roles


@click.command("draw")
@click.argument("source", metavar="SOURCE")
@click.option("--out", "out", required=True, metavar="FILE",
              help="Drawing to write: FILE.png, FILE.svg or FILE.pdf (replaced only when "
                   "complete).")
@vehicle_option
@grounded_alias_option
def draw(source, out, vehicle, grounded_alias):
    """Draw the topology of driveline SOURCE (single, dual, a shipped driveline or a
    driveline FILE) as a stick diagram.

    Inertias as boxes (width growing with log J, kg m^2), shafts as springs (N m/rad)
    with a dashpot when damped, gear meshes as two gear discs, the engine's torque arrow,
    the vehicle, the torsional damper and each synchronizer on its hub.
    """
    from ...files import atomic_write
    from ..output import check_output_path

    path = check_output_path(out, "--out", SUFFIXES)  # before any work
    network, roles = resolve_source(source, resolve_vehicle(vehicle, grounded_alias))
    import matplotlib

    matplotlib.use("Agg")
    from ...plotting.driveline import draw_driveline

    fig = draw_driveline(network, roles)
    fmt = path.suffix.lower().lstrip(".")
    atomic_write(path, lambda tmp: fig.savefig(tmp, format=fmt, dpi=150), field="--out")
    click.echo(f"wrote {path}: {network.name}, {len(network.inertias)} inertias, "
               f"{len(network.couplings)} shafts, {len(network.gears)} gear meshes, "
               f"{len(roles.synchronizers)} synchronizers")
