"""Report section beyond the paper: a global sensitivity study over the paper's own ranges.

The paper's abstract concludes that the torsional damper stiffness K1 has the strongest
influence on the forced vibration. Its parametric studies vary one parameter at a time
around one operating point; here K1, C1 and the gear ratio i1 vary together over the
ranges the paper studies, thousands of designs in a few batched calls.
"""

from __future__ import annotations

import numpy as np

from ...linear.design_sweep import DesignSpace, Dimension, Scale, design_sweep
from ...parameters import operating_point
from ...plotting.layout import fixed_margins
from ..document import Figure, Finding, ReportContext, Section, Table
from .robustness import attach

N_DESIGNS = 4096


def build(ctx: ReportContext) -> Section:
    """Latin-hypercube sweep of K1, C1, i1 for both models; Spearman sensitivities."""
    op = operating_point()
    k1, c1 = op["K1_values_n_m_per_rad"], op["C1_values_n_m_s_per_rad"]
    space = DesignSpace((
        Dimension("K1", min(k1), max(k1), Scale.LOG),
        Dimension("C1", min(c1), max(c1)),
        Dimension("i1", 0.69, 3.9),
    ))
    sec = Section("design-sweep", "Beyond the paper: which parameter matters most?")
    sec.paragraphs.append(
        f"{N_DESIGNS} designs per model (Latin hypercube, seed 0): K1 from {min(k1):g} to "
        f"{max(k1):g} N m/rad (log), C1 from {min(c1):g} to {max(c1):g} N m s/rad, i1 from "
        "0.69 to 3.9 (sixth to first gear), all at once rather than one at a time, on the "
        f"grounded model with the {op['engine']} engine at {op['engine_speed_rad_s']:g} rad/s "
        f"and {op['mean_torque_nm']:g} N m. The metric is the peak-to-peak acceleration of "
        "the synchronizer (element 4); sensitivity is the Spearman rank correlation, which "
        "ranks monotone influences whatever their scale. Also computed: the worst case over "
        "engine speeds 50-400 rad/s (an upper bound 2 sum_k |a_k| of the peak-to-peak). "
        "The same study runs from the command line: dctvib sweep --vary K1=500:50000:log "
        "--vary C1=0:10 --vary i1=0.69:3.9 --speed-range 50:400:20, optionally on a dask "
        "cluster (--scheduler).")
    metric = "synchronizer_acceleration_p2p_rad_s2"
    rows = []
    figs = []
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(11, 6.2))
    for r, model in enumerate(("single", "dual")):
        res = design_sweep(model, space, N_DESIGNS, params=ctx.params, gear=op["gear"],
                           engine=op["engine"], speed=op["engine_speed_rad_s"],
                           torque=op["mean_torque_nm"],
                           speed_range=np.linspace(50.0, 400.0, 20), seed=0)
        for m in (metric, "synchronizer_acceleration_bound_max_rad_s2"):
            sens = res.sensitivity(m)
            for row in sens.itertuples():
                rows.append({"model": model, "metric": m, "parameter": row.parameter,
                             "spearman_rho": row.spearman_rho})
        sens = res.sensitivity(metric)
        top = sens.iloc[0]
        sec.findings.append(attach(ctx, Finding(
            f"Paper (abstract): the torsional damper stiffness K1 has the strongest influence "
            f"on the forced vibration ({model} lay-shaft, operating point).",
            "Spearman rank correlation with the synchronizer's peak-to-peak acceleration: "
            + ", ".join(f"{p.parameter} {p.spearman_rho:+.2f}" for p in sens.itertuples())
            + f"; range {res.metrics[metric].min():.3g}-{res.metrics[metric].max():.3g} "
              "rad/s^2 (shipped set).",
            bool(top.parameter == "K1")), f"design_k1_strongest_{model}"))
        res.plot(metric, axes=axes[r])
        for ax in axes[r]:
            ax.set_title(f"{model} lay-shaft", fontsize=9)
        figs.append(res)
    fixed_margins(fig, left=0.75, right=0.25, bottom=0.70, top=0.40, wspace=0.75, hspace=0.85)
    import pandas as pd

    sec.tables.append(Table("design_sweep_sensitivity",
                            "Spearman rank correlation of each parameter with the "
                            "synchronizer's motion (4096 designs per model)",
                            pd.DataFrame(rows)))
    sec.figures.append(Figure("design_sweep_scatter",
                              "Peak-to-peak synchronizer acceleration (rad/s^2) of every design "
                              "against K1, C1 and i1; top single, bottom dual lay-shaft.", fig))
    return sec


build.title = "Beyond the paper: design sweep"
