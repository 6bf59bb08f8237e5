"""Layer 5: the reproduction report (HTML + CSV + PNG) of Walker & Zhang (2014)."""

from .builder import ReportResult, build_report
from .document import Figure, Finding, ReportContext, Section, Table

__all__ = ["ReportResult", "build_report", "Figure", "Finding", "ReportContext", "Section",
           "Table"]
