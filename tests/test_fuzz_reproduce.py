"""Issue 14: property-based fuzzing of ``dctvib reproduce`` over its options (``--out``,
``--force``, ``--params``, ``--quiet``), in process and cheap.

A whole report takes about a minute, so no example may run one: the report builder the
command calls is replaced by the real :func:`dctvib.reporting.build_report` with one tiny
section (the same output-folder checks, temporary folder, marker and atomic replacement,
in milliseconds). Every example asserts:

* exit 0 or 2, never a traceback; exit 0 exactly when the oracle below accepts the
  inputs (``--out`` a new folder, an empty one, a previous report, or a foreign non-empty
  folder with ``--force``; ``--params`` a valid set);
* on exit 2 one stderr line ``dctvib: error: FIELD = VALUE: reason`` naming ``--out`` or
  the parameter set, and the builder was never called (refused before any work);
* no file or folder outside the named output changed, and no temporary folder is left
  beside it; on exit 0 the output holds the marker and ``index.html``.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import shutil
import stat
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dctvib.cli.main import main
from dctvib.reporting import builder
from dctvib.reporting.document import Section

MESSAGE = re.compile(r"^dctvib: error: \S[^=]* = .+: .+$")

#: Examples per --out value (each --out candidate is its own test case).
FUZZ = settings(max_examples=max(2, int(os.environ.get("DCTVIB_FUZZ_EXAMPLES", "25")) // 10),
                deadline=None, derandomize=not os.environ.get("DCTVIB_FUZZ_RANDOM"),
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])

ROOT = os.geteuid() == 0  # root writes into a read-only (mode 0555) folder anyway

#: --out candidates -> "ok" (accepted), "force" (accepted only with --force), "no".
OUTS = {
    None: "ok",              # the default, dctvib-report in the working folder
    "new": "ok", "sub/new": "ok", "empty": "ok", "report": "ok",
    "foreign": "force", "sub": "force",      # non-empty folders that are not reports
    "": "no", " ": "no", ".": "no", "..": "no", "/": "no", "{home}": "no",
    "{cwd}": "no", "./": "no", "sub/..": "no",
    "afile": "no", "link": "no", "dangling": "no", "loop": "no", "loop/x": "no",
    "fifo": "no", "missing/x": "no", "afile/x": "no", "/dev/null": "no",
    "x" * 250: "no",                          # no room for .NAME.tmp-XXXXXXXX beside it
    "ro/new": "ok" if ROOT else "no",
}
#: --params candidates -> accepted?
PARAMS = {None: True, "walker2014-table1-fit": True, "bogus-set": False,
          "missing.toml": False, "fifo": False, "/dev/zero": False, "afile": False,
          "": False}


def _tiny(ctx):
    return Section("tiny", "A tiny section", paragraphs=["hello"])


def _sandbox() -> Path:
    """home/ (HOME) holding work/ (the working folder) and every kind of --out target."""
    top = Path(tempfile.mkdtemp(prefix="fuzz-reproduce-"))
    home = top / "home"
    cwd = home / "work"
    cwd.mkdir(parents=True)
    (cwd / "empty").mkdir()
    (cwd / "foreign").mkdir()
    (cwd / "foreign" / "thesis.tex").write_text("precious")
    (cwd / "sub").mkdir()
    (cwd / "sub" / "notes.txt").write_text("keep")
    (cwd / "report").mkdir()
    (cwd / "report" / builder.MARKER).write_text("dctvib report\n")
    (cwd / "report" / "index.html").write_text("<p>old</p>")
    (cwd / "afile").write_text("a user's file")
    (cwd / "target").mkdir()
    (cwd / "target" / "kept.txt").write_text("behind a link")
    os.symlink("target", cwd / "link")
    os.symlink("nowhere", cwd / "dangling")
    os.symlink("loop", cwd / "loop")
    os.mkfifo(cwd / "fifo")
    (cwd / "ro").mkdir()
    (cwd / "ro" / "inside.txt").write_text("read-only folder")
    os.chmod(cwd / "ro", 0o555)
    return top


def _remove(top: Path) -> None:
    for root, dirs, _files in os.walk(top):
        for d in dirs:
            p = os.path.join(root, d)
            if not os.path.islink(p):
                os.chmod(p, 0o755)
    shutil.rmtree(top, ignore_errors=True)


def _snapshot(top: Path) -> dict:
    """Every entry under ``top``: kind, size, mtime, content digest of small files."""
    out = {}
    for root, dirs, files in os.walk(top):
        for name in dirs + files:
            p = os.path.join(root, name)
            s = os.lstat(p)
            data = None
            if stat.S_ISREG(s.st_mode) and s.st_size < 10_000:
                with open(p, "rb") as fh:
                    data = fh.read()
            out[os.path.relpath(p, top)] = (stat.S_IFMT(s.st_mode), s.st_size,
                                            s.st_mtime_ns if not stat.S_ISDIR(s.st_mode)
                                            else None, data)
    return out


def _expected(out, force, params) -> bool:
    ok_out = {"ok": True, "force": force, "no": False}[OUTS[out]]
    return ok_out and PARAMS[params]


@pytest.fixture
def fake_builder(monkeypatch):
    """The command's report builder replaced by the real one with one tiny section;
    records its calls."""
    import importlib

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401 - its font cache under the real HOME, not ours

    # the command's worker process (started before the checks) imports matplotlib anew:
    # its configuration and font cache where this process has them, not in our HOME
    monkeypatch.setenv("MPLCONFIGDIR", matplotlib.get_configdir())

    cmd = importlib.import_module("dctvib.reporting")  # where the command takes it from
    calls = []

    def fake(out, params="walker2014-table1-fit", progress=None, force=False, **kw):
        calls.append(str(out))
        if progress is not None:
            progress("tiny")
        return builder.build_report(out, params=params, sections=[_tiny], force=force)

    monkeypatch.setattr(cmd, "build_report", fake)
    return calls


@pytest.mark.parametrize("out", list(OUTS), ids=lambda o: repr(o)[:20])
def test_fuzz_reproduce_options(fake_builder, monkeypatch, out):
    for force in (False, True):  # valid parameters, with and without --force
        _one_run(fake_builder, monkeypatch, out, force, None, True)

    @FUZZ
    @given(force=st.booleans(), params=st.sampled_from(sorted(PARAMS, key=str)),
           quiet=st.booleans())
    def run(force, params, quiet):
        _one_run(fake_builder, monkeypatch, out, force, params, quiet)

    run()


def _one_run(fake_builder, monkeypatch, out, force, params, quiet):
    top = _sandbox()
    home, cwd = top / "home", top / "home" / "work"
    old = os.getcwd()
    try:
        monkeypatch.setenv("HOME", str(home))
        os.chdir(cwd)
        argv = ["reproduce"]
        target = None
        if out is not None:
            text = out.format(home=home, cwd=cwd)
            argv += ["--out", text]
            target = text
        if force:
            argv.append("--force")
        if params is not None:
            argv += ["--params", params]
        if quiet:
            argv.append("-q")
        before = _snapshot(top)
        fake_builder.clear()
        o, e = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
            code = main(argv)
        err = e.getvalue()
        lines = [x for x in err.splitlines() if x.strip()]
        after = _snapshot(top)
        assert "Traceback" not in err, (argv, err[-2000:])
        assert code in (0, 2), (argv, code, err[-2000:])
        want = _expected(out, force, params)
        assert (code == 0) == want, (argv, code, err)
        dest = os.path.relpath(os.path.abspath(target or "dctvib-report"), top)
        changed = {k for k in set(before) | set(after) if before.get(k) != after.get(k)}
        outside = {k for k in changed if k != dest and not k.startswith(dest + os.sep)}
        if code == 2:
            assert len(lines) == 1 and MESSAGE.match(lines[0]), (argv, err)
            assert "--out" in lines[0] or "param" in lines[0].lower(), lines[0]
            assert not fake_builder, (argv, "refused only after the builder started")
            assert not changed, (argv, changed)
            return
        assert fake_builder, argv
        assert not outside, (argv, outside)  # nothing but the output folder changed
        assert (Path(dest if os.path.isabs(dest) else top / dest) / builder.MARKER).exists()
        assert (top / dest / "index.html").exists()
        assert "report written to" in o.getvalue()
        leftovers = [p.name for p in (top / dest).parent.iterdir()
                     if re.search(r"\.(tmp|old|probe)-", p.name)]
        assert not leftovers, leftovers
    finally:
        os.chdir(old)
        _remove(top)


def test_every_refused_out_is_refused_before_the_parameters_are_used(fake_builder,
                                                                      monkeypatch):
    """Each refused --out alone (default parameters): exit 2 naming --out, no builder."""
    top = _sandbox()
    old = os.getcwd()
    try:
        monkeypatch.setenv("HOME", str(top / "home"))
        os.chdir(top / "home" / "work")
        for out, kind in OUTS.items():
            if kind != "no":
                continue
            text = out.format(home=top / "home", cwd=top / "home" / "work")
            e = io.StringIO()
            with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(e):
                code = main(["reproduce", "--out", text])
            line = e.getvalue().strip()
            assert code == 2 and line.startswith("dctvib: error: --out = "), (text, line)
            assert "\n" not in line and ".tmp-" not in line and ".probe-" not in line
        assert not fake_builder
    finally:
        os.chdir(old)
        _remove(top)
