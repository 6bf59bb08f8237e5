"""Report section: gear meshes with backlash, torque reversal and rattle (beyond the paper).

The paper's meshes are rigid. dctvib checks, for every coupling and mesh of the linear
model, the minimum torque over the engine cycle (:mod:`dctvib.linear.torque_reversal`):
where it goes below zero a real mesh with backlash separates. At the paper's operating
point it then simulates the meshes with a clearance (:mod:`dctvib.timedomain.rattle`,
event-located contacts) for the three engines, both transmissions and the linear and
nonlinear dampers, and compares the synchronizer's (element 4) response with the linear
one. The clearance (1 mrad) and the ISO 6336 mesh stiffness are ASSUMED values
(:mod:`dctvib.presets.meshes`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...linear.torque_reversal import torque_reversal
from ...parameters import operating_point
from ...plotting.layout import fixed_margins
from ...presets import powertrain
from ...timedomain.rattle import rattle
from ...timedomain.rattle.study import STUDY_COMMAND, floats, rattle_study, rattles, shipped_study
from ...timedomain.transient import operating_point as balance_point
from ...timedomain.transient import powertrain_loads
from ..document import Figure, Finding, ReportContext, Section, Table

MODELS = ("single", "dual")
ENGINES = ("inline4", "inline6", "v8")
GEARS = (1, 2, 3, 4, 5, 6)
SPEEDS = (60.0, 100.0, 150.0, 200.0, 300.0, 450.0, 600.0)
BACKLASH_RAD = 1e-3
#: the figure's example run: simulated time and the start of the plotted window, s
DURATION_S, SETTLE_S = 0.8, 0.4
#: the nonlinear dampers are compared with the engine that rattles (the inline 4)
DAMPER_ENGINE = "inline4"
TITLE = "Gear meshes with backlash: torque reversal and rattle"


def reversal_map(params: str) -> pd.DataFrame:
    """Linear model: which elements reverse, per model, engine, gear and speed."""
    rows = []
    op = operating_point()
    for model in MODELS:
        for gear in GEARS:
            pt = powertrain(model, params, gear, vehicle="grounded")
            for eng in ENGINES:
                # every speed in one batched call
                r = torque_reversal(pt, eng, np.asarray(SPEEDS), op["mean_torque_nm"])
                i1 = r.names.index("i1")
                for k, w in enumerate(SPEEDS):
                    rows.append({"model": model, "gear": gear, "engine": eng,
                                 "speed_rad_s": w,
                                 "engaged_mesh_min_torque_nm": float(r.min_torque_nm[k, i1]),
                                 "reversing": ", ".join(
                                     n for n, rev in zip(r.names, r.torque_reversal[k],
                                                         strict=True) if rev and n != "K1")})
    return pd.DataFrame(rows)


def operating_point_rows(table: pd.DataFrame) -> pd.DataFrame:
    """The rattle study's rows at the paper's operating point (gear 4, 100 rad/s): the
    three engines with the linear damper, and the inline 4 with every damper."""
    op = operating_point()
    sel = table[(table.gear == int(op["gear"]))
                & (table.speed_rad_s == float(op["engine_speed_rad_s"]))
                & ((table.damper == "linear") | (table.engine == DAMPER_ENGINE))]
    return sel.rename(columns={"closed_sync_speed_p2p_rad_s":
                               "closed_mesh_sync_speed_p2p_rad_s"})[
        ["model", "engine", "damper", "mesh", "contact_loss_fraction", "impacts_per_s",
         "max_impact_speed_rad_s", "rattle_index_w", "sync_speed_p2p_rad_s",
         "closed_mesh_sync_speed_p2p_rad_s"]].reset_index(drop=True)


def _example(params: str):
    """One simulation for the figure: single lay-shaft, inline 4, linear damper, the
    engaged mesh with the clearance, at the operating point."""
    op = operating_point()
    T0, W = op["mean_torque_nm"], op["engine_speed_rad_s"]
    pt = powertrain("single", params, 4, "free", None, {"i1": {"backlash": BACKLASH_RAD}})
    bal = balance_point(pt, speed=W, torque=T0, balance="incline")
    loads = powertrain_loads(pt, DAMPER_ENGINE, speed=W, torque=T0, incline=bal.incline)
    return rattle(pt.system, loads, DURATION_S, initial="periodic", sample_interval=2e-4)


def build(ctx: ReportContext) -> Section:
    """The section (tables, figure, findings)."""
    sec = Section("gear-rattle", TITLE)
    sec.paragraphs.append(
        "The paper's gear meshes are rigid. Here every coupling and mesh of the linear model "
        "is checked for torque reversal over the engine cycle (mean torque of the free "
        "powertrain plus the steady oscillation at the engine orders), and the meshes are "
        f"then given a clearance of {BACKLASH_RAD * 1e3:g} mrad with an ISO 6336 mesh "
        "stiffness (both ASSUMED) and simulated with event-located contacts at the paper's "
        "operating point (gear 4, 100 N m, 100 rad/s, vehicle free at the balancing "
        "incline), for the three engines, both transmissions and the linear and nonlinear "
        "dampers (the rows of the study over speed below at gear 4 and 100 rad/s).")
    rmap = reversal_map(ctx.params)
    speed_res = speed_study(ctx.params)
    study = operating_point_rows(speed_res.table)
    example = _example(ctx.params)
    sec.tables.append(Table("torque_reversal_map", "Linear model (rigid meshes, grounded): "
                            "minimum torque of the engaged mesh over the cycle and the "
                            "elements whose torque reverses (the damper K1 left out), N m",
                            rmap))
    sec.tables.append(Table("rattle_operating_point", "Rattle at the operating point: "
                            "contact-loss fraction, impacts per second, largest impact "
                            "speed (rad/s), rattle index (impact energy per second, W) and "
                            "the synchronizer's speed peak-to-peak with backlash and with the "
                            "same meshes permanently closed (rad/s)", study))
    if example is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, (a1, a2) = plt.subplots(2, 1, figsize=(8.5, 6.5))
        example.plot(a1)
        a1.set_xlim(SETTLE_S, SETTLE_S + 0.1)
        a1.set_title("single lay-shaft, inline 4: engaged mesh i1 with 1 mrad backlash")
        tr = torque_reversal(powertrain("single", ctx.params, 4, vehicle="grounded"), "inline4",
                             100.0, 100.0)
        tr.plot(a2)
        a2.set_title("linear model: torque range of every element over the cycle")
        fixed_margins(fig, left=1.35, right=2.45, bottom=0.65, top=0.45, hspace=0.85)
        sec.figures.append(Figure("gear_rattle", "Rattle of the engaged mesh and the "
                                  "linear model's torque ranges at the operating point", fig))
    sec.findings.extend(_findings(rmap, study))
    _speed_study(speed_res, sec)
    return sec


build.title = TITLE


def speed_study(params: str):
    """The rattle study over engine speed (:mod:`dctvib.timedomain.rattle.study`): the
    shipped one when it answers ``params`` (same input fingerprint), else computed."""
    import os

    res = shipped_study(params)
    if res is None:
        res = rattle_study(params, workers=max(1, min(4, os.cpu_count() or 1)))
    return res


def _speed_study(res, sec: Section) -> None:
    t = res.table
    g = res.grid
    src = ("the shipped study (regenerate: " + STUDY_COMMAND + ")"
           if res.info.get("source") else "computed for this parameter set")
    sec.paragraphs.append(
        f"Over engine speed ({min(g.speeds_rad_s):g}-{max(g.speeds_rad_s):g} rad/s, "
        f"{len(g.speeds_rad_s)} speeds), gears {g.gears[0]}-{g.gears[-1]}, the three "
        f"engines and the dampers {', '.join(g.dampers)}, both transmissions: "
        f"{len(g.cases())} event-located simulations of {g.duration_s:g} s each (metrics "
        f"after {g.settle_s:g} s), {g.backlash_rad * 1e3:g} mrad clearance (ASSUMED); "
        f"{src}. Each point is also run with the same meshes permanently closed, so the "
        "change of element 4's speed peak-to-peak is what the clearance alone does; the "
        "linear model's (rigid meshes) minimum torque through the mesh says where the "
        "linear result flags a torque reversal.")
    summ = res.summary()
    sec.tables.append(Table("rattle_speed_study_summary", "Rattle over engine speed, per "
                            "transmission, engine, damper and mesh: share of the (gear, "
                            "speed) points where the mesh rattles (contact lost > 1 % of "
                            "the time, with impacts), where it floats in its clearance "
                            "(no impact) and where the linear torque reverses, and the "
                            "change "
                            "of element 4's speed peak-to-peak (|with clearance / closed "
                            "- 1|) where it reverses and where it does not", summ))
    lin = t[(t.damper == "linear") & (t.mesh == "i1")]
    rows = []
    for (m, e, gear), grp in lin.groupby(["model", "engine", "gear"], sort=False):
        rat = grp[rattles(grp)]
        rows.append({"model": m, "engine": e, "gear": int(gear),
                     "rattle_speeds_rad_s": ", ".join(f"{w:g}" for w in rat.speed_rad_s)
                     or "none",
                     "max_rattle_index_w": float(grp.rattle_index_w.max()),
                     "min_linear_torque_nm": float(grp.linear_min_torque_nm.min())})
    sec.tables.append(Table("rattle_speed_study_gears", "Engaged mesh i1, linear damper: "
                            "speeds (rad/s) where it rattles, its largest rattle index (W) "
                            "and the linear model's lowest mesh torque over the speeds (N m)",
                            pd.DataFrame(rows)))
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    res.plot("single", "inline4", "linear", axes=axes[:, 0], legend=False)
    res.plot("dual", "inline4", "linear", axes=axes[:, 1])
    fixed_margins(fig, left=0.95, right=1.30, bottom=0.65, top=0.60, wspace=0.95, hspace=0.30)
    sec.figures.append(Figure("rattle_speed_study", "Engaged mesh over engine speed, inline "
                              "4, linear damper: contact-loss fraction and the change of "
                              "element 4's speed peak-to-peak, per gear (filled: the linear "
                              "torque through the mesh reverses)", fig))
    sec.findings.extend(speed_study_findings(t))


def speed_study_findings(t: pd.DataFrame) -> list[Finding]:
    """Verdicts of the rattle study over speed (``RattleStudyResult.table``)."""
    out = []
    i1 = t[t.mesh == "i1"]
    lost = i1.contact_loss_fraction > 0.01
    agree = float((lost == i1.linear_reversal).mean())
    out.append(Finding(
        "The linear model's torque-reversal flag predicts where the engaged mesh (i1) "
        "loses contact: the two agree at 90 % of the points or more (both transmissions, "
        "three engines, gears 1-6, five dampers, all speeds)",
        f"agreement {100 * agree:.1f} % of {len(i1)} points; contact lost without a linear "
        f"reversal at {int((lost & ~i1.linear_reversal).sum())}, a reversal without "
        f"contact loss at {int((~lost & i1.linear_reversal).sum())}; i1 rattles "
        f"(impacts) at {int(rattles(i1).sum())} points",
        bool(agree >= 0.9)))
    ch = t.drop_duplicates(["model", "engine", "gear", "damper", "speed_rad_s"])
    key = ["model", "engine", "gear", "damper", "speed_rad_s"]
    anyrev = t.groupby(key).linear_reversal.any().reset_index()
    ch = ch.drop(columns="linear_reversal").merge(anyrev, on=key)
    rev, non = ch[ch.linear_reversal], ch[~ch.linear_reversal]
    med_r = float(rev.sync_p2p_change.abs().median()) if len(rev) else float("nan")
    med_n = float(non.sync_p2p_change.abs().median()) if len(non) else float("nan")
    out.append(Finding(
        "Where the linear model's torque through a mesh reverses, the clearance changes "
        "element 4's response by more than 5 % (median over those points), and by less "
        "where no torque reverses",
        f"median |change| of element 4's speed peak-to-peak: {100 * med_r:.1f} % at the "
        f"{len(rev)} points with a reversal, {100 * med_n:.1f} % at the {len(non)} without; "
        f"largest {100 * float(ch.sync_p2p_change.abs().max()):.0f} %",
        bool(med_r > 0.05 and med_n < med_r)))
    i3 = t[t.mesh == "i3"]
    if len(i3):
        share = float((i3.contact_loss_fraction > 0.01).mean())
        out.append(Finding(
            "On the dual lay-shaft the second lay-shaft's final-drive pair (i3, no mean "
            "torque) loses contact at nearly every operating point (90 % or more): it "
            "rattles, or floats in its clearance where nothing holds it on a flank (no "
            "drag torque modelled)",
            f"i3 loses contact more than 1 % of the time at {100 * share:.0f} % of "
            f"{len(i3)} points: rattles (impacts) at {100 * float(rattles(i3).mean()):.0f} %, "
            f"floats without an impact at {100 * float(floats(i3).mean()):.0f} %; mean "
            f"rattle index {float(i3.rattle_index_w.mean()):.3g} W",
            bool(share >= 0.9)))
    lin = i1[i1.damper == "linear"].set_index(["model", "engine", "gear", "speed_rad_s"])
    parts, better = [], []
    for d in sorted(set(i1.damper) - {"linear"}):
        nl = i1[i1.damper == d].set_index(["model", "engine", "gear", "speed_rad_s"])
        r_lin = float(lin.rattle_index_w.sum())
        r_nl = float(nl.rattle_index_w.sum())
        parts.append(f"{d}: {r_nl / r_lin:.2f} x" if r_lin > 0 else f"{d}: n/a")
        better.append(r_nl < r_lin)
    if parts:
        out.append(Finding(
            "The paper's nonlinear dampers (alt1-alt4) reduce the engaged mesh's rattle "
            "over the operating range compared with the linear damper (summed rattle "
            "index)",
            "summed i1 rattle index relative to the linear damper: " + ", ".join(parts),
            bool(all(better))))
    return out


def _findings(rmap: pd.DataFrame, study: pd.DataFrame) -> list[Finding]:
    out = []
    op = rmap[(rmap.gear == 4) & (rmap.speed_rad_s == 100.0) & (rmap.engine == "inline4")]
    single = op[op.model == "single"].iloc[0]
    dual = op[op.model == "dual"].iloc[0]
    out.append(Finding(
        "At the paper's operating point the linear model's torque reverses in gear meshes "
        "(issue 10's premise): the single lay-shaft's engaged mesh, the dual lay-shaft's "
        "second lay-shaft path",
        f"single: engaged-mesh minimum {single['engaged_mesh_min_torque_nm']:.1f} N m, "
        f"reversing: {single['reversing'] or 'none'}; dual: reversing: "
        f"{dual['reversing'] or 'none'}",
        ("i1" in single["reversing"]) and ("i3" in dual["reversing"])))
    share = (rmap.reversing.str.contains("i1")).groupby(rmap.model).mean()
    worst = rmap.loc[rmap.engaged_mesh_min_torque_nm.idxmin()]
    out.append(Finding(
        "Torque reversal of the engaged mesh is confined to a small part of the operating "
        "range (gears 1-6, 60-600 rad/s, three engines; below a quarter of the points)",
        "share of the points where i1 reverses: " + ", ".join(
            f"{m} {100 * v:.0f} %" for m, v in share.items()) + f"; lowest minimum "
        f"{worst.engaged_mesh_min_torque_nm:.0f} N m ({worst.model}, gear {worst.gear}, "
        f"{worst.engine}, {worst.speed_rad_s:g} rad/s)",
        bool(share.max() < 0.25)))
    lin = study[study.damper == "linear"]
    i4 = lin[(lin.engine == "inline4")]
    rat = i4[i4.mesh == "i1"]
    out.append(Finding(
        "With 1 mrad of backlash the engaged mesh rattles at the operating point with the "
        "inline 4 (linear damper)",
        "; ".join(f"{r.model}: contact lost {100 * r.contact_loss_fraction:.1f} % of the "
                  f"time, {r.impacts_per_s:.0f} impacts/s, rattle index "
                  f"{r.rattle_index_w:.3g} W" for r in rat.itertuples()),
        bool((rat.contact_loss_fraction > 0.01).any()), headline=True))
    diff = []
    for r in lin.drop_duplicates(["model", "engine"]).itertuples():
        diff.append((r.model, r.engine,
                     r.sync_speed_p2p_rad_s / r.closed_mesh_sync_speed_p2p_rad_s - 1.0))
    out.append(Finding(
        "Where a mesh on the synchronizer's path loses contact, the linear result for the "
        "synchronizer is not valid: on the dual lay-shaft the clearances (i1 and the "
        "second lay-shaft's pair i3, whose path has zero mean torque and which loses "
        "contact) change element 4's response by more than 5 %",
        "element-4 speed p2p with 1 mrad backlash against the same meshes closed "
        "(linear damper): " + ", ".join(
            f"{m}/{e} {100 * d:+.1f} %" for m, e, d in diff),
        bool(any(m == "dual" and abs(d) > 0.05 for m, _, d in diff))))
    nl = study[(study.damper != "linear") & (study.engine == "inline4") & (study.mesh == "i1")]
    quiet = nl[nl.contact_loss_fraction <= 0.01]
    out.append(Finding(
        "The paper's nonlinear dampers (alt1-alt4) change the rattle of the engaged mesh at "
        "the operating point (inline 4)",
        "; ".join(f"{r.model}/{r.damper}: contact lost {100 * r.contact_loss_fraction:.1f} %,"
                  f" {r.impacts_per_s:.0f} impacts/s" for r in nl.itertuples()),
        bool(len(quiet) > 0)))
    return out
