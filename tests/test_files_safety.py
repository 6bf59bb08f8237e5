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


@pytest.mark.parametrize("args", [
    ("modal", "--params", "{fifo}"),
    ("modal", "--params", "/dev/zero"),
    ("engage", "--vehicle", "grounded", "--synchronizer", "{fifo}"),
    ("engage", "--vehicle", "grounded", "--actuator-table", "{fifo}"),
    ("response", "--vehicle", "grounded", "--speed", "100", "--damper", "{fifo}"),
])
def test_inputs_never_read_from_fifos_or_devices(run_cli, tmp_path, args):
    """A FIFO would block forever and /dev/zero never ends: both are refused up front."""
    fifo = tmp_path / "in.toml"
    os.mkfifo(fifo)
    r = run_cli(*[a.format(fifo=fifo) for a in args])
    assert r.code == 2 and "not a regular file" in r.err
    assert len(r.err.strip().splitlines()) == 1


def test_oversized_input_is_refused(tmp_path):
    from dctvib.files import read_text_limited

    big = tmp_path / "big.toml"
    big.write_bytes(b"#" * 2000)
    with pytest.raises(InputError) as e:
        read_text_limited(big, "params", limit=1000)
    assert "larger than 1000 bytes" in e.value.message


def test_no_arguments_prints_usage(run_cli):
    r = run_cli()
    assert r.code == 0 and r.out.startswith("Usage: dctvib") and r.err == ""


@pytest.mark.parametrize("address", ["garbage", "127.0.0.1", "tcp://", "tcp://h:99999",
                                     "tls://127.0.0.1:1", ""])
def test_scheduler_addresses_give_one_line(run_cli, address):
    r = run_cli("engage-map", "--vary", "speed=100", "--samples", "2", "--scheduler", address)
    assert r.code == 2 and r.out == ""
    lines = r.err.strip().splitlines()
    assert len(lines) == 1 and "scheduler = " in lines[0]
