"""The report's ensemble-verdict sections: the headline summary uses the ensemble labels."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from dctvib.analysis.calibration.verdicts import FINDINGS  # noqa: E402
from dctvib.reporting.document import ReportContext  # noqa: E402
from dctvib.reporting.sections import SECTIONS, robustness, summary  # noqa: E402


def test_summary_is_first_and_uses_the_ensemble_labels():
    assert SECTIONS[0] is summary.build
    ctx = ReportContext(params="walker2014-table1-fit")
    head = summary.build(ctx)
    ev = ctx.cache[robustness.KEY]
    assert len(head.findings) == len(FINDINGS)
    for f, v in zip(head.findings, ev["verdicts"].findings, strict=True):
        assert f.verdict == v.label
        assert f"holds in {v.count} of {v.holds.size} consistent sets" in f.evidence
        assert f.holds is (True if v.count == v.holds.size else False if v.count == 0
                           else None)
    sec = robustness.build(ctx)                       # reuses the cached evaluation
    assert ctx.cache[robustness.KEY] is ev
    rows = {t.name: t.frame for t in sec.tables}["ensemble_verdicts"]
    assert list(rows.finding) == list(FINDINGS)
    assert set(rows.robustness) <= {"robust: holds in all", "robust: fails in all",
                                    "parameter-dependent"}
    plt.close("all")
