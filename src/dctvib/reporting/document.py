"""The building blocks of the reproduction report: sections, tables, figures, findings."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

__all__ = ["CATEGORIES", "Table", "Figure", "Finding", "Section", "ReportContext", "SectionBuilder"]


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
    #: The page's view of it (``builder._table_html``), filled where the section is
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
    ``verdict``, if given, replaces the default verdict text (e.g. ``parameter-dependent``
    for a finding that holds on some of the parameter sets consistent with Table 1).
    """

    statement: str
    evidence: str
    holds: bool | None
    verdict: str | None = None

    @property
    def category(self) -> str:
        """One of :data:`CATEGORIES`: ``parameter-dependent`` when the verdict text says
        so, else from ``holds``."""
        if self.verdict and "parameter-dependent" in self.verdict:
            return "parameter-dependent"
        if self.holds is None:
            return "no verdict"
        return "borne out" if self.holds else "not borne out"

    @property
    def verdict_text(self) -> str:
        """The verdict as printed: ``verdict`` if given, else the category."""
        if self.verdict:
            return self.verdict
        return "shown, no verdict" if self.holds is None else self.category


#: The four kinds of verdict the report counts, in the order it lists them.
CATEGORIES = ("borne out", "not borne out", "parameter-dependent", "no verdict")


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
