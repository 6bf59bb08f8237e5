"""``dctvib sweep-speed`` and the nonlinear options: output formats and bad inputs."""

from __future__ import annotations

import json

import pytest


def test_sweep_speed_json(run_cli):
    r = run_cli("sweep-speed", "--model", "dual", "--damper", "alt1", "--speed-range",
                "90:110:5", "--format", "json")
    assert r.code == 0, r.err
    data = json.loads(r.out)
    assert data["damper"] == "alt1" and data["element"] == "4"
    assert data["method"] == "hbm-continuation" and data["harmonics"] >= 8
    assert data["residual"] <= 1e-9
    pts = data["points"]
    assert pts[0]["speed_rad_s"] == 90.0 and pts[-1]["speed_rad_s"] == pytest.approx(110.0)
    assert {"angle_p2p_rad", "velocity_p2p_rad_s", "acceleration_p2p_rad_s2", "stable"} <= set(
        pts[0])
    assert all(p["angle_p2p_rad"] > 0 for p in pts)
    assert len(data["linear"]) == 5
    # the nonlinear damper (softer below neutral) changes the response of element 4
    assert pts[0]["angle_p2p_rad"] != pytest.approx(data["linear"][0]["angle_p2p_rad"],
                                                    rel=1e-3)


def test_sweep_speed_table_csv_and_plot(run_cli, tmp_path):
    r = run_cli("sweep-speed", "--damper", "linear", "--speed-range", "80:120:5")
    assert r.code == 0, r.err
    assert "speed_rad_s" in r.out and "angle_p2p_rad" in r.out
    r = run_cli("sweep-speed", "--damper", "alt2", "--speed-range", "95:105:3", "--format",
                "csv", "--plot", tmp_path / "c.png")
    assert r.code == 0, r.err
    header = r.out.splitlines()[0].split(",")
    assert header[:3] == ["point", "speed_rad_s", "angle_p2p_rad"]
    assert (tmp_path / "c.png").stat().st_size > 1000


def test_sweep_speed_damper_file(run_cli, tmp_path):
    p = tmp_path / "d.toml"
    p.write_text("stages = [4500.0, 3000.0]\nbreakpoints = [0.0]\nH1 = 5.0\nH2 = 5.0\n")
    r = run_cli("sweep-speed", "--damper", p, "--speed-range", "95:105:3", "--format", "json")
    assert r.code == 0, r.err
    assert json.loads(r.out)["damper"] == "d"


@pytest.mark.parametrize("text, needle", [
    ("stages = [1.0, 2.0, 3.0]\nbreakpoints = [0.1, -0.1]\n", "breakpoints[1]"),
    ("H1 = -2.0\n", "H1"),
    ("stages = [4500.0, -10.0]\nbreakpoints = [0.0]\n", "stages[1]"),
    ("bogus = 1\n", "bogus"),
])
def test_bad_damper_files_exit_2_one_line(run_cli, tmp_path, text, needle):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    r = run_cli("sweep-speed", "--damper", p, "--speed-range", "95:105:3")
    assert r.code == 2
    assert len(r.err_lines) == 1 and r.err_lines[0].startswith("dctvib: error:")
    assert needle in r.err_lines[0]


@pytest.mark.parametrize("args, needle", [
    (("--damper", "alt7"), "--damper"),
    (("--speed-range", "120:80"), "--speed-range"),
    (("--speed-range", "0:80:4"), "--speed-range"),
    (("--torque", "nan"), "--torque"),
    (("--dof", "nothing"), "dof"),
])
def test_bad_options_exit_2_one_line(run_cli, args, needle):
    base = {"--damper": "alt1", "--speed-range": "95:105:3"}
    argv = ["sweep-speed"]
    given = dict(zip(args[::2], args[1::2], strict=True))
    for k, v in {**base, **given}.items():
        argv += [k, v]
    r = run_cli(*argv)
    assert r.code == 2
    assert len(r.err_lines) == 1 and needle in r.err_lines[0]


def test_non_convergence_exit_2_one_line(run_cli, tmp_path):
    """A hysteresis switching far too sharply for the harmonics allowed: the harmonic
    count does not converge, reported as one line naming the speed and residual."""
    p = tmp_path / "sharp.toml"
    p.write_text("H1 = 10.0\nH2 = 10.0\nvelocity_smoothing = 1e-6\n")
    r = run_cli("sweep-speed", "--damper", p, "--speed-range", "95:105:3")
    assert r.code == 2
    assert len(r.err_lines) == 1
    assert "did not converge" in r.err_lines[0] and "rad/s" in r.err_lines[0]


def test_response_with_nonlinear_damper_json(run_cli):
    r = run_cli("response", "--vehicle", "grounded", "--model", "single", "--speed", "100",
                "--damper", "alt4",
                "--format", "json", "--points", "9")
    assert r.code == 0, r.err
    d = json.loads(r.out)
    for key in ("model", "gear", "grounded", "parameter_set", "method", "engine",
                "speed_rad_s", "mean_torque_nm", "fundamental_period_s", "orders", "dofs",
                "time_s", "series", "harmonics", "residual", "stable"):
        assert key in d
    assert d["method"] == "hbm" and d["harmonics"] >= 8 and d["stable"] is True
    assert d["residual"] <= 1e-9 and len(d["time_s"]) == 9
    # alt4 has stages: the mean torque winds it up by default (Eq. 15); Eq. 19 alone on
    # request gives the neutral-position value
    assert d["include_mean"] is True
    assert d["dofs"]["synchronizer"]["angle_p2p_rad"] == pytest.approx(0.0794709, rel=1e-4)
    r = run_cli("response", "--vehicle", "grounded", "--model", "single", "--speed", "100",
                "--damper", "alt4",
                "--format", "json", "--points", "9", "--no-mean-torque")
    assert json.loads(r.out)["dofs"]["synchronizer"]["angle_p2p_rad"] == pytest.approx(
        0.0563113, rel=1e-4)


def test_response_linear_damper_keeps_linear_path(run_cli):
    r = run_cli("response", "--vehicle", "grounded", "--speed", "100", "--damper", "linear",
                "--format", "json")
    assert r.code == 0, r.err
    assert json.loads(r.out)["method"] == "linear"


def test_response_method_time_matches_hbm(run_cli):
    out = {}
    for m in ("hbm", "time"):
        r = run_cli("response", "--vehicle", "grounded", "--speed", "100", "--damper", "alt2",
                    "--method", m,
                    "--format", "json", "--points", "3")
        assert r.code == 0, r.err
        out[m] = json.loads(r.out)
    assert out["time"]["method"] == "time"
    a, b = (out[m]["dofs"]["synchronizer"]["acceleration_p2p_rad_s2"] for m in ("hbm", "time"))
    assert a == pytest.approx(b, rel=1e-4)


def test_response_bad_damper_exit_2(run_cli, tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("stages = [1.0, 2.0]\nbreakpoints = [0.0]\nH2 = -1.0\n")
    r = run_cli("response", "--vehicle", "grounded", "--speed", "100", "--damper", p)
    assert r.code == 2 and len(r.err_lines) == 1 and "H2" in r.err_lines[0]


def test_response_nonlinear_needs_grounded_vehicle(run_cli):
    r = run_cli("response", "--speed", "100", "--damper", "alt1", "--vehicle", "free")
    assert r.code == 2 and len(r.err_lines) == 1 and "--vehicle" in r.err_lines[0]
