"""Every engagement output a user reads beside sync time and work, each against a closed
form or an independent record of the same run (the event log, the sampled series).

The verification switches (hub fixed, no harmonics) make the cone torque
T_c = mu_d F R_c / sin(alpha) and the index torque constant while the ring blocks, so
their ratio is the closed-form lock ratio (synchronizer.mechanics.lock_ratio) and the
slip falls linearly to zero: t_sync = J dw / (T_c + T_d) with a constant drag T_d
helping the cone. At slip zero the cone sticks when its static capacity mu_s/mu_d T_c
holds the drag (Walker & Zhang 2014, steps 2-3)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dctvib.synchronizer import load_synchronizer
from dctvib.timedomain.engagement import engagement
from dctvib.timedomain.engagement.inputs import prepare
from dctvib.timedomain.engagement.run import _samples

SV = load_synchronizer(None).values
F = 400.0  # N, the actuator force of these runs
NO_DRAG = {"drag_constant": 0.0, "drag_viscous": 0.0, "drag_quadratic": 0.0}


def _lock_ratio(mu):
    """n_f R_c mu / sin(alpha) over R_i (1 - mu_i tan(beta)) / (mu_i + tan(beta))."""
    tb = math.tan(SV["ring_index_chamfer_angle"])
    return (SV["cone_faces"] * SV["cone_radius"] * mu / math.sin(SV["cone_half_angle"])) / (
        SV["ring_index_radius"] * (1 - SV["ring_mu_index"] * tb) / (SV["ring_mu_index"] + tb))


def _mu_for(ratio):
    """The cone friction giving the shipped set this lock ratio."""
    return ratio * SV["cone_mu_dynamic"] / _lock_ratio(SV["cone_mu_dynamic"])


def _run(sync=None, sample_interval=None, **kw):
    kw = {"harmonics": False, "hub": "fixed", **kw}
    return engagement(compare=False, sample_interval=sample_interval,
                      sync_overrides={"actuator_force": F, **NO_DRAG, **(sync or {})}, **kw)


def _after(events, t):
    return [(e["phase"], e["cone_stuck"]) for e in events if e["time_s"] > t]


@pytest.fixture(scope="module")
def plain():
    return _run(sample_interval=1e-5)


def test_min_lock_ratio_is_the_closed_form_over_the_blocking_window_only(plain):
    """While the ring blocks, T_c / T_i is the closed form (F cancels). After
    synchronization the stuck cone carries no torque here (no drag): a window reaching
    past it would give 0; one missing the blocking phase, NaN."""
    s = plain.summary
    closed = _lock_ratio(SV["cone_mu_dynamic"])
    assert closed > 1.0  # the shipped set blocks
    assert s["lock_ratio"] == pytest.approx(closed, rel=1e-12)
    # the kernel's running minimum of the same ratio of two computed torques: round-off
    assert s["min_lock_ratio"] == pytest.approx(closed, rel=1e-12)
    # the index torque reported is the cone torque over the lock ratio
    assert s["index_torque_nm"] == pytest.approx(s["cone_torque_nm"] / closed, rel=1e-12)


def test_a_ramped_force_leaves_the_lock_ratio_and_delays_the_contact(plain):
    """F cancels from T_c / T_i whatever F(t) is; a force rising over 20 ms moves the
    sleeve later to the cone and lengthens the synchronization (less torque early)."""
    from dctvib.synchronizer import ramp

    r = engagement(harmonics=False, hub="fixed", compare=False, sample_interval=None,
                   sync_overrides=NO_DRAG, actuator=ramp(F, 0.02)).summary
    assert r["min_lock_ratio"] == pytest.approx(plain.summary["lock_ratio"], rel=1e-12)
    assert r["contact_time_s"] > plain.summary["contact_time_s"] * 1.5
    assert r["sync_time_s"] > plain.summary["sync_time_s"]
    # a constant force: the cone torque is reported; under a ramp it varies: None
    assert r["cone_torque_nm"] is None and plain.summary["cone_torque_nm"] is not None


@pytest.mark.parametrize("frac, sticks", [(0.98, True), (1.02, False)])
def test_static_friction_holds_the_drag_exactly_up_to_its_capacity(plain, frac, sticks):
    """A constant drag helping the cone: the slip reaches zero at J dw / (T_c + T_d);
    the cone sticks there when T_d <= mu_s / mu_d T_c (2 % below), and slips on
    through zero when it does not (2 % above)."""
    Tc = plain.summary["cone_torque_nm"]
    Td = frac * Tc * SV["cone_mu_static"] / SV["cone_mu_dynamic"]
    r = _run({"drag_constant": Td})
    s = r.summary
    J, dw = s["target_inertia_kg_m2"], s["slip_at_sync_start_rad_s"]
    t_zero = s["contact_time_s"] + J * dw / (Tc + Td)
    at = [e for e in r.events if abs(e["time_s"] - t_zero) <= 1e-6 * t_zero]
    assert at, "no event where the slip reaches zero"
    assert (at[0]["phase"], at[0]["cone_stuck"]) == ("at_stop", sticks)
    if sticks:
        assert s["sync_end_s"] == pytest.approx(t_zero, rel=1e-6)
        assert s["sync_time_s"] == pytest.approx(J * dw / (Tc + Td), rel=1e-6)
        assert s["min_lock_ratio"] == pytest.approx(s["lock_ratio"], rel=1e-12)


def test_a_drag_above_the_dynamic_capacity_sticks_under_the_static_one():
    """The same drag with mu_s raised 10 % above what holds it: it sticks (the capacity
    is mu_s, not mu_d: with mu_d's capacity it could not)."""
    base = _run()
    Tc = base.summary["cone_torque_nm"]
    mus = 1.1 * SV["cone_mu_dynamic"] * 1.15  # T_d = 1.15 T_c needs mu_s >= 1.15 mu_d
    r = _run({"drag_constant": 1.15 * Tc, "cone_mu_static": mus})
    assert ("at_stop", True) in _after(r.events, r.summary["contact_time_s"])


def test_ring_releases_and_reblocks_count_the_logged_transitions():
    """Under the engine's harmonics with a weak cone (lock ratios 1.01-1.05 at 80 rad/s,
    200 N m) the ring lets go while the cone slips: the counts equal the number of
    at_stop -> on_chamfer changes with the cone slipping and of on_chamfer -> at_stop
    changes in the event log, and the first release is the premature unblock's time.
    (No run found reblocks the ring: the count of 0 is checked, a positive one is not
    reached.)"""
    released = 0
    for ratio in (1.01, 1.03, 1.05):
        mu = _mu_for(ratio)
        for crank in (0.0, 2.0):
            r = engagement("single", 4, "inline4", 80.0, 200.0, compare=False,
                           sample_interval=None, crank_angle=crank,
                           sync_overrides={"cone_mu_dynamic": mu,
                                           "cone_mu_static": 1.1 * mu})
            ev = [(e["phase"], e["cone_stuck"]) for e in r.events]
            # a release leaves the stop while the cone slips: not at the instant the slip
            # passes zero (the end of synchronization)
            t_sync = r.summary["sync_end_s"]
            releases = sum(1 for a, b, tb in zip(ev, ev[1:], r.events[1:], strict=False)
                           if a[0] == "at_stop" and b == ("on_chamfer", False)
                           and abs(tb["time_s"] - t_sync) > 1e-9)
            reblocks = sum(1 for a, b in zip(ev, ev[1:], strict=False)
                           if a[0] == "on_chamfer" and b[0] == "at_stop")
            s = r.summary
            assert int(s["ring_releases"]) == releases, (ratio, crank)
            assert int(s["ring_reblocks"]) == reblocks, (ratio, crank)
            if releases:
                released += 1
                assert s["premature_unblock"], (ratio, crank)
                first = next(e["time_s"] for a, e in zip(r.events, r.events[1:],
                                                         strict=False)
                             if a["phase"] == "at_stop" and e["phase"] == "on_chamfer"
                             and not e["cone_stuck"])
                assert s["premature_unblock_time_s"] == pytest.approx(first, abs=1e-12)
    assert released >= 1, "no weak cone released the ring"


def test_premature_unblock_time_is_the_first_release_before_sync():
    """A lock ratio below 1: the ring turns away as soon as the cone touches (the first
    release in the log), before the speeds match."""
    mu = _mu_for(0.92)
    r = _run({"cone_mu_dynamic": mu, "cone_mu_static": 1.15 * mu})
    s = r.summary
    assert s["premature_unblock"] and s["lock_ratio"] < 1
    rel = [e["time_s"] for a, e in zip(r.events, r.events[1:], strict=False)
           if a["phase"] == "at_stop" and e["phase"] == "on_chamfer"]
    assert s["premature_unblock_time_s"] == pytest.approx(rel[0], abs=1e-12)
    assert s["contact_time_s"] <= s["premature_unblock_time_s"] <= s["ring_pass_time_s"]
    assert s["ring_passed_with_slip"] and abs(s["slip_at_ring_pass_rad_s"]) > 1.0


def test_dog_contact_and_second_bump_against_the_sampled_series(plain):
    """The dog contact is the start of indexing in the log, its slip the sampled slip
    there; the second-bump force is the largest contact force while indexing (the
    series, sampled every 10 us, reaches within 5 % of the located maximum and never
    above it); the ring pass is the start of the free fly."""
    s, ser, t = plain.summary, plain.series, plain.time_s
    times = {e["phase"]: e["time_s"] for e in plain.events}
    assert s["dog_contact_time_s"] == pytest.approx(times["indexing"], abs=1e-12)
    assert s["ring_pass_time_s"] == pytest.approx(times["free_fly"], abs=1e-12)
    assert s["engaged_time_s"] == pytest.approx(times["engaging"], abs=1e-12)
    assert s["complete_time_s"] == pytest.approx(times["complete"], abs=1e-12)
    # slip and sleeve speed just before the dog contact (the impact changes them at
    # once): the last sample before it, at most 10 us earlier, in free fly, where the
    # hub is held and the target turns freely (the slip constant to 1e-6 here)
    before = np.flatnonzero(t < s["dog_contact_time_s"])[-1]
    assert s["dog_contact_slip_rad_s"] == pytest.approx(ser["slip_rad_s"][before],
                                                        rel=1e-6)
    assert s["dog_contact_sleeve_speed_m_s"] == pytest.approx(
        ser["sleeve_speed_m_s"][before], rel=0.02)
    after = np.flatnonzero(t > s["ring_pass_time_s"])[0]
    assert s["slip_at_ring_pass_rad_s"] == pytest.approx(ser["slip_rad_s"][after],
                                                         rel=1e-6)
    indexing = (ser["phase"] == 6)  # layout.INDEXING
    assert indexing.any()
    peak = float(np.max(ser["contact_force_n"][indexing]))
    assert peak <= s["second_bump_force_n"] * (1 + 1e-9)
    assert peak >= 0.95 * s["second_bump_force_n"]
    # the clash index: |slip| over the slip the sleeve can index, 2 v / L_d
    lead = s["clash_slip_threshold_rad_s"]
    assert lead == pytest.approx(2 * s["dog_contact_sleeve_speed_m_s"]
                                 / load_synchronizer(None).dog_chamfer_lead, rel=1e-12)
    assert s["clash_index"] == pytest.approx(abs(s["dog_contact_slip_rad_s"]) / lead,
                                             rel=1e-12)
    assert s["clash"] == (s["clash_index"] > 1.0)


def test_the_dog_offset_decides_alignment_at_the_free_gap():
    """Aligned when the offset lies within the free gap (|psi| <= gap): no indexing, no
    bump, no impulse; just outside it, indexing with a bump, either sign."""
    gap = SV["dog_free_gap"]
    out = {}
    for psi in (0.999 * gap, -0.999 * gap, 1.01 * gap, -1.01 * gap):
        r = _run(dog_offset=psi)
        assert r.info["dog_offset_rad"] == psi  # passed through untouched
        out[psi] = r.summary
    for psi, s in out.items():
        aligned = abs(psi) <= gap
        assert s["dog_aligned"] is aligned, psi
        assert (s["second_bump_force_n"] > 0.0) is not aligned, psi
        assert (s["dog_impact_impulse_n_s"] > 0.0) is not aligned, psi
        assert (s["engaged_time_s"] > s["dog_contact_time_s"]) is not aligned, psi



def test_monte_carlo_samples_crank_angle_and_dog_offset_uniformly():
    """U(0, cycle) and U(-pitch/2, pitch/2): bounds, spread to both ends, means and
    variances of a uniform law (20 000 draws: 5 sigma bounds), and independence."""
    setup = prepare(harmonics=False, hub="fixed")
    cycle, half = setup.cycle_angle, setup.synchronizer.dog_pitch / 2
    theta, psi = _samples(setup, 20_000, 3)
    n = theta.size
    assert n == psi.size == 20_000
    assert theta.min() >= 0.0 and theta.max() <= cycle
    assert psi.min() >= -half and psi.max() <= half
    # the extremes reach within 0.1 % of both ends (P(miss) = e^-20)
    assert theta.min() < 1e-3 * cycle and theta.max() > (1 - 1e-3) * cycle
    assert psi.min() < -(1 - 2e-3) * half and psi.max() > (1 - 2e-3) * half
    for x, lo, hi in ((theta, 0.0, cycle), (psi, -half, half)):
        w = hi - lo
        assert abs(x.mean() - (lo + hi) / 2) < 5 * w / np.sqrt(12 * n)
        assert x.var() == pytest.approx(w**2 / 12, rel=5 * np.sqrt(0.8 / n))
    assert abs(np.corrcoef(theta, psi)[0, 1]) < 5 / np.sqrt(n)
    # the same seed, the same draws; another seed, others
    t2, p2 = _samples(setup, 20_000, 3)
    assert np.array_equal(t2, theta) and np.array_equal(p2, psi)
    assert not np.array_equal(_samples(setup, 20_000, 4)[1], psi)
