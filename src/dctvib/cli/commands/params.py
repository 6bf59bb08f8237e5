"""``dctvib params``: the parameter sets; ``params export NAME`` writes a full template."""

from __future__ import annotations

import json

import click

from ...parameters import DEFAULT_SET

__all__ = ["params_cmd", "export_toml"]


def _q(text: str) -> str:
    """A TOML basic string (JSON escapes are valid TOML escapes)."""
    return json.dumps(str(text), ensure_ascii=False)


def _entry_lines(key: str, entry) -> list[str]:
    from ...parameters import SYMBOLS

    sym = SYMBOLS[key]
    lines = [f"# {key}: {sym.meaning}, {sym.unit}; must be {sym.bound.value}"]
    parts = [f"value = {float(entry.value)!r}", f"unit = {_q(sym.unit)}",
             f"provenance = {_q(entry.provenance.value)}"]
    if entry.note:
        parts.append(f"note = {_q(entry.note)}")
    if getattr(entry, "source", ""):
        parts.append(f"source = {_q(entry.source)}")
    lines.append(f"{key} = {{ " + ", ".join(parts) + " }")
    return lines


def export_toml(name: str = DEFAULT_SET) -> str:
    """The complete, commented TOML of parameter set ``name`` (shipped name or path).

    Every parameter of both models, the gear ratios and the vehicle data with its value,
    SI unit, provenance and note, each preceded by a comment saying what it is. Loading
    the text back gives the same values, provenances and notes.
    """
    from ...parameters import load_parameter_set
    from ...parameters.symbols import GEAR_KEYS, MODEL_SYMBOLS, VEHICLE_SYMBOLS

    ps = load_parameter_set(name)
    out = [f"# dctvib parameter set {ps.name!r}, exported by `dctvib params export`.",
           "# Every value is in SI units (the unit field must stay the SI unit; values are",
           "# not converted). provenance: published, fitted, assumed, measured or",
           "# estimated; note and source are free text.",
           "# To change only a few values, start a new file with",
           f"#   extends = {_q(ps.name if ps.source == 'shipped' else ps.source)}",
           "# and copy just the entries you change under their [table].",
           "", "[meta]", f"name = {_q(ps.name)}", f"title = {_q(ps.title)}",
           f"citation = {_q(ps.citation)}", f"description = {_q(ps.description)}"]
    heads = {"single": "single lay-shaft transmission (Eqs. 1-6)",
             "dual": "dual lay-shaft transmission (Eqs. 7-12)"}
    for model in ("single", "dual"):
        out += ["", f"# The {heads[model]}; i1 comes from [gear_ratios].", f"[{model}]"]
        table = ps.tables[model]
        for key in MODEL_SYMBOLS[model]:
            if key in table:
                out += _entry_lines(key, table[key])
    out += ["", "# Engaged gear ratio i1 of each gear.", "[gear_ratios]"]
    for key in GEAR_KEYS:
        if key in ps.gear_ratios:
            out += _entry_lines(key, ps.gear_ratios[key])
    out += ["", "# Road load, Eq. 13.", "[vehicle]"]
    for key in VEHICLE_SYMBOLS:
        if key in ps.vehicle:
            out += _entry_lines(key, ps.vehicle[key])
    return "\n".join(out) + "\n"


@click.group("params")
def params_cmd():
    """Parameter sets: list the shipped ones, export one as a commented template."""


@params_cmd.command("list")
def list_cmd():
    """The shipped parameter sets, one a line."""
    from ...parameters import shipped_sets

    for name in shipped_sets():
        click.echo(name)


@params_cmd.command("export")
@click.argument("name", default=DEFAULT_SET)
@click.option("--out", "out", default=None, metavar="FILE",
              help="Write the TOML to FILE (atomically) instead of standard output.")
def export_cmd(name, out):
    """Write the complete, commented TOML of set NAME (a shipped name or a TOML path):
    every parameter with value, SI unit, provenance and a comment of what it is."""
    text = export_toml(name)
    if out is None:
        click.echo(text, nl=False)
        return
    from ..output import atomic_write_bytes, check_output_path

    path = check_output_path(out, "--out", (".toml",))
    atomic_write_bytes(path, text.encode("utf-8"), field="--out")
    click.echo(f"parameter set {name} written to {path}")
