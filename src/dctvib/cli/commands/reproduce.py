"""``dctvib reproduce``: the main job, the reproduction report of Walker & Zhang (2014)."""

from __future__ import annotations

import click

from ...parameters import DEFAULT_SET
from ...reporting import build_report


@click.command()
@click.option("--out", "out", default="dctvib-report", show_default=True,
              help="Output folder (replaced when the new report is complete).")
@click.option("--params", "params", default=DEFAULT_SET, show_default=True,
              help="Parameter set name or TOML file.")
def reproduce(out, params):
    """Write the reproduction report: HTML page plus the CSV behind every table."""
    from ...parameters import load_parameter_set

    load_parameter_set(params)  # fail fast on a bad set, before any work
    result = build_report(out, params=params,
                          progress=lambda t: click.echo(f"  {t} ...", err=True))
    n_true = sum(1 for _, h in result.findings if h is True)
    n_false = sum(1 for _, h in result.findings if h is False)
    click.echo(f"report written to {result.path}/index.html "
               f"({len(result.files)} files; {len(result.findings)} findings checked: "
               f"{n_true} borne out, {n_false} not)")
