"""``dctvib response`` and ``dctvib campbell``: outputs and one-line errors (exit 2)."""

from __future__ import annotations

import io
import json

import numpy as np
import pandas as pd
import pytest

from dctvib import powertrain, undamped_modes
from dctvib.cli.main import main
from dctvib.linear.steady_state import steady_state


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_line_error(code, out, err, *words):
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("dctvib: error:")
    for w in words:
        assert w in lines[0]
    assert "Traceback" not in err


def test_response_json(capsys):
    code, out, err = run(capsys, "response", "--vehicle", "grounded", "--model", "dual",
                         "--engine", "inline6",
                         "--speed", "120", "--torque", "80", "--points", "50",
                         "--revolutions", "1", "--format", "json")
    assert code == 0, err
    d = json.loads(out)
    for key in ("model", "gear", "engine", "speed_rad_s", "mean_torque_nm", "orders", "dofs",
                "time_s", "series", "method"):
        assert key in d
    assert d["method"] == "linear" and d["model"] == "dual" and d["engine"] == "inline6"
    assert [o["order"] for o in d["orders"]] == [3, 6, 9]
    assert d["orders"][0]["torque_amplitude_nm"] == pytest.approx(1.2 * 80)
    sync = d["dofs"]["synchronizer"]
    for key in ("angle_p2p_rad", "velocity_p2p_rad_s", "acceleration_p2p_rad_s2", "orders"):
        assert key in sync
    o0 = sync["orders"][0]
    for key in ("order", "angle_amplitude_rad", "velocity_amplitude_rad_s",
                "acceleration_amplitude_rad_s2", "angle_phase_rad"):
        assert key in o0
    ref = steady_state(powertrain("dual", vehicle="grounded").system, "inline6", 120.0, 80.0)
    j = ref.dof_index("synchronizer")
    assert sync["angle_p2p_rad"] == pytest.approx(ref.angle_p2p_rad[j], rel=1e-12)
    assert o0["angle_amplitude_rad"] == pytest.approx(abs(ref.angle_rad[0, j]), rel=1e-12)
    assert o0["velocity_amplitude_rad_s"] == pytest.approx(360 * o0["angle_amplitude_rad"])
    assert len(d["time_s"]) == 50
    assert d["time_s"][-1] == pytest.approx(2 * np.pi / 120.0)
    series = d["series"]
    assert len(series["synchronizer_angle_rad"]) == 50
    y = np.array(series["synchronizer_angle_rad"])
    assert y.max() - y.min() <= sync["angle_p2p_rad"] * (1 + 1e-12)


def test_response_csv_table_and_plot(capsys, tmp_path):
    code, out, err = run(capsys, "response", "--vehicle", "grounded", "--speed", "100", "--format",
                         "csv",
                         "--set", "K1=10000")
    assert code == 0, err
    df = pd.read_csv(io.StringIO(out))
    assert {"dof", "order", "angle_amplitude_rad", "angle_p2p_rad", "frequency_hz",
            "acceleration_p2p_rad_s2"} <= set(df.columns)
    assert len(df) == 5 * 2
    png = tmp_path / "r.png"
    code, out, err = run(capsys, "response", "--vehicle", "grounded", "--speed", "100", "--gear",
                         "2",
                         "--plot", str(png))
    assert code == 0, err
    assert "angle_p2p_rad" in out and png.stat().st_size > 1000


def test_campbell_json_and_csv(capsys, tmp_path):
    code, out, err = run(capsys, "campbell", "--vehicle", "grounded", "--model", "single",
                         "--engine", "inline4",
                         "--speed-range", "10:600:60", "--format", "json")
    assert code == 0, err
    d = json.loads(out)
    assert len(d["speed_rad_s"]) == 60 and d["dof"] == "synchronizer"
    res = d["resonances"]
    assert res and {"order", "mode", "speed_rad_s", "speed_rpm",
                    "natural_frequency_hz", "damping_ratio"} <= set(res[0])
    r0 = res[0]
    assert r0["speed_rad_s"] == pytest.approx(2 * np.pi * r0["natural_frequency_hz"]
                                              / r0["order"])
    png = tmp_path / "c.png"
    code, out, err = run(capsys, "campbell", "--vehicle", "grounded", "--speed-range", "10:300:20",
                         "--format", "csv",
                         "--dof", "engine", "--plot", str(png))
    assert code == 0, err
    assert len(pd.read_csv(io.StringIO(out))) == 40 and png.exists()
    code, out, err = run(capsys, "campbell", "--vehicle", "grounded", "--speed-range", "10:300:20")
    assert code == 0 and "Resonances crossed" in out


def _engine_file(tmp_path, text):
    p = tmp_path / "bad.toml"
    p.write_text(text, encoding="utf-8")
    return str(p)


@pytest.mark.parametrize("args, words", [
    (["--speed", "-5"], ["--speed"]),
    (["--speed", "0"], ["--speed"]),
    (["--speed", "nan"], ["--speed"]),
    (["--speed", "100", "--torque", "nan"], ["--torque"]),
    (["--speed", "100", "--torque", "inf"], ["--torque"]),
    (["--speed", "100", "--engine", "inline5"], ["engine"]),
    (["--speed", "100", "--points", "1"], ["--points"]),
    (["--speed", "100", "--revolutions", "0"], ["--revolutions"]),
    (["--speed", "100", "--gear", "9"], ["gear"]),
    (["--speed", "100", "--set", "K1=-3"], ["K1"]),
    (["--speed", "100", "--format", "xml"], ["--format"]),
])
def test_response_bad_input(capsys, args, words):
    assert_one_line_error(*run(capsys, "response", "--vehicle", "grounded", *args), *words)


@pytest.mark.parametrize("text, words", [
    ("orders = [0, 4]\namplitudes = [1.0, 0.5]\n", ["orders[0]"]),
    ("orders = [2, 4]\namplitudes = [1.0, -0.5]\n", ["amplitudes[1]"]),
    ("orders = [2, 4]\namplitudes = [1.0]\n", ["amplitudes", "same length"]),
    ("orders = [2, 4]\namplitudes = [1.0, nan]\n", ["amplitudes[1]"]),
])
def test_bad_engine_file(capsys, tmp_path, text, words):
    path = _engine_file(tmp_path, text)
    for cmd in (["response", "--vehicle", "grounded", "--speed", "100"],
                ["campbell", "--vehicle", "grounded", "--speed-range", "10:100"]):
        assert_one_line_error(*run(capsys, *cmd, "--engine", path), *words)


@pytest.mark.parametrize("model", ["single", "dual"])
def test_exactly_on_resonance_without_damping(capsys, model):
    sys = powertrain(model, vehicle="grounded", overrides={"C1": 0.0, "C5": 0.0}).system
    f = undamped_modes(sys).frequency_hz
    speed = 2 * np.pi * f[1] / 2.0  # inline-four order 2 on mode 2
    code, out, err = run(capsys, "response", "--vehicle", "grounded", "--model", model, "--set",
                         "C1=0",
                         "--set", "C5=0", "--speed", repr(float(speed)), "--format", "json")
    assert_one_line_error(code, out, err, "resonance", "order 2")
    assert out == ""


@pytest.mark.parametrize("rng, words", [
    ("300:100", ["--speed-range"]),
    ("100:100", ["--speed-range"]),
    ("-10:100", ["speed"]),
    ("a:b", ["--speed-range"]),
    ("10:100:1", ["--speed-range"]),
])
def test_campbell_bad_range(capsys, rng, words):
    assert_one_line_error(*run(capsys, "campbell", "--vehicle", "grounded", "--speed-range", rng),
                          *words)


def test_campbell_other_bad_input(capsys):
    assert_one_line_error(*run(capsys, "campbell", "--vehicle", "grounded", "--speed-range",
                               "10:100", "--dof",
                               "wheel"), "--dof")
    assert_one_line_error(*run(capsys, "campbell", "--vehicle", "grounded", "--speed-range",
                               "10:100", "--torque",
                               "nan"), "--torque")


def test_response_free_vehicle(capsys):
    code, out, err = run(capsys, "response", "--speed", "100", "--vehicle", "free",
                         "--format", "json")
    assert code == 0, err
    d = json.loads(out)
    assert d["grounded"] is False and d["method"] == "linear"
    assert_one_line_error(*run(capsys, "response", "--speed", "100", "--vehicle", "road"),
                          "--vehicle")
