"""Issue 24 items 2, 6 and 9: inputs that were silently changed, accepted or crashed are
read with their units or refused with one line ``dctvib: error: FIELD = VALUE: reason``,
exit status 2, nothing written. Each test failed on main before the change."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from dctvib.errors import DctvibError

MESSAGE = re.compile(r"^dctvib: error: \S[^=]* = .+: .+$")


def refused(res, *needles):
    """Exit 2, one stderr line in the message format naming every needle, no stdout."""
    assert res.code == 2, (res.code, res.out[-300:], res.err[-1000:])
    assert "Traceback" not in res.err
    assert len(res.err_lines) == 1, res.err
    line = res.err_lines[0]
    assert MESSAGE.match(line), line
    for n in needles:
        assert n in line, (n, line)
    return line


# --- item 2: the actuator table's units and start -------------------------------------

def _table(tmp_path, text, name="force.csv"):
    f = tmp_path / name
    f.write_text(text)
    return f


@pytest.mark.parametrize("header, rows, t_s, f_n", [
    ("time_s,force_n", "0,0\n0.02,400\n", [0.0, 0.02], [0.0, 400.0]),
    ("time_ms,force_n", "0,0\n20,400\n", [0.0, 0.02], [0.0, 400.0]),
    ("time_s,force_kN", "0,0.4\n", [0.0], [400.0]),
    ("Time_ms , Force_kn", "0,0\n20,0.4\n", [0.0, 0.02], [0.0, 400.0]),
    ("", "0,0\n0.02,400\n", [0.0, 0.02], [0.0, 400.0]),  # no header: s and N
])
def test_actuator_table_header_names_the_units(tmp_path, header, rows, t_s, f_n):
    from dctvib.synchronizer import from_csv

    act = from_csv(_table(tmp_path, (header + "\n" if header else "") + rows))
    # 20 * 1e-3 and 0.4 * 1e3 are the SI values to round-off (one ulp)
    np.testing.assert_allclose(act.time_s, t_s, rtol=1e-15, atol=0)
    np.testing.assert_allclose(act.force_n, f_n, rtol=1e-15, atol=0)


def test_actuator_table_from_a_spreadsheet_reads_its_header(tmp_path):
    """A spreadsheet's "CSV UTF-8" starts with a byte-order mark and ends lines with CRLF:
    the documented header is still read (its first name was '\ufefftime_ms', refused)."""
    from dctvib.synchronizer import from_csv

    f = tmp_path / "force.csv"
    f.write_bytes(b"\xef\xbb\xbftime_ms,force_kn\r\n0,0\r\n20,0.4\r\n")
    act = from_csv(f)
    np.testing.assert_allclose(act.time_s, [0.0, 0.02], rtol=1e-15, atol=0)
    np.testing.assert_allclose(act.force_n, [0.0, 400.0], rtol=1e-15, atol=0)


def test_actuator_table_in_kn_gives_the_closed_form_cone_torque(run_cli, tmp_path):
    """0.5 kN from t = 0 is the step of 500 N: T_c = F n mu r / sin(alpha) (as
    test_cli_engage's closed form for --actuator-force 500)."""
    f = _table(tmp_path, "time_s,force_kn\n0,0.5\n")
    r = run_cli("engage", "--vehicle", "grounded", "--harmonics", "off", "--drag", "off", "--hub",
                "fixed",
                "--actuator-table", f, "--format", "json")
    assert r.code == 0, r.err
    from dctvib.synchronizer.parameters import load_synchronizer

    v = load_synchronizer().values  # the default set's cone
    tc = (500 * v["cone_faces"] * v["cone_mu_dynamic"] * v["cone_radius"]
          / math.sin(v["cone_half_angle"]))
    assert json.loads(r.out)["cone_torque_nm"] == pytest.approx(tc, rel=1e-12)


@pytest.mark.parametrize("text, needles", [
    ("t,force_kN\n0,0.4\n", ("actuator_table header = 't,force_kN'", "time_s|time_ms")),
    ("time_s,force_lbf\n0,90\n", ("actuator_table header = 'time_s,force_lbf'",)),
    ("force_n,time_s\n0,0\n", ("actuator_table header = 'force_n,time_s'",)),
    ("time_s,force_n\n5,400\n6,400\n", ("actuator_time_s = 5.0", "start at 0 s")),
    ("time_ms,force_n\n5,400\n", ("actuator_time_s = 0.005",)),
    ("time_s,force_n\n0,0\n0.01,x\n", ("actuator_table = ", "line 3")),
])
def test_actuator_table_refused(run_cli, tmp_path, text, needles):
    f = _table(tmp_path, text)
    out = tmp_path / "series.csv"
    refused(run_cli("engage", "--vehicle", "grounded", "--actuator-table", f, "--out", out),
            *needles)
    assert not out.exists()


def test_python_table_must_start_at_zero():
    from dctvib.synchronizer.actuator import table

    with pytest.raises(DctvibError) as exc:
        table([0.005, 0.01], [400.0, 400.0])
    assert exc.value.field == "actuator_time_s" and exc.value.value == 0.005
    assert table([0.0, 0.01], [0.0, 400.0])(0.005) == pytest.approx(200.0, rel=1e-15)


# --- item 2: other inputs silently changed or accepted --------------------------------

@pytest.mark.parametrize("vary, needle", [
    (["speed=80:300:abc"], "speed = '80:300:abc'"),
    (["speed=80:300:2.5"], "speed = '80:300:2.5'"),
    (["gear=2.7"], "gear = '2.7'"),
    (["gear=2:3:3"], "gear = '2:3:3'"),         # 2, 2.5, 3
    (["gear=2", "gear=3"], "--vary = 'gear=3'"),
    (["speed=100", "torque=50", "speed=150"], "varied twice"),
    (["speed=-5,100"], "speed = '-5,100'"),
    (["speed=1000:6000rpm"], "LOW is in rad/s and HIGH in rpm"),
    (["speed=1000rpm,2000"], "speed = '1000rpm,2000': the speeds mix rpm and rad/s"),
])
def test_engage_map_vary_refused(run_cli, tmp_path, vary, needle):
    out = tmp_path / "map.csv"
    args = [a for v in vary for a in ("--vary", v)]
    refused(run_cli("engage-map", *args, "--samples", "2", "--out", out), needle)
    assert not out.exists()


def test_engage_map_vary_values():
    from dctvib.cli.commands.engage import parse_vary

    g = parse_vary(["gear=2:4:3", "speed=1000rpm:2000rpm:3", "K1=1e3,2e3"])
    assert g["gear"] == [2, 3, 4] and all(type(v) is int for v in g["gear"])
    np.testing.assert_allclose(g["speed"], np.array([1000, 1500, 2000]) * math.pi / 30,
                               rtol=1e-15)
    assert g["K1"] == [1e3, 2e3]
    g = parse_vary(["speed=1000rpm, 2000RPM", "torque=50"])
    np.testing.assert_allclose(g["speed"], np.array([1000, 2000]) * math.pi / 30,
                               rtol=1e-15)


def test_negative_constant_drag_refused(run_cli):
    """T_d = d0 sign(w) + d1 w + d2 w|w| dissipates (T_d w >= 0) only with d0 >= 0."""
    from dctvib.synchronizer import load_synchronizer

    refused(run_cli("engage", "--vehicle", "grounded", "--set", "drag_constant=-5"),
            "drag_constant = -5.0",
            "supplies energy")
    with pytest.raises(DctvibError) as exc:
        load_synchronizer(None, {"drag_constant": -1e-3})
    assert exc.value.field == "drag_constant"
    assert load_synchronizer(None, {"drag_constant": 0.0}).values["drag_constant"] == 0.0


def test_rattle_window_shorter_than_one_engine_period_refused(run_cli):
    # inline4 at 100 rad/s: the lowest order is 2, its period pi/100 = 0.0314 s
    line = refused(run_cli("rattle", "--mesh", "i1:backlash=0.001", "--duration", "1e-9",
                           "--settle", "0"), "--duration = 1e-09")
    assert "0.03142 s" in line
    refused(run_cli("rattle", "--mesh", "i1:backlash=0.001", "--duration", "0.53",
                    "--settle", "0.5"), "--duration = 0.53", "= 0.03 s")


def _trace(tmp_path, scale):
    from dctvib.excitation.slider_crank.presets import physical_engine

    deg = np.arange(-360.0, 360.0, 1.0)
    p = physical_engine("si-inline4").cylinder_pressure(np.radians(deg), 100.0) * scale
    f = tmp_path / "trace.csv"
    f.write_text("crank_angle_deg,pressure_pa\n" + "\n".join(
        f"{a},{v:.9g}" for a, v in zip(deg, p, strict=True)))
    return f, p.max()


@pytest.mark.parametrize("scale, unit", [(1e-5, "bar"), (1e-3, "kPa"), (1e-6, "MPa"),
                                         (20.0, "20x Pa")])
def test_pressure_trace_outside_a_firing_engine_refused(run_cli, tmp_path, scale, unit):
    """The si-inline4's 30 bar peak written in another unit under ``pressure_pa``."""
    f, _ = _trace(tmp_path, scale)
    out = tmp_path / "torque.csv"
    refused(run_cli("engine", "--pressure-trace", f, "--out", out),
            "pressure_pa = ", "5-300 bar")
    assert not out.exists()


def test_pressure_trace_in_pa_accepted(run_cli, tmp_path):
    f, peak = _trace(tmp_path, 1.0)
    assert 5e5 < peak < 3e7  # about 30 bar (research notes: 30 bar at 100 N m)
    r = run_cli("engine", "--pressure-trace", f, "--format", "json")
    assert r.code == 0, r.err
    assert json.loads(r.out)["mean_torque_nm"] == pytest.approx(100.0, rel=1e-3)


# --- item 6: tracebacks from extreme values -------------------------------------------

def test_subnormal_simulation_time_refused(run_cli):
    """Found by the fuzzing: 1e-320 s was a ZeroDivisionError in the step-size control."""
    refused(run_cli("simulate", "--speed", "100", "--duration", "1e-320"),
            "duration = 1e-320", "1e-09 s")
    assert run_cli("simulate", "--speed", "100", "--duration", "1e-9",
                   "--format", "json").code == 0


def test_damper_stage_beyond_double_precision_refused(run_cli, tmp_path):
    f = tmp_path / "damper.toml"
    f.write_text("stages = [1e308, 1.0]\nbreakpoints = [0.0]\n")
    refused(run_cli("response", "--vehicle", "grounded", "--speed", "100", "--damper", f),
            "stages[0] = 1e+308")
    f.write_text("stages = [4500.0, 2250.0]\nbreakpoints = [1e31]\n")
    refused(run_cli("response", "--vehicle", "grounded", "--speed", "100", "--damper", f),
            "breakpoints[0] = 1e+31")


def test_damper_override_beyond_double_precision_refused():
    from dctvib.presets.dampers import damper

    with pytest.raises(DctvibError) as exc:
        damper("alt1", 4500.0, k1a=1e308)
    assert exc.value.field == "k1a"
    assert damper("alt1", 4500.0, k1a=np.float64(5000.0)).law is not None


@pytest.mark.parametrize("hub", ["coupled", "fixed"])
def test_ring_inertia_far_below_the_others_refused(run_cli, hub):
    """1e-30 kg m^2 against the 0.009 kg m^2 target: the locked ring's constraint
    matrix is singular to machine precision (was a LinAlgError traceback)."""
    # (a range on ring_inertia in the synchronizer set may refuse it first: same field)
    refused(run_cli("engage", "--vehicle", "grounded", "--format", "json", "--hub", hub, "--set",
                    "ring_inertia=1e-30"), "ring_inertia = 1e-30")


def test_rattle_metrics_need_two_samples():
    from dctvib.presets import powertrain
    from dctvib.timedomain.rattle import rattle
    from dctvib.timedomain.transient import operating_point, powertrain_loads

    pt = powertrain("single", vehicle="free", meshes={"i1": {"backlash": 0.001}})
    op = operating_point(pt, speed=100.0, torque=100.0, balance="incline")
    res = rattle(pt.system, powertrain_loads(pt, "inline4", speed=100.0, torque=100.0,
                                             incline=op.incline), 0.02,
                 initial="periodic", sample_interval=1e-3)
    assert res.metrics(t_from=0.0)["contact_loss_fraction"].between(0, 1).all()
    for t_from in (0.0195, 0.5, -1.0, float("nan")):  # one sample left, none, before t0
        with pytest.raises(DctvibError) as exc:
            res.metrics(t_from=t_from)
        assert exc.value.field == "t_from"


def test_inertia_spread_names_the_outlier():
    from dctvib.timedomain.engagement.inputs import MAX_INERTIA_SPREAD, _check_inertia_spread

    _check_inertia_spread({"ring_inertia": 1e-4, "target_gear_inertia": 1e-4
                           * MAX_INERTIA_SPREAD, "hub_effective_inertia": 0.0})
    with pytest.raises(DctvibError) as exc:
        _check_inertia_spread({"ring_inertia": 1e-4, "target_gear_inertia": 1e-2,
                               "hub_effective_inertia": 1e9})
    assert exc.value.field == "hub_effective_inertia"


# --- item 9: messages ----------------------------------------------------------------

def test_error_after_a_progress_bar_starts_its_own_line(run_cli):
    """The first cell is refused after the bar has drawn itself (with a carriage
    return and no newline): the error line must still start a line."""
    r = run_cli("engage-map", "--samples", "1", "--format", "csv", "--vary",
                "cone_mu_dynamic=-1,0.1")
    assert r.code == 2
    errors = [ln for ln in r.err.split("\n") if "dctvib: error:" in ln]
    assert len(errors) == 1 and errors[0].startswith("dctvib: error: cone_mu_dynamic = -1")


@pytest.mark.parametrize("argv", [
    ["engage-map", "--vary", "speed=100", "--samples", "1", "--out", "{d}/dir.csv/"],
    ["response", "--vehicle", "grounded", "--speed", "100", "--plot", "{d}/fig.png/"],
    ["rattle", "--mesh", "i1:backlash=0.001", "--duration", "0.1", "--settle", "0",
     "--out", "{d}/dir.csv/"],
])
def test_output_name_ending_in_a_slash_refused(run_cli, tmp_path, argv):
    refused(run_cli(*[a.format(d=tmp_path) for a in argv]), "ends in a slash")
    assert list(tmp_path.iterdir()) == []


def test_mixed_units_in_a_speed_range_named(run_cli):
    refused(run_cli("campbell", "--vehicle", "grounded", "--speed-range", "1000:6000rpm"),
            "--speed-range = '1000:6000rpm'", "LOW is in rad/s and HIGH in rpm")
    refused(run_cli("campbell", "--vehicle", "grounded", "--speed-range", "1000rpm:600"),
            "LOW is in rpm")


def test_unknown_set_key_of_engage_lists_the_synchronizer_keys(run_cli):
    line = refused(run_cli("engage", "--vehicle", "grounded", "--set", "cone_mu=0.1"),
                   "--set = 'cone_mu'")
    assert "cone_mu_dynamic" in line and "ring_inertia" in line and "K1" in line


def test_rattle_study_window_shorter_than_one_engine_period_refused(run_cli, tmp_path):
    """As rattle: 5 ms is a sixth of the inline4's order-2 period at 100 rad/s (31.4 ms);
    the study reported a contact-loss fraction of 0.58 from it."""
    out = tmp_path / "study.csv"
    line = refused(run_cli("rattle-study", "--models", "single", "--engines", "inline4",
                           "--gears", "4", "--dampers", "linear", "--speed-range",
                           "100:110:2", "--duration", "0.005", "--settle", "0",
                           "--out", out), "--duration = 0.005", "0.03142 s at 100 rad/s")
    assert "--settle" in line
    assert not out.exists()
    from dctvib.timedomain.rattle.study import RattleStudyGrid

    with pytest.raises(DctvibError) as exc:  # v8: order 4, 15.7 ms at 100 rad/s
        RattleStudyGrid(engines=("v8",), speeds_rad_s=(100.0, 200.0), duration_s=0.215,
                        settle_s=0.2)
    assert exc.value.field == "duration_s" and "0.01571 s" in str(exc.value)
    RattleStudyGrid(engines=("v8",), speeds_rad_s=(100.0, 200.0), duration_s=0.216,
                    settle_s=0.2)
