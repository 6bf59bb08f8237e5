"""Report section: can one parameter set give Table 1 and Table 3? (joint search)

Reads the shipped joint-search results (``python -m dctvib.calibration.table3``)
and re-evaluates each stored set with the current code (one modal analysis each), so a
stale result is flagged rather than shown.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...calibration.table3 import COMMAND, I1_RANGE, load_stored
from ...findings.all_verdicts import BY_CONSTRUCTION
from ...parameters import paper_table
from ..document import Finding, ReportContext, Section, Table

MODELS = ("single", "dual")


def _undamped(table, model):
    t = paper_table(table, model)
    return t.frequency_hz / np.sqrt(1.0 - t.damping_ratio**2)


def interlacing_margins(model: str) -> pd.DataFrame:
    """Printed Tables 1/3 (undamped): how far each grounded frequency lies outside its
    interlacing interval, Hz (negative: inside), against the 0.5 Hz print precision."""
    free, grd = _undamped("table1", model), _undamped("table3", model)
    lo, hi = free[:len(grd)], free[1:len(grd) + 1]
    out = np.maximum(lo - grd, grd - hi)
    return pd.DataFrame({"model": model, "mode": np.arange(1, len(grd) + 1),
                         "lower_bound_free_hz": lo, "grounded_hz": grd,
                         "upper_bound_free_hz": hi, "outside_by_hz": out,
                         "violated_beyond_precision": out > 1.0})


def build(ctx: ReportContext) -> Section:
    """Reading 1 (same gear) proved impossible; reading 2 (another gear) searched."""
    sec = Section("table3-search", "Table 3 and Table 1 together: a joint search")
    sec.paragraphs.append(
        "Reading 1, the paper's: Table 3 is Table 1's model with the vehicle grounded in the "
        "same gear. Then every grounded undamped frequency lies between two consecutive free "
        "ones (interlacing), for any parameter values. The margins below are computed from "
        "the printed tables; a violation larger than the print precision (0.5 Hz on each "
        "value) rules the reading out for every parameter set.")
    margins = pd.concat([interlacing_margins(m) for m in MODELS], ignore_index=True)
    sec.tables.append(Table("table3_interlacing_margins", "Interlacing of the printed "
                            "Tables 1 and 3 (undamped, Hz)", margins))
    for m in MODELS:
        v = margins[(margins.model == m) & margins.violated_beyond_precision]
        sec.findings.append(Finding(
            f"{m} lay-shaft, reading 1: no parameter set reproduces Table 1 with the full "
            "model and Table 3 with the same model grounded in the same gear.",
            "; ".join(f"grounded mode {r.mode}: {r.grounded_hz:.1f} Hz outside "
                      f"[{r.lower_bound_free_hz:.1f}, {r.upper_bound_free_hz:.1f}] Hz by "
                      f"{r.outside_by_hz:.1f} Hz" for r in v.itertuples()) + ". This follows "
            "from the printed tables and the interlacing theorem, for every parameter set.",
            bool(len(v) > 0), BY_CONSTRUCTION if len(v) > 0 else None))
    stored = load_stored()
    sec.paragraphs.append(
        "Reading 2: Table 3 is the grounded model in another engaged gear (i1 free in "
        f"{I1_RANGE[0]:g}-{I1_RANGE[1]:g}), every other parameter as in Table 1's fourth-gear "
        "model. Search: every ensemble member times 181 values of i1 (one batched grounded "
        "modal analysis), then a joint least-squares fit of the 12 best candidates to both "
        "tables (20 targets; with or without the damping targets) within the ensemble's "
        f"bounds. Stored by '{COMMAND}' and re-evaluated here with the current code.")
    rows = []
    for s in stored:
        rows.append({"model": s["model"], "damping_targets": not s["frequencies_only"],
                     "grid_best_table3_error_tolerances": s["grid_best_error"],
                     "grid_best_i1": s["grid_best_i1"],
                     "joint_fit_error_tolerances": s["recomputed_error"],
                     "table1_error_tolerances": s["recomputed_table1_error"],
                     "table3_error_tolerances": s["recomputed_table3_error"],
                     "table1_damping_error_tolerances": s["damping_table1_error"],
                     "table3_damping_error_tolerances": s["damping_table3_error"],
                     "i1": s["parameters"]["i1"], "stored_matches_code": s["matches_code"],
                     **{f"table1_mode{k + 2}_hz": f for k, f in
                        enumerate(s["frequency_hz"][:5])},
                     **{f"table3_mode{k + 1}_hz": f for k, f in
                        enumerate(s["frequency_hz"][5:])}})
    df = pd.DataFrame(rows)
    sec.tables.append(Table("table3_joint_search", "Joint search, reading 2: the best set "
                            "per transmission (errors in tolerances; <= 1 reproduces)", df))
    for r in df.itertuples():
        ok = r.joint_fit_error_tolerances <= 1.0 + 1e-9
        what = "frequencies and damping ratios" if r.damping_targets else "frequencies only"
        stale = "" if r.stored_matches_code else " (stored result does not match the current " \
                                                 f"code: rerun '{COMMAND}')"
        gives = ("gives Table 1 in fourth gear and Table 3 grounded in another gear"
                 " (" if r.damping_targets else "gives the frequencies of Table 1 in fourth gear "
                 "and of Table 3 grounded in another gear (damping ratios not fitted; ")
        sec.findings.append(Finding(
            f"{r.model} lay-shaft, reading 2 ({what}): a parameter set within the bounds "
            f"{gives}search result, not a proof).",
            f"Best joint fit {r.joint_fit_error_tolerances:.3g} tolerances off (Table 1 "
            f"{r.table1_error_tolerances:.3g}, Table 3 {r.table3_error_tolerances:.3g}) with "
            f"i1 = {r.i1:.3f}; before the joint fit the best ensemble member was "
            f"{r.grid_best_table3_error_tolerances:.3g} tolerances off Table 3 at i1 = "
            f"{r.grid_best_i1:.3f}.{stale}{_unfitted(r)} An existence question, searched "
            "over every "
            "ensemble member (not a per-set verdict).", bool(ok) if r.stored_matches_code
            else None, "search over the ensemble"))
    return sec


def _unfitted(r) -> str:
    """For a frequency-only search: how far the set's damping ratios, left free, are from
    the printed ones (so a set found is not read as reproducing Table 1 as printed)."""
    if r.damping_targets:
        return ""
    if max(r.table1_damping_error_tolerances, r.table3_damping_error_tolerances) <= 1 + 1e-9:
        return " Its damping ratios, not fitted, are within the printed precision as well."
    return (f" Its damping ratios, left free, miss Table 1's by up to "
            f"{r.table1_damping_error_tolerances:.3g} tolerances and Table 3's by up to "
            f"{r.table3_damping_error_tolerances:.3g} (tolerance 0.05 percentage points), so "
            "it does not reproduce Table 1 as printed, whose damping ratios every ensemble "
            "member meets.")


build.title = "Table 3 and Table 1 together: a joint search"
