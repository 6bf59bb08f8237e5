""""Verdicts at a glance", the top of the report: the four counts, the few findings that
matter most, and every other finding folded by section.

Each finding is listed and counted once: a finding another section restates (the
robustness section states every ensemble-evaluated finding again, with the same
:attr:`~.document.Finding.key`) is listed at its own section. Labels are the one
vocabulary of :class:`~.document.Verdict`; what each rests on is its basis, beside it.
"""

from __future__ import annotations

from collections.abc import Sequence

from .document import CATEGORIES, Finding, Section

__all__ = ["HEADLINE_KEYS", "anchor", "unique_findings", "glance"]

#: The paper's headline findings (its abstract and Figs. 7, 10, 11), by ensemble key:
#: the engine ranking, the dual against the single lay-shaft, the damper spring and
#: damping, K1's influence and the nonlinear dampers. dctvib's engagement and rattle
#: findings that matter most are flagged in their sections (``Finding.headline``).
HEADLINE_KEYS = ("fig7_inline4_largest", "dual_below_single", "fig10_soft_isolates",
                 "fig11_c1_increases", "design_k1_strongest_single",
                 "design_k1_strongest_dual", "nonlinear_strong_variation")


def anchor(section: Section, index: int) -> str:
    """The HTML id of a section's ``index``-th finding (0-based)."""
    return f"{section.key}-finding-{index + 1}"


def unique_findings(sections: Sequence[Section]) -> list[tuple[Section, int, Finding]]:
    """``(section, index, finding)`` for each finding once, in report order: a restated
    finding is left out where a section states its key itself, and a key is kept at its
    first statement."""
    stated = {f.key for s in sections for f in s.findings if f.key and not f.restated}
    seen: set[str] = set()
    out = []
    for s in sections:
        for i, f in enumerate(s.findings):
            if f.key is not None:
                if (f.restated and f.key in stated) or f.key in seen:
                    continue
                seen.add(f.key)
            out.append((s, i, f))
    return out


def _counts(rows) -> dict[str, int]:
    return {c: sum(1 for r in rows if r["verdict"] == c) for c in CATEGORIES}


def glance(sections: Sequence[Section]) -> dict:
    """What the template shows: ``total``, ``counts`` (per :data:`CATEGORIES`),
    ``headline`` (rows of the findings that matter most) and ``groups`` (per section:
    its title, counts and rows of its other findings). A row: number, anchor, statement,
    verdict (a :class:`~.document.Verdict` value), basis, section title."""
    rows = []
    for s, i, f in unique_findings(sections):
        rows.append({"number": len(rows) + 1, "anchor": anchor(s, i),
                     "statement": f.statement, "verdict": f.category, "basis": f.basis,
                     "section": s.title, "section_key": s.key,
                     "headline": f.headline or f.key in HEADLINE_KEYS})
    headline = [r for r in rows if r["headline"]]
    groups = []
    for s in sections:
        rest = [r for r in rows if r["section_key"] == s.key and not r["headline"]]
        if rest:
            groups.append({"key": s.key, "title": s.title, "rows": rest,
                           "counts": _counts(rest)})
    return {"total": len(rows), "counts": _counts(rows), "headline": headline,
            "groups": groups}
