"""``dctvib models``: list presets and parameter sets with their provenance."""

from __future__ import annotations

import click

from ...parameters import MODEL_SYMBOLS, SYMBOLS, load_parameter_set, shipped_sets
from ...presets import PRESETS
from ..options import format_option
from ..output import emit_json


@click.command()
@format_option(choices=("table", "json"))
def models(fmt):
    """List the model presets and shipped parameter sets with provenance."""
    sets = []
    for name in shipped_sets():
        ps = load_parameter_set(name)
        table = {}
        for model in MODEL_SYMBOLS:
            table[model] = {sym: {"value": e.value, "unit": SYMBOLS[sym].unit,
                                  "provenance": e.provenance.value, "note": e.note}
                            for sym, e in ps.entries(model).items()}
        sets.append({"name": ps.name, "title": ps.title, "citation": ps.citation,
                     "description": ps.description, "parameters": table})
    presets = [{"model": k.value, "description": d} for k, (_, d) in PRESETS.items()]
    if fmt == "json":
        emit_json({"presets": presets, "parameter_sets": sets})
        return
    click.echo("Model presets (--model):")
    for p in presets:
        click.echo(f"  {p['model']:<8} {p['description']}")
        click.echo(f"  {'':<8} --vehicle free (default): the full model (Eqs. 1-12); "
                   "--vehicle grounded: the simplified model (Eqs. 16-18)")
    click.echo("\nParameter sets (--params NAME, or a TOML file of the same layout):")
    for s in sets:
        click.echo(f"  {s['name']}: {s['title']}")
        click.echo(f"    {s['description']}")
        click.echo(f"    cite: {s['citation']}")
        click.echo(f"    {'symbol':<8}{'single':>12}{'dual':>12}  {'unit':<10}"
                   f"{'provenance':<11}note")
        single, dual = s["parameters"]["single"], s["parameters"]["dual"]
        for sym in dict.fromkeys(list(single) + list(dual)):
            e = single.get(sym) or dual[sym]
            sv = f"{single[sym]['value']:.6g}" if sym in single else "-"
            dv = f"{dual[sym]['value']:.6g}" if sym in dual else "-"
            click.echo(f"    {sym:<8}{sv:>12}{dv:>12}  {e['unit']:<10}{e['provenance']:<11}"
                       f"{e['note']}")
