"""Every option of ``dctvib rattle`` and ``dctvib rattle-study`` reaches the computation
with its documented meaning: the command's numbers equal the library's for the
equivalent arguments (same arithmetic on the same inputs: 1e-12 relative allows a
last-bit difference of the rpm conversion), and each option changes them."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

from dctvib.presets import powertrain
from dctvib.timedomain.rattle import rattle
from dctvib.timedomain.rattle.study import RattleStudyGrid, rattle_study
from dctvib.timedomain.transient import operating_point, powertrain_loads

METRICS = ("contact_loss_fraction", "impacts", "impacts_per_s", "mean_impact_speed_rad_s",
           "max_impact_speed_rad_s", "rattle_index_w", "clearance_rad")
BASE = ("rattle", "--mesh", "i1:backlash=0.001", "--duration", "0.3", "--settle", "0.1",
        "--format", "json")


def _library(model="single", gear=4, engine="inline4", speed=100.0, torque=100.0,
             duration=0.3, settle=0.1, backlash=0.001):
    """What the command documents: vehicle free at the incline balancing the mean torque,
    started on the periodic response, metrics from ``settle``."""
    pt = powertrain(model, "walker2014-table1-fit", gear, "free", {},
                    {"i1": {"backlash": backlash}})
    op = operating_point(pt, speed=speed, torque=torque, balance="incline")
    loads = powertrain_loads(pt, engine, speed=speed, torque=torque, incline=op.incline)
    res = rattle(pt.system, loads, duration, initial="periodic",
                 sample_interval=min(2e-4, duration / 2000))
    return res.metrics(t_from=settle).set_index("coupling"), op.incline


@pytest.fixture(scope="module")
def base():
    return _library()


def _same(got, want):
    rows = {m["coupling"]: m for m in got["meshes"]}
    assert set(rows) == set(want.index)
    for c, row in want.iterrows():
        for k in METRICS:
            assert rows[c][k] == pytest.approx(row[k], rel=1e-12, abs=0.0), (c, k)


CASES = [
    ([], {}),
    (["--speed", "1200rpm"], dict(speed=1200 * math.pi / 30)),
    (["--torque", "60"], dict(torque=60.0)),
    (["--engine", "v8"], dict(engine="v8")),
    (["--settle", "0.2"], dict(settle=0.2)),
    (["--duration", "0.4"], dict(duration=0.4)),
    (["--mesh", "i1:backlash=0.002"], dict(backlash=0.002)),
]


@pytest.mark.parametrize("args, api", CASES, ids=[" ".join(a) or "defaults" for a, _ in CASES])
def test_each_rattle_option_is_the_librarys_argument(run_cli, base, args, api):
    argv = list(BASE)
    if args and args[0] == "--mesh":
        argv[2] = args[1]
        args = []
    r = run_cli(*argv, *args)
    assert r.code == 0, r.err
    got = json.loads(r.out)
    want, incline = _library(**api) if api else base
    _same(got, want)
    assert got["incline_rad"] == pytest.approx(incline, rel=1e-12)
    if api:
        assert not want.equals(base[0]), "the option changes nothing here"
    assert got["settle_s"] == api.get("settle", 0.1)
    assert got["duration_s"] == api.get("duration", 0.3)


def test_rattle_out_writes_the_time_series_and_csv_the_metrics(run_cli, tmp_path, base):
    out = tmp_path / "r.csv"
    r = run_cli(*BASE[:-2], "--format", "csv", "--out", str(out))
    assert r.code == 0, r.err
    from io import StringIO

    m = pd.read_csv(StringIO(r.out)).set_index("coupling")
    for k in METRICS:
        assert m.loc["i1", k] == pytest.approx(base[0].loc["i1", k], rel=1e-12), k
    series = pd.read_csv(out)
    assert series["time_s"].iloc[-1] == pytest.approx(0.3, rel=1e-12)
    assert set(np.unique(series["i1_contact"])) <= {-1, 0, 1}


def test_rattle_study_options_are_the_librarys_grid(run_cli, tmp_path):
    out = tmp_path / "study.csv"
    r = run_cli("rattle-study", "--models", "single", "--engines", "inline4", "--gears", "4",
                "--dampers", "linear", "--speed-range", "90:110:2", "--backlash", "0.002",
                "--torque", "80", "--duration", "0.25", "--settle", "0.1", "--out",
                str(out), "--format", "json", "-q")
    assert r.code == 0, r.err
    got = json.loads(r.out)
    grid = RattleStudyGrid(models=("single",), engines=("inline4",), gears=(4,),
                           dampers=("linear",), speeds_rad_s=(90.0, 110.0),
                           backlash_rad=0.002, mean_torque_nm=80.0, duration_s=0.25,
                           settle_s=0.1)
    assert got["grid"] == json.loads(json.dumps(grid.as_dict()))
    want = rattle_study("walker2014-table1-fit", grid).table
    pts = pd.DataFrame(got["points"])
    assert len(pts) == len(want) == 2
    for k in ("speed_rad_s", "contact_loss_fraction", "impacts_per_s", "rattle_index_w"):
        np.testing.assert_allclose(pts[k], want[k], rtol=1e-12, err_msg=k)
    assert out.is_file()


@pytest.mark.parametrize("args, line", [
    (["--models", "single,triple"], "--models = 'single,triple': expected a comma-separated "
                                    "list of single, dual"),
    (["--engines", ","], "--engines = ',': expected a comma-separated list of inline4, "
                         "inline6, v8"),
    (["--dampers", "alt5"], "--dampers = 'alt5': expected a comma-separated list of linear, "
                            "alt1, alt2, alt3, alt4"),
    (["--gears", "4,7"], "--gears = '4,7': expected gears 1-6, comma-separated"),
    (["--gears", "0"], "--gears = '0': expected gears 1-6, comma-separated"),
    (["--gears", "x"], "--gears = 'x': expected gears 1-6, comma-separated"),
])
def test_rattle_study_names_the_option_its_value_and_the_choices(run_cli, args, line):
    """The whole line: the field, the value as typed (quoted: it is text) and what is
    expected (gears 1-6 at both ends)."""
    r = run_cli("rattle-study", *args, "-q")
    assert r.code == 2 and r.out == ""
    assert r.err.strip() == f"dctvib: error: {line}"
