"""Named roles of a driveline: what the analyses need to know beyond its matrices.

A torsional network is inertias, shafts and meshes; an analysis also needs to know where
the engine torque enters, where the vehicle and its road load are, which coupling is the
torsional damper (the paper's K1, the one a nonlinear damper replaces), which parameter
the engaged gear sets, and which synchronizers sit where. A driveline file names these
(``[roles]``); the paper's two presets carry them in :data:`dctvib.presets.PAPER_ROLES`.
Every name is checked against the network by :meth:`Roles.check`.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ModelError

__all__ = ["Roles", "SynchronizerRole"]


@dataclass(frozen=True)
class SynchronizerRole:
    """One synchronizer of a driveline.

    Parameters
    ----------
    name : str
        Its name in the driveline, e.g. ``"S5"``.
    hub : str
        The node (a degree of freedom) the synchronizer hub turns with.
    target_gear : int, optional
        The gear it engages (a gear of the driveline's gear table); None: chosen per
        engagement (the paper's synchronizer engages the next gear up).
    mechanism : str
        The synchronizer parameter set (shipped name or TOML path) of its mechanics.
    target_speed_ratio : float, optional
        Speed of the target gear / speed of the open input shaft it turns with, rad/rad.
        None: the hub's speed ratio to the engine with the target gear engaged (the
        paper's layout, where engaging a gear sets the gear-ratio parameter).
    open_shaft : str
        What the target gear turns with before engagement, for outputs (e.g. ``"odd
        input shaft"``).
    """

    name: str
    hub: str
    target_gear: int | None = None
    mechanism: str = "walker2014-dct-synchronizer"
    target_speed_ratio: float | None = None
    open_shaft: str = "open input shaft"


@dataclass(frozen=True)
class Roles:
    """The named roles of a driveline (node, input and coupling names of its network).

    Parameters
    ----------
    engine : str
        Node the engine drives (the crankshaft inertia).
    engine_input : str
        Name of the engine-torque input (N m) on that node.
    vehicle : str, optional
        Node of the vehicle inertia (None: no vehicle, e.g. a test rig).
    road_load_input : str, optional
        Name of the road-load input (N m) on the vehicle node.
    damper : str, optional
        Coupling that is the torsional damper (the paper's K1, C1).
    gear_ratio : str, optional
        Parameter the engaged gear sets (the paper's ``i1``); None: one fixed gear.
    synchronizers : tuple of SynchronizerRole
        The synchronizers the engagement analyses can run on.
    """

    engine: str
    engine_input: str = "engine"
    vehicle: str | None = None
    road_load_input: str | None = None
    damper: str | None = None
    gear_ratio: str | None = None
    synchronizers: tuple[SynchronizerRole, ...] = ()

    def synchronizer(self, name: str | None = None) -> SynchronizerRole:
        """The synchronizer called ``name`` (None: the only one, or the first).

        Raises
        ------
        ModelError
            If the driveline has no synchronizer, or none of that name.
        """
        if not self.synchronizers:
            raise ModelError("the driveline names no synchronizer", field="synchronizer",
                             value=name)
        if name is None:
            return self.synchronizers[0]
        for s in self.synchronizers:
            if s.name == name:
                return s
        raise ModelError("unknown synchronizer (known: " + ", ".join(
            s.name for s in self.synchronizers) + ")", field="synchronizer", value=name)

    def without_vehicle(self) -> Roles:
        """The roles of the network with the vehicle node held fixed (grounded, Eq. 16):
        no vehicle, no road load."""
        from dataclasses import replace

        return replace(self, vehicle=None, road_load_input=None)

    def check(self, network) -> None:
        """Raise :class:`ModelError` naming the role if one points at no element of
        ``network`` (a :class:`~dctvib.model.TorsionalNetwork`)."""
        nodes = set(network.node_names)
        inputs = {i.name: i.node for i in network.inputs}
        couplings = {c.name for c in network.couplings}
        if self.engine not in nodes:
            raise ModelError("role points at no node", field="roles.engine", value=self.engine)
        if inputs.get(self.engine_input) != self.engine:
            raise ModelError(f"no input of that name acts on the engine node {self.engine!r}",
                             field="roles.engine_input", value=self.engine_input)
        if self.vehicle is not None and self.vehicle not in nodes:
            raise ModelError("role points at no node", field="roles.vehicle",
                             value=self.vehicle)
        if self.road_load_input is not None and self.road_load_input not in inputs:
            raise ModelError("role points at no input", field="roles.road_load_input",
                             value=self.road_load_input)
        if self.damper is not None and self.damper not in couplings:
            raise ModelError("role points at no coupling", field="roles.damper",
                             value=self.damper)
        seen = set()
        for s in self.synchronizers:
            if s.name in seen:
                raise ModelError("duplicate synchronizer name", field="roles.synchronizers",
                                 value=s.name)
            seen.add(s.name)
            if s.hub not in nodes:
                raise ModelError(f"synchronizer {s.name!r}: hub points at no node",
                                 field=f"synchronizers.{s.name}.hub", value=s.hub)
