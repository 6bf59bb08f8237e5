"""Aligned text tables of the command line, formatted for a reader.

Each column is formatted as a whole: numbers with a fixed number of significant digits
(``{:.6g}`` unless the command asks otherwise), a value below ``ROUND_OFF`` of its
column's largest magnitude shown as 0 (``-2.3e-11`` beside ``1e5`` is round-off, not a
value), None and NaN as ``-``, whole-number columns without decimals. A table wider than
the terminal (``COLUMNS``, else the terminal's width, else 100 characters) is shown
transposed when it has at most :data:`TRANSPOSE_MAX_ROWS` rows (one line per column), or
else folded into blocks of columns that fit, each block repeating the first column (a
transposed table still too wide is folded the same way, its rows in blocks). The
full precision and every column stay in ``--format csv`` and ``--format json``.
"""

from __future__ import annotations

import math
import shutil

import numpy as np

from ..reporting.format import ROUND_OFF

__all__ = ["format_cell_column", "human_frame", "render_table", "TRANSPOSE_MAX_ROWS"]

#: A table wider than the terminal with at most this many rows is shown transposed.
TRANSPOSE_MAX_ROWS = 6
#: Width used when neither ``COLUMNS`` nor a terminal says (a pipe, a log file).
FALLBACK_WIDTH = 100


def _is_float(v) -> bool:
    return isinstance(v, float | np.floating) and not isinstance(v, bool | np.bool_)


def format_cell_column(values, floatfmt: str = "{:.6g}") -> list[str]:
    """One column as text: floats by ``floatfmt`` with round-off of the column shown as
    0 (in ``floatfmt`` when it is a fixed format such as ``{:+.3f}``), whole-number float
    columns as integers when ``floatfmt`` counts significant digits (``g``), None and NaN
    as ``-``, infinities as ``inf`` / ``-inf``, booleans and text as they are."""
    arr = list(values)
    finite = [float(v) for v in arr if _is_float(v) and math.isfinite(float(v))]
    scale = max((abs(v) for v in finite), default=0.0)
    # a fixed format the command asked for ("{:+.3f}") is kept for whole numbers and zero;
    # only a significant-digit format shows a whole-number column without decimals
    sig = floatfmt.rstrip("}").endswith("g")
    whole = sig and bool(finite) and all(v == round(v) and abs(v) < 1e15 for v in finite)
    zero = "0" if sig else floatfmt.format(0.0)
    out = []
    for v in arr:
        if v is None or (_is_float(v) and math.isnan(float(v))):
            out.append("-")
        elif _is_float(v):
            x = float(v)
            if math.isinf(x):
                out.append("inf" if x > 0 else "-inf")
            elif x == 0 or abs(x) < ROUND_OFF * scale:
                out.append(zero)
            elif whole:
                out.append(str(int(round(x))))
            else:
                out.append(floatfmt.format(x))
        elif isinstance(v, np.integer):
            out.append(str(int(v)))
        else:
            out.append(str(v))
    return out


def human_frame(df, floatfmt: str = "{:.6g}"):
    """A copy of ``df`` as strings (:func:`format_cell_column` for each column)."""
    import pandas as pd

    return pd.DataFrame({c: format_cell_column(df[c].tolist(), floatfmt) for c in df.columns},
                        index=df.index, columns=df.columns)


def _width() -> int:
    return shutil.get_terminal_size((FALLBACK_WIDTH, 24)).columns


def render_table(df, floatfmt: str = "{:.6g}", width: int | None = None) -> str:
    """The text of ``df`` as :func:`dctvib.cli.output.emit_table` prints it (see the
    module docstring); ``width`` in characters (default: the terminal's)."""
    width = width or _width()
    text = human_frame(df, floatfmt)
    plain = text.to_string(index=False)
    if _widest(plain) <= width or df.shape[1] < 2:
        return plain
    if len(df) <= TRANSPOSE_MAX_ROWS:
        shown = text.T.reset_index()
        shown.columns = ["column"] + [f"row {i + 1}" for i in range(len(df))]
        return _fold(shown, width)  # its rows folded too if still wider than the terminal
    return _fold(text, width)


def _widest(block: str) -> int:
    return max((len(line) for line in block.splitlines()), default=0)


def _fold(text, width: int) -> str:
    """Blocks of columns that fit ``width``, each with the first column as its key (one
    block when the whole table fits)."""
    key, rest = text.columns[0], list(text.columns[1:])
    blocks, block = [], []
    for c in rest:
        if block and _widest(text[[key, *block, c]].to_string(index=False)) > width:
            blocks.append(block)
            block = [c]
        else:
            block.append(c)
    blocks.append(block)
    return "\n\n".join(text[[key, *b]].to_string(index=False) for b in blocks)
