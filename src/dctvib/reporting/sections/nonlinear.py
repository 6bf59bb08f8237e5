"""Report section: nonlinear torsional dampers (paper Eqs. 20-21, Figs. 12-13).

The paper's four damper alternatives (assumed values: :mod:`dctvib.presets.dampers`)
at the operating point of its parametric studies, by harmonic balance on the grounded
models, with the damper laws over their steady-state cycle (Fig. 12), the response
of element 4 (Fig. 13), the peak-to-peak table behind it, the paper's findings
checked, and response curves over engine speed against the linear damper.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...excitation import engine
from ...nonlinear.harmonic_balance import continue_speed, periodic_response
from ...parameters import operating_point
from ...plotting.layout import fixed_margins
from ...presets import powertrain
from ...presets.dampers import DamperKind, damper, damper_system
from ..document import Figure, Finding, ReportContext, Section, Table
from .robustness import attach

#: Alternatives shown, and the speed range (rad/s) and points of the response curves.
KINDS = (DamperKind.LINEAR, DamperKind.ALT1, DamperKind.ALT2, DamperKind.ALT3,
         DamperKind.ALT4)
CURVE_RANGE_RAD_S = (60.0, 160.0)
CURVE_POINTS = 21
CURVE_HARMONICS = 32
#: "Strong variation": the largest element-4 peak-to-peak angle at least this many times
#: the smallest, over the alternatives.
STRONG_VARIATION_RATIO = 1.2
MODELS = ("single", "dual")


def solve_all(params: str):
    """Periodic steady states at the paper's operating point: {(model, kind): result}."""
    op = operating_point()
    eng = engine(op["engine"])
    out = {}
    for model in MODELS:
        pt = powertrain(model, params, gear=int(op["gear"]), vehicle="grounded")
        K1 = float(pt.parameters.values["K1"])
        for kind in KINDS:
            d = damper(kind, K1)
            out[model, kind] = (d, periodic_response(
                damper_system(pt,
                              d), eng, speed=op["engine_speed_rad_s"], torque=op["mean_torque_nm"]))
    return out


def mean_torque_table(results, params: str) -> pd.DataFrame:
    """Element 4's angle peak-to-peak with the mean torque applied (Eq. 15) and without
    (Eq. 19 alone), per model and damper; ``results`` from :func:`solve_all` (the default
    form) supplies one of the two."""
    op = operating_point()
    eng = engine(op["engine"])
    rows = []
    for model in MODELS:
        pt = powertrain(model, params, gear=int(op["gear"]), vehicle="grounded")
        for kind in KINDS:
            d, r = results[model, kind]
            default = bool(r.meta.get("include_mean", False))
            other = periodic_response(damper_system(pt, d), eng, speed=op["engine_speed_rad_s"],
                                      torque=op["mean_torque_nm"], include_mean=not default)
            by = {default: r, not default: other}
            k = r.dof("synchronizer")
            w, wo = by[True], by[False]
            rows.append({"model": model, "damper": kind.value, "default_includes_mean": default,
                         "angle_p2p_with_mean_rad": float(w.angle_p2p_rad[k]),
                         "angle_p2p_without_mean_rad": float(wo.angle_p2p_rad[k]),
                         "change_percent": 100 * float(w.angle_p2p_rad[k]
                                                       / wo.angle_p2p_rad[k] - 1),
                         "acceleration_p2p_with_mean_rad_s2":
                             float(w.acceleration_p2p_rad_s2[k]),
                         "acceleration_p2p_without_mean_rad_s2":
                             float(wo.acceleration_p2p_rad_s2[k]),
                         "mean_twist_with_mean_rad": float(-w.twist_harmonics[
                             w.couplings.index("K1"), 0].real) if "K1" in w.couplings
                         else float("nan"),
                         "stable_with_mean": bool(w.stable),
                         "stable_without_mean": bool(wo.stable)})
    return pd.DataFrame(rows)


def _form_findings(mt: pd.DataFrame) -> dict:
    """The two nonlinear findings under each form: {form: (strong, dual_below, ratios)}."""
    out = {}
    for form, col in (("with mean torque", "angle_p2p_with_mean_rad"),
                      ("Eq. 19 alone", "angle_p2p_without_mean_rad")):
        nl = mt[mt.damper != "linear"]
        ratios = {m: float(nl[nl.model == m][col].max() / nl[nl.model == m][col].min())
                  for m in MODELS}
        piv = mt.pivot(index="damper", columns="model", values=col)
        out[form] = (all(v >= STRONG_VARIATION_RATIO for v in ratios.values()),
                     bool((piv.dual < piv.single).all()), ratios)
    return out


def p2p_table(results) -> pd.DataFrame:
    """Element 4's peak-to-peak values per model and alternative (paper Fig. 13)."""
    rows = []
    for (model, kind), (d, r) in results.items():
        k = r.dof("synchronizer")
        rows.append({"model": model, "damper": kind.value, "damper_description": d.description,
                     "angle_p2p_rad": r.angle_p2p_rad[k],
                     "velocity_p2p_rad_s": r.velocity_p2p_rad_s[k],
                     "acceleration_p2p_rad_s2": r.acceleration_p2p_rad_s2[k],
                     "method": r.method, "harmonics": r.harmonics, "residual": r.residual,
                     "stable": r.stable})
    return pd.DataFrame(rows)


def build(ctx: ReportContext) -> Section:
    """Figs. 12-13, the peak-to-peak table, the findings, response curves over speed."""
    sec = Section("nonlinear-dampers", "Nonlinear torsional dampers: Figs. 12 and 13")
    op = operating_point()
    sec.paragraphs.append(
        "The paper replaces the linear damper K1 by four alternatives (Fig. 12): (1) the "
        "piecewise stiffness of Eq. 20, (2) symmetric and (3) asymmetric hysteresis (Eq. 21) "
        "and (4) both. It gives no values; dctvib assumes k1a = K1 and k1b = K1/2 (Eq. 20 in "
        "theta_1 - theta_2), H1 = H2 = 10 N m (alt2), H1 = 10 N m and H2 = 20 N m (alt3, "
        "alt4), C1 unchanged, corners smoothed over 2 mrad, hysteresis velocity smoothing "
        "1 rad/s. Eq. 21 lost its operators in the text; dctvib's reading is "
        "T_H = tanh(v / v_e) [H1/4 (1 + tanh((x - phi1)/x_e)) + H2/4 (1 - tanh((x + phi2)/"
        "x_e))], with x = theta_1 - theta_2 and v = theta_2' - theta_1': a friction torque "
        "opposing relative motion whose loop height is H1 in the positive and H2 in the "
        "negative region of the relative displacement (phi1 = phi2 = 0 here). "
        f"Operating point: {op['mean_torque_nm']:g} N m, {op['engine_speed_rad_s']:g} rad/s, "
        f"{op['engine']}, gear {op['gear']}; grounded models (Eqs. 16-18). Default model "
        "form (dctvib's, physically complete): for the dampers with stages (alt1, alt4) the "
        "mean engine torque acts too (Eq. 15), so the static wind-up T_E0 / k1a = "
        f"{op['mean_torque_nm']:g} N m / K1 selects the stage the oscillation runs in; the "
        "others are driven by Eq. 19 about the neutral displacement, as the paper assumes "
        "for all four (the mean changes nothing for a linear spring or the alt2 "
        "hysteresis). The table 'fig13_mean_torque_effect' compares both forms. "
        "Periodic steady states by harmonic balance (AFT, exact Jacobian, harmonics raised "
        "until the peak-to-peak values change by < 1e-5), stability from Floquet "
        "multipliers.")
    results = solve_all(ctx.params)
    ctx.cache["nonlinear_results"] = results
    table = p2p_table(results)
    sec.tables.append(Table("fig13_element4_p2p",
                            "Paper Fig. 13: peak-to-peak response of element 4 per damper "
                            "alternative (harmonic balance, grounded models)", table))
    sec.figures.append(Figure("fig12_damper_laws",
                              "Paper Fig. 12: damper torque (engine-to-clutch sense) against "
                              "relative displacement theta_1 - theta_2 over the steady-state "
                              "cycle at the operating point (single lay-shaft); bottom row "
                              "without the linear K1 spring, showing each hysteresis loop.",
                              _figure12(results, ctx.params)))
    sec.figures.append(Figure("fig13_element4_response",
                              "Paper Fig. 13: steady-state angle of element 4 over one period "
                              "for each alternative, single and dual lay-shaft side by side.",
                              _figure13(results)))
    # -- findings ----------------------------------------------------------------------
    nl = table[table.damper != "linear"]
    ratios = {m: float(nl[nl.model == m].angle_p2p_rad.max() / nl[nl.model == m]
                       .angle_p2p_rad.min()) for m in MODELS}
    sec.findings.append(attach(ctx, Finding(
        "The response of element 4 varies strongly across the nonlinear damper alternatives.",
        "; ".join(f"{m}: element-4 p2p angle from {nl[nl.model == m].angle_p2p_rad.min():.4g} "
                  f"to {nl[nl.model == m].angle_p2p_rad.max():.4g} rad (ratio {ratios[m]:.2f})"
                  for m in MODELS) + f" (strong: ratio >= {STRONG_VARIATION_RATIO:g}).",
        bool(all(v >= STRONG_VARIATION_RATIO for v in ratios.values()))),
        "nonlinear_strong_variation"))
    piv = table.pivot(index="damper", columns="model", values="angle_p2p_rad")
    piva = table.pivot(index="damper", columns="model", values="acceleration_p2p_rad_s2")
    lower = bool(((piv.dual < piv.single) & (piva.dual < piva.single)).all())
    sec.findings.append(attach(ctx, Finding(
        "The dual lay-shaft layout transmits less of the engine harmonics to element 4 for "
        "every damper alternative.",
        "dual/single p2p angle: " + ", ".join(
            f"{k} {piv.dual[k] / piv.single[k]:.3f}" for k in piv.index)
        + "; acceleration: " + ", ".join(
            f"{k} {piva.dual[k] / piva.single[k]:.3f}" for k in piva.index) + ".", lower),
        "nonlinear_dual_below"))
    sec.findings.append(attach(ctx, Finding(
        "Every steady state found is converged and stable.",
        f"largest residual {table.residual.max():.2g}, harmonics {table.harmonics.min()}-"
        f"{table.harmonics.max()}, {int(table.stable.sum())}/{len(table)} stable.",
        bool(table.stable.all())), "nonlinear_stable"))
    # -- the mean torque: with (Eq. 15) and without (Eq. 19) ---------------------------
    mt = mean_torque_table(results, ctx.params)
    sec.tables.append(Table("fig13_mean_torque_effect",
                            "Element 4 peak-to-peak with the mean engine torque applied "
                            "(Eq. 15) and without (Eq. 19 alone), per damper; the default "
                            "form is marked", mt))
    forms = _form_findings(mt)
    big = mt.loc[mt.change_percent.abs().idxmax()]
    K1 = float(powertrain("single", ctx.params, vehicle="grounded").parameters.values["K1"])
    sec.paragraphs.append(
        "How much the mean torque changes Figs. 12-13: the largest change of element 4's "
        f"angle peak-to-peak is {big.change_percent:+.1f} % ({big.model}, {big.damper}); "
        "with the mean torque alt1 and alt4 sit at a mean theta_1 - theta_2 of "
        + ", ".join(f"{r.model} {r.damper} {r.mean_twist_with_mean_rad:.4f} rad"
                    for r in mt[mt.damper.isin(("alt1", "alt4"))].itertuples())
        + f" against the static wind-up T_E0 / k1a = {op['mean_torque_nm'] / K1:.4f} rad "
        "(single lay-shaft, k1a = K1): the oscillation still reaches the soft stage k1b, "
        "which pulls the mean position back, but a larger part of each cycle runs on the "
        "stiff stage than about the neutral position, and the period mean of the damper "
        "torque carries exactly T_E0. The hysteresis-only alternatives barely change (alt2 "
        "not at all: its loop does not depend on the position). The mean torque has a "
        "static solution here "
        "because the grounded model's K is non-singular; the full model with a free vehicle "
        "has a rigid-body mode and no periodic steady state (the harmonic balance refuses "
        "it).")
    for key, idx, text in (("strong_variation", 0, "The response of element 4 varies "
                                                   "strongly across the nonlinear damper "
                                                   "alternatives"),
                           ("dual_below", 1, "The dual lay-shaft transmits less to element "
                                             "4 for every damper alternative")):
        f19 = forms["Eq. 19 alone"]
        sec.findings.append(attach(ctx, Finding(
            f"{text}, with Eq. 19 alone (no mean torque: the paper's form).",
            f"largest/smallest single {f19[2]['single']:.2f}, dual {f19[2]['dual']:.2f} "
            "(shipped set).", bool(f19[idx])), f"nonlinear_{key}_eq19"))
    dep = [t for t, i in (("strong variation", 0), ("dual below single", 1))
           if forms["with mean torque"][i] != forms["Eq. 19 alone"][i]]
    sec.findings.append(Finding(
        "Which nonlinear conclusions depend on the mean-torque model form (dctvib "
        "observation, shipped set; the ensemble counts are in the findings above).",
        ("Depend on the form: " + ", ".join(dep) if dep else
         "Neither conclusion depends on the form") + "; largest change of a peak-to-peak "
        f"{big.change_percent:+.1f} % ({big.model}, {big.damper}).", None))
    # -- response curves over speed --------------------------------------------------
    fig, curves = _curves(ctx.params)
    sec.tables.append(Table("nonlinear_response_curves",
                            "Element 4 peak-to-peak angle over engine speed by "
                            "continuation, per damper alternative", curves))
    sec.figures.append(Figure("nonlinear_response_curves",
                              "Element 4 peak-to-peak angle against engine speed "
                              f"(pseudo-arc-length continuation, H = {CURVE_HARMONICS}), "
                              "nonlinear alternatives (stable solid, unstable dashed) "
                              "against the linear damper (dotted).", fig))
    folds = curves[curves.turning_point]
    sec.findings.append(Finding(
        "Over 60-160 rad/s the alternatives shift and reshape the resonance of element 4 "
        "relative to the linear damper; folds (coexisting solutions, jumps) appear where "
        "listed.",
        "peak p2p angle (rad) and its speed (rad/s): " + "; ".join(
            f"{m}/{k}: {g.angle_p2p_rad.max():.4g} at "
            f"{g.speed_rad_s[g.angle_p2p_rad.idxmax()]:.1f}"
            for (m, k), g in curves.groupby(["model", "damper"]))
        + "; folds: " + (", ".join(f"{r.model}/{r.damper} {r.speed_rad_s:.1f} rad/s"
                                    for r in folds.itertuples()) or "none") + ".", None))
    return sec


build.title = "Nonlinear torsional dampers: Figs. 12 and 13"


def _figure12(results, params: str):
    """Top: damper torque in the engine-to-clutch sense, ``-T(twist)`` (N m), against
    theta_1 - theta_2 = -twist (rad); bottom: the same less the linear K1 spring, where
    the hysteresis loops are visible."""
    import matplotlib.pyplot as plt

    K1 = float(powertrain("single", params, vehicle="grounded").parameters.values["K1"])
    fig, axes = plt.subplots(2, 4, figsize=(14, 6.5))
    for j, kind in enumerate(KINDS[1:]):
        d, r = results["single", kind]
        s, v, T = r.coupling_history("K1", 1024)
        x, tq = -s, -T
        axes[0, j].plot(x, tq, color="C0")
        axes[0, j].set_title(f"alternative {kind.value[-1]}", fontsize=9)
        axes[1, j].plot(x, tq - K1 * x, color="C1")
        axes[1, j].set_xlabel("theta_1 - theta_2 (rad)")
        for ax in axes[:, j]:
            ax.axhline(0, color="0.8", lw=0.6)
            ax.axvline(0, color="0.8", lw=0.6)
    axes[0, 0].set_ylabel("damper torque (N m)")
    axes[1, 0].set_ylabel("torque - K1 (theta_1 - theta_2) (N m)")
    fixed_margins(fig, left=0.90, right=0.30, bottom=0.65, top=0.40, wspace=0.80, hspace=0.45)
    return fig


def _figure13(results):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, model in zip(axes, MODELS, strict=True):
        for kind in KINDS:
            _, r = results[model, kind]
            t, q, _, _ = r.time_history(512)
            k = r.dof("synchronizer")
            ax.plot(1e3 * t, q[k], ":" if kind is DamperKind.LINEAR else "-",
                    label=f"{kind.value} (p2p {r.angle_p2p_rad[k]:.4f} rad)")
        ax.set_title(f"{model} lay-shaft: element 4")
        ax.set_xlabel("time (ms)")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("angle of element 4 (rad)")
    fixed_margins(fig, left=0.85, right=0.20, bottom=0.65, top=0.45, wspace=0.25)
    return fig


def _curves(params: str):
    import matplotlib.pyplot as plt

    op = operating_point()
    eng = engine(op["engine"])
    rows = []
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, model in zip(axes, MODELS, strict=True):
        pt = powertrain(model, params, gear=int(op["gear"]), vehicle="grounded")
        K1 = float(pt.parameters.values["K1"])
        for j, kind in enumerate(KINDS):
            res = continue_speed(damper_system(pt, damper(kind, K1)), eng,
                                 *CURVE_RANGE_RAD_S, torque=op["mean_torque_nm"],
                                 n_points=CURVE_POINTS, harmonics=CURVE_HARMONICS,
                                 linear_system=pt.system)
            df = res.to_dataframe("synchronizer")
            df.insert(0, "damper", kind.value)
            df.insert(0, "model", model)
            rows.append(df)
            y = df.angle_p2p_rad.to_numpy()
            st = df.stable.to_numpy()
            if kind is DamperKind.LINEAR:
                ax.plot(df.speed_rad_s, y, ":", color="0.3", label="linear")
                continue
            ax.plot(df.speed_rad_s, np.where(st, y, np.nan), "-", color=f"C{j}",
                    label=kind.value)
            if (~st).any():
                ax.plot(df.speed_rad_s, np.where(~st, y, np.nan), "--", color=f"C{j}")
        ax.set_title(f"{model} lay-shaft")
        ax.set_xlabel("engine speed (rad/s)")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("element 4 p2p angle (rad)")
    fixed_margins(fig, left=0.85, right=0.20, bottom=0.65, top=0.45, wspace=0.25)
    return fig, pd.concat(rows, ignore_index=True)
