"""The phases after speed synchronization against closed forms: ring unblocking (P3),
free fly (P4), dog indexing (P5) and engagement (P6).

Every case runs with the hub fixed (it turns at its mean speed), no engine harmonics and
a constant actuator force F, so each phase is a single rigid-body motion along its
constraint with constant forces (generalized coordinate: the sleeve travel x):

P3  the sleeve slides down the ring's chamfers (lead L_r = R_i / tan(beta), m/rad) and
    turns ring and target, stuck together by the cone, back through the index clearance
    phi_c: effective mass M3 = m_s + (J_t + J_r) / L_r^2, x'' = F / M3 from rest, over
    the travel L_r phi_c. The slip at the ring pass is the index torque's work turned
    into the target's rotation: |slip| = x'_pass / L_r = sqrt(2 F L_r phi_c / (L_r^2 M3)).
P4  the sleeve flies free: x'' = F / m_s over x_dog - x_pass; the target is decoupled,
    its slip changes only by the drag: d(slip)/dt = -T_d / J_t.
P5  at the dog chamfers (lead L_d) a plastic impact keeps the generalized momentum along
    the constraint slip = (d / L_d) x': x'_1 = (m_s x'_0 + J_t slip_0 d / L_d) / M5,
    M5 = m_s + J_t / L_d^2; then x'' = F / M5 and the chamfer's axial force (the
    "second bump") is constant, F (J_t / L_d^2) / M5, over L_d (|psi_0| - gap).
P6  dogs in mesh: the sleeve, free of the target, again x'' = F / m_s to the end stop.

The kernel integrates polynomials of degree <= 2 exactly and locates the events to
round-off; 1e-7 relative covers the bisection of events and the projection's round-off
(measured below 1e-10).
"""

from __future__ import annotations

import math

import pytest

from dctvib.synchronizer import load_synchronizer
from dctvib.timedomain.engagement import engagement, prepare

F = 150.0
REL = 1e-7


def _run(offset=None, drag=False, sync_overrides=None, **kw):
    ov = {"actuator_force": F, **(sync_overrides or {})}
    setup = prepare("single", 4, "inline4", 100.0, 100.0, harmonics=False, drag=drag,
                    hub="fixed", sync_overrides=ov, dog_offset=offset, **kw)
    r = engagement(setup=setup, compare=False, sample_interval=None)
    return r.summary, setup


def _geometry(setup):
    sync = setup.synchronizer
    v = sync.values
    Jt = setup.info["target_inertia_kg_m2"]
    return v, Jt, sync.ring_chamfer_lead, sync.dog_chamfer_lead, sync.ring_pass_travel


def test_p3_unblocking_turns_ring_and_target_back_through_the_clearance():
    s, setup = _run()
    v, Jt, Lr, _, xpass = _geometry(setup)
    M3 = v["sleeve_mass"] + (Jt + v["ring_inertia"]) / Lr**2
    travel = Lr * v["ring_index_clearance"]
    assert xpass - v["sleeve_ring_contact_travel"] == pytest.approx(travel, rel=1e-12)
    a = F / M3
    t3 = math.sqrt(2 * travel / a)
    # the sleeve leaves the ring's stop at the sync end (cone stuck) from rest
    assert s["ring_pass_time_s"] - s["sync_end_s"] == pytest.approx(t3, rel=REL)
    # the energy balance of the phase: F L_r phi_c = (M3 / 2) x'^2 (no drag, no losses)
    slip = a * t3 / Lr
    assert 0.5 * M3 * (Lr * slip) ** 2 == pytest.approx(F * travel, rel=1e-12)
    # the ring was indexed to the side of the initial (positive) slip: turning it back
    # turns the target backwards, the slip at the pass is negative
    assert s["slip_at_ring_pass_rad_s"] == pytest.approx(-slip, rel=REL)
    assert not s["premature_unblock"]


def test_p3_slip_at_the_pass_scales_with_the_square_root_of_the_force():
    s1, _ = _run()
    s4, _ = _run(sync_overrides={"actuator_force": 4 * F})
    assert s4["slip_at_ring_pass_rad_s"] == pytest.approx(
        2 * s1["slip_at_ring_pass_rad_s"], rel=REL)


def test_p4_free_fly_sleeve_under_constant_force_slip_from_drag_only():
    drag = 0.2
    s, setup = _run(drag=True, sync_overrides={"drag_constant": drag, "drag_viscous": 0.0,
                                               "drag_quadratic": 0.0})
    v, Jt, _, _, xpass = _geometry(setup)
    a = F / v["sleeve_mass"]
    t4 = s["dog_contact_time_s"] - s["ring_pass_time_s"]
    v_dog = s["dog_contact_sleeve_speed_m_s"]
    v_pass = v_dog - a * t4
    assert v_pass > 0
    assert v_dog**2 - v_pass**2 == pytest.approx(
        2 * a * (v["sleeve_dog_contact_travel"] - xpass), rel=1e-6)
    # the target turns free; the drag (target faster than the housing: T_d = +drag)
    # slows it, the hub turns on
    assert s["dog_contact_slip_rad_s"] - s["slip_at_ring_pass_rad_s"] == pytest.approx(
        -drag * t4 / Jt, rel=1e-6)


def test_p4_without_drag_the_slip_is_carried_unchanged_to_the_dogs():
    s, _ = _run()
    assert s["dog_contact_slip_rad_s"] == pytest.approx(s["slip_at_ring_pass_rad_s"],
                                                        rel=1e-12)


@pytest.mark.parametrize("offset_of_half_pitch", [0.5, 0.9])
def test_p5_indexing_impact_and_constant_second_bump(offset_of_half_pitch):
    sync = load_synchronizer()
    psi0 = offset_of_half_pitch * sync.dog_pitch / 2
    s, setup = _run(offset=psi0)
    v, Jt, _, Ld, _ = _geometry(setup)
    ms = v["sleeve_mass"]
    d = -1.0  # psi0 > 0: the gear is turned backwards onto the gap
    v0, slip0 = s["dog_contact_sleeve_speed_m_s"], s["dog_contact_slip_rad_s"]
    M5 = ms + Jt / Ld**2
    v1 = (ms * v0 + Jt * slip0 * d / Ld) / M5
    assert s["dog_impact_impulse_n_s"] == pytest.approx(ms * (v0 - v1), rel=REL)
    # the second bump: the chamfer's axial force, constant through the phase
    bump = F * (Jt / Ld**2) / M5
    assert s["second_bump_force_n"] == pytest.approx(bump, rel=REL)
    assert bump < F  # a force-controlled actuator: it cannot exceed F here
    # duration: v1 t + a t^2 / 2 = L_d (|psi0| - gap)
    a = F / M5
    travel = Ld * (abs(psi0) - v["dog_free_gap"])
    t5 = (-v1 + math.sqrt(v1**2 + 2 * a * travel)) / a
    assert s["engaged_time_s"] - s["dog_contact_time_s"] == pytest.approx(t5, rel=1e-6)


def test_p5_aligned_teeth_skip_indexing_and_p6_flies_to_the_end_stop():
    s, setup = _run(offset=0.0)
    v, *_ = _geometry(setup)
    assert s["dog_aligned"]
    assert s["second_bump_force_n"] == 0.0
    a = F / v["sleeve_mass"]
    v_dog = s["dog_contact_sleeve_speed_m_s"]
    t6 = (-v_dog + math.sqrt(v_dog**2 + 2 * a * (v["sleeve_engaged_travel"]
                                                  - v["sleeve_dog_contact_travel"]))) / a
    assert s["complete_time_s"] - s["dog_contact_time_s"] == pytest.approx(t6, rel=1e-6)


def test_p6_after_indexing_the_sleeve_carries_the_target_to_the_end_stop():
    """Engaged (P6): sleeve and target locked to the hub; the sleeve alone accelerates,
    from the indexing's end speed v_e: x_end - x_e = v_e t + F t^2 / (2 m_s)."""
    sync = load_synchronizer()
    psi0 = 0.5 * sync.dog_pitch / 2
    s, setup = _run(offset=psi0)
    v, Jt, _, Ld, _ = _geometry(setup)
    ms = v["sleeve_mass"]
    M5 = ms + Jt / Ld**2
    v1 = (ms * s["dog_contact_sleeve_speed_m_s"]
          + Jt * s["dog_contact_slip_rad_s"] * (-1.0) / Ld) / M5
    t5 = s["engaged_time_s"] - s["dog_contact_time_s"]
    x_e = v["sleeve_dog_contact_travel"] + Ld * (psi0 - v["dog_free_gap"])
    # at the engagement the target is locked to the hub (plastic): the sleeve keeps only
    # its own momentum share of the chamfer motion
    ve = v1 + F / M5 * t5
    t6 = s["complete_time_s"] - s["engaged_time_s"]
    a = F / ms
    lo = v["sleeve_engaged_travel"] - x_e
    # the projection onto "dogs engaged" leaves the sleeve's own speed unchanged
    assert ve * t6 + 0.5 * a * t6**2 == pytest.approx(lo, rel=1e-6)


def test_p5_sleeve_on_the_dog_tips_while_the_gear_turns_against_it():
    """With the offset on the other side (d = +1) the dogs' slip turns the chamfer
    against the sleeve faster than the sleeve comes on: the chamfer constraint would throw
    the sleeve back (x'_1 < 0). The sleeve's teeth stay on the dog tips instead (x' = 0,
    the frictionless tips take no torque, the slip is kept), the gear turns under them by
    half a pitch - |psi_0| at the constant slip (no drag, hub fixed) and the sleeve meets
    the next tooth's chamfer at the far edge, -pitch/2 + 0, with the gear now turning
    into the gap: x'_1 = J_t slip d / (L_d M5) from rest, over L_d (pitch/2 - gap)."""
    sync = load_synchronizer()
    psi0 = -0.5 * sync.dog_pitch / 2
    s, setup = _run(offset=psi0)
    v, Jt, _, Ld, _ = _geometry(setup)
    ms = v["sleeve_mass"]
    M5 = ms + Jt / Ld**2
    v0, slip = s["dog_contact_sleeve_speed_m_s"], s["dog_contact_slip_rad_s"]
    assert (ms * v0 + Jt * slip * (+1.0) / Ld) / M5 < 0  # would be thrown back
    assert s["dog_contact_lost"]
    assert s["dog_impact_impulse_n_s"] == pytest.approx(ms * v0, rel=1e-12)
    r = engagement(setup=setup, compare=False, sample_interval=None)
    times = {e["phase"]: e["time_s"] for e in r.events}
    half = sync.dog_pitch / 2
    t_tips = (half - abs(psi0)) / abs(slip)
    assert times["butting"] == pytest.approx(s["dog_contact_time_s"], rel=1e-12)
    assert times["indexing"] - times["butting"] == pytest.approx(t_tips, rel=1e-7)
    # the next chamfer: from rest, gear turning into the gap (offset +half, d = -1)
    v1 = Jt * slip * (-1.0) / Ld / M5
    assert v1 > 0
    bump = F * (Jt / Ld**2) / M5
    assert s["second_bump_force_n"] == pytest.approx(bump, rel=REL)
    a = F / M5
    travel = Ld * (half - v["dog_free_gap"])
    t5 = (-v1 + math.sqrt(v1**2 + 2 * a * travel)) / a
    assert s["engaged_time_s"] - times["indexing"] == pytest.approx(t5, rel=1e-6)


def test_p5_on_the_dog_tips_energy_balance_with_the_powertrain():
    """The same with the powertrain coupled and the engine's harmonics (the start that
    ended in a Zeno sequence of bounces before the tips were modelled): it engages and
    its energy balances to the round-off of the event location (1e-8 J of works of
    about 10 J, as every engagement)."""
    r = engagement("single", 4, "inline4", 100.0, 100.0, compare=False,
                   sample_interval=None, crank_angle=2.5549638088547897,
                   dog_offset=-0.025221403831810957)
    s = r.summary
    phases = [e["phase"] for e in r.events]
    assert s["dog_contact_lost"] and "butting" in phases
    assert phases.index("butting") < phases.index("indexing") < phases.index("complete")
    assert abs(s["energy_residual_j"]) < 1e-6


def test_time_series_names_the_step_of_every_sample_including_the_dog_tips():
    """to_dataframe's ``step`` column: every sample in a named step of the paper; the
    samples on the dog tips (phase code 9, butting) belong to step 5, hub indexing, and the
    column's step follows the phase code everywhere (STEP_OF_PHASE)."""
    from dctvib.timedomain.engagement.phases import STEP_NAMES, STEP_OF_PHASE, Phase

    sync = load_synchronizer()
    setup = prepare("single", 4, "inline4", 100.0, 100.0, harmonics=False, drag=False,
                    hub="fixed", sync_overrides={"actuator_force": F},
                    dog_offset=-0.5 * sync.dog_pitch / 2)
    df = engagement(setup=setup, compare=False, sample_interval=1e-5).to_dataframe()
    tips = df["phase"] == int(Phase.BUTTING)
    assert tips.sum() > 10  # the tips are held for about 3.5 ms
    assert set(df.loc[tips, "step"]) == {"hub_indexing"}
    expected = [STEP_NAMES[STEP_OF_PHASE[Phase(int(p))]] for p in df["phase"]]
    assert list(df["step"]) == expected
