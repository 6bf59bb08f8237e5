"""``dctvib simulate``: outputs, files and one-line errors (exit 2)."""

from __future__ import annotations

import json
import os

import pytest


def one_line_error(res, *words):
    assert res.code == 2, (res.out, res.err)
    assert len(res.err_lines) == 1, res.err
    line = res.err_lines[0]
    assert line.startswith("dctvib: error:")
    assert "Traceback" not in res.err
    for w in words:
        assert w in line, line


def test_simulate_json(run_cli):
    res = run_cli("simulate", "--speed", "100", "--duration", "0.3", "--incline", "0.0836",
                  "--format", "json")
    assert res.code == 0, res.err
    d = json.loads(res.out)
    assert set(d["final_speed_rad_s"]) == {"engine", "clutch", "gear", "synchronizer",
                                           "final_drive", "vehicle"}
    assert d["solver"]["method"] == "numba-dop853" and d["solver"]["rtol"] == 1e-10
    assert d["solver"]["n_steps"] > 0
    # order 2 of the inline 4 at 100 rad/s: ~2 x 0.057 rad p2p plus start-up transient
    assert 0.05 < d["synchronizer_angle_p2p_rad"] < 0.5
    assert d["incline_rad"] == 0.0836 and d["model"] == "single"
    assert 90 < d["final_speed_rad_s"]["engine"] < 110


def test_simulate_table_dual_angle_from_rest(run_cli):
    res = run_cli("simulate", "--model", "dual", "--speed", "50", "--duration", "0.2",
                  "--from-rest", "--excitation", "angle", "--engine", "v8")
    assert res.code == 0, res.err
    assert "dual lay-shaft" in res.out and "from rest" in res.out
    assert "synchronizer" in res.out and "solver numba-dop853" in res.out


def test_simulate_files(run_cli, tmp_path):
    import pandas as pd
    import xarray as xr

    csv, nc, png = tmp_path / "a.csv", tmp_path / "a.nc", tmp_path / "a.png"
    for out in (csv, nc):
        res = run_cli("simulate", "--speed", "100", "--duration", "0.1", "--out", out,
                      "--plot", png, "--set", "K1=10000", "--gear", "3")
        assert res.code == 0, res.err
    df = pd.read_csv(csv)
    assert "synchronizer_angle_rad" in df and df["time_s"].iloc[-1] == pytest.approx(0.1)
    with xr.open_dataset(nc, engine="scipy") as ds:
        assert ds.sizes["dof"] == 6
    assert png.stat().st_size > 1000
    assert sorted(os.listdir(tmp_path)) == ["a.csv", "a.nc", "a.png"]


@pytest.mark.parametrize("args, words", [
    (["--duration", "0"], ["--duration"]),
    (["--duration", "-2"], ["--duration"]),
    (["--incline", "2"], ["incline", "(-pi/2, pi/2)"]),
    (["--out", "x.txt"], ["--out", ".csv"]),
    (["--out", "/no/such/dir/x.csv"], ["--out", "directory"]),
    (["--plot", "x.gif"], ["--plot"]),
    (["--engine", "nope"], ["engine"]),
    (["--speed", "-5"], ["speed"]),
    (["--torque", "nan"], ["torque"]),
    (["--excitation", "crank"], ["excitation"]),
    (["--set", "K1=abc"], ["K1"]),
    (["--rtol", "0"], ["rtol"]),
])
def test_simulate_bad_input(run_cli, tmp_path, args, words):
    base = ["simulate", "--speed", "100", "--duration", "0.05"]
    # later options override earlier ones in click
    res = run_cli(*(base + args))
    one_line_error(res, *words)


def test_failed_run_writes_no_file(run_cli, tmp_path):
    out = tmp_path / "r.csv"
    res = run_cli("simulate", "--speed", "100", "--duration", "0.05", "--out", out,
                  "--incline", "1.6")
    one_line_error(res, "incline")
    assert not out.exists() and os.listdir(tmp_path) == []


@pytest.mark.parametrize("name", ["r.csv", "r.nc"])
def test_write_failing_midway_leaves_nothing(run_cli, tmp_path, monkeypatch, name):
    """The writer dies after writing part of the file: one error line, no file, no
    temporary left, and an earlier file of that name is kept intact."""
    from pathlib import Path

    import xarray as xr

    out = tmp_path / name
    out.write_text("previous run")
    real_write_text = Path.write_text

    def half_then_fail(path, *args, **kwargs):
        with open(path, "w") as fh:
            fh.write("half a file")
        raise OSError(28, "No space left on device", str(path))

    def text_half_then_fail(self, *args, **kwargs):
        if self.name.startswith(f".{name}"):
            half_then_fail(self)
        return real_write_text(self, *args, **kwargs)

    monkeypatch.setattr(Path, "write_text", text_half_then_fail)
    monkeypatch.setattr(xr.Dataset, "to_netcdf", lambda self, p, **kw: half_then_fail(p))
    res = run_cli("simulate", "--speed", "100", "--duration", "0.05", "--out", out)
    one_line_error(res, "No space left")
    assert out.read_text() == "previous run"
    assert os.listdir(tmp_path) == [name]


def test_simulate_registered(run_cli):
    res = run_cli("--help")
    assert "simulate" in res.out


def test_simulate_balance(run_cli):
    from dctvib.presets import powertrain
    from dctvib.timedomain.transient import operating_point

    res = run_cli("simulate", "--speed", "100", "--duration", "0.2", "--balance",
                  "--format", "json")
    assert res.code == 0, res.err
    d = json.loads(res.out)
    assert d["incline_rad"] == pytest.approx(operating_point(powertrain("single"), speed=100.0,
                                                             torque=100.0).incline, rel=1e-12)
    assert "unbalanced" not in d["initial"]
    one_line_error(run_cli("simulate", "--speed", "100", "--balance", "--incline", "0.1"),
                   "--balance")
