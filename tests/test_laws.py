"""Nonlinear coupling laws (paper Eqs. 20-21) and the damper presets and file format."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import trapezoid  # np.trapezoid needs numpy >= 2.0

from dctvib.errors import InputError, ParameterError
from dctvib.model.laws import (
    CombinedLaw,
    CubicStiffness,
    Hysteresis,
    LinearStiffness,
    MultiStageStiffness,
)
from dctvib.model.laws_protocol import CouplingLaw
from dctvib.presets.dampers import DamperKind, damper, load_damper

K1 = 4500.0


def _fd(f, x, v, h, wrt):
    if wrt == "x":
        return (f(x + h, v) - f(x - h, v)) / (2 * h)
    return (f(x, v + h) - f(x, v - h)) / (2 * h)


ALL_LAWS = [
    LinearStiffness(K1),
    CubicStiffness(1.0, 2.0),
    MultiStageStiffness((100.0, 500.0, 2000.0), (-0.05, 0.02), smoothing=0.004),
    Hysteresis(10.0, 20.0, 0.01, 0.02),
    CombinedLaw((MultiStageStiffness.eq20(K1, K1 / 2, 0.002), Hysteresis(10.0, 20.0))),
]


@pytest.mark.parametrize("law", ALL_LAWS, ids=lambda law: type(law).__name__)
def test_protocol_and_derivatives_match_finite_differences(law):
    assert isinstance(law, CouplingLaw)
    rng = np.random.default_rng(1)
    s = rng.uniform(-0.1, 0.1, 200)
    v = rng.uniform(-5, 5, 200)
    T = law.torque(s, v)
    assert T.shape == s.shape and np.all(np.isfinite(T))
    kd = _fd(law.torque, s, v, 1e-7, "x")
    cd = _fd(law.torque, s, v, 1e-6, "v")
    scale_k = max(1.0, np.abs(kd).max())
    scale_c = max(1.0, np.abs(cd).max())
    assert np.abs(law.stiffness(s, v) - kd).max() <= 1e-5 * scale_k
    assert np.abs(law.damping(s, v) - cd).max() <= 1e-5 * scale_c


def test_multistage_exact_stages_and_neutral_zero():
    law = MultiStageStiffness((100.0, 500.0, 2000.0), (-0.05, 0.02))
    assert law.torque(0.0, 0.0) == 0.0
    assert law.stiffness(-0.2, 0.0) == 100.0
    assert law.stiffness(0.0, 0.0) == 500.0
    assert law.stiffness(0.5, 0.0) == 2000.0
    # torque is the integral of the stiffness from neutral
    assert law.torque(0.1, 0.0) == pytest.approx(500 * 0.02 + 2000 * 0.08)
    assert law.torque(-0.1, 0.0) == pytest.approx(-(500 * 0.05 + 100 * 0.05))


def test_eq20_sign_convention():
    """Eq. 20: k1a for theta_1 - theta_2 >= 0, i.e. twist = theta_2 - theta_1 <= 0."""
    law = MultiStageStiffness.eq20(4500.0, 2250.0)
    assert law.stiffness(-0.01, 0.0) == 4500.0  # engine ahead of clutch
    assert law.stiffness(+0.01, 0.0) == 2250.0


@pytest.mark.parametrize("kwargs, field", [
    ({"stiffnesses": (1.0, 2.0, 3.0), "breakpoints": (0.1, -0.1)}, "breakpoints[1]"),
    ({"stiffnesses": (1.0, 2.0, 3.0), "breakpoints": (0.1, 0.1)}, "breakpoints[1]"),
    ({"stiffnesses": (-1.0, 2.0), "breakpoints": (0.0,)}, "stiffnesses[0]"),
    ({"stiffnesses": (1.0, 2.0), "breakpoints": ()}, "stiffnesses"),
    ({"stiffnesses": (1.0, 2.0), "breakpoints": (0.0,), "smoothing": -1.0}, "smoothing"),
    ({"stiffnesses": (1.0, float("nan")), "breakpoints": (0.0,)}, "stiffnesses[1]"),
])
def test_multistage_validation_names_field(kwargs, field):
    with pytest.raises(ParameterError) as exc:
        MultiStageStiffness(**kwargs)
    assert exc.value.field == field


@pytest.mark.parametrize("kwargs, field", [
    ({"H1": -1.0, "H2": 10.0}, "H1"), ({"H1": 1.0, "H2": -10.0}, "H2"),
    ({"H1": 1.0, "H2": 1.0, "velocity_smoothing": 0.0}, "velocity_smoothing"),
    ({"H1": 1.0, "H2": 1.0, "phi1": float("inf")}, "phi1"),
])
def test_hysteresis_validation_names_field(kwargs, field):
    with pytest.raises(ParameterError) as exc:
        Hysteresis(**kwargs)
    assert exc.value.field == field


def test_hysteresis_levels_and_dissipation():
    h = Hysteresis(10.0, 20.0, velocity_smoothing=1e-3, displacement_smoothing=1e-4)
    # positive region theta_1 - theta_2 > 0  <=>  twist < 0: level H1/2
    assert h.torque(-0.05, 5.0) == pytest.approx(5.0)
    assert h.torque(-0.05, -5.0) == pytest.approx(-5.0)
    assert h.torque(+0.05, 5.0) == pytest.approx(10.0)
    rng = np.random.default_rng(0)
    s, v = rng.uniform(-0.1, 0.1, 500), rng.uniform(-10, 10, 500)
    assert np.all(h.torque(s, v) * v >= 0)  # opposes relative motion: never supplies energy
    sym = Hysteresis(10.0, 10.0, velocity_smoothing=0.5)
    np.testing.assert_allclose(sym.torque(s, v), 5.0 * np.tanh(v / 0.5), rtol=1e-12)


def test_hysteresis_work_per_cycle_equals_loop_area():
    """Work done by the hysteresis over one cycle = area of its torque-twist loop; for
    sharp transitions both equal (H1 + H2) A for a cycle of amplitude A about neutral."""
    H1, H2, A, w = 10.0, 20.0, 0.08, 200.0
    h = Hysteresis(H1, H2, velocity_smoothing=0.05, displacement_smoothing=1e-4)
    t = np.linspace(0.0, 2 * np.pi / w, 400001)
    s = A * np.sin(w * t)
    v = A * w * np.cos(w * t)
    T = h.torque(s, v)
    work = trapezoid(T * v, t)
    area = 0.5 * abs(np.sum(s[:-1] * T[1:] - s[1:] * T[:-1]))  # shoelace
    assert work == pytest.approx(area, rel=1e-6)
    assert work == pytest.approx((H1 + H2) * A, rel=2e-3)


def test_presets_defaults_and_overrides():
    assert damper("linear", K1).law is None
    a1 = damper("alt1", K1).law
    assert a1.stiffness(-0.05, 0.0) == pytest.approx(K1)
    assert a1.stiffness(0.05, 0.0) == pytest.approx(K1 / 2)
    a2 = damper("alt2", K1).law
    hyst = a2.parts[1]
    assert (hyst.H1, hyst.H2) == (10.0, 10.0)
    a3 = damper(DamperKind.ALT3, K1, H2=30.0).law
    assert (a3.parts[1].H1, a3.parts[1].H2) == (10.0, 30.0)
    a4 = damper("alt4", K1).law
    assert isinstance(a4.parts[0], MultiStageStiffness)
    assert (a4.parts[1].H1, a4.parts[1].H2) == (10.0, 20.0)
    with pytest.raises(InputError):
        damper("alt9", K1)
    with pytest.raises(ParameterError):
        damper("alt1", K1, H7=1.0)


def _write(tmp_path, text, name="d.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_damper_file_roundtrip(tmp_path):
    p = _write(tmp_path, 'name = "mine"\nstages = [4500.0, 2000.0, 800.0]\n'
                         'breakpoints = [-0.02, 0.03]\nsmoothing = 0.001\nH1 = 5.0\nH2 = 8.0\n'
                         'phi1 = 0.01\nphi2 = 0.0\n')
    d = load_damper(p, K1)
    assert d.name == "mine" and d.coupling == "K1"
    stiff, hyst = d.law.parts
    assert stiff.stiffnesses == (4500.0, 2000.0, 800.0)
    assert stiff.breakpoints == (-0.02, 0.03)
    assert (hyst.H1, hyst.H2, hyst.phi1) == (5.0, 8.0, 0.01)
    assert damper(str(p), K1).name == "mine"


@pytest.mark.parametrize("text, field", [
    ("stages = [1.0, 2.0, 3.0]\nbreakpoints = [0.1, 0.0]\n", "breakpoints[1]"),
    ("stages = [1.0, -2.0]\nbreakpoints = [0.0]\n", "stages[1]"),
    ("stages = [-5.0]\n", "stages[0]"),
    ("H1 = -1.0\n", "H1"),
    ("H1 = 1.0\nH2 = -3.0\n", "H2"),
    ("stages = [1.0, 2.0]\nbreakpoints = 'x'\n", "breakpoints"),
    ("H1 = 'ten'\n", "H1"),
    ("stiffness = 3.0\n", "stiffness"),
])
def test_damper_file_errors_name_field_and_value(tmp_path, text, field):
    with pytest.raises(InputError) as exc:
        load_damper(_write(tmp_path, text), K1)
    assert exc.value.field == field
    assert field in str(exc.value)


def test_damper_file_missing_or_malformed(tmp_path):
    with pytest.raises(InputError) as exc:
        load_damper(tmp_path / "none.toml", K1)
    assert exc.value.field == "--damper"
    with pytest.raises(InputError):
        load_damper(_write(tmp_path, "stages = [1.0,\n"), K1)
