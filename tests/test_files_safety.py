"""Outputs never replace anything but a regular file (issue 14)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from dctvib.errors import InputError
from dctvib.files import atomic_write


def _write(text):
    return lambda tmp: Path(tmp).write_text(text)


def test_symlink_is_written_through(tmp_path):
    target = tmp_path / "real.csv"
    target.write_text("old")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    atomic_write(link, _write("new"))
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.csv", "real.csv"]


@pytest.mark.parametrize("make", ["dir", "fifo"])
def test_special_targets_are_refused(tmp_path, make):
    t = tmp_path / "out.csv"
    if make == "dir":
        t.mkdir()
    else:
        os.mkfifo(t)
    with pytest.raises(InputError) as e:
        atomic_write(t, _write("x"))
    assert e.value.value == str(t)
    assert [p.name for p in tmp_path.iterdir()] == ["out.csv"]  # nothing else left


def test_device_node_is_refused():
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    with pytest.raises(InputError) as e:
        atomic_write("/dev/full", _write("x"))
    assert "regular file" in e.value.message
    assert Path("/dev/full").is_char_device()


def test_empty_name_is_refused():
    with pytest.raises(InputError):
        atomic_write("", _write("x"))


def test_cli_plot_to_device_is_one_line(run_cli):
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    r = run_cli("modal", "--plot", "/dev/full")
    assert r.code == 2 and r.err.startswith("dctvib: error: --plot = '/dev/full': is not")
    assert Path("/dev/full").is_char_device()
