"""Every rattle output a user reads (RattleResult.metrics, impacts, to_dataframe,
energy_residual_j, the reduced inertia and clearance), against values worked out by hand
for a result written out here, and against the closed form of two free inertias
meeting across a clearance."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dctvib.model import Backlash, TorsionalNetwork, assemble
from dctvib.timedomain.rattle import rattle
from dctvib.timedomain.rattle.result import RattleResult
from dctvib.timedomain.transient import given


def _result(**kw) -> RattleResult:
    """Two backlash couplings over 10 s, sampled every second.

    Coupling "a": in the gap until 1.5 s, on the + flank (impact at 2 rad/s) until 3 s,
    in the gap until 6 s, on the - flank (impact at -4 rad/s) until 7 s, then in the gap.
    Coupling "b": in the gap until 2 s, then on the + flank (impact at 3 rad/s).
    """
    t = np.arange(11.0)
    sa = np.array([0, 0, 1, 0, 0, 0, -1, 0, 0, 0, 0])
    sb = np.array([0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1])
    d = dict(time_s=t, angle_rad=np.zeros((11, 1)), speed_rad_s=np.zeros((11, 1)),
             load_work_j=np.zeros((11, 1)), damping_dissipation_j=np.zeros(11),
             contact_work_j=np.zeros(11), contact_state=np.stack([sa, sb], axis=1),
             twist_rad=np.arange(22.0).reshape(11, 2) * 1e-3,
             twist_rate_rad_s=-np.arange(22.0).reshape(11, 2),
             event_time_s=np.array([1.5, 2.0, 3.0, 6.0, 7.0]),
             event_coupling=np.array([0, 1, 0, 0, 0]),
             event_state=np.array([1, 1, 0, -1, 0]),
             event_twist_rate_rad_s=np.array([2.0, 3.0, -1.0, -4.0, 1.0]),
             couplings=("a", "b"), clearance_rad=np.array([0.01, 0.02]),
             reduced_inertia_kg_m2=np.array([0.5, 2.0]), dofs=("x",))
    d.update(kw)
    return RattleResult(**d)


def test_metrics_over_the_whole_run_by_hand():
    m = _result().metrics().set_index("coupling")
    a, b = m.loc["a"], m.loc["b"]
    # a: gaps 0-1.5, 3-6, 7-10 s = 7.5 s of 10; impacts 2 (1.5 s at 2, 6 s at 4 rad/s)
    assert a["contact_loss_fraction"] == pytest.approx(0.75, rel=1e-15)
    assert a["impacts"] == 2 and a["impacts_per_s"] == pytest.approx(0.2, rel=1e-15)
    assert a["mean_impact_speed_rad_s"] == pytest.approx(3.0, rel=1e-15)
    assert a["max_impact_speed_rad_s"] == pytest.approx(4.0, rel=1e-15)
    # (1/2 0.5 2^2 + 1/2 0.5 4^2) / 10 s = 0.5 W
    assert a["rattle_index_w"] == pytest.approx(0.5, rel=1e-15)
    assert a["clearance_rad"] == 0.01
    # b: gap 0-2 s; one impact at 3 rad/s: 1/2 2 3^2 / 10 = 0.9 W
    assert b["contact_loss_fraction"] == pytest.approx(0.2, rel=1e-15)
    assert b["impacts"] == 1 and b["impacts_per_s"] == pytest.approx(0.1, rel=1e-15)
    assert b["mean_impact_speed_rad_s"] == b["max_impact_speed_rad_s"] == 3.0
    assert b["rattle_index_w"] == pytest.approx(0.9, rel=1e-15)
    assert b["clearance_rad"] == 0.02
    assert list(m.index) == ["a", "b"]


def test_metrics_from_a_later_time_start_in_the_state_then():
    """From 2.5 s (7.5 s long): "a" is on its flank then (sample at 2 s), its gaps are
    3-6 and 7-10 s, one impact (6 s, 4 rad/s); "b" is in contact throughout, no impact."""
    m = _result().metrics(t_from=2.5).set_index("coupling")
    a, b = m.loc["a"], m.loc["b"]
    assert a["contact_loss_fraction"] == pytest.approx(6.0 / 7.5, rel=1e-15)
    assert a["impacts"] == 1 and a["impacts_per_s"] == pytest.approx(1 / 7.5, rel=1e-15)
    assert a["mean_impact_speed_rad_s"] == a["max_impact_speed_rad_s"] == 4.0
    assert a["rattle_index_w"] == pytest.approx(0.5 * 0.5 * 16 / 7.5, rel=1e-15)
    assert b["contact_loss_fraction"] == 0.0 and b["impacts"] == 0
    assert b["impacts_per_s"] == 0.0 and b["rattle_index_w"] == 0.0
    # no impact: the speeds are 0, not NaN
    assert b["mean_impact_speed_rad_s"] == 0.0 and b["max_impact_speed_rad_s"] == 0.0
    # t_from on a sample (as a settle time is): the state is that sample's, which holds
    # the impact at 1.5 s, not the one before (the gaps are 3-6 and 7-10 s of 8 s)
    m2 = _result().metrics(t_from=2.0).set_index("coupling").loc["a"]
    assert m2["contact_loss_fraction"] == pytest.approx(6.0 / 8.0, rel=1e-15)
    # an event exactly at t_from counts (from t_from on, inclusive)
    m6 = _result().metrics(t_from=6.0).set_index("coupling").loc["a"]
    assert m6["impacts"] == 1
    assert m6["contact_loss_fraction"] == pytest.approx(3.0 / 4.0, rel=1e-15)


def test_metrics_from_the_start_take_the_first_samples_state():
    """An impact at 0.5 s, between the first two samples: from 0 s the coupling is in the
    gap for 0.5 s of 10 (the first sample's state, not the second's)."""
    sb = np.array([0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1])
    r = _result(contact_state=np.stack([np.zeros(11, int), sb], axis=1),
                event_time_s=np.array([0.5]), event_coupling=np.array([1]),
                event_state=np.array([1]), event_twist_rate_rad_s=np.array([3.0]))
    b = r.metrics().set_index("coupling").loc["b"]
    assert b["contact_loss_fraction"] == pytest.approx(0.05, rel=1e-15)


def test_metrics_of_no_time_left_are_refused_not_nan_nor_zero():
    """A window with less than two samples is no measurement (issue 24 item 2): refused
    naming t_from, never a NaN or a fraction of an empty window."""
    from dctvib.errors import InputError

    r = _result()
    with pytest.raises(InputError) as e:
        r.metrics(t_from=10.0)
    assert e.value.field == "t_from" and e.value.value == 10.0
    m = r.metrics(t_from=float(r.time_s[-2]))  # the last two samples: a window
    assert np.isfinite(m[["contact_loss_fraction", "impacts_per_s"]].to_numpy()).all()


def test_impacts_and_time_series_tables_pass_the_values_through():
    r = _result()
    imp = r.impacts()
    assert list(imp.columns) == ["time_s", "coupling", "state", "twist_rate_rad_s"]
    assert list(imp["coupling"]) == ["a", "b", "a", "a", "a"]
    np.testing.assert_array_equal(imp["time_s"], r.event_time_s)
    np.testing.assert_array_equal(imp["state"], r.event_state)
    np.testing.assert_array_equal(imp["twist_rate_rad_s"], r.event_twist_rate_rad_s)
    df = r.to_dataframe()
    assert list(df.columns) == ["time_s", "x_speed_rad_s", "a_twist_rad",
                                "a_twist_rate_rad_s", "a_contact", "b_twist_rad",
                                "b_twist_rate_rad_s", "b_contact"]
    np.testing.assert_array_equal(df["b_twist_rad"], r.twist_rad[:, 1])
    speeds = _result(speed_rad_s=np.arange(11.0)[:, None] * 0.5).to_dataframe()
    np.testing.assert_array_equal(speeds["x_speed_rad_s"], np.arange(11.0) * 0.5)
    np.testing.assert_array_equal(df["a_twist_rate_rad_s"], r.twist_rate_rad_s[:, 0])
    np.testing.assert_array_equal(df["a_contact"], r.contact_state[:, 0])
    assert r.duration_s == 10.0


def test_energy_residual_is_energy_change_minus_net_work():
    """One DOF, J = 2, K = 8: from (q, v) = (0, 1) to (1, 0) the energy goes from 1 J to
    4 J; 5 J of load work less 1 J damped and 1 J into the contacts balances it."""
    base = dict(angle_rad=np.array([[0.0], [1.0]]), speed_rad_s=np.array([[1.0], [0.0]]),
                time_s=np.array([0.0, 1.0]), system_J=np.array([[2.0]]),
                system_K=np.array([[8.0]]), contact_state=np.zeros((2, 2)),
                load_work_j=np.array([[0.0, 0.0], [2.0, 3.0]]),
                damping_dissipation_j=np.array([0.0, 1.0]),
                contact_work_j=np.array([0.0, 1.0]))
    assert list(_result(**base).energy_residual_j()) == [0.0, 0.0]
    less = dict(base, contact_work_j=np.array([0.0, 0.0]))
    assert list(_result(**less).energy_residual_j()) == [0.0, -1.0]
    more = dict(base, damping_dissipation_j=np.array([0.0, 3.0]))
    assert list(_result(**more).energy_residual_j()) == [0.0, 2.0]
    # works counted from the first sample: an offset of 7 J in them changes nothing
    later = dict(base, load_work_j=base["load_work_j"] + 7.0)
    assert list(_result(**later).energy_residual_j()) == [0.0, 0.0]


def test_two_free_inertias_across_a_clearance():
    """J1 = 0.02, J2 = 0.06 kg m^2 joined only by a clearance of 0.02 rad (contact
    stiffness k): the relative motion is that of the reduced inertia
    J1 J2 / (J1 + J2) = 0.015 kg m^2; from the gap's centre at a relative speed of 3 rad/s
    each elastic impact is at +-3 rad/s, each gap crossing takes 0.02 / 3 s and each
    contact pi sqrt(J_red / k)."""
    J1, J2, k, g, v0 = 0.02, 0.06, 5e3, 0.02, 3.0
    net = (TorsionalNetwork(name="pair").add_inertia("a", J1).add_inertia("b", J2)
           .couple("gap", "a", "b", stiffness=k, law=Backlash(g, k, 0.0, 0.0)))
    s = assemble(net)
    jred = J1 * J2 / (J1 + J2)
    tc = math.pi * math.sqrt(jred / k)
    T = 2 * g / v0 + 2 * tc
    # relative speed v0 with zero momentum: a at v0 J2/(J1+J2), b at -v0 J1/(J1+J2)
    r = rattle(s, [], 2 * T, initial=given(s, [0.0, 0.0],
                                           [v0 * J2 / (J1 + J2), -v0 * J1 / (J1 + J2)]))
    assert r.reduced_inertia_kg_m2 == pytest.approx([jred], rel=1e-12)
    assert r.clearance_rad == pytest.approx([g], rel=1e-15)
    assert r.couplings == ("gap",)
    # the twist is the coupling's relative angle, sign as D (a - b, or b - a)
    D = r.D[0]
    np.testing.assert_allclose(r.twist_rad[:, 0], r.angle_rad @ D, rtol=1e-12, atol=1e-15)
    assert abs(D[0]) == abs(D[1]) == 1.0 and D[0] == -D[1]
    m = r.metrics().iloc[0]
    # impacts at g/2/v0 + j T/2 within 2 T: 4, each at 3 rad/s (elastic: 1e-9, rtol 1e-10)
    assert m["impacts"] == 4
    assert m["mean_impact_speed_rad_s"] == pytest.approx(v0, rel=1e-9)
    assert m["max_impact_speed_rad_s"] == pytest.approx(v0, rel=1e-9)
    assert m["impacts_per_s"] == pytest.approx(4 / r.time_s[-1], rel=1e-12)
    assert m["rattle_index_w"] == pytest.approx(4 * 0.5 * jred * v0**2 / r.time_s[-1],
                                                rel=1e-8)
    # in the gap 2 g / v0 of each period (located switching times: 1e-8)
    assert m["contact_loss_fraction"] == pytest.approx(2 * g / v0 / T, rel=1e-6)
    entries = r.event_time_s[r.event_state != 0]
    assert entries[0] == pytest.approx(g / 2 / v0, rel=1e-9)
    assert np.diff(entries) == pytest.approx(T / 2, rel=1e-8)
    assert np.max(np.abs(r.energy_residual_j())) <= 1e-8 * 0.5 * jred * v0**2
