"""Report section: Campbell chart of each simplified model with the inline-four engine."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...linear.campbell import campbell
from ...parameters import operating_point
from ...plotting.layout import fixed_margins
from ...presets import powertrain
from ..document import Figure, Finding, ReportContext, Section, Table
from .robustness import attach

#: Engine speed range of the charts, rad/s (about 95 to 5700 rpm).
SPEED_RANGE_RAD_S = (10.0, 600.0)
N_SPEEDS = 400


def build(ctx: ReportContext) -> Section:
    """Campbell chart, order-resolved amplitude of element 4 and resonances crossed."""
    import matplotlib.pyplot as plt

    op = operating_point()
    sec = Section("campbell", "Campbell charts: engine orders against natural frequencies")
    sec.paragraphs.append(
        f"Engine speed swept from {SPEED_RANGE_RAD_S[0]:g} to {SPEED_RANGE_RAD_S[1]:g} rad/s "
        f"({N_SPEEDS} speeds, one batched solve per model) with the {op['engine']} engine at "
        f"{op['mean_torque_nm']:g} N m, gear {op['gear']}, vehicle grounded (Eqs. 16-19). "
        "Order n crosses a mode of damped natural frequency f at 2 pi f / n rad/s.")
    speeds = np.linspace(*SPEED_RANGE_RAD_S, N_SPEEDS)
    tables, near = [], []
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5), sharex=True)
    for col, model in enumerate(("single", "dual")):
        pt = powertrain(model, ctx.params, op["gear"], vehicle="grounded")
        res = campbell(pt.system, op["engine"], speeds, op["mean_torque_nm"])
        res.plot(axes=axes[:, col])
        axes[0, col].set_title(f"{model} lay-shaft, {op['engine']}, element 4")
        df = res.resonances()
        df.insert(0, "model", model)
        tables.append(df)
        w_op = op["engine_speed_rad_s"]
        rel = np.abs(df.speed_rad_s - w_op) / w_op
        if len(df):
            i = int(np.argmin(rel.to_numpy()))
            near.append((model, df.iloc[i], float(rel.iloc[i])))
    fixed_margins(fig, left=0.85, right=1.15, bottom=0.65, top=0.45, wspace=1.75, hspace=0.30)
    sec.tables.append(Table("campbell_resonances", "Resonances crossed between "
                            f"{SPEED_RANGE_RAD_S[0]:g} and {SPEED_RANGE_RAD_S[1]:g} rad/s "
                            "(engine order, mode, speed in rad/s and rpm)",
                            pd.concat(tables, ignore_index=True)))
    sec.figures.append(Figure("campbell_chart", "Campbell charts (top) and order-resolved "
                              "angle amplitude of element 4 (bottom), single (left) and dual "
                              "(right) lay-shaft.", fig))
    sec.findings.append(attach(ctx, Finding(
        "The paper's operating point (100 rad/s, inline four) lies close to a resonance: "
        "engine order 2 meets the second grounded mode within 10 % of the operating speed "
        "(a dctvib observation).",
        "; ".join(f"{m}: order {r.order:g} crosses mode {int(r['mode'])} "
                  f"({r.natural_frequency_hz:.1f} Hz, zeta {100 * r.damping_ratio:.1f} %) at "
                  f"{r.speed_rad_s:.1f} rad/s ({r.speed_rpm:.0f} rpm), {100 * d:.1f} % from "
                  "the operating speed" for m, r, d in near) + ".",
        bool(all(abs(d) <= 0.10 for _, _, d in near))), "campbell_order2_mode2"))
    return sec


build.title = "Campbell charts"
