"""Flexible gear meshes (and backlash) for the paper's presets (:class:`MeshSpec` lives in
:mod:`dctvib.driveline.mesh_spec`).

The paper's meshes are rigid, and so are the presets by default. ``powertrain(...,
meshes={"i1": {...}})`` makes chosen meshes flexible. A mesh's stiffness is the
torsional stiffness referred to its first-named gear (``input_gear`` for i1, ``pinion``
for i2, ``second_pinion`` for i3), ``k = c_gamma b r_b^2``:

==========  ==============================================================  ==========
quantity    value                                                           provenance
==========  ==============================================================  ==========
c_gamma     20 N/(mm um) = 2.0e10 N/m^2, mean mesh stiffness per face       published
            width of steel spur/helical gears (ISO 6336-1, Method B)
b           20 mm face width                                                assumed
r_b         i1: 30 mm (input gear); i2, i3: 25 mm (final-drive pinions)     assumed
zeta        0.05 damping ratio of the mesh on its first-named gear:         assumed
            ``c = 2 zeta sqrt(k J_node)`` (0.03-0.1 is the usual range)
==========  ==============================================================  ==========

giving k = 3.6e5 N m/rad (i1) and 2.5e5 N m/rad (i2, i3). A spec may give ``stiffness``
(N m/rad), ``damping`` (N m s/rad), ``backlash`` (total clearance, rad; with
``contact_damping`` N m s/rad and ``smoothing`` rad for the smooth form) or just
``"default"``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..driveline.mesh_spec import (
    BASE_RADIUS_M,
    C_GAMMA_N_M2,
    DEFAULT_MESH,
    FACE_WIDTH_M,
    MESH_DAMPING_RATIO,
    MeshSpec,
    parse_specs,
)
from ..errors import ParameterError
from ..model import TorsionalNetwork

__all__ = ["MeshSpec", "DEFAULT_MESH", "MESH_NODE", "apply_meshes", "parse_mesh_specs",
           "C_GAMMA_N_M2", "FACE_WIDTH_M", "BASE_RADIUS_M", "MESH_DAMPING_RATIO"]

MESH_NODE = {"i1": "input_gear", "i2": "pinion", "i3": "second_pinion"}


def parse_mesh_specs(meshes) -> dict[str, MeshSpec]:
    """Normalise ``{"i1": "default" | MeshSpec | {"stiffness": ..., ...}}`` (the paper's
    meshes i1, i2, i3)."""
    return parse_specs(meshes, tuple(MESH_NODE))


def apply_meshes(net: TorsionalNetwork, specs: Mapping[str, MeshSpec],
                 values: Mapping[str, Any]) -> TorsionalNetwork:
    """Make the meshes named in ``specs`` flexible in ``net``."""
    names = {g.name for g in net.gears}
    for name, spec in specs.items():
        if name not in names:
            raise ParameterError("this model has no such gear mesh (" + ", ".join(
                sorted(names)) + ")", field="mesh", value=name)
        k, c, law = spec.resolve(name, values)
        net = net.with_gear(name, stiffness=k, damping=c, law=law)
    return net
