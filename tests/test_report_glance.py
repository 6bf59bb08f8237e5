"""Issue 24 item 12: "Verdicts at a glance" is a glance.

It was 80 rows (about six screens) with 10 different labels under four counts, some
findings twice (each ensemble-evaluated finding in its own section and again in the
robustness section). Now: the four counts; the findings that matter most first (the
paper's headline findings, dctvib's engagement and rattle findings); the rest folded by
section; one vocabulary of labels (:class:`dctvib.reporting.document.Verdict`), each
verdict's basis beside it; each finding once.
"""

from __future__ import annotations

import re

import pytest

from dctvib.reporting.document import CATEGORIES, Finding, Section, Verdict
from dctvib.reporting.glance import HEADLINE_KEYS, glance, unique_findings

#: Every verdict text the sections give, with its label and basis.
TEXTS = [
    ("robust: holds in all", True, Verdict.BORNE_OUT, "every consistent parameter set"),
    ("robust: fails in all", False, Verdict.NOT_BORNE_OUT, "every consistent parameter set"),
    ("parameter-dependent", None, Verdict.PARAMETER_DEPENDENT,
     "some consistent parameter sets, not others"),
    ("holds by construction", True, Verdict.BORNE_OUT, "by construction"),
    ("fails by construction", False, Verdict.NOT_BORNE_OUT, "by construction"),
    ("independent of the unknown parameters", True, Verdict.BORNE_OUT,
     "independent of the unknown parameters"),
    ("search over the ensemble", False, Verdict.NOT_BORNE_OUT,
     "a search over the consistent parameter sets"),
    (None, True, Verdict.BORNE_OUT, "the shipped parameter set"),
    (None, False, Verdict.NOT_BORNE_OUT, "the shipped parameter set"),
    (None, None, Verdict.NO_VERDICT, "numbers shown"),
]


@pytest.mark.parametrize("text,holds,label,basis", TEXTS)
def test_every_verdict_text_maps_onto_the_four_labels(text, holds, label, basis):
    f = Finding("s", "e", holds, text)
    assert f.label is label and f.category == label.value in CATEGORIES
    assert f.basis == basis
    assert f.verdict_text == f"{label.value} ({basis})"


def test_the_four_labels_are_the_categories():
    assert CATEGORIES == ("borne out", "not borne out", "parameter-dependent", "no verdict")
    assert [v.value for v in Verdict] == list(CATEGORIES)


def _sections():
    a = Section("a", "Section A", findings=[
        Finding("K1 matters.", "e", True, "robust: holds in all", key="k1"),
        Finding("Plain.", "e", False),
        Finding("Rattle.", "e", True, headline=True)])
    b = Section("b", "Robustness", findings=[
        Finding("K1 matters.", "e", True, "robust: holds in all", key="k1", restated=True),
        Finding("Only here.", "e", None, "parameter-dependent", key="k2", restated=True),
        Finding("fig7.", "e", True, "robust: holds in all", key=HEADLINE_KEYS[0],
                restated=True)])
    return [a, b]


def test_each_finding_once_at_its_own_section():
    once = unique_findings(_sections())
    assert [(s.key, i) for s, i, _ in once] == [("a", 0), ("a", 1), ("a", 2), ("b", 1),
                                                 ("b", 2)]


def test_glance_counts_headline_first_and_the_rest_by_section():
    g = glance(_sections())
    assert g["total"] == 5
    assert g["counts"] == {"borne out": 3, "not borne out": 1, "parameter-dependent": 1,
                           "no verdict": 0}
    assert [r["anchor"] for r in g["headline"]] == ["a-finding-3", "b-finding-3"]
    assert [(grp["key"], [r["anchor"] for r in grp["rows"]]) for grp in g["groups"]] == [
        ("a", ["a-finding-1", "a-finding-2"]), ("b", ["b-finding-2"])]


def test_page_folds_the_rest_and_marks_restatements(tmp_path):
    from dctvib.reporting.builder import build_report

    secs = _sections()
    fns = []
    for s in secs:
        def build(ctx, s=s):
            return s
        build.title = s.title
        fns.append(build)
    res = build_report(tmp_path / "rep", sections=fns)
    page = (tmp_path / "rep" / "index.html").read_text(encoding="utf-8")
    top = page.split('<section id="verdicts">')[1].split("</section>")[0]
    assert top.index("What matters most") < top.index("<details")
    assert top.count("<details") == 2 and top.count("<tr><td class=\"num\">") == 5
    labels = set(re.findall(r'<td class="cat-[a-z-]+">([^<]+)</td>', top))
    assert labels <= set(CATEGORIES)
    assert page.count('class="finding cat-borne-out restated"') == 1
    assert len(res.findings) == 5 and res.categories.count("borne out") == 3


@pytest.mark.slow
def test_real_report_glance_is_short_and_has_each_finding_once():
    """The sections that state the paper's headline findings and dctvib's engagement and
    rattle findings (about 10 s)."""
    from dctvib.reporting.document import ReportContext
    from dctvib.reporting.parallel import build_section
    from dctvib.reporting.sections import (
        design_sweep,
        engagement,
        forced_response,
        gear_rattle,
        nonlinear,
        robustness,
    )

    ctx = ReportContext(params="walker2014-table1-fit")
    secs = [build_section(b, ctx) for b in (forced_response.build, robustness.build,
                                            design_sweep.build, nonlinear.build,
                                            engagement.build, gear_rattle.build)]
    g = glance(secs)
    rows = g["headline"] + [r for grp in g["groups"] for r in grp["rows"]]
    assert len(rows) == g["total"] == sum(g["counts"].values())
    assert {r["verdict"] for r in rows} <= set(CATEGORIES)
    keys = [f.key for _, _, f in unique_findings(secs) if f.key]
    assert len(keys) == len(set(keys))  # no finding twice
    own = {f.key for s in secs if s.key != "robustness" for f in s.findings if f.key}
    rob = next(s for s in secs if s.key == "robustness")
    listed = {r["anchor"] for r in rows}
    for i, f in enumerate(rob.findings):  # listed there only if no section here states it
        assert (f"robustness-finding-{i + 1}" in listed) == (f.key not in own), f.key
    head = {r["section_key"] for r in g["headline"]}
    assert {"synchronizer-engagement", "gear-rattle"} <= head, head
    assert 8 <= len(g["headline"]) <= 12
    stated = {f.key for s in secs for f in s.findings if f.headline or f.key in HEADLINE_KEYS}
    assert set(HEADLINE_KEYS) <= stated
    assert not any("[robust:" in f.statement for s in secs for f in s.findings)
