"""The operating point, the loads, the damper and the linear analyses on a driveline's
roles, not on the paper's names: the paper's model renamed gives the preset's numbers,
and a driveline with two synchronizers reports at both hubs.

The renamed driveline is the same network in the same order: the same arithmetic on the
same numbers, so 1e-12 relative only allows a last-bit difference (none is expected).
"""

from __future__ import annotations

import numpy as np
import pytest

from custom_drivelines import renamed_single, two_synchronizers
from dctvib import powertrain
from dctvib.errors import ModelError
from dctvib.linear.campbell import campbell
from dctvib.linear.hubs import synchronizer_hub, synchronizer_hubs
from dctvib.linear.steady_state import steady_state
from dctvib.presets.dampers import damper, damper_coupling, damper_stiffness, damper_system
from dctvib.timedomain.transient import operating_point, powertrain_loads


def test_operating_point_and_loads_on_the_roles():
    ref, pt = powertrain("single"), renamed_single()
    a = operating_point(ref, speed=100.0, torque=100.0)
    b = operating_point(pt, speed=100.0, torque=100.0)
    for k in ("wheel_speed", "speed_ratio", "wheel_torque", "incline", "road_load"):
        assert getattr(b, k) == pytest.approx(getattr(a, k), rel=1e-12), k
    loads = powertrain_loads(pt, "inline4", speed=100.0, torque=100.0, incline=b.incline)
    assert [ld.target for ld in loads] == ["T_crank", "T_road"]
    grounded = powertrain_loads(renamed_single(grounded=True), "inline4", speed=100.0,
                                torque=100.0)
    assert [ld.target for ld in grounded] == ["T_crank"]
    with pytest.raises(ModelError):
        operating_point(renamed_single(grounded=True), speed=100.0, torque=100.0)


def test_damper_on_the_damper_role():
    ref, pt = powertrain("single", vehicle="grounded"), renamed_single(grounded=True)
    assert damper_coupling(pt) == "damper_spring"
    assert damper_stiffness(pt) == ref.parameters["K1"]
    d = damper("alt1", damper_stiffness(pt))
    s_ref, s = damper_system(ref, damper("alt1", ref.parameters["K1"])), damper_system(pt, d)
    j = s.couplings.index("damper_spring")
    assert s.laws[j] is not None and s.laws[j] == s_ref.laws[s_ref.couplings.index("K1")]
    assert all(law is None for i, law in enumerate(s.laws) if i != j)
    np.testing.assert_array_equal(s.stiffness_matrix(exclude_laws=True),
                                  s_ref.stiffness_matrix(exclude_laws=True))


def test_steady_state_and_campbell_at_the_hub_of_a_renamed_driveline():
    ref, pt = powertrain("single", vehicle="grounded"), renamed_single(grounded=True)
    a = steady_state(ref.system, "inline4", 150.0, 100.0)
    b = steady_state(pt.system, "inline4", 150.0, 100.0, input="T_crank")
    assert synchronizer_hubs(b) == ("hub_S5",)
    np.testing.assert_allclose(b.synchronizer_inertia_torque_nm,
                               a.synchronizer_inertia_torque_nm, rtol=1e-12, atol=0)
    speeds = np.linspace(80.0, 400.0, 9)
    ca = campbell(ref.system, "inline4", speeds)
    cb = campbell(pt.system, "inline4", speeds, input="T_crank")
    assert ca.dof == "synchronizer" and cb.dof == "hub_S5"
    np.testing.assert_allclose(cb.angle_p2p_rad, ca.angle_p2p_rad, rtol=1e-12, atol=0)


def test_two_synchronizers_each_hub_reported():
    """Both hubs are the system's synchronizer hubs; the first is the default DOF; the
    two respond differently (on two lay-shafts, at different speeds)."""
    pt = two_synchronizers(grounded=True)
    assert synchronizer_hubs(pt.system) == ("hub_S1", "hub_S2")
    assert synchronizer_hub(pt.system) == "hub_S1"
    r = steady_state(pt.system, "inline4", 150.0, 100.0)
    p1, p2 = (r.peak_to_peak("angle", [h])[..., 0] for h in ("hub_S1", "hub_S2"))
    assert not np.allclose(p1, p2, rtol=1e-3)
    assert campbell(pt.system, "inline4", [150.0, 160.0], dof="hub_S2").dof == "hub_S2"


def test_no_hub_named_is_one_line():
    pt = renamed_single(grounded=True)
    s = pt.system
    from dataclasses import replace

    bare = replace(s, meta={k: v for k, v in s.meta.items() if k != "synchronizer_hubs"})
    assert synchronizer_hubs(bare) == ()
    with pytest.raises(ModelError) as exc:
        campbell(bare, "inline4", [150.0, 160.0], input="T_crank")
    assert exc.value.field == "dof" and "\n" not in str(exc.value)


def test_campbell_of_a_powertrain_reports_at_its_roles_hub():
    """Given the powertrain (not its system), the hub comes from its roles, whatever
    the system's meta says."""
    pt = two_synchronizers(grounded=True)
    assert synchronizer_hubs(pt) == ("hub_S1", "hub_S2")
    c = campbell(pt, "inline4", [150.0, 160.0])
    assert c.dof == "hub_S1"
    ref = campbell(pt.system, "inline4", [150.0, 160.0], dof="hub_S1")
    np.testing.assert_array_equal(c.angle_p2p_rad, ref.angle_p2p_rad)
