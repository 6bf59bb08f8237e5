"""Drivelines built in Python for the tests of the analyses on roles.

main's :class:`dctvib.presets.Powertrain` builds only the paper's two networks; until the
driveline files land, :class:`CustomPowertrain` is the smallest object the analyses take
as a ``powertrain``: ``parameters``, ``grounded``, ``network``, ``system`` (its meta
naming the synchronizer hubs, :data:`dctvib.linear.hubs.HUBS_META`) and ``roles``, a
frozen dataclass (the engagement rebuilds it with ``dataclasses.replace`` to free the
vehicle or engage another gear).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from functools import cached_property

from dctvib import powertrain
from dctvib.linear.hubs import HUBS_META
from dctvib.model import (
    Coupling,
    GearMesh,
    Inertia,
    Roles,
    SynchronizerRole,
    TorqueInput,
    TorsionalNetwork,
    assemble,
)
from dctvib.parameters import Parameters
from dctvib.presets.single_layshaft import single_layshaft_network


@dataclass(frozen=True)
class CustomPowertrain:
    """A powertrain of any network: ``build(values) -> TorsionalNetwork`` and its roles
    (``full_roles``: with the vehicle; ``roles`` drops it when grounded)."""

    build: Callable[[Mapping], TorsionalNetwork]
    parameters: Parameters
    full_roles: Roles
    grounded: bool = False
    name: str = "custom"

    @cached_property
    def network(self) -> TorsionalNetwork:
        net = self.build(self.parameters.values)
        return net.grounded(self.full_roles.vehicle) if self.grounded else net

    @property
    def roles(self) -> Roles:
        return self.full_roles.without_vehicle() if self.grounded else self.full_roles

    @cached_property
    def system(self):
        return assemble(self.network, coords=self.parameters.varying(),
                        meta={"model": self.name, "gear": self.parameters.gear,
                              "grounded": self.grounded,
                              HUBS_META: [s.hub for s in self.roles.synchronizers]})


def renamed(net: TorsionalNetwork, names: Mapping[str, str],
            inputs: Mapping[str, str]) -> TorsionalNetwork:
    """``net`` with its nodes, couplings and meshes renamed by ``names`` and its inputs
    by ``inputs`` (old -> new; names not in them kept), the element order kept (so the
    same matrices)."""
    def r(x, table=names):
        return None if x is None else table.get(x, x)

    return TorsionalNetwork.from_elements(
        [Inertia(r(i.name), i.inertia, i.label) for i in net.inertias],
        [Coupling(r(c.name), r(c.a), r(c.b), c.stiffness, c.damping, c.law)
         for c in net.couplings],
        [GearMesh(r(g.name), r(g.node), r(g.reference), g.ratio, g.stiffness, g.damping,
                  g.law) for g in net.gears],
        [TorqueInput(r(i.name, inputs), r(i.node)) for i in net.inputs],
        name=net.name + " renamed")


#: The paper's single lay-shaft nodes and damper, and its inputs, under other names.
RENAMES = {"engine": "crank", "clutch": "clutch_drum", "synchronizer": "hub_S5",
           "vehicle": "car", "final_drive": "diff", "K1": "damper_spring"}
INPUT_RENAMES = {"engine": "T_crank", "road_load": "T_road"}
RENAMED_ROLES = Roles(engine="crank", engine_input="T_crank", vehicle="car",
                      road_load_input="T_road", damper="damper_spring", gear_ratio="i1",
                      synchronizers=(SynchronizerRole("S5", hub="hub_S5"),))


def renamed_single(gear: int = 4, grounded: bool = False) -> CustomPowertrain:
    """The paper's single lay-shaft powertrain (default set) with :data:`RENAMES`."""
    p = powertrain("single", gear=gear).parameters
    return CustomPowertrain(lambda v: renamed(single_layshaft_network(v), RENAMES,
                                                    INPUT_RENAMES), p,
                            RENAMED_ROLES, grounded, "single renamed")


#: The damper coupling's stiffness of :func:`stiff_damper_single`, times the set's K1.
DAMPER_STIFFNESS_FACTOR = 1.5


def stiff_damper_single(grounded: bool = False, keep_k1: bool = True) -> CustomPowertrain:
    """:func:`renamed_single` in fourth gear whose damper coupling (``damper_spring``) is
    :data:`DAMPER_STIFFNESS_FACTOR` times the set's K1, read from a parameter of its own,
    ``K_damper`` (assumed); the set's ``K1`` kept unused (``keep_k1``) or left out."""
    p = powertrain("single", gear=4).parameters
    k1 = p.values["K1"]
    values = dict(p.values, K_damper=DAMPER_STIFFNESS_FACTOR * k1)
    if not keep_k1:
        del values["K1"]

    def build(v):
        net = single_layshaft_network(dict(v, K1=k1))
        return renamed(net, RENAMES, INPUT_RENAMES).with_coupling(
            "damper_spring", stiffness=v["K_damper"])

    return CustomPowertrain(build, replace(p, model="custom", values=values),
                            RENAMED_ROLES, grounded, "single, stiffer damper")


def paper_values(gear: int = 4, **extra) -> Parameters:
    """The default set's single lay-shaft values (vehicle and gear table included) with
    ``extra`` symbols added (SI units)."""
    p = powertrain("single", gear=gear).parameters
    return replace(p, model="custom", values=dict(p.values, **extra),
                   provenance=dict(p.provenance, **{k: "assumed" for k in extra}))


def _layshaft_driveline(name: str, p: Mapping, inertias: Mapping, shafts: Mapping
                        ) -> TorsionalNetwork:
    """The paper's engine, gear pairs, final drive and vehicle around ``inertias`` (node
    -> kg m^2) and ``shafts`` (name -> (a, b, N m/rad)) of one's own::

        engine -K1,C1- clutch ... input_gear = i1 * gear ... pinion = i2 * final_drive
        final_drive -K5,C5- vehicle
    """
    net = (TorsionalNetwork(name=name)
           .add_inertia("engine", p["J1"]).add_inertia("clutch", p["J2"]))
    for node, J in inertias.items():
        net = net.add_inertia(node, J)
    net = (net.add_inertia("pinion", p["J5A"]).add_inertia("final_drive", p["J5B"])
           .add_inertia("vehicle", p["J6"])
           .gear("i1", "input_gear", "gear", p["i1"])
           .gear("i2", "pinion", "final_drive", p["i2"])
           .couple("K1", "engine", "clutch", p["K1"], p["C1"]))
    for shaft, (a, b, k) in shafts.items():
        net = net.couple(shaft, a, b, k)
    return (net.couple("K5", "final_drive", "vehicle", p["K5"], p["C5"])
            .add_input("engine", "engine").add_input("road_load", "vehicle"))


def two_synchronizer_network(p: Mapping) -> TorsionalNetwork:
    """Two lay-shafts, a synchronizer hub on each, both driving the final drive (each
    through its own output pinion, as in a dual-clutch transmission)::

        clutch -K2- input_gear = i1 * gear -K3- hub_S1 -K4- pinion = i2 * final_drive
        pinion_b = i2b * final_drive, pinion_b -K4b- hub_S2

    In the rigid-body mode the first hub turns at Omega / i1, the second at
    i2b / (i1 i2) Omega: two different speeds (i2b != i2).
    """
    net = _layshaft_driveline(
        "two synchronizers on two lay-shafts", p,
        {"input_gear": p["J3A"], "gear": p["J3B"], "hub_S1": p["J4"]},
        {"K2": ("clutch", "input_gear", p["K2"]), "K3": ("gear", "hub_S1", p["K3"]),
         "K4": ("hub_S1", "pinion", p["K4"])})
    return (net.add_inertia("pinion_b", p["J5A"]).add_inertia("hub_S2", p["J4b"])
            .gear("i2b", "pinion_b", "final_drive", p["i2b"])
            .couple("K4b", "pinion_b", "hub_S2", p["K4b"]))


TWO_SYNC_ROLES = Roles(engine="engine", engine_input="engine", vehicle="vehicle",
                       road_load_input="road_load", damper="K1", gear_ratio="i1",
                       synchronizers=(SynchronizerRole("S1", hub="hub_S1", target_gear=1),
                                      SynchronizerRole("S2", hub="hub_S2", target_gear=3)))


def two_synchronizers(gear: int = 2, grounded: bool = False) -> CustomPowertrain:
    """:func:`two_synchronizer_network` on the default set's values in ``gear``; the
    second hub 0.8 times the paper's J4, its shaft 2 K4 and its output pinion's ratio
    i2b = 0.75 i2 (assumed)."""
    base = paper_values(gear)
    v = base.values
    p = replace(base, values=dict(v, J4b=0.8 * v["J4"], K4b=2 * v["K4"], i2b=0.75 * v["i2"]))
    return CustomPowertrain(two_synchronizer_network, p, TWO_SYNC_ROLES, grounded,
                            "two synchronizers")


def input_shaft_network(p: Mapping) -> TorsionalNetwork:
    """A synchronizer hub on the input shaft, between the clutch and the input gear::

        clutch -K2a- hub_in -K2b- input_gear = i1 * gear -K3- layshaft -K4- pinion
    """
    return _layshaft_driveline(
        "synchronizer on the input shaft", p,
        {"hub_in": p["J4"], "input_gear": p["J3A"], "gear": p["J3B"], "layshaft": p["J4"]},
        {"K2a": ("clutch", "hub_in", 2 * p["K2"]), "K2b": ("hub_in", "input_gear", 2 * p["K2"]),
         "K3": ("gear", "layshaft", p["K3"]), "K4": ("layshaft", "pinion", p["K4"])})


#: The input-shaft synchronizer's target: an idler gear driven from the lay-shaft,
#: turning at 0.75 times the open input shaft (assumed), no gear-ratio role needed.
INPUT_SHAFT_RATIO = 0.75
INPUT_SHAFT_ROLES = Roles(engine="engine", engine_input="engine", vehicle="vehicle",
                          road_load_input="road_load", damper="K1", gear_ratio=None,
                          synchronizers=(SynchronizerRole(
                              "S_in", hub="hub_in", target_speed_ratio=INPUT_SHAFT_RATIO,
                              open_shaft="lay-shaft idler"),))


def input_shaft_synchronizer(grounded: bool = False) -> CustomPowertrain:
    """:func:`input_shaft_network` on the default set's values in fourth gear."""
    return CustomPowertrain(input_shaft_network, paper_values(4), INPUT_SHAFT_ROLES,
                            grounded, "input-shaft synchronizer")
