"""Report section: the headline summary, one line per finding with its robustness label.

The labels come from the ensemble of parameter sets consistent with Table 1
(:mod:`.robustness`), not from the single shipped set.
"""

from __future__ import annotations

from ..document import Finding, ReportContext, Section, Table
from .robustness import ensemble_verdicts, verdict_rows


def build(ctx: ReportContext) -> Section:
    """Headline: each finding of the paper, robust or parameter-dependent."""
    sec = Section("summary", "Headline summary")
    ev = ensemble_verdicts(ctx)
    rows = verdict_rows(ev)
    n = ev["n"]
    sec.paragraphs.append(
        f"Each finding is judged on all {n} parameter sets that reproduce Table 1 within its "
        "printed precision (section 'Robustness'), not on the shipped set alone: robust "
        "findings hold in all sets (or in none); parameter-dependent ones hold for some "
        "plausible parameters and not for others, so they are not findings about the paper's "
        "data.")
    for r in rows.itertuples():
        holds = True if r.robustness.endswith("holds in all") else (
            False if r.robustness.endswith("fails in all") else None)
        sec.findings.append(Finding(
            r.statement, f"{r.robustness}: holds in {r.holds_in_sets} of {r.n_sets} "
            f"consistent sets (shipped set: {'holds' if r.shipped_set_holds else 'fails'}).",
            holds, r.robustness))
    sec.paragraphs.append(
        "Not evaluated over the ensemble: the Table 3 interlacing result (it follows from the "
        "printed Tables 1 and 3 alone, for every parameter set: section 'Table 3 and Table 1 "
        "together'), the design-sweep and nonlinear-damper findings (shown for the shipped "
        "set in their sections; the nonlinear ones also under three readings of Eq. 21, "
        "section 'Eq. 21 readings'). The unknown engine-order phases are swept in section "
        "'Engine-order phases'.")
    sec.tables.append(Table("summary_robustness", "Robustness of the paper's findings",
                            rows[["finding", "holds_in_sets", "n_sets", "robustness",
                                  "shipped_set_holds"]]))
    return sec


build.title = "Headline summary"
