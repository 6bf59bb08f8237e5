"""Roles of a driveline: the paper's presets name real elements; a role pointing at
nothing is refused naming the role."""

from dataclasses import replace

import pytest

from dctvib.errors import ModelError
from dctvib.model import Roles, SynchronizerRole, TorsionalNetwork
from dctvib.presets import PAPER_ROLES, powertrain


@pytest.mark.parametrize("model", ["single", "dual"])
@pytest.mark.parametrize("grounded", [False, True])
def test_paper_roles_point_at_elements_of_the_network(model, grounded):
    pt = powertrain(model, vehicle="grounded" if grounded else "free")
    roles = pt.roles
    roles.check(pt.network)
    assert roles.engine == "engine" and roles.damper == "K1" and roles.gear_ratio == "i1"
    assert (roles.vehicle is None) == grounded
    assert roles.synchronizer().hub == "synchronizer"
    assert pt.system.dof_index(roles.synchronizer().hub) == 3


def _net():
    return (TorsionalNetwork().add_inertia("e", 0.1).add_inertia("h", 0.01)
            .couple("k", "e", "h", 1e3).add_input("T", "e"))


@pytest.mark.parametrize("change, field", [
    ({"engine": "nowhere"}, "roles.engine"),
    ({"engine_input": "x"}, "roles.engine_input"),
    ({"vehicle": "v"}, "roles.vehicle"),
    ({"road_load_input": "r"}, "roles.road_load_input"),
    ({"damper": "K9"}, "roles.damper"),
    ({"synchronizers": (SynchronizerRole("S1", hub="q"),)}, "synchronizers.S1.hub"),
    ({"synchronizers": (SynchronizerRole("S1", hub="h"), SynchronizerRole("S1", hub="e"))},
     "roles.synchronizers"),
])
def test_a_role_pointing_at_nothing_is_refused_naming_it(change, field):
    roles = replace(Roles(engine="e", engine_input="T"), **change)
    with pytest.raises(ModelError) as exc:
        roles.check(_net())
    assert exc.value.field == field


def test_synchronizer_lookup():
    r = replace(PAPER_ROLES["single"], synchronizers=(SynchronizerRole("A", "x"),
                                                      SynchronizerRole("B", "y")))
    assert r.synchronizer().name == "A" and r.synchronizer("B").hub == "y"
    with pytest.raises(ModelError, match="known: A, B"):
        r.synchronizer("C")
    with pytest.raises(ModelError):
        Roles(engine="e").synchronizer()
