"""Writing command output: JSON (never NaN), CSV, aligned tables, atomic files."""

from __future__ import annotations

import json
from pathlib import Path

import click
import numpy as np

from ..errors import InputError
from ..files import atomic_write, check_file_name, refuse_directory_name

__all__ = ["emit_json", "emit_table", "emit_csv", "to_jsonable", "atomic_write_bytes",
           "save_figure", "plot_to_file", "check_output_path"]


def to_jsonable(obj):
    """Convert numpy scalars/arrays recursively to plain Python for json."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    return obj


def emit_json(obj) -> None:
    """Print exactly one JSON object; refuses NaN/inf (a bug, never silent)."""
    click.echo(json.dumps(to_jsonable(obj), allow_nan=False))


def emit_csv(df) -> None:
    """Print a DataFrame as CSV."""
    click.echo(df.to_csv(index=False), nl=False)


def emit_table(df, floatfmt: str = "{:.6g}") -> None:
    """Print a DataFrame (or a list of row mappings, without pandas) as an aligned text
    table for a reader: significant digits, round-off as 0, None as ``-``, transposed or
    folded when wider than the terminal (:mod:`.table_format`)."""
    from .table_format import render_table

    click.echo(render_table(df, floatfmt))


def atomic_write_bytes(path: str | Path, data: bytes, field: str = "output") -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename; errors name
    ``field`` (the option, e.g. ``--out``)."""
    atomic_write(path, lambda tmp: Path(tmp).write_bytes(data), field=field)


def save_figure(fig, path: str | Path) -> None:
    """Save a matplotlib figure atomically (format from the file extension)."""
    refuse_directory_name(path, "--plot")
    path = Path(path)
    suffix = path.suffix.lower().lstrip(".") or "png"
    if suffix not in ("png", "pdf", "svg"):
        raise InputError("plot file must end in .png, .pdf or .svg", field="--plot",
                         value=str(path))
    atomic_write(path, lambda tmp: fig.savefig(tmp, format=suffix, dpi=120,
                                               bbox_inches="tight"), field="--plot")


def plot_to_file(draw, path: str | Path, title: str | None = None) -> None:
    """Run ``draw()`` (returning a Figure, as every result's ``plot()`` does, or an Axes
    or a sequence of them) on the Agg backend, set ``title`` on the first Axes, save the
    figure atomically to ``path`` and close it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..results.figure import figure_of

    fig = figure_of(draw())
    if title:
        fig.axes[0].set_title(title)
    try:
        save_figure(fig, path)
    finally:
        plt.close(fig)


def check_output_path(path: str | None, field: str, suffixes) -> Path | None:
    """An output file named by the user, checked before any work: its suffix is one of
    ``suffixes``, its name is not too long for the file system and its directory exists
    (None passes through).

    Raises
    ------
    InputError
        Naming ``field`` and the path.
    """
    if path is None:
        return None
    refuse_directory_name(path, field)
    p = Path(path)
    if p.suffix.lower() not in suffixes:
        raise InputError(f"file must end in {' or '.join(suffixes)}", field=field, value=path)
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise InputError("directory does not exist", field=field, value=path)
    check_file_name(p, field)
    return p
