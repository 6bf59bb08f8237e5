"""The synchronizer engagement on any driveline: its hub, engine input, damper, gear ratio
and target from the driveline's roles (:class:`dctvib.model.Roles`), not the paper's node
names.

Drivelines are built in Python (``tests/custom_drivelines.py``): the paper's single
lay-shaft model with every name changed, two lay-shafts with a synchronizer each, and a
synchronizer on the input shaft.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from custom_drivelines import (
    DAMPER_STIFFNESS_FACTOR,
    INPUT_SHAFT_RATIO,
    TWO_SYNC_ROLES,
    input_shaft_synchronizer,
    renamed_single,
    stiff_damper_single,
    two_synchronizers,
)
from dctvib import powertrain
from dctvib.errors import InputError, ModelError
from dctvib.linear.steady_state import steady_state
from dctvib.model import Roles, SynchronizerRole
from dctvib.presets.dampers import damper, damper_stiffness
from dctvib.timedomain.engagement import engagement, engagement_map, monte_carlo, prepare
from dctvib.timedomain.law_kernel import pack_law

SPEED, TORQUE = 100.0, 100.0  # rad/s, N m
ENGAGED = ("sync_time_s", "friction_work_j", "dog_contact_slip_rad_s", "initial_slip_rad_s",
           "sync_friction_work_j", "complete_time_s", "engine_work_j")


def _run(**kw):
    return engagement(engine="inline4", speed=SPEED, torque=TORQUE, compare=False,
                      sample_interval=None, **kw).summary


@pytest.mark.parametrize("vehicle, damper", [("free", "linear"), ("grounded", "linear"),
                                             ("grounded", "alt4")])
def test_renamed_paper_driveline_engages_as_the_preset(vehicle, damper):
    """Same network, other names: the same arithmetic on the same numbers. 1e-12 allows
    a last-bit difference only (none is expected)."""
    grounded = vehicle == "grounded"
    ref = _run(model="single", vehicle=vehicle, damper=damper)
    got = _run(powertrain=renamed_single(grounded=grounded), damper=damper)
    for k in ENGAGED:
        assert got[k] == pytest.approx(ref[k], rel=1e-12, abs=0.0), k
    setup = prepare(powertrain=renamed_single(grounded=grounded))
    assert setup.dofs[setup.i4] == "hub_S5"
    assert setup.info["synchronizer_role"] == "S5" and setup.info["hub_node"] == "hub_S5"


def test_preset_passed_as_powertrain_equals_the_model_arguments():
    """``powertrain=`` with the paper's preset gives the engagement of ``model``/``gear``
    exactly (bit for bit: the same rebuilt networks), the Monte Carlo and the map too."""
    pt = powertrain("dual", gear=3, vehicle="grounded")
    a = prepare("dual", 3, vehicle="grounded")
    b = prepare(powertrain=pt)
    for k in ("y0", "pr", "Minv", "K", "C", "ge", "X"):
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k), err_msg=k)
    c = prepare("dual", 3, vehicle="grounded", overrides={"K3": 5e4, "gear4": 0.9})
    d = prepare(powertrain=pt, overrides={"K3": 5e4, "gear4": 0.9})
    for k in ("y0", "pr", "Minv", "K", "X"):
        np.testing.assert_array_equal(getattr(c, k), getattr(d, k), err_msg=k)
    assert not np.array_equal(c.K, a.K) and c.info["target_speed_ratio"] != \
        a.info["target_speed_ratio"]
    m1 = monte_carlo(a, 6, 3, compare=False).statistics
    m2 = monte_carlo(samples=6, seed=3, compare=False, powertrain=pt).statistics
    assert m1["sync_time_s"] == m2["sync_time_s"]
    cells = engagement_map({"speed": [SPEED]}, samples=4, seed=1, powertrain=pt).table
    ref = engagement_map({"speed": [SPEED]}, samples=4, seed=1, model="dual", gear=3,
                         vehicle="grounded").table
    assert cells["sync_time_mean_s"].iloc[0] == ref["sync_time_mean_s"].iloc[0]


def _two_sync_ratios(pt, name, gear_ratio):
    """Closed form of the hub's rigid-mode speed ratio to the engine with the lay-shaft
    gear ``gear_ratio`` engaged (tests/custom_drivelines.py): S1 on the first lay-shaft
    1 / i, S2 behind the final drive and its own pinion i2b / (i i2), rad/rad."""
    v = pt.parameters.values
    return 1 / gear_ratio if name == "S1" else v["i2b"] / (gear_ratio * v["i2"])


@pytest.mark.parametrize("name", ["S1", "S2"])
def test_two_synchronizers_on_two_layshafts_each_engage_its_own_target(name):
    """Mean torque only, vehicle free: the powertrain starts in its rigid-body mode, the
    hub at r_h Omega, the target at r_t w_in (w_in = Omega, dragged), r_h and r_t the
    hub's speed ratio with i1 and with the role's target gear (closed forms of
    :func:`_two_sync_ratios`): initial slip = (r_t - r_h) Omega (1e-12: round-off of
    the rigid mode only). The two hubs turn at different speeds, so a ratio taken at
    the other hub fails this."""
    pt = two_synchronizers(gear=2)
    role = TWO_SYNC_ROLES.synchronizer(name)
    v = pt.parameters.values
    r_h = _two_sync_ratios(pt, name, v["i1"])
    r_t = _two_sync_ratios(pt, name, v[f"gear{role.target_gear}"])
    assert abs(_two_sync_ratios(pt, "S1", v["i1"]) - _two_sync_ratios(pt, "S2", v["i1"])) \
        > 0.1 * r_h
    setup = prepare(powertrain=pt, synchronizer_role=name, harmonics=False, engine="inline4",
                    speed=SPEED, torque=TORQUE)
    assert setup.dofs[setup.i4] == role.hub and setup.info["hub_node"] == role.hub
    assert setup.info["target_gear"] == role.target_gear
    assert setup.info["hub_speed_ratio"] == pytest.approx(r_h, rel=1e-12)
    assert setup.info["target_speed_ratio"] == pytest.approx(r_t, rel=1e-12)
    assert setup.info["hub_mean_speed_rad_s"] == pytest.approx(r_h * SPEED, rel=1e-12)
    assert setup.info["target_initial_speed_rad_s"] == pytest.approx(r_t * SPEED, rel=1e-12)
    s = engagement(setup=setup, compare=False, sample_interval=None).summary
    assert s["initial_slip_rad_s"] == pytest.approx((r_t - r_h) * SPEED, rel=1e-12)
    assert s["complete_time_s"] > s["sync_time_s"] > 0
    scale = abs(s["engine_work_j"]) + abs(s["actuator_work_j"])
    assert abs(s["energy_residual_j"]) <= 1e-6 * scale


def test_two_synchronizers_start_from_their_own_hubs_oscillating_speed():
    """With the engine's harmonics, grounded: each engagement starts from its own hub's
    speed in the periodic steady state (cross-checked against steady_state's time
    history at t = 0, 1e-9 relative: two linear solves of the same system), and the two
    hubs' speeds differ by far more than that."""
    pt = two_synchronizers(gear=2, grounded=True)
    hist = steady_state(pt.system, "inline4", SPEED, TORQUE).time_history(
        revolutions=1.0, points=3)
    v0 = np.asarray(hist.velocity_rad_s)[0]
    starts = {}
    for role in TWO_SYNC_ROLES.synchronizers:
        setup = prepare(powertrain=pt, synchronizer_role=role.name, engine="inline4",
                        speed=SPEED, torque=TORQUE)
        N = setup.n + 3
        j = pt.system.dofs.index(role.hub)
        starts[role.name] = setup.y0[N + setup.i4]
        assert setup.y0[N + setup.i4] == pytest.approx(v0[j], rel=1e-9)
        w_hub = setup.info["frame_speed_rad_s"] + v0[j]
        w_t = setup.info["target_speed_ratio"] * SPEED
        s = engagement(setup=setup, compare=False, sample_interval=None).summary
        assert s["initial_slip_rad_s"] == pytest.approx(w_t - w_hub, rel=1e-9)
    assert abs(starts["S1"] - starts["S2"]) > 1e-3 * abs(starts["S1"])


@pytest.mark.parametrize("harmonics", [False, True])
def test_synchronizer_on_the_input_shaft(harmonics):
    """The hub on the input shaft turns with the engine in the rigid-body mode (ratio 1,
    closed form); the target ratio is the role's (no gear-ratio role); the engagement
    completes and its energy balances as on the paper's models
    (tests/test_engagement_physics.py: 1e-6 of the work put in)."""
    pt = input_shaft_synchronizer()
    setup = prepare(powertrain=pt, harmonics=harmonics, engine="inline4", speed=SPEED,
                    torque=TORQUE)
    assert setup.dofs[setup.i4] == "hub_in"
    assert setup.info["hub_speed_ratio"] == pytest.approx(1.0, rel=1e-12)
    assert setup.info["target_speed_ratio"] == INPUT_SHAFT_RATIO
    assert setup.info["target_gear"] is None
    sv = setup.synchronizer.values
    assert setup.info["target_inertia_kg_m2"] == pytest.approx(
        sv["target_gear_inertia"] + sv["target_open_input_inertia"] / INPUT_SHAFT_RATIO**2,
        rel=1e-15)
    s = engagement(setup=setup, compare=False, sample_interval=None).summary
    if not harmonics:
        assert s["initial_slip_rad_s"] == pytest.approx((INPUT_SHAFT_RATIO - 1) * SPEED,
                                                        rel=1e-12)
    assert s["complete_time_s"] > s["sync_time_s"] > 0
    assert s["friction_work_j"] > 0 and s["drag_work_j"] > 0
    scale = abs(s["engine_work_j"]) + abs(s["actuator_work_j"])
    assert abs(s["energy_residual_j"]) <= 1e-6 * scale


def test_the_roles_mechanism_is_used_unless_a_synchronizer_is_given():
    pt = renamed_single(grounded=True)
    other = replace(pt, full_roles=replace(pt.full_roles, synchronizers=(SynchronizerRole(
        "S5", hub="hub_S5", mechanism="typical-dct-synchronizer"),)))
    assert prepare(powertrain=other).synchronizer.name == "typical-dct-synchronizer"
    assert prepare(powertrain=other, synchronizer="walker2014-dct-synchronizer"
                   ).synchronizer.name == "walker2014-dct-synchronizer"
    assert prepare(powertrain=pt).synchronizer.name == "walker2014-dct-synchronizer"


def _with_roles(pt, **changes):
    return replace(pt, full_roles=replace(pt.full_roles, **changes))


@pytest.mark.parametrize("changes, field, value", [
    (dict(synchronizers=(SynchronizerRole("S5", hub="nowhere"),)), "synchronizers.S5.hub",
     "nowhere"),
    (dict(synchronizers=(SynchronizerRole("S5", hub="input_gear"),)),
     "synchronizers.S5.hub", "input_gear"),  # a node, but eliminated by the rigid mesh
    (dict(engine_input="T_engine"), "roles.engine_input", "T_engine"),
    (dict(damper="K9"), "roles.damper", "K9"),
    (dict(synchronizers=()), "synchronizer_role", None),
])
def test_a_role_pointing_nowhere_is_one_line_naming_it(changes, field, value):
    pt = _with_roles(renamed_single(grounded=True), **changes)
    with pytest.raises(ModelError) as exc:
        prepare(powertrain=pt)
    assert exc.value.field == field and exc.value.value == value
    assert "\n" not in str(exc.value)


def test_unknown_synchronizer_role_and_a_target_without_a_gear_ratio():
    with pytest.raises(ModelError, match="known: S1, S2") as exc:
        prepare(powertrain=two_synchronizers(), synchronizer_role="S9")
    assert exc.value.field == "synchronizer_role" and exc.value.value == "S9"
    pt = _with_roles(renamed_single(grounded=True), gear_ratio=None)
    with pytest.raises(ModelError, match="target_speed_ratio") as exc:
        prepare(powertrain=pt)
    assert exc.value.field == "roles.gear_ratio"
    with pytest.raises(InputError) as exc:
        prepare(powertrain=renamed_single(grounded=True), vehicle="free")
    assert exc.value.field == "vehicle"
    with pytest.raises(InputError) as exc:
        prepare(powertrain=renamed_single(), target_gear=4)
    assert exc.value.field == "target_gear"


def test_target_speed_ratio_must_be_a_finite_non_zero_ratio():
    pt = input_shaft_synchronizer()
    for bad in (0.0, math.inf):
        p = _with_roles(pt, synchronizers=(SynchronizerRole("S_in", hub="hub_in",
                                                            target_speed_ratio=bad),))
        with pytest.raises(InputError) as exc:
            prepare(powertrain=p)
        assert exc.value.field == "synchronizers.S_in.target_speed_ratio"


def test_roles_of_other_names_reach_the_paper_roles_check():
    """The renamed driveline's roles pass Roles.check; the paper's names do not exist
    there (the helper really renamed them)."""
    pt = renamed_single()
    pt.roles.check(pt.network)
    paper = Roles(engine="engine")
    with pytest.raises(ModelError):
        paper.check(pt.network)


def test_a_driveline_without_gear_table_needs_the_target_speed_ratio():
    """No gear1, gear2, ... parameters: a target gear cannot be engaged (one line naming
    it); with the role's target_speed_ratio the engagement needs none."""
    pt = renamed_single(grounded=True)
    values = {k: v for k, v in pt.parameters.values.items() if not k.startswith("gear")}
    bare = replace(pt, parameters=replace(pt.parameters, values=values))
    with pytest.raises(ModelError, match="gear table") as exc:
        prepare(powertrain=bare)
    assert exc.value.field == "target_gear"
    ratio = _with_roles(bare, synchronizers=(SynchronizerRole(
        "S5", hub="hub_S5", target_speed_ratio=0.9),))
    setup = prepare(powertrain=ratio)
    assert setup.info["target_speed_ratio"] == 0.9 and setup.info["target_gear"] is None


def test_a_powertrain_is_a_fixed_value_of_a_map_and_must_be_one():
    from dctvib.errors import InputError
    from dctvib.timedomain.engagement import engagement_map, prepare

    with pytest.raises(InputError) as exc:
        engagement_map({"powertrain": [1]}, 2)
    assert exc.value.field == "grid"
    with pytest.raises(InputError) as exc:
        engagement_map({"gear": [2, 3]}, 2, powertrain=powertrain("single"))
    assert (exc.value.field, exc.value.value) == ("grid", "gear")
    with pytest.raises(InputError) as exc:
        prepare(powertrain=1)
    assert exc.value.field == "powertrain"


@pytest.mark.parametrize("keep_k1", [True, False])
def test_the_damper_is_built_on_its_couplings_stiffness(keep_k1):
    """The nonlinear damper's K (k1a of Eq. 20) is the damper coupling's stiffness, not
    the set's ``K1``: on a driveline whose damper coupling is 1.5 K1 (its own parameter;
    K1 kept unused, or absent) alt1's law is Eq. 20 on 1.5 K1 (packed law exact), and the
    engagement equals the renamed paper driveline's with K1 set to 1.5 K1 (the same
    network and numbers, 1e-12) and differs from it with K1 (by far more)."""
    pt = stiff_damper_single(grounded=True, keep_k1=keep_k1)
    k1 = powertrain("single", gear=4).parameters["K1"]
    k = DAMPER_STIFFNESS_FACTOR * k1
    assert ("K1" in pt.parameters.values) == keep_k1
    assert damper_stiffness(pt) == k
    setup = prepare(powertrain=pt, damper="alt1", engine="inline4", speed=SPEED,
                    torque=TORQUE)
    np.testing.assert_array_equal(setup.lw, pack_law(damper("alt1", k).law))
    assert not np.array_equal(setup.lw, pack_law(damper("alt1", k1).law))
    got = engagement(setup=setup, compare=False, sample_interval=None).summary
    same = _run(powertrain=renamed_single(grounded=True), damper="alt1",
                overrides={"K1": k})
    with_k1 = _run(powertrain=renamed_single(grounded=True), damper="alt1")
    for key in ENGAGED:
        assert got[key] == pytest.approx(same[key], rel=1e-12, abs=0.0), key
    assert got["initial_slip_rad_s"] != pytest.approx(with_k1["initial_slip_rad_s"],
                                                      rel=1e-6)
