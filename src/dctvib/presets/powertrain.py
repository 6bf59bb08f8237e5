"""The paper's powertrains as ready-made presets: parameters + network + assembly."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from ..deprecation import renamed, warn_renamed
from ..model import AssembledSystem, Roles, SynchronizerRole, TorsionalNetwork, assemble
from ..parameters import DEFAULT_SET, Parameters, ParameterSet, load_parameter_set
from ..vocabulary import DEFAULT_VEHICLE, Vehicle, grounded_to_vehicle, vehicle_of
from .dual_layshaft import dual_layshaft_network
from .names import ENGINE, ENGINE_INPUT, ROAD_LOAD_INPUT, SYNCHRONIZER, VEHICLE, Transmission
from .single_layshaft import single_layshaft_network

__all__ = ["Powertrain", "powertrain", "PRESETS", "PAPER_ROLES"]

PRESETS = {
    Transmission.SINGLE: (single_layshaft_network,
                          "single lay-shaft DCT (Walker & Zhang 2014, Fig. 4, Eqs. 1-6)"),
    Transmission.DUAL: (dual_layshaft_network,
                        "dual lay-shaft DCT (Walker & Zhang 2014, Fig. 5, Eqs. 7-12)"),
}

#: The roles of the paper's two drivelines (:class:`~dctvib.model.Roles`): the engine on
#: element 1, the vehicle on element 6, the torsional damper K1, the engaged gear setting
#: i1, and the open synchronizer on element 4 engaging the next gear (Figs. 4-5).
PAPER_ROLES = {
    kind: Roles(engine=ENGINE, engine_input=ENGINE_INPUT, vehicle=VEHICLE,
                road_load_input=ROAD_LOAD_INPUT, damper="K1", gear_ratio="i1",
                synchronizers=(SynchronizerRole(
                    "S", hub=SYNCHRONIZER,
                    open_shaft="open input shaft (its clutch open)"),))
    for kind in Transmission
}


@dataclass(frozen=True)
class Powertrain:
    """A preset powertrain with its resolved parameters.

    Attributes
    ----------
    transmission : Transmission
        Single or dual lay-shaft.
    parameters : Parameters
        Resolved values (may hold arrays: a batch of variants).
    grounded : bool
        True for the simplified model with the vehicle grounded (Eqs. 16-18).
    meshes : tuple
        ``(name, MeshSpec)`` pairs of the meshes made flexible (empty: all rigid).
    """

    transmission: Transmission
    parameters: Parameters
    grounded: bool = False
    meshes: tuple = ()

    @cached_property
    def network(self) -> TorsionalNetwork:
        """The torsional network (vehicle removed if grounded; chosen meshes flexible)."""
        from .meshes import apply_meshes

        build, _ = PRESETS[self.transmission]
        net = build(self.parameters.values)
        if self.meshes:
            net = apply_meshes(net, dict(self.meshes), self.parameters.values)
        return net.grounded(VEHICLE) if self.grounded else net

    @property
    def roles(self) -> Roles:
        """Which nodes, inputs and couplings are the engine, vehicle, damper and
        synchronizers (no vehicle when it is grounded)."""
        roles = PAPER_ROLES[self.transmission]
        return roles.without_vehicle() if self.grounded else roles

    @cached_property
    def system(self) -> AssembledSystem:
        """The assembled matrices (Eq. 14), batch coordinates and description."""
        meta = {
            "model": self.transmission.value,
            "gear": self.parameters.gear,
            "grounded": self.grounded,
            "parameter_set": self.parameters.set_name,
            "flexible_meshes": [m for m, _ in self.meshes],
        }
        return assemble(self.network, coords=self.parameters.varying(), meta=meta)

    def __repr__(self) -> str:
        p = self.parameters
        shape = p.batch_shape
        batch = f", batch {shape}" if shape else ""
        i1 = p.values.get("i1")
        i1_txt = f" (i1 = {float(i1):g})" if i1 is not None and np.ndim(i1) == 0 else ""
        gear = f"gear {p.gear}{i1_txt}"
        if p.provenance.get("i1") == "override":  # --set i1=2: the gear no longer says it
            gear = f"i1 = {float(i1):g} (custom)" if np.ndim(i1) == 0 else "i1 varied"
        mesh = f", flexible meshes {[m for m, _ in self.meshes]}" if self.meshes else ""
        return (f"Powertrain({self.transmission.value} lay-shaft, {gear}, "
                f"vehicle {'grounded' if self.grounded else 'free'}, set "
                f"{p.set_name!r}{mesh}{batch})")

    @property
    def description(self) -> str:
        """One-line description."""
        text = PRESETS[self.transmission][1]
        return text + (", vehicle grounded (Eqs. 16-18)" if self.grounded else "")


@renamed(grounded=("vehicle", grounded_to_vehicle))
def powertrain(model: str | Transmission = "single", params: str | Path | ParameterSet =
               DEFAULT_SET, gear: int = 4, vehicle: str | Vehicle = DEFAULT_VEHICLE,
               overrides: Mapping[str, Any] | None = None,
               meshes: Mapping[str, Any] | None = None) -> Powertrain:
    """Build a preset powertrain.

    Parameters
    ----------
    model : {"single", "dual"}
        Transmission layout.
    params : str, Path or ParameterSet
        A shipped set name, a TOML file, or a loaded set.
    gear : int
        Engaged gear 1-6 (sets i1 from the set's gear ratios).
    vehicle : {"free", "grounded"} or Vehicle
        ``free`` (default): the full driveline, the vehicle a finite inertia (Eqs. 1-12,
        Table 1); ``grounded``: the vehicle held fixed, the simplified model of Eqs. 16-18.
        (``grounded=True``/``False`` is its deprecated spelling.)
    overrides : mapping, optional
        Symbol -> value (scalar or array, SI units), e.g. ``{"K1": [500, 1000]}``.
    meshes : mapping, optional
        Gear meshes to make flexible, ``{"i1": "default" | {"stiffness": N m/rad,
        "damping": N m s/rad, "backlash": rad, ...}}`` (:mod:`dctvib.presets.meshes`);
        rigid (the paper's) by default.

    Examples
    --------
    >>> pt = powertrain("dual", gear=4, vehicle="grounded")
    >>> pt.system.dofs
    ('engine', 'clutch', 'gear', 'synchronizer', 'final_drive')
    """
    from ..parameters import check_model

    kind = Transmission(check_model(model))
    pset = params if isinstance(params, ParameterSet) else load_parameter_set(params)
    from .meshes import parse_mesh_specs

    specs = tuple(sorted(parse_mesh_specs(meshes).items()))
    if isinstance(vehicle, bool):  # the old positional ``grounded``
        warn_renamed("powertrain()", "a bool (grounded) in place of vehicle",
                     "vehicle='grounded' or 'free'", stacklevel=4)  # the caller's line
        vehicle = grounded_to_vehicle(vehicle)
    grounded = vehicle_of(vehicle) is Vehicle.GROUNDED
    return Powertrain(kind, pset.resolve(kind.value, gear, overrides), grounded, specs)
