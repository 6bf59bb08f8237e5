"""``dctvib reproduce``: the main job, the reproduction report of Walker & Zhang (2014)."""

from __future__ import annotations

import click

from ...defaults import DEFAULT_SET
from ..quiet import quiet_option

# Nothing that imports numpy at module level: the worker processes start first thing
# (below) and import the report's sections while this process imports them too.


@click.command()
@click.option("--out", "out", default="dctvib-report", show_default=True,
              help="Output folder (replaced when the new report is complete; a non-empty "
                   "folder that is not a dctvib report only with --force).")
@click.option("--force", "force", is_flag=True,
              help="Replace --out even if it holds files that are not a dctvib report.")
@click.option("--params", "params", default=DEFAULT_SET, show_default=True,
              help="Parameter set name or TOML file.")
@click.option("--workers", "workers", type=click.IntRange(1, 64), default=None,
              help="Processes building the sections (default: the usable cores, at most "
                   "2); the report is the same for any number.")
@quiet_option
def reproduce(out, params, force, quiet, workers=None):
    """Write the reproduction report: HTML page plus the CSV behind every table."""
    from pathlib import Path

    from ...reporting.builder import check_output_folder
    from ...reporting.parallel import default_workers, start_pool, stop_pool

    check_out_path(out)  # the folder first: cheap, and nothing is started for a bad one
    check_output_folder(Path(out), force)
    workers = workers or default_workers()
    # the workers start now, about 0.6 s before the imports of _build would let them
    # (measured 2026-12-17); build_report stops them, and this in any case
    pool = start_pool(workers) if workers > 1 else None
    try:
        result, categories = _build(out, params, force, quiet, workers, pool)
    finally:  # build_report stops the workers too; here for a failure before it does
        if pool is not None:
            stop_pool(pool)
    n = {c: result.categories.count(c) for c in categories}
    click.echo(f"report written to {result.path}/index.html "
               f"({len(result.files)} files; {len(result.findings)} findings checked: "
               f"{n['borne out']} borne out, {n['not borne out']} not borne out, "
               f"{n['parameter-dependent']} parameter-dependent, "
               f"{n['no verdict']} no verdict)")


def _build(out, params, force, quiet, workers, pool):
    """Check the parameter set, then build the report with the started ``pool`` (or
    None); returns the :class:`~dctvib.reporting.builder.ReportResult` and the
    categories."""
    from ...parameters import load_parameter_set
    from ...progress import Progress
    from ...reporting import build_report
    from ...reporting.document import CATEGORIES

    load_parameter_set(params)  # fail fast on a bad set, before any work
    started: list[str] = []
    # the work unit: when each section should end by its measured cost, s (the estimate
    # of the time left is then the elapsed time scaled by how far the schedule has come)
    finish: dict[str, float] = {}

    def show(done, total):
        return f"{len(started)}/{len(finish)} sections" if finish else "0 sections"

    # the schedule is read once the report has imported its sections (importing them
    # here would delay this process's share of the work)
    with Progress("reproduce", None, "s of work", quiet=quiet, interval=0.0,
                  show=show) as bar:
        # a line at once: the first section may end only after a minute on a loaded
        # machine (cold kernels, several processes), and nothing else says it runs
        bar.update(0.0, note=f"starting on {workers} process{'es' if workers > 1 else ''}")

        def progress(title):  # as each section starts (one process) or ends (several)
            if not finish:
                from ...reporting.parallel import predicted_finish
                from ...reporting.sections import SECTIONS

                finish.update(predicted_finish(SECTIONS, workers))
            total = max(finish.values())
            if workers == 1:  # a section starts: the one before it has ended
                done = finish.get(started[-1], 0.0) if started else 0.0
                started.append(title)
                note = f"{title} ..."
            else:
                started.append(title)  # the k-th to end, in whichever order they do
                ends = sorted(finish.values())
                done = ends[min(len(started), len(ends)) - 1]
                note = f"{title}: done"
            bar.update(total if len(started) >= len(finish) and workers > 1 else done,
                       total, note=note)

        result = build_report(out, params=params, progress=progress, force=force,
                              workers=workers, pool=pool)
        if workers == 1 and finish:  # the last section has ended
            bar.update(max(finish.values()), note="done")
    return result, CATEGORIES


def check_out_path(out: str) -> None:
    """Refuse, before any work, an ``--out`` the report could not be written to: a
    symbolic link (or a path through a symbolic-link loop), a parent that is missing, not
    a folder or not writable, a name too long for the temporary folder beside it
    (``.NAME.tmp-XXXXXXXX``). The reason names the user's path, never a temporary one.

    Raises
    ------
    InputError
        Naming ``--out``.
    """
    import os
    import tempfile
    from pathlib import Path

    from ...errors import InputError

    def refuse(reason):
        raise InputError(reason, field="--out", value=out)

    if not out.strip():
        refuse("an empty folder name")
    p = Path(out)
    if os.path.islink(out):
        refuse("is a symbolic link: give the folder itself")
    try:
        p.resolve()
    except (RuntimeError, OSError) as exc:  # a symlink loop on the way, a bad component
        refuse(f"cannot be resolved ({exc.strerror if isinstance(exc, OSError) else exc})")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.exists():
        refuse("parent directory does not exist")
    if not parent.is_dir():
        refuse("parent is not a directory")
    try:
        name_max = os.pathconf(parent, "PC_NAME_MAX")
    except (OSError, ValueError):
        name_max = 255
    if len(os.fsencode(p.name)) + 20 > name_max:
        refuse(f"folder name too long (at most {name_max - 20} bytes here, to leave room "
               "for the temporary folder written beside it)")
    if not os.access(parent, os.W_OK | os.X_OK):
        refuse("parent directory is not writable")
    try:  # what the report does first: a temporary folder beside the target
        os.rmdir(tempfile.mkdtemp(prefix=f".{p.name}.probe-", dir=parent))
    except OSError as exc:
        refuse(f"cannot write beside it in {str(parent)!r} ({exc.strerror})")
