"""The building blocks of the reproduction report: sections, tables, figures, findings."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

__all__ = ["CATEGORIES", "Verdict", "Table", "Figure", "Finding", "Section", "ReportContext",
           "SectionBuilder"]


class Verdict(StrEnum):
    """The report's one vocabulary of verdicts: every finding's label is one of these
    four, wherever it is shown (the glance, the finding's box, the command's counts).
    What a verdict rests on (every consistent parameter set, the construction, the
    shipped set only, ...) is its :attr:`Finding.basis`, shown beside it, never a label
    of its own."""

    BORNE_OUT = "borne out"
    NOT_BORNE_OUT = "not borne out"
    PARAMETER_DEPENDENT = "parameter-dependent"
    NO_VERDICT = "no verdict"


#: What a section's own verdict text says the verdict rests on (lower case, by prefix).
_BASIS = (("robust: holds in all", "every consistent parameter set"),
          ("robust: fails in all", "every consistent parameter set"),
          ("parameter-dependent", "some consistent parameter sets, not others"),
          ("holds by construction", "by construction"),
          ("fails by construction", "by construction"),
          ("independent of the unknown parameters", "independent of the unknown parameters"),
          ("search over the ensemble", "a search over the consistent parameter sets"))


@dataclass
class Table:
    """A table of the report; written as ``<name>.csv`` and shown as HTML.

    Column names carry their unit (``frequency_hz``, ``angle_p2p_rad``, ...).
    """

    name: str
    caption: str
    frame: Any  # pandas.DataFrame
    #: Columns the page shows (None: all); the CSV always has every column of ``frame``
    shown: tuple[str, ...] | None = None
    #: The page's view of it (``table_html.table_html``), filled where the section is
    #: written (in the process that built it), so that the page is not formatted serially
    html: dict | None = None


@dataclass
class Figure:
    """A matplotlib figure; written as ``<name>.png``."""

    name: str
    caption: str
    figure: Any  # matplotlib.figure.Figure


@dataclass
class Finding:
    """A statement of the paper (or of dctvib) checked against computed numbers.

    ``holds`` is True, False, or None when the numbers are shown but no verdict is drawn.
    ``verdict``, if given, says what the verdict rests on (e.g. ``robust: holds in all``
    from the ensemble, ``holds by construction``); the label shown is always a
    :class:`Verdict` (:attr:`category`) and the text its :attr:`basis`. ``key`` names the
    finding where more than one section states it (the ensemble finding's key); a
    ``restated`` finding repeats one made in another section and is listed and counted
    once, at its own section. ``headline``: one of the few the report's glance lists
    first (the paper's headline findings, dctvib's engagement and rattle findings).
    """

    statement: str
    evidence: str
    holds: bool | None
    verdict: str | None = None
    key: str | None = None
    restated: bool = False
    headline: bool = False

    @property
    def label(self) -> Verdict:
        """The :class:`Verdict`: parameter-dependent when the verdict text says so, else
        from ``holds``."""
        if self.verdict and "parameter-dependent" in self.verdict:
            return Verdict.PARAMETER_DEPENDENT
        if self.holds is None:
            return Verdict.NO_VERDICT
        return Verdict.BORNE_OUT if self.holds else Verdict.NOT_BORNE_OUT

    @property
    def category(self) -> str:
        """The label as text, one of :data:`CATEGORIES`."""
        return self.label.value

    @property
    def basis(self) -> str:
        """What the verdict rests on: mapped from ``verdict`` (:data:`_BASIS`); without
        one, the shipped parameter set (or the numbers shown, without a verdict)."""
        text = (self.verdict or "").strip()
        low = text.lower()
        for prefix, basis in _BASIS:
            if low.startswith(prefix):
                return basis
        if text:
            return text
        return "numbers shown" if self.holds is None else "the shipped parameter set"

    @property
    def verdict_text(self) -> str:
        """The verdict as printed: ``label (basis)``."""
        return f"{self.category} ({self.basis})"


#: The four kinds of verdict the report counts, in the order it lists them.
CATEGORIES = tuple(v.value for v in Verdict)


@dataclass
class Section:
    """One section of the report."""

    key: str
    title: str
    paragraphs: list[str] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    figures: list[Figure] = field(default_factory=list)
    findings: list[Finding] = field(default_factory=list)


@dataclass
class ReportContext:
    """What section builders get: the parameter set and a cache for shared results."""

    params: str
    cache: dict = field(default_factory=dict)


SectionBuilder = Callable[[ReportContext], Section]
