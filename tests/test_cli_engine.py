"""``dctvib engine`` (the JSON contract, misfire, CSV, plots, bad input) and ``--engine``
with slider-crank presets on response, campbell, simulate and sweep-speed."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from dctvib.excitation import engine
from dctvib.excitation.slider_crank.presets import PHYSICAL_ENGINES, physical_engine


def one_line_error(run, *needles):
    assert run.code == 2, (run.code, run.out, run.err)
    assert "Traceback" not in run.err
    lines = run.err_lines
    assert len(lines) == 1 and lines[0].startswith("dctvib: error: "), run.err
    for n in needles:
        assert n in lines[0], (n, lines[0])


@pytest.mark.parametrize("name", PHYSICAL_ENGINES)
def test_engine_json_contract(run_cli, name):
    r = run_cli("engine", "--engine", name, "--speed", "150", "--torque", "90",
                "--format", "json")
    assert r.code == 0, r.err
    d = json.loads(r.out)
    assert {"engine", "speed_rad_s", "mean_torque_nm", "orders"} <= set(d)
    assert d["engine"] == name and d["speed_rad_s"] == 150.0
    assert d["mean_torque_nm"] == pytest.approx(90.0, rel=1e-12)
    orders = [o["order"] for o in d["orders"]]
    assert orders == list(np.arange(1, 25) / 2.0)          # half orders up to 12
    for o in d["orders"]:
        assert {"order", "amplitude_nm", "phase_rad"} <= set(o)
    s = physical_engine(name).spectrum(150.0, 90.0, max_order=12)
    np.testing.assert_allclose([o["amplitude_nm"] for o in d["orders"]], s.amplitude_nm)
    # phases referred to cylinder 1's firing TDC: they rebuild the torque curve
    th = np.asarray(d["crank_angle_rad"])
    rebuilt = 90.0 + sum(o["amplitude_nm"] * np.sin(o["order"] * th + o["phase_rad"])
                         for o in d["orders"])
    err = np.sqrt(np.mean((rebuilt - np.asarray(d["torque_nm"])) ** 2))
    assert err < 0.01 * np.ptp(d["torque_nm"])


def test_engine_misfire_restores_half_orders(run_cli):
    ok = json.loads(run_cli("engine", "--engine", "si-inline4", "--speed", "100",
                            "--torque", "100", "--format", "json").out)
    mis = json.loads(run_cli("engine", "--engine", "si-inline4", "--speed", "100",
                             "--torque", "100", "--misfire", "3", "--format", "json").out)
    half = {o["order"]: o["amplitude_nm"] for o in ok["orders"]}
    half_m = {o["order"]: o["amplitude_nm"] for o in mis["orders"]}
    assert half[0.5] < 1e-9 and half_m[0.5] > 5.0
    assert mis["misfire"] == [3] and mis["cylinder_scale"] == [1.0, 1.0, 0.0, 1.0]
    assert mis["mean_torque_nm"] == pytest.approx(100.0)


def test_engine_table_csv_out_plot(run_cli, tmp_path):
    out, png = tmp_path / "t.csv", tmp_path / "e.png"
    r = run_cli("engine", "--engine", "si-v8", "--speed", "300", "--torque", "200",
                "--out", out, "--plot", png, "--points", "181")
    assert r.code == 0, r.err
    assert "si-v8" in r.out and "order" in r.out
    df = pd.read_csv(out)
    assert len(df) == 181 and {"crank_angle_rad", "torque_nm", "gas_torque_nm",
                               "inertia_torque_nm", "cylinder_8_pressure_pa"} <= set(df)
    assert png.stat().st_size > 1000
    r = run_cli("engine", "--engine", "si-inline4", "--format", "csv", "--max-order", "16")
    df = pd.read_csv(__import__("io").StringIO(r.out))
    assert df["order"].max() == 16.0 and "amplitude_nm" in df
    r = run_cli("engine", "--engine", "inline4", "--format", "json")
    d = json.loads(r.out)
    assert {o["order"]: o["amplitude_nm"] for o in d["orders"]}[2.0] == pytest.approx(180.0)


def test_engine_pressure_trace(run_cli, tmp_path):
    eng = physical_engine("diesel-inline6")
    deg = np.arange(-360.0, 360.0, 1.0)
    p = eng.cylinder_pressure(np.radians(deg), 800.0)
    f = tmp_path / "p.csv"
    pd.DataFrame({"crank_angle_deg": deg, "pressure_pa": p}).to_csv(f, index=False)
    d = json.loads(run_cli("engine", "--engine", "diesel-inline6", "--pressure-trace", f,
                           "--format", "json").out)
    assert d["mean_torque_nm"] == pytest.approx(800.0, rel=2e-3)
    bad = tmp_path / "bad.csv"
    pd.DataFrame({"crank_angle_deg": deg[::-1], "pressure_pa": p}).to_csv(bad, index=False)
    one_line_error(run_cli("engine", "--engine", "diesel-inline6", "--pressure-trace", bad),
                   "crank_angle_deg")


def test_engine_imep_sets_the_load(run_cli):
    d = json.loads(run_cli("engine", "--engine", "si-inline4", "--imep", "6.29e5",
                           "--format", "json").out)
    assert d["imep_pa"] == pytest.approx(6.29e5, rel=1e-12)
    assert d["load"]["intake_pressure_pa"] == pytest.approx(0.56e5, rel=0.05)
    one_line_error(run_cli("engine", "--imep", "5e5", "--torque", "80"), "--imep")


@pytest.mark.parametrize("args, needle", [
    (("--engine", "si-inline4", "--misfire", "5"), "misfire = 5"),
    (("--engine", "si-inline4", "--torque", "-3"), "mean_torque = -3.0"),
    (("--engine", "si-inline4", "--torque", "900"), "full-load"),
    (("--engine", "si-inline4", "--speed", "-1"), "--speed"),
    (("--engine", "nope"), "engine = 'nope'"),
    (("--engine", "inline4", "--misfire", "1"), "--engine"),
])
def test_engine_bad_input(run_cli, args, needle):
    one_line_error(run_cli("engine", *args), needle)


@pytest.mark.parametrize("old, new, needle", [
    ("conrod_m = { value = 0.143", "conrod_m = { value = 0.03", "conrod_m = 0.03"),
    ("reciprocating_mass_kg = { value = 0.60", "reciprocating_mass_kg = { value = 0.0",
     "reciprocating_mass_kg = 0.0"),
    ("bore_m = { value = 0.086", "bore_m = { value = -0.086", "bore_m = -0.086"),
    ("[1, 3, 4, 2]", "[1, 3, 3, 2]", "firing_order = [1, 3, 3, 2]"),
    ("[1, 3, 4, 2]", "[1, 4, 3, 2]", "firing_order = [1, 4, 3, 2]"),   # not the crank's
])
def test_engine_bad_file(run_cli, tmp_path, old, new, needle):
    from importlib import resources

    src = resources.files("dctvib").joinpath("data", "engines", "si-inline4.toml").read_text(
        encoding="utf-8")
    assert src.count(old) >= 1
    f = tmp_path / "e.toml"
    f.write_text(src.replace(old, new, 1), encoding="utf-8")
    one_line_error(run_cli("engine", "--engine", f), needle)
    one_line_error(run_cli("response", "--vehicle", "grounded", "--engine", f, "--speed", "100"),
                   needle)


def test_engine_bad_trace_values(run_cli, tmp_path):
    deg = np.arange(-360.0, 360.0, 2.0)
    p = np.full(deg.size, 1e5)
    p[200] = -1.0
    f = tmp_path / "neg.csv"
    pd.DataFrame({"crank_angle_deg": deg, "pressure_pa": p}).to_csv(f, index=False)
    one_line_error(run_cli("engine", "--pressure-trace", f), "pressure_pa = -1.0")
    g = tmp_path / "gap.csv"
    keep = (deg < -100) | (deg > 0)
    pd.DataFrame({"crank_angle_deg": deg[keep], "pressure_pa": 1e5}).to_csv(g, index=False)
    one_line_error(run_cli("engine", "--pressure-trace", g),
                   "crank_angle_deg = -102.0: gap of 104 deg")


def test_response_with_physical_engine(run_cli):
    r = run_cli("response", "--vehicle", "grounded", "--model", "dual", "--engine", "si-v8",
                "--speed", "120",
                "--torque", "150", "--format", "json")
    assert r.code == 0, r.err
    d = json.loads(r.out)
    e = engine("si-v8", speed=120.0, torque=150.0)
    assert d["engine"] == "si-v8"
    np.testing.assert_allclose([o["torque_amplitude_nm"] for o in d["orders"]],
                               e.amplitudes * 150.0, rtol=1e-10)


def test_campbell_simulate_sweep_speed_take_physical_engines(run_cli):
    r = run_cli("campbell", "--vehicle", "grounded", "--model", "single", "--engine", "si-inline4",
                "--speed-range",
                "50:450:40", "--format", "json")
    assert r.code == 0, r.err
    d = json.loads(r.out)
    assert d["speed_dependent_engine"] is True
    # the slider-crank spectrum is taken at every speed of the sweep, not at one speed
    for k in (0, 17, 39):
        e = engine("si-inline4", speed=d["speed_rad_s"][k], torque=100.0)
        got = {o["order"]: o["torque_amplitude_nm"][k] for o in d["orders"]}
        np.testing.assert_allclose([got[q] for q in e.orders], e.amplitudes * 100.0,
                                   rtol=1e-10)
    first = [o["torque_amplitude_nm"][0] for o in d["orders"]]
    last = [o["torque_amplitude_nm"][-1] for o in d["orders"]]
    assert not np.allclose(first, last, rtol=1e-3)  # the inertia orders grow as Omega^2
    r = run_cli("simulate", "--model", "single", "--engine", "diesel-inline6", "--torque",
                "300", "--speed", "150", "--duration", "0.05", "--format", "json")
    assert r.code == 0, r.err
    assert json.loads(r.out)["engine"] == "diesel-inline6"
    r = run_cli("sweep-speed", "--model", "single", "--damper", "alt3", "--engine",
                "si-inline6", "--speed-range", "80:200:12", "--format", "json")
    assert r.code == 0, r.err
    assert json.loads(r.out)["engine"] == "si-inline6"
    one_line_error(run_cli("response", "--vehicle", "grounded", "--engine", "si-inline4",
                           "--speed", "100",
                           "--torque", "0"), "mean_torque")
