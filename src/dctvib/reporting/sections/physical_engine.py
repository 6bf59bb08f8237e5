"""Report section: Table 2 against slider-crank engines (gas pressure, reciprocating
inertia, firing order), their orders against speed and load, Table 2's inconsistency
in numbers, and the paper's Fig. 7 study repeated with the physical engines.

Everything is batched: one :meth:`PhysicalEngine.spectra` call per engine for the
speed-load grids and one steady-state call per transmission for Fig. 7.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...excitation import ENGINES
from ...excitation.slider_crank.presets import PHYSICAL_ENGINES, physical_engine
from ...findings.all_verdicts import INDEPENDENT
from ...linear.steady_state import steady_state
from ...parameters import load_parameter_set, operating_point
from ...plotting.layout import fixed_margins
from ...presets import powertrain
from ..document import Figure, Finding, ReportContext, Section, Table
from .robustness import attach

PAIRS = (("inline4", "si-inline4"), ("inline6", "si-inline6"), ("v8", "si-v8"))
MAIN = {"si-inline4": 2.0, "si-inline6": 3.0, "si-v8": 4.0, "diesel-inline6": 3.0}
SPEEDS = np.linspace(20.0, 650.0, 64)
MISFIRE = "si-inline4:misfire=1"


def _order_table(speed, torque) -> pd.DataFrame:
    rows = []
    for t2, name in PAIRS + ((None, "diesel-inline6"),):
        eng = physical_engine(name)
        s = eng.spectrum(speed, torque, max_order=16)
        ref = ENGINES[t2] if t2 else None
        for q, a, p in zip(s.orders, s.amplitude_ratio, s.phase_rad, strict=True):
            table2 = None
            if ref is not None:
                hit = [h.amplitude for h in ref.harmonics if h.order == q]
                table2 = hit[0] if hit else None
            if a > 1e-6 or table2:
                rows.append({"engine": name, "order": q, "amplitude_ratio": a,
                             "phase_rad": p, "table2_engine": t2 or "",
                             "table2_amplitude_ratio": np.nan if table2 is None else table2})
    return pd.DataFrame(rows)


def _speed_load(torques: dict) -> pd.DataFrame:
    rows = []
    for name in PHYSICAL_ENGINES:
        eng = physical_engine(name)
        b = eng.spectra(SPEEDS, torques[name], max_order=16)
        k = int(np.flatnonzero(np.isclose(b.orders, MAIN[name]))[0])
        for j, T in enumerate(b.mean_torque_nm):
            for i, w in enumerate(SPEEDS):
                rows.append({"engine": name, "order": MAIN[name], "mean_torque_nm": T,
                             "speed_rad_s": w, "amplitude_ratio": b.amplitude_ratio[i, j, k],
                             "peak_pressure_pa": b.peak_pressure_pa[j]})
    return pd.DataFrame(rows)


def _fig7(params: str, op: dict):
    names = [t2 for t2, _ in PAIRS] + list(PHYSICAL_ENGINES) + [MISFIRE]
    speed, torque = op["engine_speed_rad_s"], op["mean_torque_nm"]
    engines = [ENGINES[n] if n in ENGINES else
               physical_engine(n).engine_model(speed, torque) for n in names]
    ps = load_parameter_set(params)
    rows, results = [], {}
    for model in ("single", "dual"):
        pt = powertrain(model, ps, op["gear"], vehicle="grounded")
        res = steady_state(pt.system, engines, speed, torque)
        results[model] = res
        j = res.dof_index("synchronizer")
        for i, n in enumerate(names):
            rows.append({"model": model, "engine": n,
                         "angle_p2p_rad": res.angle_p2p_rad[i, j],
                         "velocity_p2p_rad_s": res.velocity_p2p_rad_s[i, j],
                         "acceleration_p2p_rad_s2": res.acceleration_p2p_rad_s2[i, j]})
    return pd.DataFrame(rows), results, names


def _speed_sweep(params: str, op: dict) -> pd.DataFrame:
    torque = op["mean_torque_nm"]
    eng = physical_engine("si-inline4")
    resolved = [eng.engine_model(w, torque) for w in SPEEDS]
    frozen = eng.engine_model(float(SPEEDS.mean()), torque)
    pt = powertrain("single", load_parameter_set(params), op["gear"], vehicle="grounded")
    j = pt.system.dof_index("synchronizer")
    out = {"speed_rad_s": SPEEDS}
    for col, e in (("resolved_angle_p2p_rad", resolved), ("frozen_angle_p2p_rad", frozen),
                   ("table2_angle_p2p_rad", ENGINES["inline4"])):
        out[col] = steady_state(pt.system, e, SPEEDS, torque).angle_p2p_rad[..., j]
    return pd.DataFrame(out)


def build(ctx: ReportContext) -> Section:
    """Table 2 vs slider-crank engines; Fig. 7 with them."""
    import matplotlib.pyplot as plt

    title = "Engines from first principles: Table 2 against slider-crank models"
    sec = Section("physical-engines", title)
    op = operating_point()
    speed, torque = op["engine_speed_rad_s"], op["mean_torque_nm"]
    sec.paragraphs.append(
        "Each cylinder's torque is (p - p_cc) A_p x'(theta) from a single-zone Wiebe "
        "cylinder pressure plus the reciprocating inertia -m_rec omega^2 x' x'' (varying "
        "inertia); cylinders are summed at their firing angles and the complex orders are "
        "taken over the 720 deg cycle, phases from cylinder 1's firing TDC. The gasoline "
        "engines share one 2.0 L / 4 cylinder (86 x 86 mm, CR 10, throttled); the diesel is "
        "the MWM-like 7.1 L six of openTorsion, fuel-controlled. Parameters and their "
        "provenance: src/dctvib/data/engines/*.toml. Mean torque is the indicated torque.")
    df = _order_table(speed, torque)
    sec.tables.append(Table("physical_engine_orders", f"Order amplitudes / mean torque at "
                            f"{speed:g} rad/s and {torque:g} N m, slider-crank model and "
                            "Table 2", df))
    # -- inconsistency of Table 2 ---------------------------------------------------------
    imep = 6.29e5
    same = {n: physical_engine(n) for n in ("si-inline4", "si-inline6", "si-v8")}
    spec = {n: e.spectrum(speed, imep * e.displacement_m3 / (4 * np.pi), max_order=16)
            for n, e in same.items()}
    r4 = {n: spec[n].amplitude(4) / spec[n].mean_torque_nm for n in ("si-inline4", "si-v8")}
    r12 = {n: spec[n].amplitude(12) / spec[n].mean_torque_nm for n in spec}
    sec.findings.append(Finding(
        "Table 2 is inconsistent: identical cylinders give the same order-4 ratio for any "
        "number of cylinders, but Table 2 has 0.7 for the inline four and 0.9 for the V8.",
        f"Same cylinder at IMEP {imep / 1e5:g} bar and {speed:g} rad/s: order 4 / mean "
        f"torque = {r4['si-inline4']:.4f} (inline four) and {r4['si-v8']:.4f} (V8), "
        f"difference {abs(r4['si-inline4'] - r4['si-v8']):.1e}; order 12 = "
        + ", ".join(f"{r12[n]:.4f} ({n})" for n in r12)
        + f". Table 2: 0.7 and 0.9 ({100 * (0.9 / 0.7 - 1):.0f} % apart). Table 2 also "
          f"omits the V8's order 12 ({r12['si-v8']:.3f}), larger than its order 16 "
          f"({spec['si-v8'].amplitude(16) / spec['si-v8'].mean_torque_nm:.3f}).",
        bool(abs(r4["si-inline4"] - r4["si-v8"]) < 1e-9 * r4["si-v8"]), INDEPENDENT))
    i4 = df[(df.engine == "si-inline4")].set_index("order")
    gas = physical_engine("si-inline4").spectrum(0.0, torque)
    sec.findings.append(Finding(
        "The paper's inline four (Table 2: orders 2, 4 at 1.8, 0.7) is close to a "
        "2.0 L gasoline four at the paper's operating point (within 20 %).",
        f"si-inline4 at {speed:g} rad/s, {torque:g} N m: order 2 = "
        f"{i4.loc[2.0, 'amplitude_ratio']:.3f}, order 4 = "
        f"{i4.loc[4.0, 'amplitude_ratio']:.3f}; gas torque alone "
        f"{gas.amplitude(2) / torque:.3f} and {gas.amplitude(4) / torque:.3f} (the inertia "
        f"order 2 at {speed:g} rad/s opposes the gas order 2).",
        bool(abs(i4.loc[2.0, "amplitude_ratio"] / 1.8 - 1) < 0.2
             and abs(i4.loc[4.0, "amplitude_ratio"] / 0.7 - 1) < 0.2), INDEPENDENT))
    # -- orders against speed and load ------------------------------------------------------
    torques = {}
    for n in PHYSICAL_ENGINES:
        full = physical_engine(n).full_load_torque_nm()
        torques[n] = np.array([0.25, 0.5, 1.0]) * full
    sl = _speed_load(torques)
    sec.tables.append(Table("physical_engine_speed_load", "Main order / mean torque against "
                            "speed and load (25, 50, 100 % of full-load torque)", sl))
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    table2_main = {"si-inline4": 1.8, "si-inline6": 1.2, "si-v8": 0.9}
    for ax, n in zip(axes.ravel(), PHYSICAL_ENGINES, strict=True):
        sub = sl[sl.engine == n]
        for T, g in sub.groupby("mean_torque_nm"):
            ax.plot(g.speed_rad_s, g.amplitude_ratio, label=f"{T:.0f} N m")
        if n in table2_main:
            ax.axhline(table2_main[n], color="k", ls="--", lw=0.8, label="Table 2")
        ax.set_title(f"{n}: order {MAIN[n]:g}")
        ax.set_ylabel("amplitude / mean torque (-)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("engine speed (rad/s)")
    fixed_margins(fig, left=0.85, right=0.20, bottom=0.65, top=0.45, wspace=0.70, hspace=0.50)
    sec.figures.append(Figure("physical_engine_speed_load", "Main engine order as a fraction "
                              "of the mean torque against speed at three loads; Table 2 "
                              "dashed.", fig))
    i4s = sl[(sl.engine == "si-inline4")]
    full4 = i4s[np.isclose(i4s.mean_torque_nm, torques["si-inline4"][-1])]
    kmin = full4.amplitude_ratio.idxmin()
    dz = sl[sl.engine == "diesel-inline6"]
    dz_lo = dz[np.isclose(dz.mean_torque_nm, torques["diesel-inline6"][0])]
    dz_hi = dz[np.isclose(dz.mean_torque_nm, torques["diesel-inline6"][-1])]
    sec.findings.append(Finding(
        "A fixed ratio table cannot hold over speed and load: the inertia order 2 of the "
        "inline four cancels much of its gas order 2 at high speed, and a fuel-controlled "
        "diesel's ratios grow as the load falls (dctvib observation).",
        f"si-inline4 at full load ({torques['si-inline4'][-1]:.0f} N m): order 2 / mean "
        f"from {full4.amplitude_ratio.iloc[0]:.2f} at {SPEEDS[0]:g} rad/s down to "
        f"{full4.amplitude_ratio.min():.2f} at {full4.speed_rad_s[kmin]:.0f} rad/s. "
        f"diesel-inline6 order 3 at {SPEEDS[0]:g} rad/s: "
        f"{dz_hi.amplitude_ratio.iloc[0]:.2f} at full load, "
        f"{dz_lo.amplitude_ratio.iloc[0]:.2f} at 25 %.",
        bool(full4.amplitude_ratio.min() < 0.5 * full4.amplitude_ratio.iloc[0]
             and dz_lo.amplitude_ratio.iloc[0] > dz_hi.amplitude_ratio.iloc[0]), INDEPENDENT))
    # -- speed-resolved spectrum against one frozen at the middle of the range -------------
    sweep = _speed_sweep(ctx.params, op)
    sec.tables.append(Table("physical_engine_speed_sweep", "Element 4 angle peak-to-peak "
                            "against speed (single lay-shaft, grounded, gear 4, 100 N m): "
                            "si-inline4 spectrum at every speed, frozen at the middle of the "
                            "range (as dctvib campbell / sweep-speed use it), and Table 2",
                            sweep))
    fig, ax = plt.subplots(figsize=(7, 3.8))
    for col, lab in (("resolved_angle_p2p_rad", "si-inline4, spectrum at each speed"),
                     ("frozen_angle_p2p_rad", f"si-inline4, frozen at {SPEEDS.mean():g} "
                                              "rad/s"),
                     ("table2_angle_p2p_rad", "inline4 (Table 2)")):
        ax.semilogy(sweep.speed_rad_s, sweep[col], label=lab)
    ax.set_xlabel("engine speed (rad/s)")
    ax.set_ylabel("element 4 angle p2p (rad)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fixed_margins(fig, left=0.85, right=0.20, bottom=0.65, top=0.25)
    sec.figures.append(Figure("physical_engine_speed_sweep", "Element 4 against engine "
                              "speed with the speed-dependent si-inline4 spectrum, the "
                              "spectrum frozen at one speed, and Table 2.", fig))
    rel = sweep.frozen_angle_p2p_rad / sweep.resolved_angle_p2p_rad - 1
    k = int(np.argmax(np.abs(rel)))
    sec.findings.append(Finding(
        "Freezing the physical engine's spectrum at one speed (what a fixed order table "
        "does; dctvib's campbell, sweep and sweep-speed take it at every speed) changes "
        "element 4's peak-to-peak over a speed range (dctvib observation, for the size of "
        "that approximation).",
        f"si-inline4, 100 N m, {SPEEDS[0]:g}-{SPEEDS[-1]:g} rad/s: frozen / resolved angle "
        f"p2p from {1 + rel.min():.3f} to {1 + rel.max():.3f} (largest deviation at "
        f"{sweep.speed_rad_s[k]:.0f} rad/s).", None))
    # -- Fig. 7 repeated ----------------------------------------------------------------------
    f7, results, names = _fig7(ctx.params, op)
    sec.tables.append(Table("fig7_physical_engines", "Paper Fig. 7 repeated: peak-to-peak "
                            "motion of element 4 (grounded model, gear 4, 100 rad/s, "
                            "100 N m), Table 2 and slider-crank engines", f7))
    fig, axes = plt.subplots(3, 2, figsize=(11, 7.5), sharex=True)
    for col, model in enumerate(("single", "dual")):
        results[model].plot(dof="synchronizer", revolutions=2.0, points=361,
                            axes=axes[:, col], labels=names,
                            title=f"{model} lay-shaft: element 4")
    fixed_margins(fig, left=1.10, right=0.20, bottom=1.25, top=0.45, wspace=1.10, hspace=0.30)
    sec.figures.append(Figure("fig7_physical_engines", "Paper Fig. 7 with Table 2 and the "
                              "slider-crank engines (phases from the engine).", fig))
    p = f7.set_index(["model", "engine"]).angle_p2p_rad
    rank = all(p[m, "si-inline4"] > p[m, "si-inline6"] > p[m, "si-v8"]
               for m in ("single", "dual"))
    sec.findings.append(attach(ctx, Finding(
        "Fig. 7's ranking (the four-cylinder engine gives the largest response of element "
        "4, the V8 the smallest) holds with the slider-crank engines.",
        "; ".join(f"{m}: angle p2p " + ", ".join(f"{n} {p[m, n]:.4g}" for n in names)
                  + " rad" for m in ("single", "dual")) + ".", bool(rank)),
        "physical_fig7_ranking"))
    mis = {m: p[m, MISFIRE] / p[m, "si-inline4"] for m in ("single", "dual")}
    sec.findings.append(Finding(
        "One misfiring cylinder of the inline four (its half and first orders restored) "
        "changes element 4's response more than the choice between Table 2 and the "
        "physical engine does (dctvib observation).",
        "angle p2p with cylinder 1 misfiring / even firing at the same mean torque: "
        + ", ".join(f"{m} {mis[m]:.2f}" for m in mis) + "; inline4 (Table 2) / si-inline4: "
        + ", ".join(f"{m} {p[m, 'inline4'] / p[m, 'si-inline4']:.2f}" for m in mis) + ".",
        None))
    v8 = p["dual", "si-v8"] / p["single", "si-v8"]
    v8_t2 = p["dual", "v8"] / p["single", "v8"]
    sec.findings.append(attach(ctx, Finding(
        "Fig. 7(c) with the slider-crank V8: the difference between the transmissions is "
        "the same as with Table 2's V8 (dual / single within 0.05); whether it is 'about "
        "half' is judged with Table 2 in the forced-response section.",
        f"dual / single angle p2p: si-v8 {v8:.3f}, Table 2 V8 {v8_t2:.3f}; si-inline4 "
        f"{p['dual', 'si-inline4'] / p['single', 'si-inline4']:.3f}, si-inline6 "
        f"{p['dual', 'si-inline6'] / p['single', 'si-inline6']:.3f}, diesel-inline6 "
        f"{p['dual', 'diesel-inline6'] / p['single', 'diesel-inline6']:.3f}.",
        bool(abs(v8 - v8_t2) < 0.05)), "physical_fig7c_same"))
    return sec


build.title = "Engines from first principles: Table 2 against slider-crank models"
