"""Report section: synchronizer engagement under engine harmonics (the paper's question).

Walker & Zhang (2014) ask whether the increased vibration that engine harmonics bring to
the synchronizer (element 4) has a greater influence on its engagement (steps 1-6 of
"Synchronizer Mechanism Background"). dctvib answers with
:mod:`dctvib.analysis.engagement`: at the paper's operating point (Eqs. 13-15, free
vehicle) the synchronizer pre-selects gear 5 from gear 4, a Monte Carlo over the start
crank angle and the dog-tooth offset runs once with the engine harmonics (Eq. 15) and
once, on the same samples, on the mean torque alone; for the three engines and both
transmissions, and over gears 1-5 for the inline four. The synchronizer values are an
ASSUMED typical set (``typical-dct-synchronizer``), the powertrain the fitted one.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...analysis.engagement import EngagementMap, engagement
from ...analysis.engagement.study import (
    ENGINES,
    MODELS,
    SAMPLES,
    SEED,
    SWEEP_ENGINE,
    SWEEP_GEARS,
    SWEEP_SAMPLES,
    EngagementStudy,
    engagement_study,
)
from ...analysis.steady_state import steady_state
from ...parameters import operating_point
from ...plotting.layout import fixed_margins
from ...presets import powertrain
from ...synchronizer import load_synchronizer
from ..document import Figure, Finding, ReportContext, Section, Table

#: A harmonic effect "changes the engagement" when a 95th percentile differs from the
#: engagement on the mean torque alone by more than this fraction.
CHANGE_FRACTION = 0.10
SYNC = "synchronizer"
TITLE = "Synchronizer engagement under engine harmonics"


def _vibration(params, gear, engines, speed, torque, model):
    """Element 4's steady-state p2p velocity (rad/s) and acceleration (rad/s^2) per
    engine, grounded model (Eqs. 16-19)."""
    pt = powertrain(model, params, gear, grounded=True)
    res = steady_state(pt.system, list(engines), speed, torque)
    j = res.dof_index(SYNC)
    return (np.asarray(res.velocity_p2p_rad_s)[:, j],
            np.asarray(res.acceleration_p2p_rad_s2)[:, j])


def _stats_row(st: dict) -> dict:
    return {"sync_time_mean_s": st["sync_time_s"]["mean"],
            "sync_time_p95_s": st["sync_time_s"]["p95"],
            "friction_work_mean_j": st["friction_work_j"]["mean"],
            "friction_work_p95_j": st["friction_work_j"]["p95"],
            "premature_unblock_probability": st["premature_unblock_probability"],
            "clash_probability": st["clash_probability"],
            "min_lock_ratio": st["min_lock_ratio"],
            "dog_contact_slip_mean_rad_s": st["dog_contact_slip_rad_s"]["mean"],
            "dog_contact_slip_p95_rad_s": st["dog_contact_slip_rad_s"]["p95"]}


def _study(params: str) -> tuple[EngagementStudy, dict]:
    """The study's Monte Carlo results (:mod:`dctvib.analysis.engagement.study`: shipped
    samples when their fingerprints match, else computed): (study, {case: (setup, mc)})."""
    op = operating_point()
    study, setups = engagement_study(params, op["engine_speed_rad_s"], op["mean_torque_nm"],
                                     int(op["gear"]))
    from ...analysis.engagement.study import cases

    cs = cases(int(op["gear"]))
    return study, {c: (s, study.monte_carlo(c, s)) for c, s in zip(cs, setups, strict=True)}


def operating_point_study(params: str, runs: dict | None = None):
    """Monte Carlo with and without harmonics per model and engine at the operating
    point: (table, {(model, engine): MonteCarloResult})."""
    op = operating_point()
    gear, speed, torque = int(op["gear"]), op["engine_speed_rad_s"], op["mean_torque_nm"]
    runs = runs if runs is not None else _study(params)[1]
    rows, results = [], {}
    for model in MODELS:
        vel, acc = _vibration(params, gear, ENGINES, speed, torque, model)
        for i, eng in enumerate(ENGINES):
            setup, mc = next(v for c, v in runs.items() if c.study == "operating_point"
                             and c.model == model and c.engine == eng)
            ref = engagement(setup=setup, compare=False, sample_interval=None).summary
            results[model, eng] = mc
            lr = mc.samples["min_lock_ratio"].to_numpy()
            common = {"model": model, "engine": eng, "gear": gear,
                      "target_gear": setup.info["target_gear"], "samples": SAMPLES,
                      "element4_velocity_p2p_rad_s": float(vel[i]),
                      "element4_acceleration_p2p_rad_s2": float(acc[i]),
                      "clash_slip_threshold_rad_s": ref["clash_slip_threshold_rad_s"]}
            rows.append({**common, "harmonics": True, **_stats_row(mc.statistics),
                         "dog_contact_slip_max_rad_s": float(
                             np.abs(mc.samples["dog_contact_slip_rad_s"]).max()),
                         "negative_lock_ratio_samples": int(np.sum(lr < 0))})
            rows.append({**common, "harmonics": False, **_stats_row(mc.baseline),
                         "dog_contact_slip_max_rad_s": mc.baseline["dog_contact_slip_rad_s"]
                         ["p95"], "negative_lock_ratio_samples": 0})
    return pd.DataFrame(rows), results


def gear_sweep(params: str, runs: dict | None = None) -> EngagementMap:
    """Monte Carlo with and without harmonics over gears 1-5 (target the next gear),
    inline four, both models, as an :class:`EngagementMap` over gear, model, harmonics."""
    op = operating_point()
    speed, torque = op["engine_speed_rad_s"], op["mean_torque_nm"]
    runs = runs if runs is not None else _study(params)[1]
    rows = []
    for model in MODELS:
        vel, _ = zip(*(_vibration(params, g, [SWEEP_ENGINE], speed, torque, model)
                       for g in SWEEP_GEARS), strict=True)
        for g, v in zip(SWEEP_GEARS, vel, strict=True):
            setup, mc = next(val for c, val in runs.items() if c.study == "gear_sweep"
                             and c.model == model and c.gear == g)
            for h, st in ((True, mc.statistics), (False, mc.baseline)):
                rows.append({"gear": g, "model": model, "harmonics": h,
                             "target_gear": setup.info["target_gear"],
                             "engine": SWEEP_ENGINE, "samples": SWEEP_SAMPLES,
                             "element4_velocity_p2p_rad_s": float(v[0]), **_stats_row(st),
                             "initial_slip_rad_s": float(
                                 setup.y0[2 * setup.n + 3] - setup.y0[setup.n + 3
                                                                        + setup.i4]),
                             "target_inertia_kg_m2": setup.info["target_inertia_kg_m2"]})
    return EngagementMap(pd.DataFrame(rows), {"coords": ["gear", "model", "harmonics"],
                                              "samples": SWEEP_SAMPLES, "seed": SEED,
                                              "fixed": {"engine": SWEEP_ENGINE,
                                                        "speed": speed, "torque": torque}})


def _excess(table: pd.DataFrame, metric: str, keys=("model", "engine")) -> pd.Series:
    """Relative harmonic effect: (p95 with harmonics - value without) / value without."""
    w = table[table.harmonics].set_index(list(keys))
    wo = table[~table.harmonics].set_index(list(keys))
    return (w[f"{metric}_p95_{_U[metric]}"] - wo[f"{metric}_mean_{_U[metric]}"]) / \
        wo[f"{metric}_mean_{_U[metric]}"]


_U = {"sync_time": "s", "friction_work": "j", "dog_contact_slip": "rad_s"}


def _pct(x: float) -> str:
    return f"{100 * x:+.1f} %"


def _findings(tab: pd.DataFrame, sweep: pd.DataFrame) -> list[Finding]:
    out = []
    ex = {m: _excess(tab, m) for m in ("sync_time", "friction_work", "dog_contact_slip")}
    w = tab[tab.harmonics].set_index(["model", "engine"])
    wo = tab[~tab.harmonics].set_index(["model", "engine"])
    # -- (a) harmonics change the engagement -------------------------------------------
    changed = bool((ex["sync_time"].abs() > CHANGE_FRACTION).any()
                   or (ex["friction_work"].abs() > CHANGE_FRACTION).any()
                   or (w.clash_probability != wo.clash_probability).any()
                   or (w.premature_unblock_probability
                       != wo.premature_unblock_probability).any())
    parts = []
    for key in w.index:
        a, b = w.loc[key], wo.loc[key]
        parts.append(
            f"{key[0]}/{key[1]}: sync time mean {a.sync_time_mean_s:.4g} s (without "
            f"{b.sync_time_mean_s:.4g} s), p95 {a.sync_time_p95_s:.4g} s "
            f"({_pct(ex['sync_time'][key])}); friction work mean {a.friction_work_mean_j:.3g}"
            f" J (without {b.friction_work_mean_j:.3g} J), p95 {a.friction_work_p95_j:.3g} J "
            f"({_pct(ex['friction_work'][key])}); dog-contact slip p95 "
            f"{a.dog_contact_slip_p95_rad_s:.3g} rad/s (without "
            f"{b.dog_contact_slip_p95_rad_s:.3g}); P(clash) {a.clash_probability:.3g} "
            f"(without {b.clash_probability:.3g})")
    out.append(Finding(
        "Engine harmonics change the synchronizer engagement at the paper's operating "
        "point (gear 4 -> 5, 100 rad/s, 100 N m): a 95th percentile of synchronization "
        f"time or friction work differs by more than {100 * CHANGE_FRACTION:.0f} % from "
        "the engagement on the mean torque alone, or a clash / premature-unblock "
        "probability changes.",
        "; ".join(parts) + f" ({SAMPLES} engagements each, seed {SEED}, the same samples "
        "without harmonics).", changed))
    # -- (a') ... but neither premature unblocking nor clash ---------------------------
    none = bool((w.premature_unblock_probability == 0).all()
                and (w.clash_probability == 0).all())
    margin = (w.clash_slip_threshold_rad_s / w.dog_contact_slip_max_rad_s)
    rev = w.negative_lock_ratio_samples
    out.append(Finding(
        "dctvib: at the assumed synchronizer defaults the harmonics cause neither premature "
        "ring unblocking nor clash, for any engine or transmission; what they change is "
        "the synchronization time, the friction work and the residual slip at the dog "
        "teeth.",
        f"P(premature unblock) with harmonics: max {w.premature_unblock_probability.max():.3g}"
        f"; P(clash): max {w.clash_probability.max():.3g}. The blocking condition compares "
        "cone and index torque, both proportional to the actuator force, so the lock "
        f"ratio stays {wo.min_lock_ratio.min():.3g} without harmonics and its minimum with "
        f"harmonics is {w.min_lock_ratio.min():.3g}"
        + (" (negative in " + ", ".join(
               f"{k[0]}/{k[1]} {int(v)} of {SAMPLES}" for k, v in rev.items() if v > 0)
           + " engagements: the minimum falls at the instant the slip, driven by the hub's "
           "vibration, passes through zero at the end of synchronization; the sampled cone "
           "torque keeps its sign and neither a ring release nor a premature unblock "
           "follows, so it is not a loss of blocking)" if (rev > 0).any() else "")
        + ". Largest dog-contact slip with harmonics "
        f"{w.dog_contact_slip_max_rad_s.max():.3g} rad/s against a clash threshold of "
        f"about {w.clash_slip_threshold_rad_s.min():.3g} rad/s (margin x"
        f"{margin.min():.2g} at least).", none, headline=True))
    # -- (b) dual against single ----------------------------------------------------------
    sw = sweep.copy()
    swx = {m: _excess(sw, m, ("model", "gear")) for m in ("sync_time", "friction_work")}
    cmp_op = {m: {e: (ex[m]["dual", e], ex[m]["single", e]) for e in ENGINES}
              for m in ("sync_time", "friction_work")}
    cmp_sw = {m: {g: (swx[m]["dual", g], swx[m]["single", g]) for g in SWEEP_GEARS}
              for m in ("sync_time", "friction_work")}
    smaller_op = {m: [e for e, (d, s) in v.items() if d < s] for m, v in cmp_op.items()}
    smaller_sw = {m: [g for g, (d, s) in v.items() if d < s] for m, v in cmp_sw.items()}
    holds_b = all(len(smaller_op[m]) == len(ENGINES) and
                  len(smaller_sw[m]) == len(SWEEP_GEARS) for m in cmp_op)
    vr = w.element4_velocity_p2p_rad_s
    out.append(Finding(
        "The dual lay-shaft's lower transmission of the harmonics shows up in the "
        "engagement: the harmonics' effect on synchronization time and friction work "
        "(relative excess of the 95th percentile over the mean-torque engagement) is "
        "smaller in the dual than in the single lay-shaft, for every engine at gear 4 and "
        "every gear 1-5 with the inline four.",
        "element-4 velocity p2p dual/single: " + ", ".join(
            f"{e} {vr['dual', e] / vr['single', e]:.2f}" for e in ENGINES)
        + ". Effect on the p95, dual vs single (gear 4): " + "; ".join(
            f"{m.replace('_', ' ')}: " + ", ".join(
                f"{e} {_pct(d)} vs {_pct(s)}" for e, (d, s) in v.items())
            for m, v in cmp_op.items())
        + ". Gears 1-5 (inline4): " + "; ".join(
            f"{m.replace('_', ' ')}: " + ", ".join(
                f"gear {g} {_pct(d)} vs {_pct(s)}" for g, (d, s) in v.items())
            for m, v in cmp_sw.items())
        + ". Dual smaller in " + "; ".join(
            f"{m.replace('_', ' ')} {len(smaller_op[m])}/{len(ENGINES)} engines, "
            f"{len(smaller_sw[m])}/{len(SWEEP_GEARS)} gears" for m in cmp_op) + ".",
        holds_b))
    # -- (c) the paper's claim -----------------------------------------------------------
    top = {m: ENGINES[int(np.argmax([vr[m, e] for e in ENGINES]))] for m in MODELS}
    largest = all(ex[q][m, top[m]] > max(ex[q][m, e] for e in ENGINES if e != top[m])
                  for m in MODELS for q in ("sync_time", "friction_work"))
    order = {(m, q): [e for e in sorted(ENGINES, key=lambda e: -ex[q][m, e])]
             for m in MODELS for q in ("sync_time", "friction_work")}
    vib_order = {m: sorted(ENGINES, key=lambda e: -vr[m, e]) for m in MODELS}
    full = all(order[m, q] == vib_order[m] for m, q in order)
    rho = {m: _spearman(sw[sw.harmonics & (sw.model == m)].sort_values("gear")
                        .element4_velocity_p2p_rad_s.to_numpy(),
                        np.array([swx["friction_work"][m, g] for g in SWEEP_GEARS]))
           for m in MODELS}
    out.append(Finding(
        "Paper: increased vibration from the engine harmonics has a greater influence on "
        "synchronizer engagement; read as: the engine giving element 4 the largest "
        "vibration changes the engagement most (largest relative p95 excess of both "
        "synchronization time and friction work), in both transmissions.",
        "element-4 velocity p2p (rad/s): " + "; ".join(
            f"{m}: " + ", ".join(f"{e} {vr[m, e]:.3g}" for e in ENGINES) for m in MODELS)
        + ". Largest vibration: " + ", ".join(f"{m} {top[m]}" for m in MODELS)
        + ". Relative p95 excess (sync time / friction work): " + "; ".join(
            f"{m}: " + ", ".join(f"{e} {_pct(ex['sync_time'][m, e])} / "
                                 f"{_pct(ex['friction_work'][m, e])}" for e in ENGINES)
            for m in MODELS)
        + ". Engines ordered by effect " + ("match" if full else "do not all match")
        + " their order by vibration (" + "; ".join(
            f"{m}/{q.replace('_', ' ')}: {' > '.join(o)}" for (m, q), o in order.items())
        + "). Over gears 1-5 (inline4) the rank correlation of element-4 velocity p2p "
        "with the friction-work effect is " + ", ".join(
            f"{m} {rho[m]:+.2f}" for m in MODELS) + ".", bool(largest), headline=True))
    return out


def _spearman(a, b) -> float:
    ra = np.argsort(np.argsort(a)).astype(float)
    rb = np.argsort(np.argsort(b)).astype(float)
    return float(np.corrcoef(ra, rb)[0, 1])


def build(ctx: ReportContext) -> Section:
    """Monte Carlo engagements with and without harmonics, the table, two figures and
    the verdicts on the paper's question."""
    sec = Section("synchronizer-engagement", TITLE)
    op = operating_point()
    study, runs = _study(ctx.params)
    tab, results = operating_point_study(ctx.params, runs)
    sweep = gear_sweep(ctx.params, runs)
    sync_name = load_synchronizer(None).name
    sec.paragraphs.append(
        "The paper's question: does the increased vibration that engine harmonics bring "
        "to the synchronizer (element 4) have a greater influence on its engagement? "
        "dctvib simulates the engagement itself, the paper's steps 1-6 (initial "
        "displacement, speed synchronization, ring unblocking, second displacement, hub "
        "indexing, engaged), coupled to the full powertrain (Eqs. 1-15, free vehicle with "
        "the road load of Eq. 13 at the incline that balances the mean torque): the hub "
        "rides on element 4, the target side (gear being selected, open input shaft, "
        "clutch disc) is one inertia reflected to the synchronizer with oil drag, and the "
        "cone, blocker ring, sleeve, detent and dog teeth follow an event-driven model. "
        f"Operating point: {op['engine_speed_rad_s']:g} rad/s, {op['mean_torque_nm']:g} N m, "
        f"gear {op['gear']} engaged, gear {int(op['gear']) + 1} pre-selected, open shaft "
        "at engine speed. Each case is a Monte Carlo over the start crank angle "
        "U(0, engine cycle) and the dog-tooth offset U(-pitch/2, pitch/2) "
        f"({SAMPLES} engagements, seed {SEED}), run once with the engine orders of Eq. 15 "
        "and once, on the same samples, on the mean torque alone; the gear sweep (gears "
        f"1-5, target the next gear, {SWEEP_ENGINE}) uses {SWEEP_SAMPLES} per cell. "
        "Friction work is the cone's total friction work over the engagement (J); "
        "'effect' below is the relative excess of the 95th percentile with harmonics over "
        "the value without (which is one value: without harmonics the start crank angle "
        "does not matter). "
        + ("The engagement samples are read from the study shipped with dctvib "
           "(dctvib.analysis.engagement.study; its input and code fingerprints match this "
           "installation, so they are the samples this run would compute)."
           if study.info.get("source") == "shipped" else
           "The engagement samples were computed in this run (the shipped study's "
           "fingerprints do not match this installation's inputs or code)."))
    sec.paragraphs.append(
        f"ASSUMPTION: the verdicts rest on an assumed synchronizer parameter set "
        f"('{sync_name}': typical published values for a single-cone DCT synchronizer "
        "where a source gives one, assumed where none does; the paper gives none) and on "
        f"the powertrain parameters fitted to the paper's Table 1 ('{ctx.params}'). A "
        "different cone, actuator force or target inertia can change them; the numbers "
        "show the mechanism, not a measured synchronizer.")
    ctx.cache["engagement_monte_carlo"] = results
    ctx.cache["engagement_gear_sweep"] = sweep
    sec.tables.append(Table(
        "engagement_harmonics",
        f"Synchronizer engagement at gear {op['gear']} -> {int(op['gear']) + 1}, "
        f"{op['engine_speed_rad_s']:g} rad/s, {op['mean_torque_nm']:g} N m: Monte Carlo "
        "statistics with and without engine harmonics, per transmission and engine, "
        "with element 4's steady-state vibration", tab))
    sec.tables.append(Table(
        "engagement_gear_sweep",
        f"Synchronizer engagement over gears 1-5 (target the next gear), {SWEEP_ENGINE}, "
        "with and without engine harmonics", sweep.table))
    sec.findings.extend(_findings(tab, sweep.table))
    # -- figures --------------------------------------------------------------------------
    mc = results["single", "inline4"]
    worst = mc.samples.loc[mc.samples.friction_work_j.idxmax()]
    ex = engagement("single", int(op["gear"]), "inline4", op["engine_speed_rad_s"],
                    op["mean_torque_nm"], params=ctx.params,
                    crank_angle=float(worst.crank_angle_rad),
                    dog_offset=float(worst.dog_offset_rad))
    fig1 = _example_figure(ex)
    sec.figures.append(Figure(
        "engagement_example",
        "One engagement (single lay-shaft, inline four, gear 4 -> 5) at the start crank "
        "angle with the largest friction work of the Monte Carlo, against the same "
        "engagement on the mean torque alone (dashed): slip, sleeve position, cone and "
        "index torque; the paper's steps 1-6 shaded and numbered.", fig1))
    sec.figures.append(Figure(
        "engagement_monte_carlo",
        f"Top: distributions of synchronization time and cone friction work over {SAMPLES}"
        " engagements (single lay-shaft, inline four) with the value without harmonics "
        "marked. Bottom: 95th percentiles over gears 1-5 (inline four), with (solid) and "
        "without (dashed) harmonics.", _summary_figure(mc, sweep)))
    return sec


build.title = TITLE


def _example_figure(result):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    result.plot(axes)
    fixed_margins(fig, left=1.00, right=2.25, bottom=0.65, top=0.65, hspace=0.25)
    return fig


def _summary_figure(mc, sweep):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    mc.plot(axes[0])
    sweep.plot(axes[1, 0], "sync_time_p95_s")
    axes[1, 0].get_legend().remove()
    sweep.plot(axes[1, 1], "friction_work_p95_j")
    fixed_margins(fig, left=0.85, right=2.30, bottom=0.65, top=0.40, wspace=0.70, hspace=0.70)
    return fig
