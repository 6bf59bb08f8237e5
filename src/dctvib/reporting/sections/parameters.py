"""Report section: the parameter values used, with provenance."""

from __future__ import annotations

import pandas as pd

from ...parameters import SYMBOLS, load_parameter_set
from ..document import ReportContext, Section, Table


def build(ctx: ReportContext) -> Section:
    """Table of every parameter for both models with unit, provenance and note."""
    ps = load_parameter_set(ctx.params)
    single, dual = ps.entries("single"), ps.entries("dual")
    rows = []
    for sym in dict.fromkeys(list(single) + list(dual)):
        e = single.get(sym) or dual[sym]
        rows.append({
            "symbol": sym, "unit": SYMBOLS[sym].unit, "meaning": SYMBOLS[sym].meaning,
            "single": single[sym].value if sym in single else float("nan"),
            "dual": dual[sym].value if sym in dual else float("nan"),
            "provenance": e.provenance.value, "note": e.note,
        })
    df = pd.DataFrame(rows)
    sec = Section("parameters", "Parameters")
    sec.paragraphs.append(
        f"Parameter set {ps.name}: {ps.description} Citation: {ps.citation}. "
        "A blank cell means the symbol does not occur in that model. The engaged gear "
        "ratio i1 is the ratio of the selected gear (fourth, 1.0, unless stated).")
    shown = df.astype(object).where(df.notna(), "")
    sec.tables.append(Table("parameters", f"Parameter set {ps.name}", shown))
    return sec


build.title = "Parameters"
