"""Flexible gear meshes (and backlash) for the paper's presets.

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

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import ParameterError
from ..model import Backlash, TorsionalNetwork

__all__ = ["MeshSpec", "DEFAULT_MESH", "MESH_NODE", "apply_meshes", "parse_mesh_specs",
           "C_GAMMA_N_M2", "FACE_WIDTH_M", "BASE_RADIUS_M", "MESH_DAMPING_RATIO"]

C_GAMMA_N_M2 = 2.0e10          #: ISO 6336-1 mean mesh stiffness per face width, N/m^2
FACE_WIDTH_M = 0.020           #: assumed face width, m
BASE_RADIUS_M = {"i1": 0.030, "i2": 0.025, "i3": 0.025}  #: assumed base radii, m
MESH_DAMPING_RATIO = 0.05      #: assumed
MESH_NODE = {"i1": "input_gear", "i2": "pinion", "i3": "second_pinion"}
_NODE_INERTIA = {"i1": "J3A", "i2": "J5A", "i3": "J5C"}


@dataclass(frozen=True)
class MeshSpec:
    """How one mesh is modelled: torsional ``stiffness`` (N m/rad, referred to its
    first-named gear; None: the default), ``damping`` (N m s/rad; None: the default
    damping ratio), ``backlash`` (total clearance, rad; 0: none), ``contact_damping``
    (N m s/rad, with backlash; None: as ``damping``), ``smoothing`` (rad)."""

    stiffness: float | None = None
    damping: float | None = None
    backlash: float = 0.0
    contact_damping: float | None = None
    smoothing: float = 0.0

    def resolve(self, name: str, values: Mapping[str, Any]) -> tuple[float, float, Any]:
        """(stiffness N m/rad, damping N m s/rad, law or None) for mesh ``name``."""
        k = self.stiffness
        if k is None:
            k = C_GAMMA_N_M2 * FACE_WIDTH_M * BASE_RADIUS_M[name] ** 2
        _check(f"{name}.stiffness", k, positive=True)
        c = self.damping
        if c is None:
            c = 2.0 * MESH_DAMPING_RATIO * math.sqrt(k * float(values[_NODE_INERTIA[name]]))
        _check(f"{name}.damping", c)
        _check(f"{name}.backlash", self.backlash)
        law = None
        if self.backlash > 0:
            cc = c if self.contact_damping is None else self.contact_damping
            _check(f"{name}.contact_damping", cc)
            law = Backlash(self.backlash, k, cc, self.smoothing)
            c = 0.0  # the contact law carries the damping when the flanks touch
        return float(k), float(c), law


DEFAULT_MESH = MeshSpec()


def _check(field, value, positive=False):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError("must be a number", field=field, value=value) from None
    if not math.isfinite(v) or v < 0 or (positive and v == 0):
        raise ParameterError("must be finite and " + ("> 0" if positive else ">= 0"),
                             field=field, value=value)


def parse_mesh_specs(meshes) -> dict[str, MeshSpec]:
    """Normalise ``{"i1": "default" | MeshSpec | {"stiffness": ..., ...}}``."""
    out = {}
    for name, spec in dict(meshes or {}).items():
        if name not in MESH_NODE:
            raise ParameterError("unknown gear mesh (i1, i2, i3)", field="mesh", value=name)
        if spec in ("default", None, True):
            spec = MeshSpec()
        elif isinstance(spec, Mapping):
            extra = set(spec) - set(MeshSpec.__dataclass_fields__)
            if extra:
                raise ParameterError("unknown mesh setting (stiffness, damping, backlash, "
                                     "contact_damping, smoothing)", field=f"{name}.{min(extra)}",
                                     value=spec[min(extra)])
            spec = MeshSpec(**spec)
        elif not isinstance(spec, MeshSpec):
            raise ParameterError("a mesh spec is 'default' or a mapping", field=name,
                                 value=spec)
        out[name] = spec
    return out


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
