"""Drivelines of other shapes than the paper's, for the drawing's tests (topology only:
values are plausible, not a published design)."""

from __future__ import annotations

from dctvib.model import Roles, TorsionalNetwork
from dctvib.model.backlash import Backlash
from dctvib.model.roles import SynchronizerRole


def chain(n: int) -> TorsionalNetwork:
    """``n`` inertias in a line (node0 ... node{n-1}), the first driven."""
    net = TorsionalNetwork(name=f"{n}-DOF chain")
    for k in range(n):
        net = net.add_inertia(f"node{k}", 0.01 * (1 + k % 7))
    for k in range(n - 1):
        net = net.couple(f"K{k}", f"node{k}", f"node{k + 1}", stiffness=1e4,
                         damping=1.0 if k == 0 else 0.0)
    return net.add_input("engine", "node0")


def twenty_dof() -> tuple[TorsionalNetwork, Roles]:
    """A 20-DOF dual-clutch driveline: engine, dual-mass flywheel, two clutches on a
    housing (a branching shaft), odd and even input shafts, two lay shafts with a
    synchronizer each (two synchronizers on lay shaft A), final drive, drive shaft and
    vehicle with a grounded tyre."""
    net = TorsionalNetwork(name="20-DOF dual-clutch driveline")
    inertias = {"engine": 0.15, "dmf_secondary": 0.06, "housing": 0.05, "odd_clutch": 0.012,
                "in1": 0.001, "in3": 0.0012, "even_clutch": 0.011, "in2": 0.0011,
                "in4": 0.0013, "g1": 0.004, "hub13": 0.003, "g3": 0.0035, "hub57": 0.003,
                "pinion_a": 0.002, "g2": 0.0041, "hub24": 0.003, "g4": 0.0036,
                "pinion_b": 0.002, "final_drive": 0.5, "vehicle": 120.0}
    for name, j in inertias.items():
        net = net.add_inertia(name, j)
    shafts = [("K_dmf", "engine", "dmf_secondary", 600.0, 2.0),
              ("K1", "dmf_secondary", "housing", 4500.0, 4.7),
              ("K_odd", "housing", "odd_clutch", 2e4, 0.0),
              ("K_odd1", "odd_clutch", "in1", 1.3e4, 0.0),
              ("K_odd3", "in1", "in3", 3e4, 0.0),
              ("K_even", "housing", "even_clutch", 2e4, 0.0),
              ("K_even2", "even_clutch", "in2", 1.3e4, 0.0),
              ("K_even4", "in2", "in4", 3e4, 0.0),
              ("KA1", "g1", "hub13", 3.4e4, 0.0), ("KA2", "hub13", "g3", 3.4e4, 0.0),
              ("KA3", "g3", "hub57", 3.4e4, 0.0), ("KA4", "hub57", "pinion_a", 8e4, 0.0),
              ("KB1", "g2", "hub24", 3.4e4, 0.0), ("KB2", "hub24", "g4", 3.4e4, 0.0),
              ("KB3", "g4", "pinion_b", 8e4, 0.0),
              ("K5", "final_drive", "vehicle", 1270.0, 25.7)]
    for name, a, b, k, c in shafts:
        net = net.couple(name, a, b, stiffness=k, damping=c)
    net = net.ground("K_tyre", "vehicle", stiffness=0.0, damping=30.0)
    net = (net.gear("i1", "in1", "g1", 0.3)
           .gear("i3", "in3", "g3", 0.8, stiffness=5e5)
           .gear("i2", "in2", "g2", 0.5)
           .gear("i4", "in4", "g4", 1.1, stiffness=5e5,
                 law=Backlash(clearance=1e-3, contact_stiffness=5e5))
           .gear("iA", "pinion_a", "final_drive", 4.1)
           .gear("iB", "pinion_b", "final_drive", 3.9, stiffness=1e6))
    net = net.add_input("engine", "engine").add_input("road_load", "vehicle")
    roles = Roles(engine="engine", vehicle="vehicle", road_load_input="road_load",
                  damper="K1",
                  synchronizers=(SynchronizerRole("S13", "hub13", target_gear=3),
                                 SynchronizerRole("S57", "hub57", target_gear=5),
                                 SynchronizerRole("S24", "hub24", target_gear=4),
                                 SynchronizerRole("S_in", "in3", target_gear=1,
                                                  open_shaft="odd input shaft")))
    return net, roles


def grounded_middle() -> TorsionalNetwork:
    """A three-inertia shaft with its middle node grounded (a bearing drag) and both
    ends grounded (a torsional rig), plus a flexible mesh with backlash to a second
    shaft."""
    net = (TorsionalNetwork(name="rig")
           .add_inertia("a", 0.1).add_inertia("b", 0.01).add_inertia("c", 0.05)
           .add_inertia("d", 0.02).add_inertia("e", 0.3)
           .couple("Kab", "a", "b", 1e4).couple("Kbc", "b", "c", 2e4, 0.5)
           .ground("Ga", "a", 500.0).ground("Gb", "b", 0.0, 0.2).ground("Gc", "c", 800.0)
           .gear("m", "d", "b", 2.0, stiffness=3e5,
                 law=Backlash(clearance=2e-3, contact_stiffness=3e5))
           .couple("Kde", "d", "e", 5e3))
    return net.add_input("drive", "a")


def fan() -> TorsionalNetwork:
    """A shaft with three lay shafts meshing from it, the last of which cannot reach its
    partner without passing another lay shaft (the layout must still end)."""
    net = TorsionalNetwork(name="fan")
    for n in ("a0", "a1", "a2", "b0", "b1", "b2", "b3", "c0", "c1", "c2", "c3", "d0", "d1"):
        net = net.add_inertia(n, 0.01)
    for ch in (("a0", "a1", "a2"), ("b0", "b1", "b2", "b3"), ("c0", "c1", "c2", "c3"),
               ("d0", "d1")):
        for u, v in zip(ch, ch[1:], strict=False):
            net = net.couple(f"K{u}{v}", u, v, stiffness=1e4)
    net = (net.gear("mb", "b0", "a2", 2.0).gear("mc", "c0", "a0", 2.0)
           .gear("md", "d0", "a1", 2.0))
    return net.add_input("engine", "a0")


def _shafts_of(net: TorsionalNetwork, chains) -> TorsionalNetwork:
    """``net`` with 0.01 kg m^2 inertias and 1e4 N m/rad shafts along each chain."""
    for ch in chains:
        for n in ch:
            net = net.add_inertia(n, 0.01)
    for ch in chains:
        for u, v in zip(ch, ch[1:], strict=False):
            net = net.couple(f"K{u}{v}", u, v, stiffness=1e4)
    return net


def two_lay_shafts() -> TorsionalNetwork:
    """A 4-inertia shaft with two 2-inertia lay shafts meshing at a0 and a2: the lay
    shafts fit on one row only with a free column between b1 and c0."""
    net = _shafts_of(TorsionalNetwork(name="two lay shafts"),
                     (("a0", "a1", "a2", "a3"), ("b0", "b1"), ("c0", "c1")))
    net = net.gear("mb", "b0", "a0", 2.0).gear("mc", "c0", "a2", 2.0)
    return net.add_input("engine", "a0")


def corridor() -> TorsionalNetwork:
    """A 6-inertia shaft a0-a5 with three lay shafts: b (at a5) on row 1; c (c1 at a2,
    c0..c4 reaching b's column) pushed to row 2, its mesh passing row 1 in column a2;
    d (d0 at a0, d0..d2 reaching column a2) would fit on row 1 but for c's mesh."""
    net = _shafts_of(TorsionalNetwork(name="corridor"),
                     (tuple(f"a{k}" for k in range(6)), ("b0", "b1"),
                      tuple(f"c{k}" for k in range(5)), ("d0", "d1", "d2")))
    net = (net.gear("mb", "b0", "a5", 2.0).gear("mc", "c1", "a2", 2.0)
           .gear("md", "d0", "a0", 2.0))
    return net.add_input("engine", "a0")


def listed_out_of_order() -> TorsionalNetwork:
    """One shaft e-c-g-p whose inertias are listed c, e, g, p: the first listed is not an
    end of the shaft (the chain must still be the whole shaft)."""
    net = TorsionalNetwork(name="listed out of order")
    for n in ("c", "e", "g", "p"):
        net = net.add_inertia(n, 0.01)
    net = (net.couple("Kec", "e", "c", 1e4).couple("Kcg", "c", "g", 1e4)
           .couple("Kgp", "g", "p", 1e4))
    return net.add_input("engine", "e")


def engine_last() -> tuple[TorsionalNetwork, Roles]:
    """A single lay-shaft driveline whose inertias are listed from the vehicle to the
    engine (the engine last), with a flexible backlash mesh i1 and a rigid one i2; the
    damper K1 (engine to clutch) is damped."""
    net = TorsionalNetwork(name="engine listed last")
    for name, j in (("vehicle", 80.0), ("final", 0.3), ("pinion", 0.002), ("gear", 0.004),
                    ("in_gear", 0.002), ("clutch", 0.02), ("engine", 0.15)):
        net = net.add_inertia(name, j)
    net = (net.couple("K1", "engine", "clutch", 4500.0, 4.7)
           .couple("K2", "clutch", "in_gear", 1.3e4)
           .couple("K3", "gear", "pinion", 3.4e4)
           .couple("K5", "final", "vehicle", 1270.0, 25.7)
           .gear("i1", "gear", "in_gear", 1.0, stiffness=5e5,
                 law=Backlash(clearance=1e-3, contact_stiffness=5e5))
           .gear("i2", "final", "pinion", 4.4)
           .add_input("engine", "engine").add_input("road_load", "vehicle"))
    return net, Roles(engine="engine", vehicle="vehicle", road_load_input="road_load",
                      damper="K1")
