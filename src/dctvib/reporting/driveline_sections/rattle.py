"""Driveline report section: gear rattle, when the driveline has flexible meshes with
backlash: the linear torque-reversal check of ``dctvib rattle``
(:func:`dctvib.timedomain.rattle.linear_check.linear_reversal`) and an event-located
simulation of the clearances at the operating point (:func:`dctvib.timedomain.rattle.rattle`)."""

from __future__ import annotations

import pandas as pd

from ...errors import DctvibError
from ...model.backlash import Backlash
from ...timedomain.rattle import rattle
from ...timedomain.rattle.linear_check import linear_reversal
from ...timedomain.transient import operating_point as balance_point
from ...timedomain.transient import powertrain_loads
from ..document import Figure, Finding, Section, Table

TITLE = "Gear meshes with backlash: torque reversal and rattle"
#: Simulated time and the start of the window the metrics are taken over, s.
DURATION_S, SETTLE_S = 0.8, 0.4


def backlash_elements(pt) -> list[str]:
    """Names of the meshes and couplings of ``pt``'s network with a backlash law."""
    net = pt.network
    return [e.name for e in (*net.gears, *net.couplings) if isinstance(e.law, Backlash)]


def reversal_table(ctx) -> pd.DataFrame:
    """Linear model (vehicle grounded, meshes with backlash rigid: ``dctvib rattle``'s):
    mean, minimum and maximum torque of every coupling and mesh over the engine cycle
    (N m) at the operating point, and whether it reverses."""
    r = linear_reversal(ctx.powertrain, ctx.engine, ctx.speed, ctx.torque)
    return pd.DataFrame({"element": r.names, "kind": r.kinds,
                         "mean_torque_nm": r.mean_torque_nm, "min_torque_nm": r.min_torque_nm,
                         "max_torque_nm": r.max_torque_nm,
                         "torque_reversal": r.torque_reversal})


def simulate(ctx):
    """The rattle simulation at the operating point (the free vehicle balanced by the
    road incline; a grounded one carries no road load)."""
    pt = ctx.powertrain
    incline = None
    if not pt.grounded and pt.roles.vehicle is not None:
        incline = balance_point(pt, speed=ctx.speed, torque=ctx.torque,
                                balance="incline").incline
    loads = powertrain_loads(pt, ctx.engine, speed=ctx.speed, torque=ctx.torque,
                             incline=incline)
    return rattle(pt.system, loads, DURATION_S, initial="periodic", speed=ctx.speed,
                  sample_interval=2e-4)


def build(ctx) -> Section:
    """Torque reversal, rattle metrics and the first mesh's relative displacement."""
    import matplotlib.pyplot as plt

    sec = Section("rattle", TITLE)
    names = backlash_elements(ctx.powertrain)
    if not names:
        sec.paragraphs.append("No mesh or shaft of the driveline has backlash (a mesh's "
                              "backlash = ... in the file): there is no rattle to simulate.")
        return sec
    rev = reversal_table(ctx)
    sec.tables.append(Table("torque_reversal", "Linear model (vehicle grounded, meshes with "
                            "backlash rigid): torque of each element over the engine cycle "
                            "(N m) and whether it reverses", rev))
    try:
        res = simulate(ctx)
    except DctvibError as exc:
        sec.paragraphs.append(f"Elements with backlash: {', '.join(names)}; the linear "
                              "torque-reversal check below. The rattle simulation did not "
                              f"run: {exc}.")
        return sec
    met = res.metrics(SETTLE_S)
    sec.paragraphs.append(
        f"Elements with backlash: {', '.join(names)}. First the linear check (the "
        "clearances closed: meshes with backlash rigid, vehicle grounded): the torque "
        "of every coupling and mesh over the engine cycle, mean plus the steady "
        "oscillation at the engine orders; where it changes sign a "
        f"mesh with backlash separates. Then {DURATION_S:g} s simulated with event-located "
        f"contacts from the periodic linear state at {ctx.operating_point}; metrics from "
        f"{SETTLE_S:g} s on.")
    sec.tables.append(Table("rattle_metrics", "Rattle of each element with backlash: "
                            "clearance (rad), contact-loss fraction, impacts, impacts per "
                            "second, impact speeds (rad/s) and rattle index (W)", met))
    linear = rev.set_index("element").torque_reversal
    for row in met.itertuples():
        predicted = bool(linear.get(row.coupling, False))
        sec.findings.append(Finding(
            f"The linear torque-reversal check predicts whether mesh {row.coupling} "
            "loses contact.",
            f"linear model: torque {'reverses' if predicted else 'does not reverse'} "
            f"(minimum {rev.set_index('element').min_torque_nm.get(row.coupling, float('nan')):.4g}"
            f" N m); simulation with backlash: contact lost {100 * row.contact_loss_fraction:.3g}"
            f" % of the time, {row.impacts_per_s:.4g} impacts/s",
            predicted == (row.contact_loss_fraction > 0), verdict="the driveline's values",
            headline=True))
    fig, ax = plt.subplots(figsize=(9, 3.8))
    res.plot(ax)
    ax.set_xlim(SETTLE_S, min(SETTLE_S + 0.1, DURATION_S))
    ax.set_title(f"{ctx.label}, {ctx.engine}: {met.coupling[0]} with "
                 f"{met.clearance_rad[0] * 1e3:g} mrad backlash", fontsize=9)
    sec.figures.append(Figure("rattle", f"{ctx.label}: relative displacement of "
                              f"{met.coupling[0]} against its clearance", fig))
    return sec
