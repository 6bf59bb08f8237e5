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

from ...analysis.harmonic_balance import continue_speed, periodic_response
from ...excitation import engine
from ...parameters import operating_point
from ...presets import powertrain
from ...presets.dampers import DamperKind, damper, damper_system
from ..document import Figure, Finding, ReportContext, Section, Table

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
        pt = powertrain(model, params, gear=int(op["gear"]), grounded=True)
        K1 = float(pt.parameters.values["K1"])
        for kind in KINDS:
            d = damper(kind, K1)
            out[model, kind] = (d, periodic_response(
                damper_system(pt, d), eng, op["mean_torque_nm"], op["engine_speed_rad_s"]))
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
        f"{op['engine']}, gear {op['gear']}; grounded models (Eqs. 16-18) driven by Eq. 19, "
        "the nonlinearities acting about the neutral displacement as the paper assumes. "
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
    sec.findings.append(Finding(
        "The response of element 4 varies strongly across the nonlinear damper alternatives.",
        "; ".join(f"{m}: element-4 p2p angle from {nl[nl.model == m].angle_p2p_rad.min():.4g} "
                  f"to {nl[nl.model == m].angle_p2p_rad.max():.4g} rad (ratio {ratios[m]:.2f})"
                  for m in MODELS) + f" (strong: ratio >= {STRONG_VARIATION_RATIO:g}).",
        bool(all(v >= STRONG_VARIATION_RATIO for v in ratios.values()))))
    piv = table.pivot(index="damper", columns="model", values="angle_p2p_rad")
    piva = table.pivot(index="damper", columns="model", values="acceleration_p2p_rad_s2")
    lower = bool(((piv.dual < piv.single) & (piva.dual < piva.single)).all())
    sec.findings.append(Finding(
        "The dual lay-shaft layout transmits less of the engine harmonics to element 4 for "
        "every damper alternative.",
        "dual/single p2p angle: " + ", ".join(
            f"{k} {piv.dual[k] / piv.single[k]:.3f}" for k in piv.index)
        + "; acceleration: " + ", ".join(
            f"{k} {piva.dual[k] / piva.single[k]:.3f}" for k in piva.index) + ".", lower))
    sec.findings.append(Finding(
        "Every steady state found is converged and stable.",
        f"largest residual {table.residual.max():.2g}, harmonics {table.harmonics.min()}-"
        f"{table.harmonics.max()}, {int(table.stable.sum())}/{len(table)} stable.",
        bool(table.stable.all())))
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

    K1 = float(powertrain("single", params, grounded=True).parameters.values["K1"])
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
    fig.tight_layout()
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
    fig.tight_layout()
    return fig


def _curves(params: str):
    import matplotlib.pyplot as plt

    op = operating_point()
    eng = engine(op["engine"])
    rows = []
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, model in zip(axes, MODELS, strict=True):
        pt = powertrain(model, params, gear=int(op["gear"]), grounded=True)
        K1 = float(pt.parameters.values["K1"])
        for j, kind in enumerate(KINDS):
            res = continue_speed(damper_system(pt, damper(kind, K1)), eng,
                                 op["mean_torque_nm"], *CURVE_RANGE_RAD_S,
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
    fig.tight_layout()
    return fig, pd.concat(rows, ignore_index=True)
