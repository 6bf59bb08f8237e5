"""Waveform shape and phase measures (linear/waveform.py) on synthetic waveforms with
closed-form answers, and on a steady-state result against its own time history."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from dctvib.errors import ExcitationError
from dctvib.linear.steady_state import steady_state
from dctvib.linear.waveform import (
    SAWTOOTH_ASYMMETRY,
    harmonic_ratio,
    rise_fraction,
    waveform_correlation,
    waveform_shape,
)
from dctvib.presets import powertrain

P = 3600
X = 2 * np.pi * np.arange(P) / P


def test_sine_is_symmetric_and_pure():
    y = np.sin(X)
    # max at pi/2, min at 3 pi/2: from min to next max is half the period exactly
    assert rise_fraction(y) == pytest.approx(0.5, abs=1.0 / P)
    assert harmonic_ratio(y) == pytest.approx(0.0, abs=1e-12)  # round-off of the FFT


def test_ideal_sawtooth_rises_over_the_whole_period():
    y = X / (2 * np.pi) - 0.5                     # slow linear rise, drop at the end
    assert rise_fraction(y) == pytest.approx(1.0, abs=1.5 / P)
    assert rise_fraction(-y) == pytest.approx(0.0, abs=1.5 / P)  # fast rise, slow fall
    # Fourier series of a saw-tooth: b_k = 1/k, so RMS(k >= 2)/|b_1| = sqrt(pi^2/6 - 1);
    # the sampled jump aliases by O(1/P) per harmonic: 1e-3 is ample for P = 3600
    assert harmonic_ratio(y) == pytest.approx(np.sqrt(np.pi**2 / 6 - 1), abs=1e-3)


def test_two_term_sawtooth_series():
    # f = sin x - sin(2x)/2: f' = cos x - cos 2x = 0 at x = 2 pi/3 (max) and 4 pi/3 (min),
    # so from min to next max is 4 pi/3 of 2 pi: r = 2/3, asymmetry 1/3 >= threshold
    y = np.sin(X) - 0.5 * np.sin(2 * X)
    r = rise_fraction(y)
    assert r == pytest.approx(2.0 / 3.0, abs=1.0 / P)
    assert abs(2 * r - 1) >= SAWTOOTH_ASYMMETRY
    assert harmonic_ratio(y) == pytest.approx(0.5, abs=1e-12)


def test_symmetric_harmonics_do_not_count_as_sawtooth():
    # odd harmonics in phase (square-like) keep the half-wave symmetry: r = 1/2
    y = np.sin(X) + 0.3 * np.sin(3 * X)
    assert rise_fraction(y) == pytest.approx(0.5, abs=1.0 / P)
    assert harmonic_ratio(y) == pytest.approx(0.3, abs=1e-12)


@given(st.floats(-np.pi, np.pi))
def test_correlation_of_shifted_sines_is_cos_of_the_shift(phi):
    c = waveform_correlation(np.sin(X), np.sin(X + phi))
    assert c == pytest.approx(np.cos(phi), abs=1e-9)


def test_inverted_waveform_correlates_minus_one():
    y = np.sin(X) - 0.5 * np.sin(2 * X)
    assert waveform_correlation(y, -y) == pytest.approx(-1.0, abs=1e-12)


@pytest.fixture(scope="module")
def gears():
    ratios = np.array([3.5, 2.0, 1.3, 1.0, 0.8, 0.65])
    pt = powertrain("single", vehicle="grounded", overrides={"i1": ratios})
    return steady_state(pt.system, "inline4", 100.0, 100.0)


def test_waveform_shape_matches_the_time_history(gears):
    ws = waveform_shape(gears, "synchronizer", "angle", points=720)
    assert ws.waveform.shape == (6, 720) and ws.n_variants == 6
    # another code path: SteadyStateResult.time_history over one period (1/g revolution)
    h = gears.time_history(revolutions=0.5, points=721)
    y = h.angle_rad[..., :-1, gears.dof_index("synchronizer")]
    y = y - y.mean(axis=-1, keepdims=True)
    np.testing.assert_allclose(ws.waveform, y, atol=1e-12 * np.abs(y).max())
    np.testing.assert_allclose(ws.rise_fraction, rise_fraction(y), atol=1.0 / 720)
    # the main-order phase is that of the order-2 phasor against the engine torque
    j = gears.dof_index("synchronizer")
    expect = np.angle(gears.angle_rad[:, 0, j] / gears.torque_nm[:, 0])
    np.testing.assert_allclose(ws.main_phase_rad, expect, atol=1e-12)
    d = ws.phase_shift_rad(0)
    assert d[0] == 0 and np.all(np.abs(d) <= np.pi)
    assert ws.to_dataframe().shape[0] == 6


def test_waveform_shape_bad_input(gears):
    with pytest.raises(ExcitationError, match="quantity"):
        waveform_shape(gears, quantity="jerk")
    with pytest.raises(ExcitationError, match="points"):
        waveform_shape(gears, points=4)
    with pytest.raises(ExcitationError, match="labels"):
        waveform_shape(gears, labels=["a"])
    with pytest.raises(ExcitationError, match="dof"):
        waveform_shape(gears, dof="nope")
