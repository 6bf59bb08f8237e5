"""Writing command output: JSON (never NaN), CSV, aligned tables, atomic files."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import click
import numpy as np

from ..errors import InputError

__all__ = ["emit_json", "emit_table", "emit_csv", "to_jsonable", "atomic_write_bytes",
           "save_figure"]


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
    """Print a DataFrame as an aligned text table."""
    click.echo(df.to_string(index=False, float_format=lambda x: floatfmt.format(x)))


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename."""
    path = Path(path)
    if path.parent and not path.parent.exists():
        raise InputError("directory does not exist", field="output", value=str(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent or ".")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        _default_mode(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def save_figure(fig, path: str | Path) -> None:
    """Save a matplotlib figure atomically (format from the file extension)."""
    path = Path(path)
    if path.parent and not path.parent.exists():
        raise InputError("directory does not exist", field="--plot", value=str(path))
    suffix = path.suffix.lower().lstrip(".") or "png"
    if suffix not in ("png", "pdf", "svg"):
        raise InputError("plot file must end in .png, .pdf or .svg", field="--plot",
                         value=str(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix,
                               dir=path.parent or ".")
    os.close(fd)
    try:
        fig.savefig(tmp, format=suffix, dpi=120, bbox_inches="tight")
        _default_mode(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _default_mode(path: str) -> None:
    """Give a temporary file the permissions a plain ``open`` would (0666 minus umask)."""
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(path, 0o666 & ~umask)
