"""Report section: the headline summary, one row per ensemble-evaluated finding with its
verdict in the report's one vocabulary (:class:`~dctvib.reporting.document.Verdict`) and
what it rests on (the findings themselves stay in their sections; the top of the page,
:mod:`dctvib.reporting.glance`, lists every finding once).

The verdicts come from the ensemble of parameter sets consistent with Table 1
(:mod:`.robustness`), not from the single shipped set.
"""

from __future__ import annotations

from ..document import Finding, ReportContext, Section, Table
from .robustness import ensemble_verdicts, holds_of_label, not_evaluated_rows, verdict_rows


def build(ctx: ReportContext) -> Section:
    """Headline: each finding of the paper over the consistent sets, with its verdict."""
    sec = Section("summary", "Headline summary")
    ev = ensemble_verdicts(ctx)
    rows = verdict_rows(ev)
    n = ev["n"]
    sec.paragraphs.append(
        f"Each finding is judged on all {n} parameter sets that reproduce Table 1 within its "
        "printed precision (section 'Robustness'), not on the shipped set alone. A finding "
        "that holds in every set is borne out, one that fails in every set is not borne "
        "out; one that holds for some plausible parameters and not for others is "
        "parameter-dependent: it is not a finding about the paper's data.")
    sec.paragraphs.append(
        "The report has one vocabulary of verdicts: borne out, not borne out, "
        "parameter-dependent, no verdict (numbers shown). Beside each verdict its basis "
        "says what it rests on: every consistent parameter set, some of them, the "
        "construction of the model, a search over the sets, or the shipped set alone "
        "(engagement, rattle, continuation curves and a few observations, for the cost of "
        "one time simulation per set); the second table lists those findings with the "
        "reason.")
    shown = rows[["section", "statement", "holds_in_sets", "n_sets"]].copy()
    labels = [Finding("", "", holds_of_label(r), r) for r in rows["robustness"]]
    shown["verdict"] = [f.category for f in labels]
    shown["basis"] = [f.basis for f in labels]
    shown["shipped_set_holds"] = rows["shipped_set_holds"]
    sec.tables.append(Table("summary_robustness", "The paper's findings over the consistent "
                            "parameter sets: verdict and basis", shown))
    sec.tables.append(Table("summary_not_per_set", "Findings without a per-set evaluation: "
                            "basis and reason",
                            not_evaluated_rows().rename(columns={"label": "basis"})))
    return sec


build.title = "Headline summary"
