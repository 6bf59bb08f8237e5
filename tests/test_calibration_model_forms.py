"""Model-form alternatives: the Eq. 21 readings (dissipation, loop heights, Jacobians) and the
engine-order phases."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dctvib.calibration.hysteresis import (
    READINGS,
    DriveCoastHysteresis,
    StageHysteresis,
    hysteresis_reading,
)
from dctvib.errors import ParameterError

H = st.floats(0.0, 50.0)


@settings(max_examples=60, deadline=None)
@given(reading=st.sampled_from(READINGS), H1=H, H2=H,
       amps=st.lists(st.floats(1e-4, 0.2), min_size=1, max_size=4),
       phases=st.lists(st.floats(0, 2 * np.pi), min_size=4, max_size=4),
       offset=st.floats(-0.05, 0.05))
def test_energy_dissipated_per_cycle_is_nonnegative(reading, H1, H2, amps, phases, offset):
    law = hysteresis_reading(reading, H1, H2)
    t = np.linspace(0.0, 2 * np.pi, 4001)
    k = np.arange(1, len(amps) + 1)[:, None]
    a = np.array(amps)[:, None]
    p = np.array(phases[:len(amps)])[:, None]
    twist = offset + np.sum(a * np.sin(k * t + p), axis=0)
    rate = 30.0 * np.sum(a * k * np.cos(k * t + p), axis=0)   # at 30 rad/s
    power = law.torque(twist, rate) * rate
    assert np.all(power >= -1e-12)                     # pointwise: only dissipates
    work = float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(t)))   # trapezoid rule
    assert work >= -1e-12


@pytest.mark.parametrize("H1,H2", [(10.0, 20.0), (20.0, 10.0), (5.0, 5.0)])
def test_drive_coast_loop_height(H1, H2):
    law = DriveCoastHysteresis(H1, H2)
    for x in (-0.1, 0.0, 0.07):
        up, down = law.torque(x, 50.0), law.torque(x, -50.0)
        assert up == pytest.approx(H1 / 2, rel=1e-12)
        assert down == pytest.approx(-H2 / 2, rel=1e-12)
        assert up - down == pytest.approx((H1 + H2) / 2, rel=1e-12)


@pytest.mark.parametrize("H1,H2", [(10.0, 20.0), (20.0, 10.0)])
def test_stage_loop_heights_inside_and_outside(H1, H2):
    law = StageHysteresis(H1, H2, stage_angle=0.02, displacement_smoothing=1e-4)
    for x, h in ((0.0, H1), (0.01, H1), (-0.01, H1), (0.05, H2), (-0.05, H2)):
        assert law.torque(x, 50.0) - law.torque(x, -50.0) == pytest.approx(h, rel=1e-9)


def test_all_readings_coincide_for_equal_heights():
    x = np.linspace(-0.1, 0.1, 41)[:, None]
    v = np.linspace(-5, 5, 41)[None, :]
    ref = hysteresis_reading("sign", 10.0, 10.0).torque(x, v)
    for r in READINGS[1:]:
        np.testing.assert_allclose(hysteresis_reading(r, 10.0, 10.0).torque(x, v), ref,
                                   atol=1e-12)


@pytest.mark.parametrize("law", [DriveCoastHysteresis(10.0, 20.0),
                                 StageHysteresis(10.0, 20.0)])
def test_derivatives_match_finite_differences(law):
    x = np.linspace(-0.06, 0.06, 25)
    v = np.linspace(-3.0, 3.0, 25)
    h = 1e-7
    kx = (law.torque(x + h, v) - law.torque(x - h, v)) / (2 * h)
    cv = (law.torque(x, v + h) - law.torque(x, v - h)) / (2 * h)
    np.testing.assert_allclose(law.stiffness(x, v), kx, rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(law.damping(x, v), cv, rtol=1e-5, atol=1e-5)


def test_bad_readings():
    with pytest.raises(ParameterError):
        hysteresis_reading("other", 1.0, 1.0)
    with pytest.raises(ParameterError):
        StageHysteresis(1.0, -1.0)


def test_phase_ranges_contain_zero_phase_and_shift_invariance():
    from dctvib.calibration.model_forms import _phase_grid, phase_ranges
    from dctvib.excitation import ENGINES
    from dctvib.excitation.engine import EngineModel, Harmonic
    from dctvib.linear.steady_state import steady_state
    from dctvib.presets import powertrain

    for r in phase_ranges(steps=8, models=("single",)):
        assert r.min_rad <= r.zero_phase_rad * (1 + 1e-12)
        assert r.max_rad >= r.zero_phase_rad * (1 - 1e-12)
        assert r.n_variants == 8 ** (len(ENGINES[r.engine].harmonics) - 1)
    # a common time shift (phase n_k * phi on order n_k) leaves the peak-to-peak unchanged
    sys = powertrain("single", vehicle="grounded").system
    eng = ENGINES["inline6"]
    shifted = EngineModel("s", tuple(Harmonic(h.order, h.amplitude, h.order * 0.7)
                                     for h in eng.harmonics))
    j = sys.dof_index("synchronizer")
    a = steady_state(sys, eng, 100.0, 100.0).angle_p2p_rad[j]
    b = steady_state(sys, shifted, 100.0, 100.0).angle_p2p_rad[j]
    assert a == pytest.approx(b, rel=1e-9)
    assert _phase_grid(3, 4).shape == (16, 3)
