"""Report section: Tables 1 and 3 against dctvib, the interlacing check, and paper Fig. 8."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...errors import ParameterError
from ...findings.all_verdicts import BY_CONSTRUCTION
from ...linear import modal_analysis, undamped_modes
from ...parameters import GEARS, PAPER_FREQUENCY_PRECISION_HZ, load_parameter_set, paper_table
from ...plotting.layout import fixed_margins
from ...presets import powertrain
from ..document import Figure, Finding, ReportContext, Section, Table

#: Acceptance used in the tests and shown here: 2 % or the paper's print precision
#: (whole Hz) for frequencies, 0.3 percentage points for damping ratios.
FREQ_REL_TOL = 0.02
DAMPING_ABS_TOL = 0.003



#: Label of a finding that fails for every parameter set (Cauchy interlacing: the printed
#: Tables 1 and 3 violate a bound that holds for any K >= 0, J > 0).
FAILS_BY_CONSTRUCTION = "fails by construction"

def compare_table(table: str, model: str, params: str) -> pd.DataFrame:
    """Paper ``table`` (table1 / table3) for ``model`` next to dctvib's values."""
    paper = paper_table(table, model)
    pt = powertrain(model, params, gear=4, vehicle="grounded" if table == "table3" else "free")
    res = modal_analysis(pt.system)
    f = res.frequency_hz
    z = res.damping_ratio
    tol = np.maximum(FREQ_REL_TOL * paper.frequency_hz, 0.5 * PAPER_FREQUENCY_PRECISION_HZ)
    rounds_to_paper = np.round(f) == paper.frequency_hz
    f_ok = (np.abs(f - paper.frequency_hz) <= tol) | rounds_to_paper
    z_ok = np.abs(z - paper.damping_ratio) <= DAMPING_ABS_TOL
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(paper.frequency_hz > 0, (f - paper.frequency_hz) / paper.frequency_hz,
                       0.0)
    return pd.DataFrame({
        "model": model, "mode": np.arange(1, len(f) + 1),
        "paper_frequency_hz": paper.frequency_hz,
        "dctvib_frequency_hz": f,
        "dctvib_undamped_frequency_hz": res.undamped_frequency_hz,
        "difference_hz": f - paper.frequency_hz,
        "difference_percent": 100 * rel,
        "frequency_within_tolerance": f_ok,
        "paper_damping_percent": 100 * paper.damping_ratio,
        "dctvib_damping_percent": 100 * z,
        "difference_damping_points": 100 * (z - paper.damping_ratio),
        "damping_within_tolerance": z_ok,
    })


def interlacing_check(free_hz: np.ndarray, grounded_hz: np.ndarray) -> pd.DataFrame:
    """Cauchy interlacing bounds ``f_k(free) <= f_k(grounded) <= f_{k+1}(free)`` per mode."""
    n = len(grounded_hz)
    lo, hi = free_hz[:n], free_hz[1:n + 1]
    return pd.DataFrame({
        "mode": np.arange(1, n + 1),
        "lower_bound_free_hz": lo,
        "grounded_hz": grounded_hz,
        "upper_bound_free_hz": hi,
        "within_bounds": (grounded_hz >= lo - 1e-9) & (grounded_hz <= hi + 1e-9),
    })


def _paper_undamped(table: str, model: str) -> np.ndarray:
    t = paper_table(table, model)
    return t.frequency_hz / np.sqrt(1.0 - t.damping_ratio**2)


def build(ctx: ReportContext) -> Section:
    """Tables 1 and 3, interlacing, Fig. 8."""
    sec = Section("free-vibration", "Free vibration: Tables 1 and 3")
    sec.paragraphs.append(
        "Damped state-space eigenanalysis of Eq. 14 in fourth gear. dctvib frequencies are "
        "damped natural frequencies (the imaginary part of the eigenvalue), as in a state-space "
        f"analysis; a frequency passes if it is within {100 * FREQ_REL_TOL:.0f} % of the paper "
        "or rounds to the paper's whole-Hz value, a damping ratio if it is within "
        f"{100 * DAMPING_ABS_TOL:.1f} percentage points.")
    t1 = pd.concat([compare_table("table1", m, ctx.params) for m in ("single", "dual")])
    t3 = pd.concat([compare_table("table3", m, ctx.params) for m in ("single", "dual")])
    sec.tables.append(Table("table1_comparison", "Paper Table 1 (full models) vs dctvib", t1))
    sec.tables.append(Table("table3_comparison",
                            "Paper Table 3 (vehicle grounded) vs dctvib", t3))
    ok1 = bool(t1.frequency_within_tolerance.all() and t1.damping_within_tolerance.all())
    worst = t1.loc[t1.paper_frequency_hz > 0, "difference_percent"].abs().max()
    sec.findings.append(Finding(
        "The shipped parameter set reproduces Table 1 for both models.",
        f"Largest frequency difference {worst:.2f} %, largest damping difference "
        f"{t1.difference_damping_points.abs().max():.2f} points "
        f"({int(t1.frequency_within_tolerance.sum())}/{len(t1)} frequencies and "
        f"{int(t1.damping_within_tolerance.sum())}/{len(t1)} damping ratios within tolerance).",
        ok1, BY_CONSTRUCTION))
    ok3 = bool(t3.frequency_within_tolerance.all())
    bad3 = t3[~t3.frequency_within_tolerance]
    sec.findings.append(Finding(
        "Grounding the vehicle of the same model reproduces Table 3.",
        "Modes outside tolerance: " + (", ".join(
            f"{r.model} mode {r.mode}: paper {r.paper_frequency_hz:g} Hz, dctvib "
            f"{r.dctvib_frequency_hz:.1f} Hz" for r in bad3.itertuples()) or "none") + ".",
        ok3, "holds by construction" if ok3 else FAILS_BY_CONSTRUCTION))

    # -- interlacing ----------------------------------------------------------------------
    sec.paragraphs.append(
        "Interlacing. Grounding one degree of freedom removes one row and column of J and K. "
        "For symmetric K >= 0 and J > 0 the Courant-Fischer (Cauchy interlacing) theorem then "
        "bounds every undamped natural frequency of the grounded model between two "
        "consecutive ones of the free model: f_k(free) <= f_k(grounded) <= f_{k+1}(free), "
        "whatever the parameter values. The check below applies it first to dctvib's own "
        "undamped frequencies and then to the paper's printed values (converted to undamped "
        "with f / sqrt(1 - zeta^2)).")
    checks = []
    for model in ("single", "dual"):
        free = undamped_modes(powertrain(model, ctx.params, vehicle="free").system)
        grd = undamped_modes(powertrain(model, ctx.params, vehicle="grounded").system)
        d = interlacing_check(free.frequency_hz, grd.frequency_hz)
        d.insert(0, "source", "dctvib")
        d.insert(0, "model", model)
        checks.append(d)
        p = interlacing_check(_paper_undamped("table1", model), _paper_undamped("table3", model))
        p.insert(0, "source", "paper Tables 1 and 3")
        p.insert(0, "model", model)
        checks.append(p)
    chk = pd.concat(checks, ignore_index=True)
    sec.tables.append(Table("interlacing_check",
                            "Interlacing bounds: grounded-model frequencies between free-model "
                            "ones (undamped, Hz)", chk))
    own_ok = bool(chk[chk.source == "dctvib"].within_bounds.all())
    viol = chk[(chk.source != "dctvib") & ~chk.within_bounds]
    sec.findings.append(Finding(
        "dctvib's grounded models obey the interlacing bounds.",
        f"{int(chk[chk.source == 'dctvib'].within_bounds.sum())} of "
        f"{int((chk.source == 'dctvib').sum())} bounds hold.", own_ok, BY_CONSTRUCTION))
    sec.findings.append(Finding(
        "The paper's Table 3 cannot come from Table 1's model by grounding the vehicle alone: "
        "it breaks the interlacing bound.",
        "Violations: " + ("; ".join(
            f"{r.model} mode {r.mode}: {r.grounded_hz:.1f} Hz outside "
            f"[{r.lower_bound_free_hz:.1f}, {r.upper_bound_free_hz:.1f}] Hz"
            for r in viol.itertuples()) or "none") + ".",
        bool(len(viol) > 0), BY_CONSTRUCTION))

    sec.findings.append(_gear_scan_finding(ctx.params))

    sec.figures.append(Figure("mode_shapes", "Mode shapes of the full models in fourth gear "
                              "(magnitude with the sign of the real part, each DOF in its own "
                              "coordinate: the final drive turns 1/i2 as fast as the "
                              "lay-shaft).", _mode_shape_figure(ctx.params)))

    # -- Fig. 8: natural frequencies against gear ratio ------------------------------------
    fig, df8 = _figure8(ctx.params)
    sec.tables.append(Table("fig8_frequencies_vs_gear",
                            "Paper Fig. 8: natural frequencies of the simplified models "
                            "against gear ratio (Hz)", df8))
    sec.figures.append(Figure("fig8_frequencies_vs_gear",
                              "Paper Fig. 8: damped natural frequencies of the simplified "
                              "(vehicle grounded) models in gears 1-6, batched over i1.", fig))
    return sec


build.title = "Free vibration: Tables 1 and 3"


def _figure8(params: str):
    import matplotlib.pyplot as plt

    ps = load_parameter_set(params)
    missing = [f"gear{g}" for g in GEARS if f"gear{g}" not in ps.gear_ratios]
    if missing:
        raise ParameterError(f"missing gear ratio in set {ps.name!r} (Fig. 8 needs gears 1-6)",
                             field=missing[0], value=None)
    ratios = np.array([ps.gear_ratios[f"gear{g}"].value for g in GEARS])
    rows = []
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=False)
    for ax, model in zip(axes, ("single", "dual"), strict=True):
        res = modal_analysis(powertrain(model, ps, vehicle="grounded",
                                        overrides={"i1": ratios}).system)
        for m in range(res.n_modes):
            ax.semilogy(ratios, res.frequency_hz[:, m], "o-", label=f"mode {m + 1}")
        ax.set_xlabel("engaged gear ratio i1 (-)")
        ax.set_ylabel("damped natural frequency (Hz)")
        ax.set_title(f"{model} lay-shaft, vehicle grounded")
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
        for g, r in zip(GEARS, ratios, strict=True):
            row = {"model": model, "gear": g, "i1": r}
            row.update({f"mode{m + 1}_frequency_hz": res.frequency_hz[g - 1, m]
                        for m in range(res.n_modes)})
            rows.append(row)
    fixed_margins(fig, left=0.75, right=1.05, bottom=0.65, top=0.45, wspace=1.55)
    return fig, pd.DataFrame(rows)


def _gear_scan_finding(params: str) -> Finding:
    """Is Table 3 the grounded model in another gear? Scan i1 in one batched call."""
    ratios = np.linspace(0.5, 5.0, 901)
    parts, found = [], []
    for model in ("single", "dual"):
        target = paper_table("table3", model).frequency_hz
        res = modal_analysis(powertrain(model, params, vehicle="grounded",
                                        overrides={"i1": ratios}).system)
        err = np.abs(np.log(res.frequency_hz / target)).max(axis=1)
        k = int(np.argmin(err))
        # reproduces: all five frequencies within the printed precision (+-0.5 Hz)
        # reproduces: every frequency within the printed precision (whole Hz: +-0.5 Hz)
        off = np.max(np.abs(res.frequency_hz - target), axis=1)
        if off.min() <= PAPER_FREQUENCY_PRECISION_HZ / 2:
            found.append(f"{model}: i1 = {ratios[int(np.argmin(off))]:.2f}")
        parts.append(f"{model}: best i1 = {ratios[k]:.2f} gives "
                     + ", ".join(f"{f:.0f}" for f in res.frequency_hz[k])
                     + f" Hz against the paper's {', '.join(f'{t:g}' for t in target)} Hz "
                     f"(worst mode off by {100 * (np.exp(err[k]) - 1):.0f} %); matched alone, "
                     + ", ".join(_alone(res.frequency_hz[:, m], target[m], ratios, m)
                                 for m in (2, 3)))
    return Finding(
        "Could Table 3 be the grounded model in another gear? A scan of the engaged ratio "
        "i1 from 0.5 to 5 (901 variants in one batched call) finds the ratio that best "
        "matches all five of its frequencies.",
        "; ".join(parts) + ". With the shipped set "
        + ("no gear ratio in the scan reproduces Table 3's frequencies (+-0.5 Hz)"
           if not found else "Table 3's frequencies (+-0.5 Hz) are reproduced by "
           + ", ".join(found))
        + "; the search over every ensemble member is in section table3-search.", None)


def _alone(f: np.ndarray, target: float, ratios: np.ndarray, m: int) -> str:
    """Which i1 matches mode m+1 alone (or that none in the scan does)."""
    k = int(np.argmin(np.abs(f - target)))
    if abs(f[k] - target) > 0.02 * target:
        return (f"mode {m + 1} ({target:g} Hz) is matched by no i1 in the scan "
                f"(range {f.min():.0f}-{f.max():.0f} Hz)")
    return f"mode {m + 1} needs i1 = {ratios[k]:.2f}"


def _mode_shape_figure(params: str):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for ax, model in zip(axes, ("single", "dual"), strict=True):
        modal_analysis(powertrain(model, params).system).plot(ax=ax)
    fixed_margins(fig, left=0.95, right=2.10, bottom=0.60, top=0.45, wspace=2.85)
    return fig
