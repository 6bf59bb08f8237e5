"""Issue 24 item 10: engine speeds in rpm wherever users type one, on the command line
(every speed option and range) and in Python (``dctvib.rpm`` and ``speed="3000rpm"``),
parsed in one place (``dctvib.units``) and converted to rad/s before any numerics."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from dctvib.errors import DctvibError

W3000 = 3000 * 2 * math.pi / 60  # 314.159... rad/s


def test_rpm_helper():
    import dctvib

    # 3000 * (2 pi / 60): one rounding of the product, so within one ulp of 100 pi
    assert dctvib.rpm(3000) == pytest.approx(100 * math.pi, rel=2.3e-16)
    np.testing.assert_allclose(dctvib.rpm(np.array([60.0, 1500.0])),
                               [2 * math.pi, 50 * math.pi], rtol=2.3e-16)
    for bad in ("3000", True, None, float("nan"), [1.0, float("inf")]):
        with pytest.raises(DctvibError) as exc:
            dctvib.rpm(bad)
        assert exc.value.field == "rpm"


@pytest.mark.parametrize("text, rad_s", [("3000rpm", W3000), ("3000 RPM", W3000),
                                         ("157.5", 157.5), ("157.5rad/s", 157.5),
                                         (157.5, 157.5)])
def test_speed_text(text, rad_s):
    from dctvib.excitation import check_speed
    from dctvib.units import speed_rad_s

    assert speed_rad_s(text) == pytest.approx(rad_s, rel=2.3e-16)
    assert check_speed(text) == pytest.approx(rad_s, rel=2.3e-16)


@pytest.mark.parametrize("text", ["3000rmp", "fast", "-3000rpm", "1e7rpm"])
def test_bad_speed_text_names_the_field(text):
    from dctvib.excitation import check_speed

    with pytest.raises(DctvibError) as exc:
        check_speed(text, "speed")
    assert exc.value.field == "speed" and exc.value.value == text


def test_steady_state_and_campbell_take_rpm():
    from dctvib.excitation import engine
    from dctvib.linear.campbell import campbell
    from dctvib.linear.steady_state import steady_state
    from dctvib.presets import powertrain

    pt = powertrain("single")
    eng = engine("inline4")
    a = steady_state(pt.system, eng, "3000rpm").to_dataframe()
    b = steady_state(pt.system, eng, W3000).to_dataframe()
    # the same float reaches the solver: bit-identical inputs, identical results
    assert a.equals(b)
    c = campbell(pt.system, eng, ["1000rpm", "2000rpm", "3000rpm"])
    np.testing.assert_allclose(c.speed_rad_s, np.array([1000, 2000, 3000]) * math.pi / 30,
                               rtol=2.3e-16)
    np.testing.assert_allclose(c.speed_rpm, [1000, 2000, 3000], rtol=1e-15)


def test_engagement_setup_takes_rpm():
    from dctvib.timedomain.engagement import prepare

    a = prepare(speed="1500rpm", hub="fixed")
    b = prepare(speed=1500 * math.pi / 30, hub="fixed")
    assert a.info["engine_speed_rad_s"] == b.info["engine_speed_rad_s"]
    np.testing.assert_array_equal(a.y0, b.y0)
    with pytest.raises(DctvibError) as exc:
        prepare(speed="1500rmp", hub="fixed")
    assert exc.value.field == "speed"


def test_transient_steady_start_takes_rpm():
    from dctvib.presets import powertrain
    from dctvib.timedomain.transient.initial import steady
    from dctvib.timedomain.transient.inputs import compile_loads
    from dctvib.timedomain.transient.scenario import powertrain_loads

    pt = powertrain("single", vehicle="grounded")
    plan = compile_loads(pt.system, powertrain_loads(pt, "inline4", speed=W3000, torque=100.0))
    a = steady(pt.system, plan, "3000rpm")
    b = steady(pt.system, plan, W3000)
    np.testing.assert_array_equal(a.speeds, b.speeds)


def _speed_params():
    """(command, option) of every CLI option whose name says it is a speed."""
    from dctvib.cli.commands import COMMANDS

    return [(cmd.name, p) for cmd in COMMANDS for p in cmd.params
            if "speed" in p.name and p.name != "open_shaft_speed" or p.name == "speed"]


def test_every_cli_speed_option_takes_rpm():
    """Every single-speed option is the SPEED type; every speed range is parsed by
    parse_range with a speed field (rpm ends accepted)."""
    from dctvib.cli.options import parse_range
    from dctvib.cli.units import SpeedType

    seen = set()
    for name, p in _speed_params():
        seen.add(name)
        if p.name.endswith("range"):
            assert p.type.name == "text", (name, p.name)
        else:
            assert isinstance(p.type, SpeedType), (name, p.name, p.type)
    for name in ("engine", "response", "campbell", "simulate", "sweep-speed", "engage",
                 "rattle", "rattle-study", "sweep"):
        assert name in seen, name
    np.testing.assert_allclose(parse_range("1000rpm:6000rpm:3", "--speed-range"),
                               np.array([1000, 3500, 6000]) * math.pi / 30, rtol=2.3e-16)


def test_engine_command_takes_rpm(run_cli):
    a = run_cli("engine", "--speed", "3000rpm", "--format", "json")
    b = run_cli("engine", "--speed", repr(W3000), "--format", "json")
    assert a.code == 0 and b.code == 0, a.err
    assert json.loads(a.out) == json.loads(b.out)
    assert json.loads(a.out)["speed_rad_s"] == pytest.approx(W3000, rel=2.3e-16)
    bad = run_cli("engine", "--speed", "3000rmp")
    assert bad.code == 2 and bad.err_lines == [
        "dctvib: error: --speed = '3000rmp': unknown unit: give rad/s (default) or rpm"]


def test_campbell_and_engage_map_take_rpm(run_cli):
    r = run_cli("campbell", "--vehicle", "grounded", "--speed-range", "1000rpm:2000rpm:3",
                "--format", "json")
    assert r.code == 0, r.err
    np.testing.assert_allclose(json.loads(r.out)["speed_rpm"], [1000, 1500, 2000],
                               rtol=1e-15)
    from dctvib.cli.commands.engage import parse_vary

    np.testing.assert_allclose(parse_vary(["speed=1000rpm,2000rpm"])["speed"],
                               [1000 * math.pi / 30, 2000 * math.pi / 30], rtol=2.3e-16)


def test_torque_reversal_and_design_sweep_take_rpm():
    import dctvib
    from dctvib.linear.design_sweep import DesignSpace, Dimension, design_sweep
    from dctvib.linear.torque_reversal import torque_reversal
    from dctvib.presets import powertrain

    pt = powertrain("single", vehicle="grounded")
    assert torque_reversal(pt, "inline4", speed="3000rpm").as_dict() == \
        torque_reversal(pt, "inline4", speed=dctvib.rpm(3000)).as_dict()
    space = DesignSpace((Dimension.parse("K1=500:50000"),))
    a = design_sweep("single", space, 4, speed="2000rpm",
                     speed_range=["1000rpm", "3000rpm"]).to_dataframe()
    b = design_sweep("single", space, 4, speed=dctvib.rpm(2000),
                     speed_range=dctvib.rpm(np.array([1000.0, 3000.0]))).to_dataframe()
    assert a.equals(b)  # the same floats reach the same batched solve


def test_speed_sweep_takes_rpm():
    """continue_speed (the harmonic-balance sweep behind sweep-speed) reads its range
    ends with their unit: the same floats reach the same sweep."""
    import dctvib
    from dctvib.nonlinear.harmonic_balance import continue_speed
    from dctvib.presets import powertrain

    pt = powertrain("dual", vehicle="grounded")
    a = continue_speed(pt.system, "inline4", "900rpm", "1100rpm", torque=100.0, n_points=3)
    b = continue_speed(pt.system, "inline4", dctvib.rpm(900), dctvib.rpm(1100), torque=100.0,
                       n_points=3)
    np.testing.assert_array_equal(a.speed_rad_s, b.speed_rad_s)
    np.testing.assert_array_equal(a.angle_p2p_rad, b.angle_p2p_rad)
    assert a.speed_rad_s[0] == pytest.approx(30 * math.pi, rel=2.3e-16)
    with pytest.raises(DctvibError) as exc:
        continue_speed(pt.system, "inline4", "900rmp", "1100rpm", torque=100.0)
    assert exc.value.field == "speed_low" and exc.value.value == "900rmp"


def test_rattle_study_grid_takes_rpm_and_refuses_what_is_not_a_speed():
    """The grid's speeds in rpm are stored in rad/s; a text, NaN or a bare number was a
    TypeError or accepted (min() of a NaN is not <= 0)."""
    from dctvib.timedomain.rattle.study import RattleStudyGrid

    g = RattleStudyGrid(speeds_rad_s=("1000rpm", "2000rpm"))
    assert type(g.speeds_rad_s) is tuple
    np.testing.assert_allclose(g.speeds_rad_s, [1000 * math.pi / 30, 2000 * math.pi / 30],
                               rtol=2.3e-16)  # one rounding of the product
    assert RattleStudyGrid(speeds_rad_s=np.array([60.0, 80.0])).speeds_rad_s == (60.0, 80.0)
    for bad in (("fast",), (float("nan"),), (100.0, float("nan")), 100.0, (), "100"):
        with pytest.raises(DctvibError) as exc:
            RattleStudyGrid(speeds_rad_s=bad)
        assert exc.value.field == "speeds_rad_s"


def test_negative_engine_speed_named_as_typed(run_cli):
    """-100rpm was reported as '--speed = -10.471975511965976' (converted, unit lost)."""
    r = run_cli("engine", "--speed", "-100rpm")
    assert r.code == 2 and r.err_lines == [
        "dctvib: error: --speed = '-100rpm': must be a finite speed >= 0 rad/s"], r.err
