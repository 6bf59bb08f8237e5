"""Report section: steady-state response of element 4, paper Figs. 7, 9, 10 and 11.

Each study is one batched call of :func:`dctvib.linear.steady_state.steady_state`
per model on the simplified (vehicle grounded) model, Eqs. 16-19, at the paper's
operating point (100 N m, 100 rad/s, inline four, fourth gear unless varied).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ...linear.steady_state import SteadyStateResult, steady_state
from ...linear.waveform import SAWTOOTH_ASYMMETRY, waveform_shape
from ...parameters import GEARS, load_parameter_set, operating_point
from ...plotting.layout import fixed_margins
from ...presets import powertrain
from ..document import Figure, Finding, ReportContext, Section, Table
from .robustness import attach

MODELS = ("single", "dual")
SYNC = "synchronizer"
P2P = ("angle_p2p_rad", "velocity_p2p_rad_s", "acceleration_p2p_rad_s2")


@dataclass(frozen=True)
class Study:
    """One parametric study: its variable, values, and a result per model."""

    key: str
    figure: str
    column: str
    labels: tuple[str, ...]
    values: tuple
    results: dict  # model -> SteadyStateResult

    def frame(self) -> pd.DataFrame:
        """Peak-to-peak motion of element 4 per model and variant."""
        rows = []
        for model, res in self.results.items():
            j = res.dof_index(SYNC)
            for i, (lab, val) in enumerate(zip(self.labels, self.values, strict=True)):
                rows.append({"model": model, "variant": lab, self.column: val,
                             "angle_p2p_rad": res.angle_p2p_rad[i, j],
                             "velocity_p2p_rad_s": res.velocity_p2p_rad_s[i, j],
                             "acceleration_p2p_rad_s2": res.acceleration_p2p_rad_s2[i, j]})
        return pd.DataFrame(rows)

    def p2p(self, model: str, quantity: str = "angle_p2p_rad") -> np.ndarray:
        """Peak-to-peak of element 4 over the variants of ``model``."""
        res = self.results[model]
        return getattr(res, quantity)[:, res.dof_index(SYNC)]



#: The ensemble key of each finding of :func:`_findings`, in order
#: (:data:`dctvib.findings.verdicts.FINDINGS`).
ENSEMBLE_KEYS = ("fig7_inline4_largest", "fig7c_v8_half", "fig9_gear_trend",
                 "fig10_soft_isolates", "fig10d_stiff_worst", "fig11_c1_increases",
                 "dual_below_single")

def _run(params, op, column, values, labels, key, figure, overrides=None,
         engines=None) -> Study:
    results = {}
    for model in MODELS:
        pt = powertrain(model, params, op["gear"], vehicle="grounded", overrides=overrides)
        results[model] = steady_state(pt.system, engines or op["engine"],
                                      op["engine_speed_rad_s"], op["mean_torque_nm"])
    return Study(key, figure, column, tuple(labels), tuple(values), results)


def studies(params: str) -> list[Study]:
    """The four studies of Figs. 7, 9, 10 and 11, each batched per model."""
    op = operating_point()
    ps = load_parameter_set(params)
    engines = ("inline4", "inline6", "v8")
    ratios = np.array([ps.gear_ratios[f"gear{g}"].value for g in GEARS])
    K1 = np.array(op["K1_values_n_m_per_rad"])
    C1 = np.array(op["C1_values_n_m_s_per_rad"])
    return [
        _run(ps, op, "engine", engines, engines, "fig7", "7", engines=list(engines)),
        _run(ps, op, "i1", ratios, [f"gear {g}" for g in GEARS], "fig9", "9",
             overrides={"i1": ratios}),
        _run(ps, op, "K1_n_m_per_rad", K1, [f"K1 = {k:g} N m/rad" for k in K1], "fig10",
             "10", overrides={"K1": K1}),
        _run(ps, op, "C1_n_m_s_per_rad", C1, [f"C1 = {c:g} N m s/rad" for c in C1], "fig11",
             "11", overrides={"C1": C1}),
    ]


def _figure(study: Study, title: str):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(11, 7.5), sharex=True)
    for col, model in enumerate(MODELS):
        res: SteadyStateResult = study.results[model]
        res.plot(dof=SYNC, revolutions=2.0, points=361, axes=axes[:, col],
                 labels=list(study.labels), title=f"{model} lay-shaft: element 4")
    fig.suptitle(title)
    fixed_margins(fig, left=1.05, right=0.40, bottom=1.10, top=0.75, wspace=1.20, hspace=0.30)
    return fig


def _ratios(a, b):
    return ", ".join(f"{x / y:.2f}" for x, y in zip(a, b, strict=True))


def _fmt(values, unit="rad"):
    return ", ".join(f"{v:.4g}" for v in values) + f" {unit}"


def _nums(values) -> str:
    return ", ".join(f"{v:.3g}" for v in values)


def _findings(st: dict[str, Study]) -> list[Finding]:
    out = []
    f7 = st["fig7"]
    # -- Fig. 7: engines -------------------------------------------------------------------
    ok = all(int(np.argmax(f7.p2p(m, q))) == 0 for m in MODELS for q in P2P)
    out.append(Finding(
        "Fig. 7: the four-cylinder engine gives the largest response of element 4 in both "
        "transmissions.",
        "; ".join(f"{m}: angle p2p (inline4, inline6, V8) = {_fmt(f7.p2p(m))}, "
                  f"acceleration p2p = {_fmt(f7.p2p(m, P2P[2]), 'rad/s^2')}"
                  for m in MODELS) + ".", ok))
    ratio = {q: f7.p2p("dual", q) / f7.p2p("single", q) for q in P2P}
    v8 = np.array([ratio[q][2] for q in P2P])
    out.append(Finding(
        "Fig. 7(c): with the V8 the difference between the transmissions is largest; the "
        "dual lay-shaft's peak-to-peak is reduced to about half of the single's (read as "
        "dual / single in [0.35, 0.65] for angle, velocity and acceleration).",
        "dual / single peak-to-peak (inline4, inline6, V8): angle " + _ratios(
            f7.p2p("dual"), f7.p2p("single")) + "; velocity " + _ratios(
            f7.p2p("dual", P2P[1]), f7.p2p("single", P2P[1])) + "; acceleration " + _ratios(
            f7.p2p("dual", P2P[2]), f7.p2p("single", P2P[2])) + ". Other reading, V8 / "
        "inline six (single): angle " + f"{f7.p2p('single')[2] / f7.p2p('single')[1]:.2f}, "
        "acceleration " + f"{f7.p2p('single', P2P[2])[2] / f7.p2p('single', P2P[2])[1]:.2f}.",
        bool(np.all((v8 >= 0.35) & (v8 <= 0.65)))))
    # -- Fig. 9: gears ---------------------------------------------------------------------
    f9 = st["fig9"]
    mono = {m: bool(np.all(np.diff(f9.p2p(m)) > 0)) for m in MODELS}
    out.append(Finding(
        "Fig. 9: the response amplitude of element 4 rises as the gear ratio falls "
        "(first to sixth gear).",
        "; ".join(f"{m}: angle p2p gears 1-6 = {_fmt(f9.p2p(m))} "
                  f"({'increasing' if mono[m] else 'not monotonic'})" for m in MODELS)
        + "; i1 = " + ", ".join(f"{v:g}" for v in f9.values) + ".",
        all(mono.values())))
    # -- Fig. 10: damper stiffness ---------------------------------------------------------
    f10 = st["fig10"]
    soft = {m: bool(np.all(f10.p2p(m)[:2, None] < f10.p2p(m)[None, 2:])) for m in MODELS}
    out.append(Finding(
        "Fig. 10: a soft damper spring (K1 = 500, 1000 N m/rad, like a dual-mass flywheel) "
        "isolates the transmission: element 4 moves less than with the stiffer dampers "
        "(10 000 and 50 000 N m/rad).",
        "; ".join(f"{m}: angle p2p for K1 = 500, 1000, 10 000, 50 000 N m/rad = "
                  f"{_fmt(f10.p2p(m))}; acceleration p2p = "
                  f"{_fmt(f10.p2p(m, P2P[2]), 'rad/s^2')}" for m in MODELS) + ".",
        all(soft.values())))
    top = {(m, q): int(np.argmax(f10.p2p(m, q))) for m in MODELS for q in P2P}
    out.append(Finding(
        "Fig. 10(d): the near-rigid damper (K1 = 50 000 N m/rad, direct feed-through) "
        "transmits the largest vibration to element 4.",
        "Stiffness with the largest peak-to-peak: " + "; ".join(
            f"{m} {q.split('_')[0]}: K1 = {f10.values[top[(m, q)]]:g} N m/rad"
            for m in MODELS for q in P2P) + ".",
        all(v == 3 for v in top.values())))
    # -- Fig. 11: damper damping -----------------------------------------------------------
    f11 = st["fig11"]
    nondec = {m: bool(np.all(np.diff(f11.p2p(m)) >= 0)) for m in MODELS}
    out.append(Finding(
        "Fig. 11: increasing C1 does not reduce the overall peak-to-peak of element 4; it "
        "increases it.",
        "; ".join(f"{m}: angle p2p for C1 = 0, 1, 2, 5, 10 N m s/rad = {_fmt(f11.p2p(m))}"
                  for m in MODELS) + ".",
        all(nondec.values())))
    c = st["fig11"].results["single"]
    sec_note = (f"At this operating point engine order 2 excites "
                f"{float(c.frequency_hz[0, 0]):.1f} Hz, close to the second grounded mode "
                "(about 33 Hz), where the damper damping C1 controls the resonant amplitude.")
    out[-1].evidence += " " + sec_note
    # -- dual vs single over every variant --------------------------------------------------
    counts, total, worst = 0, 0, []
    for s in st.values():
        r = s.p2p("dual") / s.p2p("single")
        counts += int(np.sum(r < 1))
        total += r.size
        worst.append((float(r.max()), s.labels[int(np.argmax(r))]))
    hi = max(worst)
    out.append(Finding(
        "Figs. 7-11: the dual lay-shaft transmits less vibration to the synchronizer than the "
        "single lay-shaft.",
        f"Angle peak-to-peak of element 4 lower for the dual in {counts} of {total} variants "
        f"of the four studies; largest dual / single ratio {hi[0]:.2f} ({hi[1]}).",
        counts == total))
    return out


def _shape(study: Study, model: str):
    return waveform_shape(study.results[model], SYNC, "angle", labels=study.labels)


def _waveform_findings(st: dict[str, Study]) -> tuple[pd.DataFrame, list[Finding]]:
    """Figs. 9 and 10 waveform claims judged by :mod:`dctvib.linear.waveform`."""
    f9, f10 = st["fig9"], st["fig10"]
    w9 = {m: _shape(f9, m) for m in MODELS}
    w10 = {m: _shape(f10, m) for m in MODELS}
    frames = []
    for key, ws in (("fig9", w9), ("fig10", w10)):
        for m, w in ws.items():
            d = w.to_dataframe()
            d.insert(0, "model", m)
            d.insert(0, "figure", key)
            frames.append(d)
    table = pd.concat(frames, ignore_index=True)
    thr = SAWTOOTH_ASYMMETRY
    crit = (f"Criterion: saw-tooth when the asymmetry |2r - 1| of the angle waveform over one "
            f"period is at least {thr:g}, r being the time from its minimum to its next "
            "maximum over the period (a sine has 0, an ideal saw-tooth 1)")
    out = []
    saw = {m: w9[m].is_sawtooth()[:3] for m in MODELS}
    out.append(Finding(
        "Fig. 9(a)-(c): element 4 shows a saw-tooth response in gears 1-3.",
        crit + ". " + "; ".join(
            f"{m}: asymmetry gears 1-6 = {_nums(w9[m].asymmetry)} (harmonic ratio "
            f"{_nums(w9[m].harmonic_ratio)})" for m in MODELS) + ".",
        all(bool(np.all(v)) for v in saw.values())))
    corr = {m: np.array([[w9[m].correlation(r)[g] for r in range(3)] for g in (4, 5)])
            for m in MODELS}
    out.append(Finding(
        "Fig. 9(e)-(f): the phase of element 4's response is inverted in gears 5 and 6.",
        "Criterion: inverted when the waveform of gear 5 and of gear 6 correlates negatively "
        "(Pearson, one period, mean removed) with each of gears 1-3. " + "; ".join(
            f"{m}: correlation of gears 5, 6 with gear 1 = "
            f"{corr[m][0, 0]:.3f}, {corr[m][1, 0]:.3f}, with gear 4 = "
            f"{w9[m].correlation(3)[4]:.3f}, {w9[m].correlation(3)[5]:.3f}; main-order phase "
            "against the engine torque gears 1-6 = "
            + ", ".join(f"{v:.0f}" for v in np.degrees(w9[m].main_phase_rad)) + " deg"
            for m in MODELS) + ".",
        all(bool(np.all(c < 0)) for c in corr.values())))
    rising = {m: bool(np.all(np.diff(w10[m].asymmetry) > 0)) for m in MODELS}
    out.append(Finding(
        "Fig. 10: as the damper stiffness K1 rises the response of element 4 becomes more "
        "saw-tooth.",
        "Criterion: the asymmetry |2r - 1| of the angle waveform (0 sine, 1 saw-tooth) rises "
        "strictly from K1 = 500 to 1000, 10 000 and 50 000 N m/rad. " + "; ".join(
            f"{m}: asymmetry = {_nums(w10[m].asymmetry)} (harmonic ratio "
            f"{_nums(w10[m].harmonic_ratio)})" for m in MODELS) + ".",
        all(rising.values())))
    return table, out


def build(ctx: ReportContext) -> Section:
    """Figs. 7, 9, 10, 11 with their peak-to-peak tables and the paper's findings."""
    op = operating_point()
    sec = Section("forced-response", "Steady-state response of element 4: Figs. 7, 9-11")
    sec.paragraphs.append(
        "Simplified model (vehicle grounded, Eqs. 16-18) driven by the oscillating engine "
        "torque of Eq. 19, solved exactly in the frequency domain: one complex solve "
        "(K - w^2 J + i w C) X = b F per engine order, superposed; each study is a single "
        f"batched call per model. Operating point: {op['mean_torque_nm']:g} N m mean "
        f"torque, {op['engine_speed_rad_s']:g} rad/s, {op['engine']} engine, gear "
        f"{op['gear']} unless varied. Peak-to-peak values are over one fundamental period "
        "(exact to round-off); curves are plotted over two engine revolutions.")
    st = {s.key: s for s in studies(ctx.params)}
    ctx.cache["forced_response_studies"] = st
    titles = {
        "fig7": "Paper Fig. 7: element 4 with inline 4, inline 6 and V8 engines",
        "fig9": "Paper Fig. 9: element 4 in gears 1-6",
        "fig10": "Paper Fig. 10: element 4 with damper stiffness K1",
        "fig11": "Paper Fig. 11: element 4 with damper damping C1",
    }
    for key, s in st.items():
        sec.tables.append(Table(f"{key}_element4_p2p", titles[key] + ": peak-to-peak "
                                "angle (rad), velocity (rad/s), acceleration (rad/s^2)",
                                s.frame()))
        sec.figures.append(Figure(f"{key}_element4_response",
                                  titles[key] + "; single (left) and dual (right) lay-shaft.",
                                  _figure(s, titles[key])))
    # each statement judged on the shipped set, then over the ensemble (its label)
    for f, key in zip(_findings(st), ENSEMBLE_KEYS, strict=True):
        sec.findings.append(attach(ctx, f, key))
    shapes, findings = _waveform_findings(st)
    sec.tables.append(Table("fig9_fig10_waveform_shape",
                            "Paper Figs. 9 and 10: waveform shape and phase of element 4's "
                            "angle over one period (rise fraction, asymmetry |2r - 1|, "
                            "harmonic ratio, main-order phase against the engine torque)",
                            shapes))
    sec.findings.extend(findings)
    return sec


build.title = "Steady-state response of element 4: Figs. 7, 9-11"
