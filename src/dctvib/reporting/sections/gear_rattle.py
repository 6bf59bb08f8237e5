"""Report section: gear meshes with backlash, torque reversal and rattle (beyond the paper).

The paper's meshes are rigid. dctvib checks, for every coupling and mesh of the linear
model, the minimum torque over the engine cycle (:mod:`dctvib.analysis.torque_reversal`):
where it goes below zero a real mesh with backlash separates. At the paper's operating
point it then simulates the meshes with a clearance (:mod:`dctvib.analysis.rattle`,
event-located contacts) for the three engines, both transmissions and the linear and
nonlinear dampers, and compares the synchronizer's (element 4) response with the linear
one. The clearance (1 mrad) and the ISO 6336 mesh stiffness are ASSUMED values
(:mod:`dctvib.presets.meshes`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...analysis.rattle import rattle
from ...analysis.torque_reversal import torque_reversal
from ...analysis.transient import operating_point as balance_point
from ...analysis.transient import powertrain_loads
from ...parameters import operating_point
from ...presets import powertrain
from ...presets.dampers import damper, damper_system
from ..document import Figure, Finding, ReportContext, Section, Table

MODELS = ("single", "dual")
ENGINES = ("inline4", "inline6", "v8")
DAMPERS = ("linear", "alt1", "alt2", "alt3", "alt4")
GEARS = (1, 2, 3, 4, 5, 6)
SPEEDS = (60.0, 100.0, 150.0, 200.0, 300.0, 450.0, 600.0)
BACKLASH_RAD = 1e-3
#: meshes given the clearance: the engaged pair, and on the dual lay-shaft also the
#: second lay-shaft's final-drive pair (its path carries no mean torque)
MESHES = {"single": ("i1",), "dual": ("i1", "i3")}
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
            pt = powertrain(model, params, gear, grounded=True)
            for eng in ENGINES:
                for w in SPEEDS:
                    r = torque_reversal(pt, eng, w, op["mean_torque_nm"])
                    d = r.as_dict()
                    rows.append({"model": model, "gear": gear, "engine": eng,
                                 "speed_rad_s": w,
                                 "engaged_mesh_min_torque_nm": d["i1"]["min_torque_nm"],
                                 "reversing": ", ".join(n for n in r.reversing
                                                        if n != "K1")})
    return pd.DataFrame(rows)


def rattle_study(params: str) -> tuple[pd.DataFrame, object]:
    """Rattle at the operating point: models x engines x dampers; the synchronizer's
    speed p2p with backlash against the linear flexible-mesh steady state."""
    op = operating_point()
    T0, W = op["mean_torque_nm"], op["engine_speed_rad_s"]
    rows = []
    example = None
    for model in MODELS:
        meshes = {m: {"backlash": BACKLASH_RAD} for m in MESHES[model]}
        pt = powertrain(model, params, 4, False, None, meshes)
        bal = balance_point(pt, T0, W, balance="incline")
        for eng in ENGINES:
            loads = powertrain_loads(pt, eng, T0, W, incline=bal.incline)
            for d in (DAMPERS if eng == DAMPER_ENGINE else ("linear",)):
                p2p = []
                s0 = damper_system(pt, damper(d, float(pt.parameters["K1"])))
                for closed in (False, True):
                    s = _closed_contacts(s0, MESHES[model]) if closed else s0
                    r = rattle(s, loads, DURATION_S, initial="periodic", sample_interval=2e-4)
                    keep = r.time_s >= SETTLE_S
                    p2p.append(float(np.ptp(r.speed_rad_s[keep, r.dofs.index(
                        "synchronizer")])))
                    if not closed:
                        res = r
                m = res.metrics(t_from=SETTLE_S)
                for _, row in m.iterrows():
                    rows.append({"model": model, "engine": eng, "damper": d,
                                 "mesh": row["coupling"],
                                 "contact_loss_fraction": row["contact_loss_fraction"],
                                 "impacts_per_s": row["impacts_per_s"],
                                 "max_impact_speed_rad_s": row["max_impact_speed_rad_s"],
                                 "rattle_index_w": row["rattle_index_w"],
                                 "sync_speed_p2p_rad_s": p2p[0],
                                 "closed_mesh_sync_speed_p2p_rad_s": p2p[1]})
                if model == "single" and eng == "inline4" and d == "linear":
                    example = res
    return pd.DataFrame(rows), example


def _closed_contacts(system, names):
    """The same system with the meshes' clearance set to zero: a permanently closed
    contact, linear, integrated by the same event-located kernel."""
    from dataclasses import replace

    from ...model import Backlash

    laws = list(system.laws)
    for nm in names:
        c = system.couplings.index(nm)
        law = laws[c]
        laws[c] = Backlash(0.0, law.contact_stiffness, law.contact_damping)
    return replace(system, laws=tuple(laws))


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
        f"dampers; metrics from {SETTLE_S:g} s to {DURATION_S:g} s.")
    rmap = reversal_map(ctx.params)
    study, example = rattle_study(ctx.params)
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
        tr = torque_reversal(powertrain("single", ctx.params, 4, grounded=True), "inline4",
                             100.0, 100.0)
        tr.plot(a2)
        a2.set_title("linear model: torque range of every element over the cycle")
        fig.tight_layout()
        sec.figures.append(Figure("gear_rattle", "Rattle of the engaged mesh and the "
                                  "linear model's torque ranges at the operating point", fig))
    sec.findings.extend(_findings(rmap, study))
    return sec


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
        bool((rat.contact_loss_fraction > 0.01).any())))
    diff = []
    for r in lin.drop_duplicates(["model", "engine"]).itertuples():
        diff.append((r.model, r.engine,
                     r.sync_speed_p2p_rad_s / r.closed_mesh_sync_speed_p2p_rad_s - 1.0))
    out.append(Finding(
        "Where a mesh on the synchronizer's path loses contact, the linear result for the "
        "synchronizer is not valid: on the dual lay-shaft the rattling second-lay-shaft "
        "pair (i3, zero mean torque) changes element 4's response by more than 5 %",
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
