"""Driveline report section: the driveline itself (its drawing, DOFs, roles and where
every value came from)."""

from __future__ import annotations

import pandas as pd

from ..document import Figure, Section, Table

TITLE = "The driveline"


def without_synchronizers(sec: Section, what: str) -> Section:
    """``sec`` saying in one line that the driveline names no synchronizer, so ``what``."""
    sec.paragraphs.append("The driveline names no synchronizer (no [[synchronizer]] role): "
                          f"{what}.")
    return sec


def dof_table(pt) -> pd.DataFrame:
    """One row per degree of freedom of the assembled system: its name, inertia
    (kg m^2, reflected through rigid meshes) and the roles that name it."""
    import numpy as np

    system = pt.system
    roles = pt.roles
    named = {roles.engine: "engine", roles.vehicle: "vehicle"}
    rows = []
    J = np.asarray(system.J)
    for i, dof in enumerate(system.dofs):
        what = [r for node, r in named.items() if node == dof]
        what += [f"synchronizer {s.name} hub" for s in roles.synchronizers if s.hub == dof]
        rows.append({"dof": dof, "inertia_kg_m2": float(J[i, i]), "role": ", ".join(what)})
    return pd.DataFrame(rows)


def role_table(pt) -> pd.DataFrame:
    """What each role points to (engine, vehicle, damper, gear ratio, synchronizers)."""
    r = pt.roles
    rows = [{"role": k, "points_to": v} for k, v in (
        ("engine", r.engine), ("engine input", r.engine_input), ("vehicle", r.vehicle),
        ("road-load input", r.road_load_input), ("damper", r.damper),
        ("gear-ratio parameter", r.gear_ratio)) if v]
    for s in r.synchronizers:
        target = (f"gear {s.target_gear}" if s.target_gear is not None
                  else f"speed ratio {s.target_speed_ratio:g}"
                  if s.target_speed_ratio is not None else "the next gear up")
        rows.append({"role": f"synchronizer {s.name}",
                     "points_to": f"hub {s.hub}, target {target}, mechanism {s.mechanism}, "
                                  f"open shaft: {s.open_shaft}"})
    return pd.DataFrame(rows)


def parameter_table(pt) -> pd.DataFrame:
    """Every named value: the value used (SI), its unit, provenance, plausible range and
    source; an override (``--set``) says so."""
    d = pt.driveline
    values = pt.parameters.values
    prov = pt.parameters.provenance
    rows = []
    for name, p in d.parameters.items():
        lo, hi = p.range if p.range is not None else (None, None)
        rows.append({"parameter": name, "value_si": float(values.get(name, p.value)),
                     "unit": p.unit, "provenance": prov.get(name, p.provenance),
                     "range_low_si": lo, "range_high_si": hi,
                     "source": p.source or p.note})
    return pd.DataFrame(rows)


def build(ctx) -> Section:
    """The drawing, the DOF, role and parameter tables."""
    from ...plotting.driveline import draw_driveline

    pt = ctx.powertrain
    d = pt.driveline
    sec = Section("driveline", TITLE)
    par = parameter_table(pt)
    assumed = par[par.provenance == "assumed"]
    ranged = assumed[assumed.range_low_si.notna()]
    sec.paragraphs.append(
        f"{pt.description} (file {d.origin or d.name}). "
        f"{pt.system.n} degrees of freedom after the rigid meshes are eliminated, "
        f"{len(pt.roles.synchronizers)} synchronizer"
        f"{'s' if len(pt.roles.synchronizers) != 1 else ''}. "
        f"{len(par)} named values: {len(assumed)} assumed ({len(ranged)} with a plausible "
        "range), the others as their provenance says.")
    if d.source:
        sec.paragraphs.append(f"Source: {d.source}.")
    fig = draw_driveline(pt.network, pt.roles, title=ctx.label)  # sized to its layout
    sec.figures.append(Figure("driveline", f"{ctx.label}: the driveline as drawn from its "
                              "file (shafts as rows, meshes to the rows below)", fig))
    sec.tables.append(Table("driveline_dofs", "Degrees of freedom: inertia on the diagonal "
                            "of the assembled J (kg m^2) and the roles that name them",
                            dof_table(pt)))
    sec.tables.append(Table("driveline_roles", "Roles: what each analysis takes from "
                            "the driveline", role_table(pt)))
    sec.tables.append(Table("driveline_parameters", "Named values (SI units) with their "
                            "provenance and, where given, their plausible range", par))
    return sec
