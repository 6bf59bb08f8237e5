"""``dctvib reproduce``: the main job, the reproduction report of Walker & Zhang (2014)."""

from __future__ import annotations

import click

from ...parameters import DEFAULT_SET
from ...progress import Progress
from ...reporting import build_report
from ...reporting.document import CATEGORIES
from ..options import quiet_option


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

    from ...parameters import load_parameter_set
    from ...reporting.builder import check_output_folder

    load_parameter_set(params)  # fail fast on a bad set or folder, before any work
    check_out_path(out)
    check_output_folder(Path(out), force)
    started: list[str] = []

    from ...reporting.parallel import default_workers

    workers = workers or default_workers()
    # the total is read once the report has imported its sections (importing them here
    # would delay the worker processes, which build_report starts first)
    with Progress("reproduce", None, "section", quiet=quiet, interval=0.0) as bar:
        def progress(title):  # as each section starts (one process) or ends (several)
            from ...reporting.sections import SECTIONS

            total = float(len(SECTIONS))
            if workers > 1:
                started.append(title)
                bar.update(len(started), total, note=f"{title}: done")
            else:
                bar.update(len(started), total, note=f"{title} ...")
                started.append(title)

        result = build_report(out, params=params, progress=progress, force=force,
                              workers=workers)
        bar.update(len(started), note="done")
    n = {c: result.categories.count(c) for c in CATEGORIES}
    click.echo(f"report written to {result.path}/index.html "
               f"({len(result.files)} files; {len(result.findings)} findings checked: "
               f"{n['borne out']} borne out, {n['not borne out']} not borne out, "
               f"{n['parameter-dependent']} parameter-dependent, "
               f"{n['no verdict']} no verdict)")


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
