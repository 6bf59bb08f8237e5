"""Issue 14: the Python API refuses bad arguments with a DctvibError naming the argument,
and accepts a Powertrain where an AssembledSystem is meant (its ``.system``)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dctvib import modal_analysis, powertrain, undamped_modes, validate
from dctvib.errors import DctvibError, InputError


@pytest.fixture(scope="module")
def pt():
    return powertrain("single", vehicle="grounded")


@pytest.fixture(scope="module")
def dsys(pt):
    from dctvib.presets.dampers import damper, damper_system

    return damper_system(pt, damper("alt3", pt.parameters.values["K1"]))


def _refused(call, field):
    with pytest.raises(DctvibError) as info:
        call()
    assert info.value.field == field, str(info.value)
    return info.value


# --- the shared validators -------------------------------------------------------------

@pytest.mark.parametrize("bad", [True, False, np.True_, "1", None, math.nan, math.inf,
                                 -math.inf, [1.0], object()])
def test_number_refuses_non_numbers(bad):
    with pytest.raises(InputError) as info:
        validate.number(bad, "x")
    assert info.value.field == "x"


@pytest.mark.parametrize("good", [0, 1, -2.5, np.float64(3.0), np.int32(4), np.array(5.0)])
def test_number_accepts_real_numbers(good):
    assert validate.number(good, "x") == float(good)


def test_positive_and_ranges():
    assert validate.positive(1e-12, "rtol") == 1e-12
    for bad in (0, -1, 0.0):
        with pytest.raises(InputError):
            validate.positive(bad, "rtol")
    with pytest.raises(InputError):
        validate.number(2.0, "x", high=1.0)
    assert validate.positive(None, "x", optional=True) is None


@pytest.mark.parametrize("bad", [True, 2.5, "3", math.nan, 0, -1])
def test_integer_refuses(bad):
    with pytest.raises(InputError):
        validate.integer(bad, "harmonics", low=1)


def test_integer_accepts_integral_values():
    assert validate.integer(np.int64(3), "n", low=1) == 3
    assert validate.integer(4.0, "n", low=1) == 4
    assert validate.seed(None) is None
    assert validate.seed(2**64 - 1) == 2**64 - 1
    for bad in (-1, 2**64, True, 1.5):
        with pytest.raises(InputError):
            validate.seed(bad)


def test_flag_only_booleans():
    assert validate.flag(np.bool_(True), "stability") is True
    for bad in (0, 1, "yes", None):
        with pytest.raises(InputError):
            validate.flag(bad, "stability")


# --- the public functions --------------------------------------------------------------

def test_modal_analysis_of_a_powertrain_is_that_of_its_system(pt):
    a, b = modal_analysis(pt), modal_analysis(pt.system)
    np.testing.assert_array_equal(a.frequency_hz, b.frequency_hz)
    np.testing.assert_array_equal(undamped_modes(pt).frequency_hz,
                                  undamped_modes(pt.system).frequency_hz)


@pytest.mark.parametrize("tol", [math.nan, -1.0, 0.0, True])
def test_modal_rigid_tol_refused(pt, tol):
    _refused(lambda: modal_analysis(pt.system, rigid_tol=tol), "rigid_tol")


def test_modal_of_nonsense_is_refused():
    _refused(lambda: modal_analysis(None), "system")
    _refused(lambda: undamped_modes("single"), "system")


def test_boolean_parameter_values_refused():
    _refused(lambda: powertrain("single", overrides={"K1": True}), "K1")
    _refused(lambda: powertrain("single", vehicle=2), "vehicle")


@pytest.mark.parametrize("value", [1e308, 1e-320, -1e31])
def test_parameter_magnitudes_outside_double_precision_refused(value):
    _refused(lambda: powertrain("single", overrides={"K1": value}), "K1")


def test_steady_state_refuses_booleans_and_accepts_a_powertrain(pt):
    from dctvib.linear.steady_state import steady_state

    _refused(lambda: steady_state(pt.system, "inline4", True), "speed")
    _refused(lambda: steady_state(pt.system, "inline4", 100.0, True), "mean_torque")
    a = steady_state(pt, "inline4", 100.0)
    b = steady_state(pt.system, "inline4", 100.0)
    np.testing.assert_array_equal(a.angle_rad, b.angle_rad)


@pytest.mark.parametrize("kw, field", [
    ({"subharmonic": 0}, "subharmonic"), ({"harmonics": 0}, "harmonics"),
    ({"rtol": -1.0}, "rtol"), ({"max_points": 0}, "max_points"),
    ({"n_points": True}, "n_points"), ({"htol": math.nan}, "htol"),
    ({"stability": "no"}, "stability")])
def test_continue_speed_refuses_nonsense(dsys, kw, field):
    from dctvib.nonlinear.harmonic_balance import continue_speed

    _refused(lambda: continue_speed(dsys, "inline4", 50.0, 100.0, torque=100.0, **kw), field)


@pytest.mark.parametrize("kw, field", [
    ({"harmonics": 0}, "harmonics"), ({"rtol": -1.0}, "rtol"), ({"htol": 0.0}, "htol"),
    ({"max_harmonics": 0}, "max_harmonics"), ({"subharmonic": True}, "subharmonic")])
def test_periodic_response_refuses_nonsense(dsys, kw, field):
    from dctvib.nonlinear.harmonic_balance import periodic_response

    _refused(lambda: periodic_response(dsys, "inline4", speed=100.0, torque=100.0, **kw), field)


@pytest.mark.parametrize("kw, field", [
    ({"seed": -1}, "seed"), ({"seed": 1.5}, "seed"), ({"chunk_size": True}, "chunk_size"),
    ({"speed_range": [0.0, 100.0]}, "speed_range")])
def test_design_sweep_refuses_nonsense(kw, field):
    from dctvib.linear.design_sweep import DesignSpace, Dimension, design_sweep

    space = DesignSpace((Dimension.parse("K1=500:50000"),))
    _refused(lambda: design_sweep("single", space, 4, **kw), field)


def test_design_sweep_refuses_a_parameter_its_model_does_not_use():
    from dctvib.linear.design_sweep import DesignSpace, Dimension, design_sweep

    for sym in ("mV=1000:2000", "gear2=1:2"):
        space = DesignSpace((Dimension.parse(sym),))
        _refused(lambda s=space: design_sweep("single", s, 4, gear=4), "--vary")


@pytest.mark.parametrize("kw, field", [
    ({"duration": 1e308}, "duration"), ({"duration": True}, "duration"),
    ({"rtol": 1e308}, "rtol"), ({"rtol": True}, "rtol"), ({"max_steps": 0}, "max_steps")])
def test_simulate_refuses_nonsense(pt, kw, field):
    from dctvib.timedomain.transient import simulate

    args = {"duration": 0.01, **kw}
    _refused(lambda: simulate(pt.system, [], args.pop("duration"), **args), field)


def test_monte_carlo_and_engagement_map_refuse_negative_seeds():
    from dctvib.timedomain.engagement import engagement_map, monte_carlo

    _refused(lambda: monte_carlo(samples=2, seed=-1), "seed")
    _refused(lambda: engagement_map({"speed": [100.0]}, samples=2, seed=-1), "seed")


# --- rattle(), engagement(), engagement_map(), torque_reversal(): every argument --------

def _gap_system():
    from dctvib.model import Backlash, TorsionalNetwork, assemble

    net = (TorsionalNetwork(name="gap").add_inertia("x", 0.02)
           .couple("gap", "x", None, stiffness=5e3, law=Backlash(0.02, 5e3, 0.0, 0.0))
           .add_input("u", "x"))
    return assemble(net)


def _rattle(**kw):
    from dctvib.timedomain.rattle import rattle

    args = {"system": _gap_system(), "loads": [], "duration": 0.01, "initial": "rest", **kw}

    def call():  # a copy each time: the case can run twice (mutmut runs every test again)
        a = dict(args)
        return rattle(a.pop("system"), a.pop("loads"), a.pop("duration"), **a)

    return call


def _engagement(**kw):
    from dctvib.timedomain.engagement import engagement

    return lambda: engagement(**{"compare": False, "sample_interval": None, **kw})


def _map(**kw):
    from dctvib.timedomain.engagement import engagement_map

    return lambda: engagement_map(**{"grid": {"speed": [100.0]}, "samples": 1, **kw})


def _reversal(**kw):
    from dctvib.linear.torque_reversal import torque_reversal

    return lambda: torque_reversal(**{"pt": powertrain("single", vehicle="grounded"), **kw})


#: (callable with one bad argument, the field the error must name). Each argument of each
#: signature has at least one bad value; every one of these was accepted or raised a raw
#: Python error (AttributeError, TypeError, ValueError) or named another field before.
BAD_CALLS = [
    # rattle(system, loads, duration, *, initial, speed, rtol, atol, sample_interval,
    #        max_steps, max_impacts)
    (_rattle(system="single"), "system"),
    (_rattle(loads="engine"), "loads"),
    (_rattle(loads=5), "loads"),
    (_rattle(duration=True), "duration"),
    (_rattle(duration=math.nan), "duration"),
    (_rattle(duration=-1.0), "duration"),
    (_rattle(initial="bogus"), "initial"),
    (_rattle(speed=-1.0), "speed"),
    (_rattle(speed=True), "speed"),
    (_rattle(speed=math.inf), "speed"),
    (_rattle(rtol=True), "rtol"),
    (_rattle(rtol=math.nan), "rtol"),
    (_rattle(rtol=0.0), "rtol"),
    (_rattle(atol=True), "atol"),
    (_rattle(atol=-1e-9), "atol"),
    (_rattle(sample_interval=True), "sample_interval"),
    (_rattle(sample_interval=math.nan), "sample_interval"),
    (_rattle(sample_interval=0.0), "sample_interval"),
    (_rattle(max_steps=0), "max_steps"),
    (_rattle(max_steps=2.5), "max_steps"),
    (_rattle(max_steps=True), "max_steps"),
    (_rattle(max_steps=10**12), "max_steps"),
    (_rattle(max_impacts=0), "max_impacts"),
    (_rattle(max_impacts=True), "max_impacts"),
    (_rattle(max_impacts=10**12), "max_impacts"),
    # engagement(model, gear, engine, speed, torque, *, compare, sample_interval, setup,
    #            **options of prepare())
    (_engagement(model="nope"), "model"),
    (_engagement(gear=True), "gear"),
    (_engagement(gear=2.5), "gear"),
    (_engagement(gear=9), "gear"),
    (_engagement(engine=5), "engine"),
    (_engagement(speed=math.nan), "speed"),
    (_engagement(speed=True), "speed"),
    (_engagement(speed=-1.0), "speed"),
    (_engagement(torque=math.inf), "torque"),
    (_engagement(torque=True), "torque"),
    (_engagement(compare="yes"), "compare"),
    (_engagement(sample_interval=True), "sample_interval"),
    (_engagement(sample_interval=math.nan), "sample_interval"),
    (_engagement(sample_interval=-1.0), "sample_interval"),
    (_engagement(setup="x"), "setup"),
    (_engagement(target_gear=0), "target_gear"),
    (_engagement(target_gear=True), "target_gear"),
    (_engagement(harmonics=1), "harmonics"),
    (_engagement(drag="no"), "drag"),
    (_engagement(hub="bogus"), "hub"),
    (_engagement(vehicle="bogus"), "vehicle"),
    (_engagement(drag_reference="bogus"), "drag_reference"),
    (_engagement(open_shaft_speed=math.nan), "open_shaft_speed"),
    (_engagement(crank_angle=math.nan), "crank_angle"),
    (_engagement(crank_angle=True), "crank_angle"),
    (_engagement(dog_offset=math.inf), "dog_offset"),
    (_engagement(rtol=-1.0), "rtol"),
    (_engagement(rtol=True), "rtol"),
    (_engagement(rtol=math.nan), "rtol"),
    (_engagement(damper="bogus"), "damper"),
    (_engagement(overrides=[1]), "overrides"),
    (_engagement(sync_overrides=[1]), "sync_overrides"),
    (_engagement(synchronizer=5), "synchronizer"),
    (_engagement(actuator="x"), "actuator"),
    (_engagement(params="nope"), "params"),
    (_engagement(bogus_option=1), "bogus_option"),
    # engagement_map(grid, samples, seed, *, scheduler, progress, **fixed)
    (_map(grid=[1, 2]), "grid"),
    (_map(grid={}), "grid"),
    (_map(grid={"bogus": [1]}), "grid"),        # names the unknown coordinate as value
    (_map(grid={"speed": 5.0}), "speed"),
    (_map(grid={"speed": "100"}), "speed"),
    (_map(samples=0), "samples"),
    (_map(samples=True), "samples"),
    (_map(seed=-1), "seed"),
    (_map(seed=1.5), "seed"),
    (_map(scheduler=5), "scheduler"),
    (_map(progress="yes"), "progress"),
    (_map(bogus=1), "grid"),
    # torque_reversal(pt, engine, speed, mean_torque, *, system)
    (_reversal(pt="single"), "pt"),
    (_reversal(pt=powertrain("single", vehicle="grounded").system), "pt"),
    (_reversal(engine=5), "engine"),
    (_reversal(engine="bogus"), "engine"),
    (_reversal(speed="abc"), "speed"),
    (_reversal(speed=True), "speed"),
    (_reversal(speed=math.nan), "speed"),
    (_reversal(speed=[100.0, -1.0]), "speed"),
    (_reversal(torque=math.nan), "torque"),
    (_reversal(torque=True), "torque"),
    (_reversal(torque="x"), "torque"),
    (_reversal(system="x"), "system"),
]


@pytest.mark.parametrize("call, field", BAD_CALLS,
                         ids=[f"{i}-{f}" for i, (_, f) in enumerate(BAD_CALLS)])
def test_rattle_engagement_and_torque_reversal_refuse_every_bad_argument(call, field):
    _refused(call, field)


def test_the_checked_calls_still_run(pt):
    """The same calls with good values run (the checks refuse only bad values)."""
    _rattle(duration=0.01, speed=None, max_steps=10_000, max_impacts=100)()
    r = _reversal(speed=np.array([100.0, 200.0]))()
    lo, hi = np.asarray(r.min_torque_nm), np.asarray(r.max_torque_nm)
    assert 2 in lo.shape and np.all(hi >= lo)
