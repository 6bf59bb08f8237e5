"""Report section: the unknown phases of the engine orders (a model-form alternative).

Table 2 gives no phases; the paper and dctvib use zero. Here every relative phase is swept
(:func:`dctvib.calibration.model_forms.phase_ranges`) and the range of element 4's
peak-to-peak is shown for the three engines and both transmissions.
"""

from __future__ import annotations

import pandas as pd

from ...calibration.model_forms import phase_ranges
from ..document import Finding, ReportContext, Section, Table
from .robustness import attach


def build(ctx: ReportContext) -> Section:
    """Range of element 4's peak-to-peak over the engine-order phases."""
    sec = Section("engine-phases", "Engine-order phases: how much do they matter?")
    steps = 36
    ranges = phase_ranges(ctx.params, steps=steps)
    sec.paragraphs.append(
        "Eq. 15 with Table 2 gives amplitudes but no phases; zero phases are assumed "
        "elsewhere in this report. A common time shift changes every order's phase in "
        "proportion to its order, so the first order's phase is fixed at 0 and each other "
        f"phase takes {steps} values over a full turn (all combinations, one batched "
        "steady-state call per engine and model; grounded model at the paper's operating "
        "point).")
    df = pd.DataFrame([{"model": r.model, "engine": r.engine, "variants": r.n_variants,
                        "angle_p2p_zero_phase_rad": r.zero_phase_rad,
                        "angle_p2p_min_rad": r.min_rad, "angle_p2p_max_rad": r.max_rad,
                        "angle_relative_spread": r.relative_spread,
                        "acceleration_p2p_zero_phase_rad_s2": r.acceleration_zero_phase_rad_s2,
                        "acceleration_p2p_min_rad_s2": r.acceleration_min_rad_s2,
                        "acceleration_p2p_max_rad_s2": r.acceleration_max_rad_s2}
                       for r in ranges])
    sec.tables.append(Table("engine_phase_ranges", "Element 4 peak-to-peak over the "
                            "engine-order phases", df))
    by = {(r.model, r.engine): r for r in ranges}
    order_ok = all(by[(m, "inline4")].min_rad > by[(m, "inline6")].max_rad
                   and by[(m, "inline6")].min_rad > by[(m, "v8")].max_rad
                   for m in ("single", "dual"))
    dual_ok = all(by[("dual", e)].max_rad < by[("single", e)].min_rad
                  for e in ("inline4", "inline6", "v8"))
    worst = df.loc[df.angle_relative_spread.idxmax()]
    sec.findings.append(attach(ctx, Finding(
        "The engine ranking of Fig. 7 (inline four > inline six > V8 at element 4) and the "
        "dual-below-single comparison hold for every choice of the order phases.",
        f"Largest spread over phases: {100 * worst.angle_relative_spread:.2f} % of the "
        f"zero-phase angle peak-to-peak ({worst.model}, {worst.engine}); the engine ranges "
        f"{'do not overlap' if order_ok else 'overlap'}, and the dual's range lies "
        f"{'below' if dual_ok else 'not entirely below'} the single's for every engine "
        "(shipped set).",
        bool(order_ok and dual_ok)), "phases_ranking_dual"))
    return sec


build.title = "Engine-order phases: how much do they matter?"
