"""Report section: transient simulation of the full models and the simplification check.

Runs the full single and dual lay-shaft models (Eqs. 1-13, 15) at the paper's operating
point (inline 4, T_E0 = 100 N m, 100 rad/s, fourth gear) with the incline solved so that the
mean engine torque balances the road load, and compares element 4's steady oscillation
order by order with the grounded model's linear steady state (Eqs. 16-19).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...findings.all_verdicts import INDEPENDENT
from ...plotting.layout import fixed_margins
from ...timedomain.transient.simplification import (
    NUMERICAL_TOL,
    SIMPLIFICATION_TOL,
    simplification_check,
)
from ..document import Figure, Finding, ReportContext, Section, Table
from .robustness import attach

MODELS = ("single", "dual")


def build(ctx: ReportContext) -> Section:
    """Transient figures of both models and the per-order simplification check."""
    import matplotlib.pyplot as plt

    sec = Section("transient", "Transient simulation and the simplified model")
    sec.paragraphs.append(
        "The full models (Eqs. 1-13 with the engine torque of Eq. 15 in its time form) are "
        "integrated for 10 s with an adaptive 8th-order Runge-Kutta method (DOP853, local "
        "tolerances 1e-10) from steady operation at 100 rad/s, every shaft pre-wound to the "
        "static torque distribution. The operating point balances: at 100 rad/s in fourth "
        "gear the road incline is solved (RoadLoad.balance_incline) so that the mean engine "
        "torque of 100 N m, reflected to the wheel, equals the road load of Eq. 13 at the "
        "wheel speed. After the start-up transients have died, the mean motion is removed "
        "and the complex amplitude of each engine order of element 4 (the synchronizer) is "
        "fitted by least squares over the last whole fundamental periods (about 1 s). These "
        "are compared with the linear steady state of the grounded model (Eqs. 16-19) and "
        "with the full model's own linear steady state, which separates the error of the "
        "simplification from the numerical one.")
    checks = [simplification_check(m, ctx.params) for m in MODELS]
    ctx.cache["simplification_checks"] = checks
    table = pd.concat([c.to_dataframe() for c in checks], ignore_index=True)
    ops = pd.DataFrame([{
        "model": c.model, "gear": c.gear, "mean_torque_nm": c.mean_torque_nm,
        "engine_speed_rad_s": c.engine_speed_rad_s, "wheel_speed_rad_s": c.wheel_speed_rad_s,
        "balancing_incline_rad": c.incline_rad, "duration_s": c.duration_s,
        "fit_from_s": c.fit_window_s[0], "fit_to_s": c.fit_window_s[1],
        "fit_residual_rad": c.fit_residual_rad, "solver": c.solver["method"],
        "solver_steps": c.solver["n_steps"], "solver_wall_s": c.solver["wall_s"]}
        for c in checks])
    sec.tables.append(Table("transient_operating_points",
                            "Balanced operating points of the transient runs", ops))
    sec.tables.append(Table("simplification_check",
                            "Element 4 per engine order: full model (simulated, and linear) "
                            "against the grounded model (amplitudes in rad)", table))
    for c in checks:
        fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
        c.result.plot(axes=axes)
        fixed_margins(fig, left=0.85, right=0.20, bottom=0.65, top=0.45, hspace=0.30)
        sec.figures.append(Figure(
            f"transient_{c.model}",
            f"{c.model} lay-shaft, full model: speeds of the engine, synchronizer and vehicle "
            "(rad/s) and the synchronizer's oscillation (angle minus its mean motion, rad) "
            "over 10 s from steady, pre-wound operation at the balanced point.", fig))
        fig2, axes2 = plt.subplots(1, 2, figsize=(10, 3.6),
                                   gridspec_kw={"width_ratios": [2, 1]})
        c.plot(axes=axes2)
        fixed_margins(fig2, left=0.95, right=0.20, bottom=0.65, top=0.40, wspace=1.10)
        sec.figures.append(Figure(
            f"simplification_{c.model}",
            f"{c.model} lay-shaft: element 4 over the last fundamental periods, simulated "
            "full model against the grounded model's steady state, and the per-order "
            "amplitudes.", fig2))
    worst = max(float(c.simplification_error.max()) for c in checks)
    worst_pred = max(float(c.predicted_simplification_error.max()) for c in checks)
    worst_num = max(float(c.numerical_error.max()) for c in checks)
    sec.findings.append(attach(ctx, Finding(
        "When the mean engine torque balances the vehicle's resistance, the grounded model "
        "(Eqs. 16-19) gives the synchronizer's steady oscillation of the full model.",
        f"Largest per-order difference, simulated full model vs grounded model: {worst:.2e} "
        f"(relative, acceptance {SIMPLIFICATION_TOL:g}); the exact linear theory of the full "
        f"model predicts {worst_pred:.2e}. "
        + "; ".join(f"{c.model}: " + ", ".join(
            f"order {o:g} {e:.2e}" for o, e in zip(c.orders, c.simplification_error,
                                                    strict=True)) for c in checks) + ".",
        bool(all(c.simplification_error.max() <= SIMPLIFICATION_TOL for c in checks))),
        "transient_simplification"))
    sec.findings.append(Finding(
        "The transient solver reproduces the full model's linear steady state.",
        f"Largest per-order difference simulated vs linear full model: {worst_num:.2e} "
        f"(acceptance {NUMERICAL_TOL:g}).",
        bool(worst_num <= NUMERICAL_TOL), INDEPENDENT))
    sec.paragraphs.append(_explanation(ctx, checks))
    return sec


build.title = "Transient simulation and the simplified model"


def _explanation(ctx: ReportContext, checks) -> str:
    """Why the full and grounded models differ, with this run's numbers."""
    from ...linear import modal_analysis
    from ...presets import powertrain

    c = checks[0]
    ratio = ", ".join(f"{abs(r):.2e} at order {o:g}" for o, r in
                      zip(c.orders, c.vehicle_ratio, strict=True))
    parts = []
    for c2 in checks:
        frac = c2.predicted_simplification_error / np.abs(c2.vehicle_ratio)
        lo, hi = f"{np.min(frac):.0%}", f"{np.max(frac):.0%}"
        parts.append(f"{c2.model} {lo}" + ("" if lo == hi else f" to {hi}"))
    share = ", ".join(parts)
    modes = []
    for c2 in checks:
        f_full = modal_analysis(powertrain(c2.model, ctx.params).system).frequency_hz
        f_grd = modal_analysis(powertrain(c2.model, ctx.params, vehicle="grounded").system
                               ).frequency_hz
        modes.append(f"{c2.model}: {f_full[1]:.2f} Hz full, {f_grd[0]:.2f} Hz grounded")
    return (
        "Why they differ at all: in the full model the vehicle is a finite inertia J6 behind "
        "the drive shafts (K5, C5), not ground. At an order's frequency w the vehicle follows "
        "the final drive by X6 / X5B = z5 / (z5 - J6 w^2), z5 = K5 + i w C5 (at these "
        "frequencies the shafts' damping w C5 dominates K5): here |X6 / X5B| = "
        f"{ratio}. The drive shafts' hold on the final drive is weakened by that fraction; "
        "element 4, which swings mostly with the lay-shaft against the engine side, feels "
        f"only part of it ({share} of |X6 / X5B|), which gives the few 1e-5 in the table. "
        "The low-frequency dynamics - the full model's rigid-body mode and the shuffle "
        "mode of the drivetrain on the drive shafts, against the vehicle in the full model "
        "and against ground in the grounded one ("
        + "; ".join(modes) + ") - lie far below the 32 Hz of order 2; they carry the mean "
        "motion and the start-up transient (the slow swing in the figures, decaying at about "
        "1.5 1/s), which the comparison removes by the trend fit and by waiting 9 s.")
