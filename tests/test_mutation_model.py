"""Model-layer tests added after the mutation run of 2026-12-17 (tools/mutation.sh,
CONTRIBUTING.md "Mutation testing"); expectations written out here."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.errors import ModelError
from dctvib.model import mesh_torsional_stiffness


def test_mesh_torsional_stiffness_by_hand_and_its_checks():
    """k = k_line r_b^2: 2e8 N/m * (0.03 m)^2 = 1.8e5 N m/rad, elementwise for arrays; a
    zero or negative line stiffness or base radius is refused, naming which."""
    assert mesh_torsional_stiffness(2e8, 0.03) == pytest.approx(1.8e5, rel=1e-14)
    np.testing.assert_allclose(mesh_torsional_stiffness(np.array([1e8, 4e8]), 0.02),
                               [4e4, 1.6e5], rtol=1e-14)
    for args, field, value in (((0.0, 0.03), "line_stiffness", 0.0),
                               ((2e8, -0.03), "base_radius", -0.03)):
        with pytest.raises(ModelError) as exc:
            mesh_torsional_stiffness(*args)
        assert (exc.value.field, exc.value.value) == (field, value)
        assert exc.value.message == "must be > 0"


def test_assembled_system_repr():
    from dctvib.presets import powertrain

    assert repr(powertrain("single", vehicle="grounded").system) == (
        "AssembledSystem('single lay-shaft DCT (vehicle grounded)': 5 DOFs (engine, clutch, "
        "gear, synchronizer, final_drive), 5 couplings, 0 rigid modes, inputs ['engine'])")
    assert repr(powertrain("single", overrides={"K1": [1.0, 2.0]}).system) == (
        "AssembledSystem('single lay-shaft DCT': 6 DOFs (engine, clutch, gear, synchronizer, "
        "final_drive, vehicle), 5 couplings, 1 rigid mode, inputs ['engine', 'road_load'], "
        "batch (2,))")


@pytest.mark.parametrize("method, field, what, known", [
    ("coupling_index", "coupling", "unknown coupling", "couplings"),
    ("dof_index", "dof", "unknown degree of freedom", "dofs")])
def test_unknown_name_is_named_with_the_known_ones(method, field, what, known):
    from dctvib.presets import powertrain

    s = powertrain("single", vehicle="grounded").system
    with pytest.raises(ModelError) as exc:
        getattr(s, method)("nope")
    assert (exc.value.field, exc.value.value) == (field, "nope")
    assert exc.value.message == f"{what} (known: {', '.join(getattr(s, known))})"


def test_variant_keeps_its_own_mesh_torque_rows():
    """The i1 mesh (input gear, rigid) receives the input-shaft torque K2 (theta_3A -
    theta_clutch) with theta_3A = i1 theta_gear, i1 = 1 in 4th gear: its stiffness row is
    (0, -K2, K2, 0, 0, 0) for the DOFs (engine, clutch, gear, synchronizer, final_drive,
    vehicle), for each K2 of the batch."""
    from dctvib.presets import powertrain

    s = powertrain("single", overrides={"K2": [1e4, 2e4]}).system
    for i, k2 in enumerate((1e4, 2e4)):
        v = s.variant(i)
        assert v.mesh_torque is not None and v.mesh_torque.Pk.shape == (2, 6)
        np.testing.assert_allclose(v.mesh_torque.Pk[0], [0.0, -k2, k2, 0.0, 0.0, 0.0],
                                   rtol=1e-14, atol=0)


def test_stiffness_matrix_keeps_law_springs_by_default():
    """K of Eq. 14 includes every spring unless asked to leave out those with a law: with
    the alt2 damper on K1, the default is K itself and the excluded form drops K1's
    D^T k D block (K1 between engine and clutch: k1 [[1, -1], [-1, 1]])."""
    from dctvib.presets import powertrain
    from dctvib.presets.dampers import damper, damper_system

    pt = powertrain("single", vehicle="grounded")
    s = damper_system(pt, damper("alt2", 4500.0))
    np.testing.assert_array_equal(s.stiffness_matrix(), s.K)
    diff = s.K - s.stiffness_matrix(exclude_laws=True)
    want = np.zeros_like(diff)
    want[:2, :2] = 4500.0 * np.array([[1.0, -1.0], [-1.0, 1.0]])
    np.testing.assert_allclose(diff, want, rtol=1e-12, atol=1e-9)


def test_repr_and_variant_of_a_system_without_meta_or_mesh_operator():
    """A system built by hand may have no meta (its repr says 'network') and no mesh-torque
    operator (its variants have none either)."""
    import dataclasses

    from dctvib.presets import powertrain

    s = powertrain("single", vehicle="grounded", overrides={"K2": [1e4, 2e4]}).system
    bare = dataclasses.replace(s, meta={}, mesh_torque=None)
    assert repr(bare).startswith("AssembledSystem('network': 5 DOFs")
    assert bare.variant(1).mesh_torque is None
    # the clutch node carries K1 (to the engine) and K2 (to the input gear, i1 = 1)
    assert bare.variant(1).K[1, 1] == pytest.approx(4500.0 + 2e4, rel=1e-14)


def test_unknown_input_error_names_the_input_and_the_known_ones():
    from dctvib.model import TorsionalNetwork, assemble

    net = (TorsionalNetwork(name="n").add_inertia("a", 1.0).add_inertia("b", 2.0)
           .couple("k", "a", "b", stiffness=10.0).add_input("engine", "a")
           .add_input("road", "b"))
    sys_ = assemble(net)
    assert sys_.input_index("road") == 1
    with pytest.raises(ModelError) as e:
        sys_.input_index("brake")
    assert (e.value.field, e.value.value) == ("input", "brake")
    assert e.value.message == "unknown input (known: engine, road)"
