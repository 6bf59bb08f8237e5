"""Road-load and engine tests added after the mutation run of 2026-12-17 (tools/mutation.sh,
CONTRIBUTING.md "Mutation testing"): each kills surviving mutants with an expectation written
out here (paper Eq. 13 by hand, exact floating-point cases, the error's field and value)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dctvib.errors import ExcitationError, ParameterError
from dctvib.excitation import RoadLoad
from dctvib.excitation.road_load import check_incline

ROAD = {"mV": 1500.0, "rT": 0.3, "CR": 0.015, "CD": 0.3, "AV": 2.2}


def _error(exc, field, value, words):
    """The error names ``field`` and ``value`` and says ``words``."""
    assert exc.value.field == field
    assert exc.value.value == value
    assert words in exc.value.message


@pytest.mark.parametrize("name", ["mV", "rT", "g"])
def test_road_load_positive_fields(name):
    with pytest.raises(ParameterError) as exc:
        RoadLoad(**{**ROAD, name: 0.0})
    _error(exc, name, 0.0, "must be > 0")


@pytest.mark.parametrize("name", ["CR", "CD", "AV", "rho"])
def test_road_load_nonnegative_fields(name):
    RoadLoad(**{**ROAD, name: 0.0})  # zero is allowed (no rolling resistance, no drag)
    with pytest.raises(ParameterError) as exc:
        RoadLoad(**{**ROAD, name: -1.0})
    _error(exc, name, -1.0, "must be >= 0")


def test_road_load_scalar_in_float_out():
    """A scalar speed gives a Python float, an array an array (Eq. 13 by hand)."""
    r = RoadLoad(**ROAD)
    a = 0.5 * 0.3 * 1.2 * 2.2 * 0.3**3
    t0 = 0.015 * 1500.0 * 9.81 * 0.3
    assert type(r.torque(20.0)) is float and type(r.dtorque_dspeed(20.0)) is float
    assert r.torque(20.0) == pytest.approx(t0 + a * 400.0, rel=1e-14)
    assert r.dtorque_dspeed(-20.0) == pytest.approx(2 * a * 20.0, rel=1e-14)


def test_balance_speed_uses_the_incline_given():
    """w = sqrt((T - T0(phi)) / a) with the phi of the call, not the road's own phi = 0."""
    r = RoadLoad(**ROAD)
    a = 0.5 * 0.3 * 1.2 * 2.2 * 0.3**3
    phi = 0.05
    t0 = (0.015 * math.cos(phi) + math.sin(phi)) * 1500.0 * 9.81 * 0.3
    assert r.balance_speed(500.0, phi) == pytest.approx(math.sqrt((500.0 - t0) / a), rel=1e-12)
    with pytest.raises(ExcitationError) as exc:
        r.balance_speed(t0 - 1.0, phi)
    _error(exc, "wheel_torque", t0 - 1.0, f"{t0:.1f} N m")


def test_balance_speed_at_exactly_the_static_load_and_unit_drag():
    """Excess exactly 0 has no balance speed; a drag coefficient of exactly 1 (CD = 2,
    rho = AV = rT = 1: a = 0.5 * 2 * 1 * 1 * 1) is an ordinary drag: w = sqrt(excess)."""
    r = RoadLoad(**ROAD)
    with pytest.raises(ExcitationError):
        r.balance_speed(r.static_torque())
    unit = RoadLoad(mV=1.0, rT=1.0, CR=0.0, CD=2.0, AV=1.0, rho=1.0, g=1.0)
    assert unit.drag_coefficient == 1.0
    assert unit.balance_speed(9.0) == pytest.approx(3.0, rel=1e-15)
    with pytest.raises(ExcitationError):
        RoadLoad(**{**ROAD, "CD": 0.0}).balance_speed(1000.0)


def test_balance_incline_limits():
    """s = T / (rT m g) = 1 exactly with CR = 0, w = 0: phi = asin(1) = pi/2, which is not an
    incline (the incline check names "incline"); s > 1 has no incline at all."""
    r = RoadLoad(mV=1.0, rT=1.0, CR=0.0, CD=0.0, AV=0.0, g=1.0)
    with pytest.raises(ExcitationError) as exc:
        r.balance_incline(1.0, 0.0)
    assert exc.value.field == "incline"
    with pytest.raises(ExcitationError) as exc:
        r.balance_incline(1.5, 0.0)
    _error(exc, "wheel_torque", 1.5, "no incline")
    assert r.balance_incline(0.5, 0.0) == pytest.approx(math.asin(0.5), rel=1e-15)


@pytest.mark.parametrize("phi", [-1.2, 1.2, -1.5707, 1.5707])
def test_steep_inclines_are_inclines(phi):
    """Any angle strictly inside (-pi/2, pi/2) (1.2 rad is beyond pi/3 = 1.047)."""
    assert check_incline(phi) == phi


@pytest.mark.parametrize("phi", [math.pi / 2, -math.pi / 2, math.nan])
def test_incline_outside_names_the_value(phi):
    with pytest.raises(ExcitationError) as exc:
        check_incline(phi)
    assert exc.value.field == "incline"
    assert np.isnan(exc.value.value) if math.isnan(phi) else exc.value.value == phi
    assert "(-pi/2, pi/2)" in exc.value.message


def test_engine_file_errors_say_what_is_wrong(tmp_path):
    """A missing list names the key and the file; lists of different lengths name the
    amplitudes and the three lengths."""
    from dctvib.excitation import EngineModel

    f = tmp_path / "e.toml"
    f.write_text("orders = [2.0]\n")
    with pytest.raises(ExcitationError) as exc:
        EngineModel.from_toml(f)
    _error(exc, "amplitudes", None, f"missing key in engine file {f}")
    f.write_text("orders = [2.0, 4.0]\namplitudes = [1.0]\n")
    with pytest.raises(ExcitationError) as exc:
        EngineModel.from_toml(f)
    _error(exc, "amplitudes", "2 orders, 1 amplitudes, 2 phases", "same length")


def test_oscillating_torque_of_a_2d_time_grid():
    """Eq. 19 by hand, T0 sum_k A_k sin(n_k Omega t + p_k), for t of shape (2, 3): the sum
    runs over the harmonics only."""
    from dctvib.excitation import EngineModel, Harmonic

    rows = ((2.0, 0.4, 0.3), (4.0, 0.1, -0.5))
    e = EngineModel("p", tuple(Harmonic(n, A, p) for n, A, p in rows))
    t = np.linspace(0.0, 0.02, 6).reshape(2, 3)
    speed = 150.0
    want = 80.0 * sum(A * np.sin(n * speed * t + p) for n, A, p in rows)
    # O(1) sines times 80 N m: 1e-12 N m covers the rounding of the arguments
    np.testing.assert_allclose(e.oscillating_torque(t, 80.0, speed), want, rtol=0, atol=1e-12)


@pytest.mark.parametrize("call", [
    lambda e: e.torque_amplitudes(math.nan),
    lambda e: e.complex_amplitudes(math.inf),
])
def test_amplitudes_of_a_bad_mean_torque_name_it(call):
    from dctvib.excitation import ENGINES

    with pytest.raises(ExcitationError) as exc:
        call(ENGINES["inline4"])
    assert exc.value.field == "mean_torque"


def test_harmonic_limits_and_errors():
    """Order in (0, 1e4], amplitude in [0, 1e3] (both ends included), phase finite; a
    non-number names the field and the raw value."""
    from dctvib.excitation import Harmonic
    from dctvib.excitation.engine import MAX_AMPLITUDE, MAX_ORDER

    h = Harmonic(MAX_ORDER, MAX_AMPLITUDE)
    assert (h.order, h.amplitude) == (1e4, 1e3)
    assert Harmonic(1.0, 0.0).amplitude == 0.0
    with pytest.raises(ExcitationError) as exc:
        Harmonic("2", 0.1)
    _error(exc, "order", "2", "must be a number > 0 and <= 10000")
    with pytest.raises(ExcitationError) as exc:
        Harmonic(2.0, 1001.0)
    _error(exc, "amplitude", 1001.0, "must be a number from 0 to 1000")


def test_engine_model_errors_name_field_and_value():
    from dctvib.excitation import EngineModel, Harmonic

    with pytest.raises(ExcitationError) as exc:
        EngineModel("e", ())
    _error(exc, "orders", [], "at least one harmonic")
    with pytest.raises(ExcitationError) as exc:
        EngineModel("e", ((2.0, 0.1),))
    _error(exc, "harmonics", ((2.0, 0.1),), "must be Harmonic objects")
    with pytest.raises(ExcitationError) as exc:
        EngineModel("e", (Harmonic(2.0, 0.1), Harmonic(2.0, 0.2)))
    _error(exc, "orders", [2.0, 2.0], "must be distinct")
    for bad in ("x", 0.0, True):
        with pytest.raises(ExcitationError) as exc:
            EngineModel("e", (Harmonic(2.0, 0.1),), cycle_revolutions=bad)
        _error(exc, "cycle_revolutions", bad, "crankshaft revolutions per engine cycle")


def test_cycle_revolutions_below_one_and_stored_as_float():
    """Half a revolution per cycle is allowed (e.g. a two-stroke counted per half turn); the
    value is stored as a float and sets the Fig. 6 cycle length 2 pi x revolutions."""
    from dctvib.excitation import EngineModel, Harmonic

    e = EngineModel("e", (Harmonic(2.0, 0.1),), cycle_revolutions=0.5)
    assert e.cycle_revolutions == 0.5
    e = EngineModel("e", (Harmonic(2.0, 0.1),), cycle_revolutions=2)
    assert type(e.cycle_revolutions) is float
    theta, _ = e.cycle_torque_percent(5)
    assert theta[-1] == pytest.approx(4 * np.pi, rel=1e-15)


@pytest.mark.parametrize("bad, words", [
    ("fast", "must be a speed in rad/s or rpm"), ("1500rmp", "unknown unit"),
    (None, "must be a number (rad/s)"), (True, "must be a number (rad/s)"),
    (-1.0, "must be a finite speed >= 0 rad/s"), (math.inf, "must be a finite speed >= 0"),
    (1e7, "must be at most"),
])
def test_check_speed_names_field_and_value(bad, words):
    from dctvib.excitation.engine import check_speed

    with pytest.raises(ExcitationError) as exc:
        check_speed(bad, "engine_speed")
    _error(exc, "engine_speed", bad, words)


def test_check_speed_limits_are_included():
    from dctvib.excitation.engine import MAX_SPEED_RAD_S, check_speed

    assert check_speed(MAX_SPEED_RAD_S) == MAX_SPEED_RAD_S
    assert check_speed(0) == 0.0


def test_engine_file_defaults_and_description(tmp_path):
    """A four-stroke by default (2 revolutions a cycle); the description is read."""
    from dctvib.excitation import EngineModel

    f = tmp_path / "e.toml"
    f.write_text('orders = [2.0]\namplitudes = [0.5]\ndescription = "my engine"\n')
    e = EngineModel.from_toml(f)
    assert (e.cycle_revolutions, e.description) == (2.0, "my engine")


# --- added after the full run: messages, fields and values; order tolerance -----------

def test_check_torque_errors_name_message_field_and_value():
    from dctvib.excitation.engine import MAX_TORQUE_NM, check_torque

    cases = [("abc", "must be a number (N m)"), (None, "must be a number (N m)"),
             (math.inf, "must be a finite torque in N m"),
             (math.nan, "must be a finite torque in N m"),
             (-2e9, f"must not exceed {MAX_TORQUE_NM:g} N m in magnitude")]
    for bad, message in cases:
        with pytest.raises(ExcitationError) as e:
            check_torque(bad, field="mean_torque")
        assert e.value.field == "mean_torque" and e.value.message == message
        assert e.value.value is bad or (bad != bad and e.value.value != e.value.value)
    assert MAX_TORQUE_NM == 1e9
    assert check_torque(1e9) == 1e9 and check_torque(-1e9) == -1e9  # the limit itself
    with pytest.raises(ExcitationError):
        check_torque(np.nextafter(1e9, np.inf))


def test_fundamental_order_tolerance_is_relative_to_the_order():
    """An order within 1e-9 * n of a fraction is read as that fraction: 2 + 1e-9 (1e-9 <=
    2e-9) is order 2; 0.5 + 1e-9 (1e-9 > 5e-10) is not a fraction of denominator <= 1000,
    and the error names the order."""
    from dctvib.excitation.engine import EngineModel, Harmonic

    assert EngineModel("a", (Harmonic(2.0 + 1e-9, 1.0, 0.0),)).fundamental_order() == 2.0
    bad = 0.5 + 1e-9
    with pytest.raises(ExcitationError) as e:
        EngineModel("b", (Harmonic(bad, 1.0, 0.0),)).fundamental_order()
    assert e.value.field == "orders" and e.value.value == bad
    assert e.value.message == ("order is not a fraction with denominator <= 1000: the "
                               "engine torque is not periodic")


def test_engine_of_a_physical_engine_object_uses_that_object():
    """engine(PhysicalEngine) takes the object as given (here a preset with cylinder 3
    misfiring, which no plain preset name is): its spectrum is the object's own at the
    reference speed and torque, and differs from the healthy preset's."""
    import dataclasses

    from dctvib.excitation import engine
    from dctvib.excitation.engine import REFERENCE_SPEED_RAD_S, REFERENCE_TORQUE_NM
    from dctvib.excitation.slider_crank.presets import physical_engine

    healthy = physical_engine("si-inline4")
    misfire = dataclasses.replace(healthy, name="custom", cylinder_scale=(1.0, 1.0, 0.0, 1.0))
    got = engine(misfire)
    want = misfire.engine_model(REFERENCE_SPEED_RAD_S, REFERENCE_TORQUE_NM)
    assert [h.order for h in got.harmonics] == [h.order for h in want.harmonics]
    assert [h.amplitude for h in got.harmonics] == [h.amplitude for h in want.harmonics]
    assert len(got.harmonics) > len(engine("si-inline4").harmonics)  # misfire: half orders
