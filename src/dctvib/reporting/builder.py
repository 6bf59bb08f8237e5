"""Assemble the reproduction report: run each section, write HTML, CSV and PNG atomically.

The report is written to a temporary folder beside the target and moved into
place only when complete, so a failed run never leaves a half-written report.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

from ..errors import InputError
from .document import ReportContext, Section, SectionBuilder
from .table_html import LONG_TABLE_ROWS, table_html

__all__ = ["ReportResult", "build_report", "LONG_TABLE_ROWS"]


@dataclass(frozen=True)
class ReportResult:
    """Where the report went and what it holds."""

    path: Path
    files: tuple[str, ...]
    sections: tuple[str, ...]
    findings: tuple[tuple[str, bool | None], ...]
    #: One of :data:`~dctvib.reporting.document.CATEGORIES` per finding, same order.
    categories: tuple[str, ...] = ()


def _render(sections: list[Section], params: str) -> str:
    import jinja2
    import markupsafe

    from .. import __version__
    from .document import CATEGORIES

    env = jinja2.Environment(
        loader=jinja2.PackageLoader("dctvib.reporting", "templates"),
        autoescape=jinja2.select_autoescape(["html"]),
    )
    from .glance import anchor, glance

    summary = glance(sections)
    listed = {r["anchor"] for r in summary["headline"]} | {
        r["anchor"] for g in summary["groups"] for r in g["rows"]}
    view = []
    for s in sections:
        tables = []
        for t in s.tables:
            d = dict(t.html or table_html(t))
            d["html"] = markupsafe.Markup(d["html"])
            tables.append(d)
        findings = [{"anchor": anchor(s, i), "statement": f.statement,
                     "evidence": f.evidence, "holds": f.holds, "verdict": f.category,
                     "basis": f.basis, "category": f.category,
                     "listed": anchor(s, i) in listed}
                    for i, f in enumerate(s.findings)]
        view.append({"key": s.key, "title": s.title, "paragraphs": s.paragraphs,
                     "findings": findings, "tables": tables,
                     "figures": [{"name": f.name, "caption": f.caption} for f in s.figures]})
    tpl = env.get_template("report.html")
    return tpl.render(sections=view, params=params, version=__version__,
                      glance=summary, categories=CATEGORIES,
                      generated=datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"))


#: Marker file of a folder written by dctvib (only such a folder is replaced).
MARKER = ".dctvib-report"


def check_output_folder(out: Path, force: bool = False) -> None:
    """Refuse an output folder whose replacement could lose a user's files: ``.``,
    ``..``, ``/``, the home directory or any folder holding the working directory, and a
    non-empty folder that is not a previous dctvib report (no :data:`MARKER`) unless
    ``force``.

    Raises
    ------
    InputError
        Naming ``--out`` and the folder.
    """
    text = str(out)
    if not text.strip():
        raise InputError("an empty folder name", field="--out", value=text)
    res = out.resolve()
    cwd = Path.cwd().resolve()
    home = Path.home().resolve()
    if res == Path(res.anchor) or res == home or res == cwd or res in cwd.parents:
        raise InputError("refusing to replace this folder (/, home, the working folder or "
                         "one that holds it): give a new folder", field="--out", value=text)
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.exists():
        raise InputError("parent directory does not exist", field="--out", value=text)
    if out.is_symlink() or (out.exists() and not out.is_dir()):
        raise InputError("exists and is not a directory", field="--out", value=text)
    if out.exists() and any(out.iterdir()) and not (out / MARKER).exists() and not force:
        raise InputError("holds files that are not a dctvib report: give an empty or new "
                         "folder, or --force to replace it", field="--out", value=text)


def _clean_leftovers(out: Path, parent: Path) -> None:
    """Remove ``.<name>.tmp-*`` / ``.<name>.old-*`` folders of killed runs (their
    process no longer exists); a live concurrent run's are left alone."""
    for d in parent.glob(f".{out.name}.*-*"):
        if not d.is_dir() or not (d.name.startswith(f".{out.name}.tmp-")
                                  or d.name.startswith(f".{out.name}.old-")):
            continue
        marker = d / MARKER if (d / MARKER).exists() else d / "report" / MARKER
        pid = None
        try:
            for line in marker.read_text(encoding="utf-8").splitlines():
                if line.startswith("pid "):
                    pid = int(line.split()[1])
        except (OSError, ValueError):
            pid = None
        if pid is not None and _alive(pid) and pid != os.getpid():
            continue
        if pid is None and d.name.startswith(f".{out.name}.tmp-"):
            continue  # no marker yet: possibly a run that has just started
        shutil.rmtree(d, ignore_errors=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _build(out: Path, params: str, sections, progress, workers: int, pool
           ) -> tuple[list[Section], list[str]]:
    """Build every section into a temporary folder beside ``out`` and move it into place
    (see :func:`build_report`); ``pool``: started workers, or None for one process (a
    single section is built in this process either way)."""
    from .parallel import build_section, run_parallel, write_section
    from .sections import SECTIONS

    parent = out.parent if str(out.parent) else Path(".")
    _clean_leftovers(out, parent)
    builders = list(SECTIONS if sections is None else sections)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=parent))
    try:
        (tmp / MARKER).write_text(f"dctvib report\npid {os.getpid()}\n", encoding="utf-8")
        done: list[Section] = []
        files: list[str] = ["index.html"]
        if pool is not None and len(builders) > 1:
            done, written = run_parallel(builders, params, tmp, workers, progress, pool=pool)
            files.extend(written)
        else:
            ctx = ReportContext(params=params)
            for build in builders:
                if progress:
                    progress(getattr(build, "title", build.__name__))
                sec, written = write_section(build_section(build, ctx), tmp)
                done.append(sec)
                files.extend(written)
        (tmp / "index.html").write_text(_render(done, params), encoding="utf-8")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)  # mkdtemp makes it 0700; a report is for sharing
        old = None
        if out.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=parent))
            os.replace(out, old / "report")
        os.replace(tmp, out)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return done, files


def build_report(out: str | Path = "dctvib-report", params: str = "walker2014-table1-fit",
                 sections: Sequence[SectionBuilder] | None = None,
                 progress: Callable[[str], None] | None = None,
                 force: bool = False, workers: int = 1, pool=None) -> ReportResult:
    """Build the report into ``out`` (a folder): ``index.html`` plus CSV and PNG files.

    Parameters
    ----------
    out : path
        Target folder; replaced as a whole when the new report is complete.
    params : str
        Parameter set (shipped name or TOML path).
    sections : sequence of callables, optional
        Section builders; default :data:`dctvib.reporting.sections.SECTIONS`.
    progress : callable, optional
        Called with each section title: as it starts (one process) or as it finishes
        (several).
    force : bool
        Replace ``out`` even if it holds files that are not a dctvib report.
    workers : int
        Processes building the sections (:mod:`.parallel`; ``dctvib reproduce`` uses
        :func:`~dctvib.reporting.parallel.default_workers`, the usable cores, at most 2).
        The report is the same for any number. With more than 1, a script calling this
        must guard its own code with ``if __name__ == "__main__":`` (the workers are
        started by ``spawn`` and import the script), and ``sections`` must be module-level
        functions.
    pool : optional
        The ``workers - 1`` worker processes, started earlier by
        :func:`~dctvib.reporting.parallel.start_pool` (so that they import while the
        caller still does, as ``dctvib reproduce`` does); stopped here in any case. Default:
        started here.

    Raises
    ------
    InputError
        A folder that could lose a user's files (:func:`check_output_folder`).
    """
    from .parallel import start_pool, stop_pool

    try:
        import matplotlib

        matplotlib.use("Agg")

        from ..validate import integer

        out = Path(out)
        check_output_folder(out, force)
        workers = integer(workers, "workers", low=1, high=64)
        sections = None if sections is None else list(sections)
        parallel = workers > 1 and (sections is None or len(sections) > 1)
    except BaseException:
        if pool is not None:
            stop_pool(pool)
        raise
    if not parallel and pool is not None:  # one section: built here
        stop_pool(pool)
        pool = None
    elif parallel and pool is None:
        # the workers start (and import the sections) while this process imports them too
        pool = start_pool(workers)
    try:
        done, files = _build(out, params, sections, progress, workers, pool)
    finally:
        if pool is not None:
            stop_pool(pool)
    from .glance import unique_findings

    once = [f for _, _, f in unique_findings(done)]  # as the page lists and counts them
    findings = tuple((f.statement, f.holds) for f in once)
    categories = tuple(f.category for f in once)
    return ReportResult(out, tuple(files), tuple(s.key for s in done), findings, categories)
