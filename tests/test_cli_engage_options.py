"""Every option of ``dctvib engage`` and ``dctvib engage-map`` reaches the computation
with its documented meaning: the command's JSON equals the library's result for the
equivalent argument, and that argument changes the result (so an option the command
dropped or misread would fail).

The command and the library run the same arithmetic on the same inputs; 1e-12 relative
allows only a last-bit difference of a unit conversion (rpm)."""

from __future__ import annotations

import io
import json
import math

import numpy as np
import pandas as pd
import pytest

from dctvib.synchronizer import load_synchronizer, ramp, table
from dctvib.timedomain.engagement import engagement, engagement_map, monte_carlo, prepare

F_SET = load_synchronizer(None).values["actuator_force"]  # N, the shipped set's

# the command's defaults, spelled out for the library (whose vehicle default differs)
BASE_CLI = ("engage", "--vehicle", "grounded", "--harmonics", "off", "--format", "json")
BASE_API = dict(harmonics=False, vehicle="grounded")
COMPARED = ("sync_time_s", "sync_friction_work_j", "friction_work_j", "contact_time_s",
            "slip_at_sync_start_rad_s", "initial_slip_rad_s", "target_inertia_kg_m2",
            "min_lock_ratio", "second_bump_force_n", "dog_contact_slip_rad_s",
            "complete_time_s", "drag_work_j", "engine_work_j", "steps")


def _same(cli: dict, summary: dict) -> None:
    for k in COMPARED:
        assert cli[k] == pytest.approx(summary[k], rel=1e-12, abs=0.0, nan_ok=True), k


def _differs(a: dict, b: dict) -> bool:
    return any(not (a[k] == pytest.approx(b[k], rel=1e-9, nan_ok=True)) for k in COMPARED)


@pytest.fixture(scope="module")
def base_summary():
    return engagement(compare=False, sample_interval=None, **BASE_API).summary


def _actuator_csv(tmp_path):
    f = tmp_path / "force.csv"
    f.write_text("time_s,force_n\n0,0\n0.005,300\n0.02,450\n", encoding="utf-8")
    return str(f)


CASES = [
    (["--model", "dual"], dict(model="dual")),
    (["--gear", "3"], dict(gear=3)),
    (["--target-gear", "3"], dict(target_gear=3)),
    (["--speed", "1200rpm"], dict(speed=1200 * math.pi / 30)),
    (["--speed", "140"], dict(speed=140.0)),
    (["--harmonics", "on", "--torque", "180"], dict(harmonics=True, torque=180.0)),
    (["--vehicle", "free"], dict(vehicle="free")),
    (["--set", "cone_mu_dynamic=0.09"], dict(sync_overrides={"cone_mu_dynamic": 0.09})),
    (["--set", "K1=9000"], dict(overrides={"K1": 9000.0})),
    (["--harmonics", "on"], dict(harmonics=True)),
    (["--harmonics", "on", "--engine", "v8"], dict(harmonics=True, engine="v8")),
    (["--harmonics", "on", "--crank-angle", "1.0"], dict(harmonics=True, crank_angle=1.0)),
    (["--drag", "off"], dict(drag=False)),
    (["--hub", "fixed"], dict(hub="fixed")),
    (["--drag-reference", "slip"], dict(drag_reference="slip")),
    (["--open-shaft-speed", "90"], dict(open_shaft_speed=90.0)),
    (["--actuator-force", "520"], dict(actuator=ramp(520.0, 0.0))),
    (["--actuator-ramp", "0.01"], dict(actuator=ramp(F_SET, 0.01))),
    (["--actuator-force", "520", "--actuator-ramp", "0.01"],
     dict(actuator=ramp(520.0, 0.01))),
    (["--actuator-table", "FORCE_CSV"],
     dict(actuator=table([0.0, 0.005, 0.02], [0.0, 300.0, 450.0]))),
    (["--rtol", "1e-6"], dict(rtol=1e-6)),
    (["--damper", "alt1"], dict(damper="alt1")),
    (["--dog-offset", "0.0"], dict(dog_offset=0.0)),
]


@pytest.mark.parametrize("args, api", CASES, ids=[" ".join(a) for a, _ in CASES])
def test_each_engage_option_is_the_librarys_argument(run_cli, tmp_path, base_summary,
                                                     args, api):
    args = [_actuator_csv(tmp_path) if a == "FORCE_CSV" else a for a in args]
    r = run_cli(*BASE_CLI, *args)
    assert r.code == 0, r.err
    got = json.loads(r.out)
    expect = engagement(sample_interval=None, **{**BASE_API, **api})
    _same(got, expect.summary)
    assert _differs(expect.summary, base_summary), "the option changes nothing here"
    if api.get("harmonics"):
        # with harmonics on, the command also reports the run on the mean torque alone
        assert got["without_harmonics"]["sync_time_s"] == pytest.approx(
            expect.summary["without_harmonics"]["sync_time_s"], rel=1e-12)


def test_the_ramp_and_the_force_of_the_set_are_used_when_not_given(run_cli):
    """--actuator-ramp alone keeps the set's force; a --set of the set's force or ramp
    time is what the command runs without the options."""
    r = json.loads(run_cli(*BASE_CLI, "--set", "actuator_force=520", "--set",
                           "actuator_ramp_time=0.01").out)
    expect = engagement(sample_interval=None, **BASE_API,
                        sync_overrides={"actuator_force": 520.0,
                                        "actuator_ramp_time": 0.01}).summary
    _same(r, expect)
    r2 = json.loads(run_cli(*BASE_CLI, "--set", "actuator_force=520", "--actuator-ramp",
                            "0.01").out)
    _same(r2, expect)


def test_samples_and_seed_give_the_librarys_monte_carlo(run_cli):
    r = run_cli(*BASE_CLI, "--samples", "6", "--seed", "5")
    assert r.code == 0, r.err
    got = json.loads(r.out)["monte_carlo"]
    setup = prepare(**BASE_API)
    mc = monte_carlo(setup, 6, 5)
    want = mc.to_dict()
    assert got["seed"] == 5 and got["samples"] == 6
    for k in ("premature_unblock_probability", "clash_probability", "min_lock_ratio"):
        assert got[k] == pytest.approx(want[k], rel=1e-12), k
    for k in ("sync_time_s", "friction_work_j", "dog_contact_slip_rad_s"):
        assert got[k] == pytest.approx(want[k], rel=1e-12), k
    other = json.loads(run_cli(*BASE_CLI, "--samples", "6", "--seed", "6").out)
    assert {k: v for k, v in other["monte_carlo"].items() if k != "seed"} != \
        {k: v for k, v in got.items() if k != "seed"}


def test_out_and_csv_format_write_the_series_and_the_samples(run_cli, tmp_path):
    out = tmp_path / "series.csv"
    r = run_cli(*BASE_CLI, "--out", str(out))
    assert r.code == 0, r.err
    series = pd.read_csv(out)
    expect = engagement(sample_interval=1e-4, compare=False, **BASE_API)
    want = expect.to_dataframe()
    assert list(series.columns) == list(want.columns)
    # the CSV's text of the floats reads back to 1e-12 (pandas writes repr digits)
    np.testing.assert_allclose(series["slip_rad_s"], want["slip_rad_s"], rtol=1e-12,
                               atol=1e-12)
    r = run_cli("engage", "--vehicle", "grounded", "--harmonics", "off", "--format", "csv",
                "--samples", "4")
    mc = pd.read_csv(io.StringIO(r.out))
    want = monte_carlo(prepare(**BASE_API), 4, 0).to_dataframe()
    assert len(mc) == 4
    np.testing.assert_allclose(mc["sync_time_s"], want["sync_time_s"], rtol=1e-12)
    # a CSV round trip: pandas 2.1's float parser (the lower bound) is not correctly
    # rounded and reads repr digits back 1 ulp off (1.1e-15 relative seen)
    np.testing.assert_allclose(mc["dog_offset_rad"], want["dog_offset_rad"], rtol=1e-14)


def test_the_table_shows_the_numbers_of_the_json(run_cli, base_summary, monkeypatch):
    # a terminal wide enough for the table unfolded (a narrower one folds it into blocks:
    # tests/test_cli_tables.py; a pipe counts as 100 columns)
    monkeypatch.setenv("COLUMNS", "200")
    r = run_cli("engage", "--vehicle", "grounded", "--harmonics", "off")
    assert r.code == 0, r.err
    rows = {line.split()[0]: line.split() for line in r.out.splitlines() if line.strip()}
    for k in ("sync_time_s", "min_lock_ratio", "second_bump_force_n", "complete_time_s"):
        shown = float(rows[k][1])
        assert shown == pytest.approx(base_summary[k], rel=1e-3), k


def test_engage_map_options_are_the_librarys_grid(run_cli, tmp_path):
    """--vary of a speed range in rpm, a text list, an on/off list and a numeric range;
    --samples, --seed, --max-clash and --out."""
    out = tmp_path / "map.csv"
    r = run_cli("engage-map", "--vary", "speed=900rpm:1200rpm:2", "--vary", "model=single",
                "--vary", "harmonics=off", "--vary", "cone_mu_dynamic=0.09:0.1:2",
                "--samples", "3", "--seed", "2", "--max-clash", "0", "--out", str(out),
                "--format", "json")
    assert r.code == 0, r.err
    got = json.loads(r.out)
    assert (got["samples"], got["seed"]) == (3, 2)
    grid = {"speed": [900 * math.pi / 30, 1200 * math.pi / 30], "model": ["single"],
            "harmonics": [False], "cone_mu_dynamic": [0.09, 0.1]}
    want = engagement_map(grid, 3, 2).to_dataframe()
    cells = pd.DataFrame(got["cells"])
    assert len(cells) == len(want) == 4
    np.testing.assert_allclose(cells["speed"], want["speed"], rtol=1e-12)
    np.testing.assert_allclose(cells["cone_mu_dynamic"], want["cone_mu_dynamic"], rtol=0)
    numeric = [k for k in want.columns if want[k].dtype.kind == "f"]
    assert {"sync_time_mean_s", "friction_work_mean_j", "clash_probability"} <= set(numeric)
    for k in numeric:  # every statistic of a cell, whatever the library names it
        np.testing.assert_allclose(cells[k], want[k], rtol=1e-12, err_msg=k)
    # at most 0: the cells without a clash (the bound is inclusive)
    assert list(cells["meets_max_clash"]) == list(want["clash_probability"] == 0.0)
    written = pd.read_csv(out)
    np.testing.assert_allclose(written["sync_time_mean_s"], want["sync_time_mean_s"],
                               rtol=1e-12)
    # cells differ along the mu axis: the coordinate reached the synchronizer
    assert len(set(np.round(cells["sync_time_mean_s"], 12))) == 4
