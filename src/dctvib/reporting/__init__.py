"""Layer 5: the reproduction report (HTML + CSV + PNG) of Walker & Zhang (2014), and the
report of any driveline (:func:`build_driveline_report`, imported on first use)."""

from .builder import ReportResult, build_report
from .document import Figure, Finding, ReportContext, Section, Table

__all__ = ["ReportResult", "build_report", "Figure", "Finding", "ReportContext", "Section",
           "Table", "build_driveline_report", "DrivelineReport"]


def __getattr__(name: str):
    # lazily: ``dctvib reproduce`` imports this package in its worker processes, which
    # need none of the driveline report's imports
    if name in ("build_driveline_report", "DrivelineReport"):
        from . import driveline_report

        return getattr(driveline_report, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
