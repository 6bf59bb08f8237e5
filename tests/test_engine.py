"""Engine torque model: Table 2, Eq. 15/19 conventions, TOML loading and validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import trapezoid  # np.trapezoid needs numpy >= 2.0

from dctvib.errors import ExcitationError
from dctvib.excitation import ENGINES, EngineModel, Harmonic, engine


def test_table2_presets():
    assert list(ENGINES["inline4"].orders) == [2, 4]
    assert list(ENGINES["inline4"].amplitudes) == [1.8, 0.7]
    assert list(ENGINES["inline6"].orders) == [3, 6, 9]
    assert list(ENGINES["inline6"].amplitudes) == [1.2, 0.5, 0.2]
    assert list(ENGINES["v8"].orders) == [4, 8, 16]
    assert list(ENGINES["v8"].amplitudes) == [0.9, 0.15, 0.03]


@pytest.mark.parametrize("name", list(ENGINES))
def test_complex_amplitude_convention(name):
    """A T0 sin(n Omega t + p) == Im(F exp(i n Omega t)) (Eq. 19)."""
    e = EngineModel(name, tuple(Harmonic(h.order, h.amplitude, 0.3 * k + 0.1)
                                for k, h in enumerate(ENGINES[name].harmonics)))
    t = np.linspace(0.0, 0.2, 101)
    F = e.complex_amplitudes(80.0)
    w = e.order_frequencies(120.0)
    via_phasor = np.imag(np.exp(1j * t[:, None] * w) @ F)
    np.testing.assert_allclose(via_phasor, e.oscillating_torque(t, 80.0, 120.0), rtol=0,
                               atol=1e-12)
    np.testing.assert_allclose(e.torque(t, 80.0, 120.0) - 80.0, via_phasor, rtol=0,
                               atol=1e-12)


@pytest.mark.parametrize("name, g", [("inline4", 2), ("inline6", 3), ("v8", 4)])
def test_fundamental_order_presets(name, g):
    assert ENGINES[name].fundamental_order() == g


def test_fundamental_order_half_orders_and_incommensurate():
    e = EngineModel("half", (Harmonic(0.5, 0.1), Harmonic(1.5, 0.2), Harmonic(3.0, 0.3)))
    assert e.fundamental_order() == 0.5
    bad = EngineModel("pi", (Harmonic(1.0, 0.1), Harmonic(math.pi, 0.1)))
    with pytest.raises(ExcitationError) as exc:
        bad.fundamental_order()
    assert exc.value.field == "orders"


def test_cycle_torque_mean_is_100_percent():
    for e in ENGINES.values():
        theta, pct = e.cycle_torque_percent(4001)
        assert theta[-1] == pytest.approx(4 * np.pi)
        # trapezoid mean over whole cycles: the harmonics average out
        assert trapezoid(pct, theta) / theta[-1] == pytest.approx(100.0, rel=1e-9)


@pytest.mark.parametrize("kwargs, field", [
    ({"order": 0.0, "amplitude": 1.0}, "order"),
    ({"order": -2.0, "amplitude": 1.0}, "order"),
    ({"order": float("nan"), "amplitude": 1.0}, "order"),
    ({"order": 2.0, "amplitude": -0.1}, "amplitude"),
    ({"order": 2.0, "amplitude": float("nan")}, "amplitude"),
    ({"order": 2.0, "amplitude": 1.0, "phase": float("inf")}, "phase"),
    ({"order": "two", "amplitude": 1.0}, "order"),
])
def test_harmonic_validation(kwargs, field):
    with pytest.raises(ExcitationError) as exc:
        Harmonic(**kwargs)
    assert exc.value.field == field


def test_engine_validation():
    with pytest.raises(ExcitationError):
        EngineModel("none", ())
    with pytest.raises(ExcitationError):
        EngineModel("dup", (Harmonic(2, 1.0), Harmonic(2, 0.5)))
    with pytest.raises(ExcitationError) as exc:
        EngineModel("rev", (Harmonic(2, 1.0),), cycle_revolutions=0)
    assert exc.value.field == "cycle_revolutions"


def _write(tmp_path, text):
    p = tmp_path / "eng.toml"
    p.write_text(text, encoding="utf-8")
    return p


def test_toml_roundtrip(tmp_path):
    p = _write(tmp_path, 'name = "test"\norders = [1, 2.5]\namplitudes = [0.3, 0.1]\n'
                         'phases = [0.0, 1.0]\ncycle_revolutions = 2\n')
    e = engine(str(p))
    assert e.name == "test"
    np.testing.assert_array_equal(e.orders, [1.0, 2.5])
    np.testing.assert_array_equal(e.phases, [0.0, 1.0])
    assert e.fundamental_order() == 0.5


@pytest.mark.parametrize("text, field", [
    ("orders = [2, 4]\namplitudes = [1.0]\n", "amplitudes"),
    ("orders = [0, 4]\namplitudes = [1.0, 0.5]\n", "orders[0]"),
    ("orders = [2, 4]\namplitudes = [1.0, -0.5]\n", "amplitudes[1]"),
    ("orders = [2, 4]\namplitudes = [1.0, nan]\n", "amplitudes[1]"),
    ("orders = [2, 4]\n", "amplitudes"),
    ("orders = [2, 4]\namplitudes = [1.0, 0.5]\nfoo = 1\n", "foo"),
    ('orders = [2, "x"]\namplitudes = [1.0, 0.5]\n', "orders"),
    ("orders = [2, 4]\namplitudes = [1.0, 0.5]\ncycle_revolutions = -1\n",
     "cycle_revolutions"),
    ("orders = [2, 4\n", "engine"),
])
def test_toml_errors(tmp_path, text, field):
    with pytest.raises(ExcitationError) as exc:
        engine(str(_write(tmp_path, text)))
    assert exc.value.field == field


def test_unknown_engine_name():
    with pytest.raises(ExcitationError) as exc:
        engine("inline5")
    assert exc.value.field == "engine"
