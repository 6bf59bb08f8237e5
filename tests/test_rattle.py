"""Event-located backlash integration (rattle): closed forms, energy, convergence, and
agreement with the linear torque-reversal check."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dctvib import powertrain
from dctvib.errors import DctvibError
from dctvib.linear.torque_reversal import torque_reversal
from dctvib.model import Backlash, TorsionalNetwork, assemble
from dctvib.timedomain.rattle import rattle
from dctvib.timedomain.transient import (
    ConstantTorque,
    given,
    operating_point,
    powertrain_loads,
    simulate,
)


def _oscillator(J=0.02, k=5e3, g=0.02, c=0.0, smoothing=0.0):
    law = Backlash(g, k, c, smoothing)
    net = (TorsionalNetwork(name="gap").add_inertia("x", J)
           .couple("gap", "x", None, stiffness=k, law=law).add_input("u", "x"))
    return assemble(net), law


def test_backlash_oscillator_period_and_energy_exact():
    J, k, g, v0 = 0.02, 5e3, 0.02, 3.0
    s, law = _oscillator(J, k, g)
    T = 2 * g / v0 + 2 * math.pi * math.sqrt(J / k)
    r = rattle(s, [], 4 * T, initial=given(s, [0.0], [v0]))
    entries = r.event_time_s[r.event_state == 1]
    assert np.diff(entries) == pytest.approx(T, rel=1e-9)
    assert np.abs(r.event_twist_rate_rad_s) == pytest.approx(v0, rel=1e-9)  # elastic
    E = 0.5 * J * r.speed_rad_s[:, 0] ** 2 + law.potential(r.angle_rad[:, 0])
    # rtol 1e-10 over four periods: the energy drifts by ~1e-9 of itself
    assert np.max(np.abs(E - E[0])) <= 1e-8 * E[0]
    m = r.metrics().iloc[0]
    # in the gap for 2 g / v0 of every period
    assert m["contact_loss_fraction"] == pytest.approx((2 * g / v0) / T, rel=1e-3)
    assert m["rattle_index_w"] == pytest.approx(0.5 * J * v0**2 * m["impacts_per_s"],
                                                rel=1e-9)


def test_contact_damping_energy_balance_and_restitution():
    """A damped contact: energy in = stored + lost, to 1e-9 of the initial energy; the
    rebound speed falls at each impact."""
    s, law = _oscillator(c=2.0)
    r = rattle(s, [], 0.2, initial=given(s, [0.0], [3.0]))
    E0 = 0.5 * 0.02 * 9.0
    assert np.max(np.abs(r.energy_residual_j())) <= 1e-9 * E0
    entry = np.abs(r.event_twist_rate_rad_s[r.event_state != 0])
    assert np.all(np.diff(entry) < 0)


def test_switching_times_converge():
    s, _ = _oscillator(c=1.0)
    runs = [rattle(s, [], 0.1, initial=given(s, [0.0], [3.0]), rtol=rt, atol=rt * 1e-2)
            for rt in (1e-6, 1e-8, 1e-10)]
    n = min(len(r.event_time_s) for r in runs)
    d1 = np.abs(runs[0].event_time_s[:n] - runs[2].event_time_s[:n]).max()
    d2 = np.abs(runs[1].event_time_s[:n] - runs[2].event_time_s[:n]).max()
    assert d2 < d1 and d2 < 1e-9


def test_smooth_law_converges_to_the_event_located_one():
    """The regularised law (for harmonic balance) integrated by the generic path tends to
    the exact event-located motion as the smoothing shrinks."""
    s0, _ = _oscillator(c=0.5)
    ref = rattle(s0, [], 0.05, initial=given(s0, [0.0], [3.0]), sample_interval=1e-4)
    errs = []
    for e in (1e-3, 1e-4):
        s, _ = _oscillator(c=0.5, smoothing=e)
        r = simulate(s, [ConstantTorque(0.0, "u")], 0.05, initial=given(s, [0.0], [3.0]),
                     rtol=1e-10, atol=1e-12, sample_interval=1e-4)
        errs.append(np.max(np.abs(r.angle_rad[:, 0] - ref.angle_rad[:, 0])))
    assert errs[1] < 0.3 * errs[0]


def test_powertrain_rattle_agrees_with_the_linear_reversal_check():
    """Single lay-shaft, 1 mrad of backlash in the engaged mesh: at the paper's point
    (inline 4, 100 rad/s, 100 N m) the linear model's mesh torque reverses and the mesh
    loses contact; with a V8 at 300 rad/s it does neither."""
    for eng, speed, expect in (("inline4", 100.0, True), ("v8", 300.0, False)):
        pt = powertrain("single", meshes={"i1": {"backlash": 0.001}})
        op = operating_point(pt, speed=speed, torque=100.0, balance="incline")
        loads = powertrain_loads(pt, eng, speed=speed, torque=100.0, incline=op.incline)
        r = rattle(pt.system, loads, 0.6, sample_interval=5e-4)
        m = r.metrics(t_from=0.3).iloc[0]
        lin = torque_reversal(powertrain("single", vehicle="grounded"), eng, speed, 100.0)
        assert lin.as_dict()["i1"]["torque_reversal"] is expect
        assert bool(m["contact_loss_fraction"] > 0.01) is expect
        assert bool(m["impacts_per_s"] > 0) is expect
        assert np.max(np.abs(r.energy_residual_j())) <= 1e-9 * np.abs(r.load_work_j).max()


def test_loose_idle_gear_rattles():
    """An idle gear held only by its mesh's backlash and an oil drag (a grounded damper),
    on a shaft that oscillates: it rattles; with the oscillation removed it settles."""
    net = (TorsionalNetwork(name="idler")
           .add_inertia("shaft", 0.05).add_inertia("idler", 2e-4)
           .couple("mount", "shaft", None, stiffness=2e4, damping=10.0)
           .gear("mesh", "idler", "shaft", -1.5, stiffness=2e5,
                 law=Backlash(0.003, 2e5, 0.5))
           .couple("drag", "idler", None, stiffness=0.0, damping=2e-3)
           .add_input("u", "shaft"))
    s = assemble(net)
    from dctvib.excitation import EngineModel, Harmonic
    from dctvib.timedomain.transient import EngineTorque

    eng = EngineModel("shaker", (Harmonic(1.0, 1.0, 0.0),))
    r = rattle(s, [EngineTorque(eng, mean_torque=20.0, speed=300.0, target="u")], 0.5,
               initial="rest")
    shaken = r.metrics(t_from=0.2).iloc[0]
    assert shaken["impacts_per_s"] > 100 and shaken["contact_loss_fraction"] > 0.1
    quiet = rattle(s, [ConstantTorque(20.0, "u")], 0.5, initial="rest")
    # without the oscillation only the start-up drift of the idler is left
    assert quiet.metrics(t_from=0.2).iloc[0]["rattle_index_w"] < 1e-3 * shaken[
        "rattle_index_w"]


@pytest.mark.parametrize("law,field", [
    (Backlash(0.01, 1e4, smoothing=1e-3), "gap.smoothing"),
])
def test_rattle_refuses_smoothed_laws(law, field):
    net = (TorsionalNetwork().add_inertia("x", 1.0)
           .couple("gap", "x", None, stiffness=1e4, law=law))
    with pytest.raises(DctvibError) as e:
        rattle(assemble(net), [], 0.1, initial="rest")
    assert e.value.field == field
