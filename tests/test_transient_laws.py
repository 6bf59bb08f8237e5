"""Nonlinear coupling laws plug into the transient simulation (CouplingLaw protocol)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from dctvib.model import assemble
from dctvib.model.laws_protocol import CouplingLaw
from dctvib.presets import powertrain
from dctvib.timedomain.transient import given, powertrain_loads, simulate


@dataclass(frozen=True)
class Cubic:
    """Hardening spring tau = k x + k3 x^3 (N m), no rate dependence (test law)."""

    k: float
    k3: float = 0.0

    def torque(self, twist, twist_rate):
        x = np.asarray(twist, dtype=float)
        return self.k * x + self.k3 * x**3

    def stiffness(self, twist, twist_rate):
        x = np.asarray(twist, dtype=float)
        return self.k + 3 * self.k3 * x**2

    def damping(self, twist, twist_rate):
        return np.zeros_like(np.asarray(twist, dtype=float))

    def energy(self, twist):
        return 0.5 * self.k * twist**2 + 0.25 * self.k3 * twist**4


def with_law(law, model="single", **over):
    pt = powertrain(model, overrides=over or None)
    return pt, assemble(pt.network.with_coupling("K1", law=law), meta=dict(pt.system.meta))


def test_protocol_runtime_check():
    assert isinstance(Cubic(1.0), CouplingLaw)
    assert not isinstance(object(), CouplingLaw)


def test_linear_law_equals_linear_spring():
    """A law reproducing k x must give the same motion as the linear model (generic path vs
    the compiled kernel), also from the steady pre-wound state."""
    pt, s_law = with_law(Cubic(4500.0))
    assert s_law.law_mask.tolist() == [True, False, False, False, False]
    loads = powertrain_loads(pt, "inline4", speed=100.0, torque=100.0, incline=0.05)
    a = simulate(pt.system, loads, 0.2, sample_interval=1e-3, rtol=1e-11, atol=1e-11)
    b = simulate(s_law, loads, 0.2, sample_interval=1e-3, rtol=1e-11, atol=1e-11)
    assert a.method == "numba-dop853" and b.method == "scipy-dop853"
    assert np.max(np.abs(a.angle_rad - b.angle_rad)) <= 1e-8
    assert np.allclose(a.coupling_torque_nm, b.coupling_torque_nm, atol=1e-4)


def test_nonlinear_law_energy_and_torque():
    """Undamped, unloaded, with a hardening K1: KE + linear strain + law energy constant;
    the reported K1 torque is the law's torque (plus c twist rate, here c = 0)."""
    law = Cubic(4500.0, 4.0e8)
    pt, s = with_law(law, C1=0.0, C5=0.0)
    rng = np.random.default_rng(3)
    q0 = 5e-3 * rng.standard_normal(s.n)
    v0 = rng.standard_normal(s.n)
    r = simulate(s, [], 0.25, initial=given(s, q0, v0), sample_interval=1e-3, rtol=1e-11,
                 atol=1e-11)
    x = r.angle_rad @ s.D[0]
    e = r.kinetic_energy_j + r.strain_energy_j + law.energy(x)
    assert np.max(np.abs(e - e[0])) <= 1e-8 * e[0]
    # work done on the law equals the change of its potential energy
    assert np.allclose(r.law_work_j, law.energy(x) - law.energy(x[0]), atol=1e-8 * e[0])
    assert np.allclose(r.coupling_torque_nm[:, 0], law.torque(x, 0))
    # the cubic term matters at these twists
    assert np.max(np.abs(law.k3 * x**3)) > 0.1 * np.max(np.abs(law.k * x))


def test_steady_pre_wind_with_nonlinear_law():
    """The pre-wind solves the nonlinear static balance: the K1 law carries the engine's mean
    torque (minus nothing: the loads balance here), and nothing rings."""
    from dctvib.excitation import EngineModel, Harmonic
    from dctvib.timedomain.transient import operating_point

    law = Cubic(4500.0, 4.0e8)
    pt, s = with_law(law)
    inc = operating_point(pt, speed=100.0, torque=100.0).incline
    quiet = EngineModel("quiet", (Harmonic(2.0, 0.0),))
    r = simulate(s, powertrain_loads(pt, quiet, speed=100.0, torque=100.0, incline=inc), 0.5,
                 sample_interval=1e-3)
    assert r.coupling_torque_nm[0, 0] == pytest.approx(-100.0, rel=1e-9)
    twist = float(r.angle_rad[0] @ s.D[0])
    assert law.torque(twist, 0.0) == pytest.approx(-100.0, rel=1e-9)
    assert abs(twist) < 100.0 / 4500.0  # hardening: less twist than the linear spring
    assert np.max(np.abs(r.coupling_torque_nm - r.coupling_torque_nm[0])) <= 1e-5
