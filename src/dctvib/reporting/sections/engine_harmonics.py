"""Report section: the engines of Table 2 and paper Fig. 6 (torque over one engine cycle)."""

from __future__ import annotations

import pandas as pd

from ...excitation import ENGINES
from ...findings.all_verdicts import INDEPENDENT
from ...plotting.layout import fixed_margins
from ..document import Figure, Finding, ReportContext, Section, Table


def engine_table(n_points: int = 2881) -> pd.DataFrame:
    """Table 2 with the extremes of T_E / T_E0 over one cycle (percent, Eq. 15)."""
    rows = []
    for e in ENGINES.values():
        _, pct = e.cycle_torque_percent(n_points)
        rows.append({"engine": e.name,
                     "orders": ", ".join(f"{n:g}" for n in e.orders),
                     "amplitudes": ", ".join(f"{a:g}" for a in e.amplitudes),
                     "fundamental_order": e.fundamental_order(),
                     "max_torque_percent": float(pct.max()),
                     "min_torque_percent": float(pct.min()),
                     "fluctuation_p2p_percent": float(pct.max() - pct.min())})
    return pd.DataFrame(rows)


def build(ctx: ReportContext) -> Section:
    """Table 2 and Fig. 6."""
    import matplotlib.pyplot as plt

    from ...plotting.steady_state import plot_engine_torque

    sec = Section("engine-harmonics", "Engine harmonics: Table 2 and Fig. 6")
    sec.paragraphs.append(
        "Eq. 15: T_E = T_E0 (1 + sum_k A_k sin(n_k theta_1)), orders n_k per crankshaft "
        "revolution and amplitudes A_k as fractions of the mean torque (Table 2, all phases "
        "zero). Fig. 6 shows the instantaneous torque as a percentage of the mean over one "
        "four-stroke cycle (two revolutions).")
    df = engine_table()
    sec.tables.append(Table("table2_engines", "Paper Table 2 and the torque extremes over "
                            "one engine cycle (% of mean)", df))
    fig, ax = plt.subplots(figsize=(7, 3.8))
    plot_engine_torque(list(ENGINES.values()), axes=ax)
    ax.set_title("Instantaneous engine torque as a percent of mean torque")
    fixed_margins(fig, left=0.90, right=1.10, bottom=0.65, top=0.45)
    sec.figures.append(Figure("fig6_engine_torque", "Paper Fig. 6: engine torque over one "
                              "engine cycle, % of mean torque (Eq. 15).", fig))
    fl = dict(zip(df.engine, df.fluctuation_p2p_percent, strict=True))
    sec.findings.append(Finding(
        "The inline four has the largest torque fluctuation, the V8 the smallest (Fig. 6).",
        "Peak-to-peak torque over a cycle: " + ", ".join(
            f"{k} {v:.0f} %" for k, v in fl.items()) + " of the mean.",
        bool(fl["inline4"] > fl["inline6"] > fl["v8"]), INDEPENDENT))
    sec.findings.append(Finding(
        "With Table 2's amplitudes the instantaneous torque of the inline four and six "
        "reverses sign during the cycle (dctvib observation, no verdict).",
        "Minimum torque: " + ", ".join(f"{r.engine} {r.min_torque_percent:.0f} %"
                                       for r in df.itertuples()) + " of the mean.",
        None))
    return sec


build.title = "Engine harmonics: Table 2 and Fig. 6"
