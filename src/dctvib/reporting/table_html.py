"""A report table as the page shows it: human headers and numbers, transposed, split or
collapsed to fit the page (the CSV beside it keeps every column at full precision)."""

from __future__ import annotations

import html

__all__ = ["table_html", "LONG_TABLE_ROWS", "WIDE_TABLE_COLUMNS", "TRANSPOSE_MAX_ROWS",
           "SPLIT_TABLE_COLUMNS"]

#: Tables longer than this are collapsed in a ``<details>`` element (CSV linked).
LONG_TABLE_ROWS = 25
#: A table with more columns than this and at most :data:`TRANSPOSE_MAX_ROWS` rows is
#: shown transposed (one row per column); any other wide table is set in smaller type
#: with its headers wrapped (the page's CSS), and split as below, to fit the page's
#: 1 100 px (``tests/test_report_browser.py`` checks that no table scrolls).
WIDE_TABLE_COLUMNS = 9
TRANSPOSE_MAX_ROWS = 3
#: A table with more columns than this is shown as several tables of at most this many,
#: each repeating the first column (the CSV keeps them together).
SPLIT_TABLE_COLUMNS = 16


def table_html(t) -> dict:
    """One table as the page shows it: human headers and numbers (:mod:`.format`),
    transposed when wide and short, split into blocks of columns when wider than the
    page, collapsed when long; only ``t.shown`` columns if given (the CSV keeps all)."""
    from .format import format_frame

    frame = format_frame(t.frame if t.shown is None else t.frame[list(t.shown)])
    transposed = frame.shape[1] > WIDE_TABLE_COLUMNS and len(frame) <= TRANSPOSE_MAX_ROWS
    if transposed:
        shown = frame.T.reset_index()
        shown.columns = ["Quantity"] + [f"Row {i + 1}" for i in range(len(frame))]
    else:
        shown = frame
    wide = shown.shape[1] > WIDE_TABLE_COLUMNS  # smaller type, headers wrapped (CSS)
    n = shown.shape[1]
    if n > SPLIT_TABLE_COLUMNS:
        step = SPLIT_TABLE_COLUMNS - 1
        blocks = [[0, *range(k, min(k + step, n))] for k in range(1, n, step)]
    else:
        blocks = [list(range(n))]
    parts = []
    for b in blocks:
        caption = t.caption if len(blocks) == 1 else (
            f"{t.caption} (columns {b[1] + 1}-{b[-1] + 1} of {n}, with the first)")
        body = shown.iloc[:, b].to_html(index=False, border=0, escape=True,
                                        classes="wide" if wide else None)
        cut = body.index(">") + 1
        parts.append(body[:cut] + f"<caption>{html.escape(caption)}</caption>" + body[cut:])
    body = "\n".join(parts)
    return {"name": t.name, "caption": t.caption, "rows": len(t.frame),
            "long": len(t.frame) > LONG_TABLE_ROWS, "transposed": transposed,
            "html": body}
