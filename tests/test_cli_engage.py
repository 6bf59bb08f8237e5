"""``dctvib engage`` and ``engage-map``: the JSON contract, the verification switches
and bad input (one line, exit status 2, no file written)."""

from __future__ import annotations

import json
import math

import pytest

CONTRACT = ("parameters", "target_inertia_kg_m2", "initial_slip_rad_s",
            "slip_at_sync_start_rad_s", "cone_torque_nm", "sync_time_s",
            "sync_friction_work_j", "friction_work_j", "drag_work_j", "min_lock_ratio",
            "premature_unblock", "clash", "phases", "harmonics")


@pytest.fixture
def _run(run_cli):
    return run_cli


def test_json_contract_and_monte_carlo(_run):
    r = _run("engage", "--vehicle", "grounded", "--model", "dual", "--gear", "3", "--engine", "v8",
             "--speed", "150",
             "--torque", "120", "--format", "json", "--samples", "30", "--seed", "4")
    assert r.code == 0, r.out
    d = json.loads(r.out)
    for k in CONTRACT:
        assert k in d, k
    assert d["harmonics"] is True and isinstance(d["clash"], bool)
    assert d["parameters"]["cone_mu_dynamic"] == 0.1
    names = [p["name"] for p in d["phases"]]
    assert names == ["initial_displacement", "speed_synchronization", "ring_unblocking",
                     "second_displacement", "hub_indexing", "engaged"]
    starts = [p["start_s"] for p in d["phases"]]
    assert starts == sorted(starts)
    assert all(p["end_s"] >= p["start_s"] for p in d["phases"])
    mc = d["monte_carlo"]
    assert mc["samples"] == 30 and 0 <= mc["clash_probability"] <= 1
    assert mc["sync_time_s"]["p95"] >= mc["sync_time_s"]["mean"] * 0.5
    again = json.loads(_run("engage", "--vehicle", "grounded", "--model", "dual", "--gear", "3",
                            "--engine", "v8",
                            "--speed", "150", "--torque", "120", "--format", "json",
                            "--samples", "30", "--seed", "4").out)
    assert again["monte_carlo"] == mc


def test_switches_reach_the_closed_form(_run):
    r = _run("engage", "--vehicle", "grounded", "--harmonics", "off", "--drag", "off", "--hub",
             "fixed",
             "--actuator-force", "500", "--format", "json")
    d = json.loads(r.out)
    J, dw = d["target_inertia_kg_m2"], d["slip_at_sync_start_rad_s"]
    Tc = 500 * 2 * 0.1 * 0.035 / math.sin(0.113446)  # the default's double 35 mm cone
    assert d["cone_torque_nm"] == pytest.approx(Tc, rel=1e-12)
    assert d["sync_time_s"] == pytest.approx(J * dw / Tc, rel=1e-6)
    assert d["sync_friction_work_j"] == pytest.approx(J * dw**2 / 2, rel=1e-6)
    assert d["drag_work_j"] == 0.0 and d["harmonics"] is False


@pytest.mark.parametrize("args,field", [
    (["--set", "cone_mu_dynamic=0"], "cone_mu_dynamic"),
    (["--set", "ring_mu_index=1.2"], "ring_mu_index"),
    (["--set", "cone_half_angle=0.8"], "cone_half_angle"),
    (["--set", "ring_index_chamfer_angle=1.6"], "ring_index_chamfer_angle"),
    (["--set", "target_gear_inertia=-1"], "target_gear_inertia"),
    (["--set", "sleeve_mass=0"], "sleeve_mass"),
    (["--set", "cone_radius=0"], "cone_radius"),
    (["--actuator-force", "-5"], "--actuator-force"),
    (["--actuator-force", "5"], "criteria_time_limit"),  # below the 10 N detent
    (["--target-gear", "4"], "target_gear"),
])
def test_bad_input_one_line_exit_2(_run, args, field, tmp_path):
    out = tmp_path / "series.csv"
    r = _run("engage", "--vehicle", "grounded", *args, "--out", str(out))
    assert r.code == 2 and r.out == ""
    lines = r.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"dctvib: error: {field} = ")
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_actuator_table_must_increase(_run, tmp_path):
    table = tmp_path / "force.csv"
    table.write_text("time_s,force_n\n0,0\n0.01,300\n0.005,400\n")
    r = _run("engage", "--vehicle", "grounded", "--actuator-table", str(table))
    assert r.code == 2 and "actuator_time_s = 0.005" in r.err
    table.write_text("time_s,force_n\n0,0\n0.01,300\n0.02,400\n")
    r = _run("engage", "--vehicle", "grounded", "--actuator-table", str(table), "--format", "json")
    assert r.code == 0 and json.loads(r.out)["cone_torque_nm"] is None


def test_series_csv_and_map(_run, tmp_path):
    out = tmp_path / "s.csv"
    r = _run("engage", "--vehicle", "grounded", "--out", str(out), "--format", "json")
    assert r.code == 0
    head = out.read_text().splitlines()[0].split(",")
    for col in ("time_s", "slip_rad_s", "sleeve_position_m", "cone_torque_nm",
                "index_torque_nm", "synchronizer_speed_rad_s"):
        assert col in head
    r = _run("engage-map", "--vary", "actuator_force=150,600", "--vary",
             "harmonics=on,off", "--samples", "8", "--format", "json", "--max-clash", "0.1")
    assert r.code == 0, r.out
    cells = json.loads(r.out)["cells"]
    assert len(cells) == 4
    by = {(c["actuator_force"], c["harmonics"]): c for c in cells}
    # more force, shorter synchronization (the mean over the same random samples)
    assert by[(600.0, True)]["sync_time_mean_s"] < by[(150.0, True)]["sync_time_mean_s"]
    assert by[(600.0, False)]["sync_time_p95_s"] == pytest.approx(
        by[(600.0, False)]["sync_time_mean_s"], rel=1e-9)  # no harmonics: no spread


def test_plots_are_written(_run, tmp_path):
    one, mc = tmp_path / "one.png", tmp_path / "mc.png"
    assert _run("engage", "--vehicle", "grounded", "--plot", str(one)).code == 0
    assert _run("engage", "--vehicle", "grounded", "--samples", "20", "--plot", str(mc)).code == 0
    for p in (one, mc):
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000


def test_speeds_in_rpm(_run):
    a = json.loads(_run("engage", "--vehicle", "grounded", "--speed", "1500rpm", "--format",
                        "json").out)
    b = json.loads(_run("engage", "--vehicle", "grounded", "--speed", str(1500 * 2 * math.pi / 60),
                        "--format",
                        "json").out)
    assert a["engine_speed_rad_s"] == pytest.approx(1500 * 2 * math.pi / 60, rel=1e-15)
    assert a["sync_time_s"] == b["sync_time_s"]
    r = _run("engage", "--vehicle", "grounded", "--speed", "1500rmp")
    assert r.code == 2 and "--speed = '1500rmp': unknown unit" in r.err
    m = json.loads(_run("engage-map", "--vary", "speed=1000rpm:3000rpm:3", "--samples", "2",
                        "--format", "json").out)
    assert [c["speed"] for c in m["cells"]] == pytest.approx(
        [1000 * math.pi / 30, 2000 * math.pi / 30, 3000 * math.pi / 30], rel=1e-12)


def test_monte_carlo_output_carries_wilson_intervals_and_null_for_no_unblock(_run):
    from dctvib.results.intervals import wilson_interval

    d = json.loads(_run("engage", "--vehicle", "grounded", "--format", "json", "--samples", "8",
                        "--seed", "1").out)
    assert d["premature_unblock"] is False and d["premature_unblock_time_s"] is None
    mc = d["monte_carlo"]
    k = round(mc["clash_probability"] * 8)
    assert mc["clash_probability_ci95"] == pytest.approx(list(wilson_interval(k, 8)),
                                                         abs=1e-15)
    text = _run("engage", "--vehicle", "grounded", "--samples", "8", "--seed", "1").out
    lo, hi = mc["premature_unblock_probability_ci95"]
    assert f"premature unblock 0 [{lo:.3g}, {hi:.3g}]" in text and "95 % Wilson" in text
    assert "1 (< 0: cone torque reversed)" in text


def test_engage_map_names_the_signed_lock_ratio_and_the_intervals(_run):
    d = json.loads(_run("engage-map", "--vary", "actuator_force=400", "--samples", "4",
                        "--format", "json").out)
    cell = d["cells"][0]
    assert "min_cone_to_index_torque_ratio" in cell and "min_lock_ratio" not in cell
    assert cell["clash_probability_low"] <= cell["clash_probability"] <= \
        cell["clash_probability_high"]


def test_engage_map_json_gives_null_for_a_cell_whose_rings_never_blocked(_run, monkeypatch):
    import pandas as pd

    import dctvib.timedomain.engagement as eng
    from dctvib.timedomain.engagement import EngagementMap

    cells = pd.DataFrame({"actuator_force": [400.0, 500.0], "clash_probability": [0.0, 0.1],
                          "min_cone_to_index_torque_ratio": [1.3, float("nan")]})
    monkeypatch.setattr(eng, "engagement_map",
                        lambda *a, **k: EngagementMap(cells, {"coords": ["actuator_force"]}))
    r = _run("engage-map", "--vary", "actuator_force=400,500", "--samples", "4",
             "--format", "json")
    assert r.code == 0, r.err
    got = json.loads(r.out)["cells"]
    assert got[0]["min_cone_to_index_torque_ratio"] == 1.3
    assert got[1]["min_cone_to_index_torque_ratio"] is None
    assert got[1]["clash_probability"] == 0.1
