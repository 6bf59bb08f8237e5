"""The report's ensemble-verdict sections: the headline summary uses the ensemble labels."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from dctvib.findings.all_verdicts import (  # noqa: E402
    COMPARATIVE,
    NONLINEAR_FINDINGS,
)
from dctvib.findings.ensemble_findings import EXTRA_FINDINGS  # noqa: E402
from dctvib.findings.verdicts import FINDINGS  # noqa: E402
from dctvib.reporting.document import ReportContext  # noqa: E402
from dctvib.reporting.sections import SECTIONS, robustness, summary  # noqa: E402


def test_summary_is_first_and_uses_the_ensemble_labels():
    assert SECTIONS[0] is summary.build
    ctx = ReportContext(params="walker2014-table1-fit")
    head = summary.build(ctx)
    ev = ctx.cache[robustness.KEY]
    keys = [v.key for v in ev["verdicts"].findings]
    # every linear study, the extra batched findings, the nonlinear ones from the cache
    assert keys[:len(FINDINGS)] == list(FINDINGS)
    assert set(EXTRA_FINDINGS) <= set(keys)
    assert set(NONLINEAR_FINDINGS) <= set(keys), ev["nonlinear_note"]
    # the headline lists every evaluated finding with its label; the findings themselves
    # (labelled by robustness.attach) stay in their sections, counted once
    assert not head.findings
    table = {t.name: t.frame for t in head.tables}["summary_robustness"]
    assert len(table) == len(keys)
    for (_, r), v in zip(table.iterrows(), ev["verdicts"].findings, strict=True):
        # in the report's one vocabulary: the verdict, and the ensemble as its basis
        want = {"robust: holds in all": "borne out", "robust: fails in all": "not borne out"}
        assert r.verdict == want.get(v.label, "parameter-dependent"), (r.verdict, v.label)
        assert r.basis.endswith("consistent parameter set" if v.label.startswith("robust")
                                else "consistent parameter sets, not others")
        assert r.holds_in_sets == v.count
        assert r.n_sets == v.holds.size
    sec = robustness.build(ctx)                       # reuses the cached evaluation
    assert ctx.cache[robustness.KEY] is ev
    rows = {t.name: t.frame for t in sec.tables}["ensemble_verdicts"]
    assert list(rows.finding) == keys
    assert set(rows.section) >= {"forced-response", "campbell", "transient", "design-sweep",
                                 "engine-phases", "nonlinear-dampers"}
    other = {t.name: t.frame for t in sec.tables}["findings_without_ensemble"]
    assert {"holds by construction", "independent of the unknown parameters"} <= set(
        other.label)
    assert set(rows.robustness) <= {"robust: holds in all", "robust: fails in all",
                                    "parameter-dependent"}
    plt.close("all")


def test_attach_sets_label_and_consistent_holds():
    from dctvib.reporting.document import Finding

    ctx = ReportContext(params="walker2014-table1-fit")
    ev = robustness.ensemble_verdicts(ctx)
    for v in ev["verdicts"].findings:
        f = robustness.attach(ctx, Finding("s", "e.", True), v.key)
        assert f.verdict == v.label
        assert f.holds is robustness.holds_of_label(v.label)
        assert f"holds in {v.count} of {v.holds.size}" in f.evidence
        # the comparative findings (dual against single) say how the sets pair members
        assert (robustness.pairing(ev["ensembles"]) in f.evidence) == (v.key in COMPARATIVE)
    f = robustness.attach(ctx, Finding("s", "e.", True), "no-such-finding")
    assert f.verdict is None and f.holds is True and f.evidence == "e."


def test_sections_carry_the_ensemble_labels():
    from dctvib.findings.verdicts import FINDINGS as LINEAR
    from dctvib.reporting.sections import forced_response

    ctx = ReportContext(params="walker2014-table1-fit")
    ev = robustness.ensemble_verdicts(ctx)
    sec = forced_response.build(ctx)
    labelled = {f.statement: f for f in sec.findings if f.verdict}
    by_key = {v.key: v for v in ev["verdicts"].findings}
    assert len(labelled) >= len(LINEAR)
    for key in forced_response.ENSEMBLE_KEYS:
        v = by_key[key]
        f = next(f for f in sec.findings if f"holds in {v.count} of {v.holds.size}"
                 in f.evidence and f.verdict == v.label)
        assert f.holds is robustness.holds_of_label(v.label)
    plt.close("all")
