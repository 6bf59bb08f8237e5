"""``reproduce --out`` never loses a user's files (issue 14)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from dctvib.errors import InputError
from dctvib.reporting.builder import MARKER, build_report
from dctvib.reporting.document import Section


def _tiny(ctx):
    return Section("tiny", "A tiny section", paragraphs=["hello"])


def test_report_folder_is_marked_and_replaced(tmp_path):
    out = tmp_path / "rep"
    build_report(out, sections=[_tiny])
    assert (out / MARKER).exists() and (out / "index.html").exists()
    (out / "stale.csv").write_text("from an older report")
    build_report(out, sections=[_tiny])               # a previous report: replaced
    assert not (out / "stale.csv").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]  # nothing left behind


def test_user_folder_is_refused_unless_forced(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("precious")
    with pytest.raises(InputError) as e:
        build_report(out, sections=[_tiny])
    assert e.value.field == "--out" and "--force" in e.value.message
    assert (out / "thesis.tex").read_text() == "precious"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine"]
    build_report(out, sections=[_tiny], force=True)
    assert (out / MARKER).exists() and not (out / "thesis.tex").exists()


@pytest.mark.parametrize("target", [".", "..", "/", "~"])
def test_dangerous_folders_are_refused(tmp_path, monkeypatch, target):
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    monkeypatch.chdir(work)
    monkeypatch.setenv("HOME", str(tmp_path / "a"))
    t = Path(os.path.expanduser(target))
    with pytest.raises(InputError) as e:
        build_report(t, sections=[_tiny])
    assert "refusing" in e.value.message


def test_leftovers_of_a_killed_run_are_cleaned(tmp_path):
    """A run killed mid-way leaves .rep.tmp-* (with a marker naming its dead pid); the
    next run removes it and leaves a live run's folder alone."""
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()
    stale = tmp_path / ".rep.tmp-abc"
    stale.mkdir()
    (stale / MARKER).write_text(f"dctvib report\npid {dead}\n")
    live = tmp_path / ".rep.tmp-live"
    live.mkdir()
    (live / MARKER).write_text(f"dctvib report\npid {os.getppid()}\n")
    build_report(tmp_path / "rep", sections=[_tiny])
    assert not stale.exists() and live.exists()


def test_cli_refuses_before_any_work(run_cli, tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    r = run_cli("reproduce", "--out", str(mine))
    assert r.code == 2 and r.out == "" and "--force" in r.err
    assert (mine / "notes.txt").read_text() == "keep"
