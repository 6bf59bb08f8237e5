"""Driveline report section: the Campbell diagram over the engine's orders and the
report's speed range, and the resonances crossed (:func:`dctvib.linear.campbell.campbell`)."""

from __future__ import annotations

import numpy as np

from ...linear.campbell import campbell
from ..document import Figure, Finding, Section, Table

TITLE = "Campbell diagram: engine orders against natural frequencies"
#: A resonance is "near" the operating point within this fraction of its speed.
NEAR_FRACTION = 0.10


def response_dof(pt) -> str:
    """The DOF the chart's lower panel shows: the first synchronizer hub that is a degree
    of freedom (not eliminated by a rigid mesh), else the engine."""
    dofs = pt.system.dofs
    return next((s.hub for s in pt.roles.synchronizers if s.hub in dofs), pt.roles.engine)


def sweep(ctx, dof: str):
    """The speed sweep of ``dof`` (kept in ``ctx.cache``; the forced response reads it)."""
    key = ("campbell", dof)
    if key not in ctx.cache:
        pt = ctx.powertrain
        ctx.cache[key] = campbell(pt.system, ctx.engine, ctx.speeds, ctx.torque, dof=dof,
                                  input=pt.roles.engine_input)
    return ctx.cache[key]


def build(ctx) -> Section:
    """Chart, crossings and whether one lies near the operating speed."""
    import matplotlib.pyplot as plt

    dof = response_dof(ctx.powertrain)
    res = sweep(ctx, dof)
    lo, hi = float(ctx.speeds[0]), float(ctx.speeds[-1])
    sec = Section("campbell", TITLE)
    sec.paragraphs.append(
        f"Engine speed swept from {lo:g} to {hi:g} rad/s ({len(ctx.speeds)} speeds) with "
        f"the {ctx.engine} engine's orders ({', '.join(f'{o:g}' for o in res.orders)}) at "
        f"{ctx.torque:g} N m. Order n crosses a mode of damped natural frequency f at "
        "2 pi f / n rad/s; the lower panel is the order-resolved angle amplitude at "
        f"{dof}.")
    cross = res.resonances()
    sec.tables.append(Table("campbell_crossings", f"Resonances crossed between {lo:g} and "
                            f"{hi:g} rad/s: order, mode, natural frequency (Hz), damping "
                            "ratio and the engine speed of the crossing", cross))
    near = cross[np.abs(cross.speed_rad_s - ctx.speed) <= NEAR_FRACTION * cross.speed_rad_s]
    sec.findings.append(Finding(
        f"No resonance of the {ctx.engine} engine's orders lies within "
        f"{100 * NEAR_FRACTION:.0f} % of the operating speed ({ctx.speed:g} rad/s).",
        ("none: the nearest crossing is order "
         f"{cross.order[np.argmin(np.abs(cross.speed_rad_s - ctx.speed))]:g} at "
         f"{cross.speed_rad_s[np.argmin(np.abs(cross.speed_rad_s - ctx.speed))]:.4g} rad/s"
         if len(cross) and not len(near) else
         "no crossing in the speed range" if not len(cross) else
         "; ".join(f"order {r.order:g} x mode {r.mode} ({r.natural_frequency_hz:.4g} Hz) "
                   f"at {r.speed_rad_s:.4g} rad/s" for r in near.itertuples())),
        len(near) == 0, verdict="the driveline's values", headline=True))
    fig, axes = plt.subplots(2, 1, figsize=(9, 7.5), sharex=True)
    res.plot(axes=axes)
    axes[0].set_title(f"Campbell chart, {ctx.engine}, {ctx.label}")
    sec.figures.append(Figure("campbell", f"{ctx.label}: Campbell chart and the "
                              f"order-resolved angle amplitude at {dof}", fig))
    return sec
