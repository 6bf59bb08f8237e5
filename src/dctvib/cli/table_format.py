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
    """A copy of the DataFrame ``df`` as strings (:func:`format_cell_column` for each
    column)."""
    import pandas as pd

    return pd.DataFrame({c: format_cell_column(df[c].tolist(), floatfmt) for c in df.columns},
                        index=df.index, columns=df.columns)


def _width() -> int:
    return shutil.get_terminal_size((FALLBACK_WIDTH, 24)).columns


def _columns(table) -> dict[str, list]:
    """``table`` (a DataFrame, a mapping of column name to values, or a list of row
    mappings, a key missing in a row as None) as column name -> list of values."""
    if isinstance(table, list):
        names: dict[str, None] = {}
        for row in table:
            names.update(dict.fromkeys(row))
        return {str(c): [row.get(c) for row in table] for c in names}
    if isinstance(table, dict):
        return {str(c): list(v) for c, v in table.items()}
    return {str(c): table[c].tolist() for c in table.columns}


def _layout(columns: dict[str, list[str]], names: list[str]) -> str:
    """Columns of text as ``DataFrame.to_string(index=False)`` lays them out: each column
    as wide as its widest cell or name, everything right-aligned, one space between
    columns (tests/test_cli_tables.py compares the two)."""
    widths = [max(len(n), *(len(v) for v in columns[n])) for n in names]
    rows = zip(*(columns[n] for n in names), strict=True)
    lines = [" ".join(n.rjust(w) for n, w in zip(names, widths, strict=True))]
    lines += [" ".join(v.rjust(w) for v, w in zip(row, widths, strict=True)) for row in rows]
    return "\n".join(lines)


def render_table(df, floatfmt: str = "{:.6g}", width: int | None = None) -> str:
    """The text of ``df`` (a DataFrame, a mapping of column name to values, or a list of
    row mappings) as :func:`dctvib.cli.output.emit_table` prints it (see the module
    docstring); ``width`` in characters (default: the terminal's). No pandas is needed
    (it costs a command 0.3-0.9 s of start-up)."""
    width = width or _width()
    values = _columns(df)
    names = list(values)
    n_rows = len(next(iter(values.values()), []))
    if not n_rows:  # pandas' own wording of an empty table
        import pandas as pd

        return pd.DataFrame(values).to_string(index=False)
    text = {c: format_cell_column(v, floatfmt) for c, v in values.items()}
    plain = _layout(text, names)
    if _widest(plain) <= width or len(names) < 2:
        return plain
    if n_rows <= TRANSPOSE_MAX_ROWS:
        shown = {"column": names}
        shown.update({f"row {i + 1}": [text[c][i] for c in names] for i in range(n_rows)})
        return _fold(shown, width)  # its rows folded too if still wider than the terminal
    return _fold(text, width)


def _widest(block: str) -> int:
    return max((len(line) for line in block.splitlines()), default=0)


def _fold(text: dict[str, list[str]], width: int) -> str:
    """Blocks of columns that fit ``width``, each with the first column as its key (one
    block when the whole table fits)."""
    key, *rest = list(text)
    blocks, block = [], []
    for c in rest:
        if block and _widest(_layout(text, [key, *block, c])) > width:
            blocks.append(block)
            block = [c]
        else:
            block.append(c)
    blocks.append(block)
    return "\n\n".join(_layout(text, [key, *b]) for b in blocks)
