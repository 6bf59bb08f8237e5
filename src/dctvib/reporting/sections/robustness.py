"""Report section: the paper's findings on every parameter set consistent with Table 1.

The shipped ensembles (``dctvib.analysis.calibration.ensemble``) hold, per transmission,
sets that reproduce Table 1 within its printed precision and lie within documented
plausible bounds. Each finding of the forced-response section is evaluated on every pair
of sets in batched calls, and labelled robust (holds in all, or in none) or
parameter-dependent.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...analysis.calibration.ensemble import BASE_SET, ensemble_problem, load_ensemble
from ...analysis.calibration.identifiability import identifiability
from ...analysis.calibration.verdicts import evaluate_findings
from ..document import Figure, Finding, ReportContext, Section, Table

MODELS = ("single", "dual")
KEY = "ensemble_verdicts"


def ensemble_verdicts(ctx: ReportContext) -> dict:
    """Ensembles, their verdicts and the shipped set's verdicts (computed once per report,
    kept in ``ctx.cache``)."""
    if KEY in ctx.cache:
        return ctx.cache[KEY]
    ens = {m: load_ensemble(m) for m in MODELS}
    n = min(e.size for e in ens.values())
    members = {m: e.overrides(np.arange(n)) for m, e in ens.items()}
    out = {"ensembles": ens, "n": n,
           "verdicts": evaluate_findings(members, BASE_SET),
           "shipped": evaluate_findings({m: {} for m in MODELS}, ctx.params)}
    ctx.cache[KEY] = out
    return out


def _table1_check(ens) -> tuple[int, float]:
    prob = ensemble_problem(ens.model)
    r = (prob.predict(ens.values) - prob.values) / prob.tolerances
    err = np.max(np.abs(r), axis=1)
    return int(np.sum(err <= 1.0 + 1e-9)), float(err.max())


def _identifiability_table(ens):
    prob = ensemble_problem(ens.model)
    ident = identifiability(prob, ens.values[0])
    df = ident.to_dataframe()[["direction", "singular_value", "relative_singular_value",
                               "free", "combination"]]
    df.insert(0, "model", ens.model)
    return ident, df


def verdict_rows(ev: dict) -> pd.DataFrame:
    """One row per finding: k of N, the shipped set's verdict and metric, the label."""
    rows = []
    for f in ev["verdicts"].findings:
        s = ev["shipped"][f.key]
        rows.append({"finding": f.key, "statement": f.statement,
                     "holds_in_sets": f.count, "n_sets": f.holds.size,
                     "robustness": f.label,
                     "shipped_set_holds": bool(s.holds[0]),
                     "shipped_set_metric": float(s.metric[0]),
                     "metric": f.metric_name,
                     "ensemble_metric_distribution": f.distribution()})
    return pd.DataFrame(rows)


def build(ctx: ReportContext) -> Section:
    """Ensemble verdicts, ensemble ranges and identifiability of Table 1."""
    import matplotlib.pyplot as plt

    from ...plotting.calibration import (
        plot_ensemble_ranges,
        plot_identifiability,
        plot_verdict_metrics,
    )

    sec = Section("robustness", "Robustness: the findings on every set consistent with "
                                "Table 1")
    ev = ensemble_verdicts(ctx)
    ens, n = ev["ensembles"], ev["n"]
    m0 = ens["single"].meta
    checks = {m: _table1_check(e) for m, e in ens.items()}
    sec.paragraphs.append(
        "The paper prints no parameter table, so many parameter sets reproduce its Table 1. "
        f"The shipped ensembles hold {ens['single'].size} (single) and {ens['dual'].size} "
        "(dual) sets, each reproducing the elastic modes 2-6 of Table 1 within the printed "
        "precision (+-0.5 Hz, +-0.05 percentage points of damping): " + "; ".join(
            f"{m}: {k} of {ens[m].size} sets within tolerance, worst "
            f"{err:.3f} tolerances" for m, (k, err) in checks.items()) + ". Sampler: "
        f"{m0['sampler']}, seed {m0['seed']}, dctvib {m0['code_version']}; regenerate with "
        f"'{m0['command']}' (and --model dual). Bounds: K1 and C1 the paper's own Fig. 10/11 "
        "ranges, final drives 3-5.5, every other inertia and stiffness within a factor 3 of "
        "the shipped fit (engineering judgement; the paper gives no values); J6 and i1 fixed.")
    sec.paragraphs.append(
        f"A set below is the pair (member k single, member k dual), k = 1..{n}; each finding "
        "is tested exactly as in the forced-response section, in one batched steady-state "
        "call per study and model. Robust: holds in all sets or in none; otherwise "
        "parameter-dependent, with the distribution of the finding's number. "
        f"The shipped set ({ctx.params}) is shown beside; it is itself one fit, and not "
        "within the printed precision of Table 1 for every mode.")
    rows = verdict_rows(ev)
    for r in rows.itertuples():
        holds = True if r.robustness.endswith("holds in all") else (
            False if r.robustness.endswith("fails in all") else None)
        sec.findings.append(Finding(
            r.statement + f" [{r.robustness}]",
            f"Holds in {r.holds_in_sets} of {r.n_sets} consistent sets. Shipped set: "
            f"{'holds' if r.shipped_set_holds else 'does not hold'} ({r.metric} = "
            f"{r.shipped_set_metric:.4g}). Ensemble {r.metric}: "
            f"{r.ensemble_metric_distribution}.", holds, r.robustness))
    sec.tables.append(Table("ensemble_verdicts", "The paper's findings over the ensemble "
                            "(k of N consistent sets) and on the shipped set", rows))
    sec.tables.append(Table("ensemble_verdicts_per_set", "Each finding's verdict and number "
                            "per set", ev["verdicts"].per_set_dataframe()))
    ranges = pd.concat([e.ranges().assign(model=m) for m, e in ens.items()])
    sec.tables.append(Table("ensemble_parameter_ranges", "Per-parameter ranges across the "
                            "ensembles, SI units (spread_factor = max / min)", ranges))
    idents, frames = {}, []
    for m, e in ens.items():
        idents[m], df = _identifiability_table(e)
        frames.append(df)
    sec.tables.append(Table("table1_identifiability", "What Table 1 determines: singular "
                            "values of d(target/tolerance)/d log(parameter) at ensemble "
                            "member 1 and the combination of parameters along each "
                            "direction (free: left open by Table 1)", pd.concat(frames)))
    for m in MODELS:
        idf = idents[m]
        sec.paragraphs.append(
            f"{m} lay-shaft: Table 1 gives {int((~idf.free).sum())} constraints on "
            f"{len(idf.parameters)} parameters; best determined combination "
            f"{idf.describe(0)}; least determined of the pinned ones "
            f"{idf.describe(int((~idf.free).sum()) - 1)}; left open ({int(idf.free.sum())} "
            "combinations), e.g. " + "; ".join(idf.describe(int(k)) for k in
                                               np.flatnonzero(idf.free)[:2])
            + "; parameters identifiable on their own: "
            + (", ".join(p for p, i in zip(idf.parameters, idf.identifiable, strict=True)
                         if i) or "none") + ". Across the ensemble the parameters spread by "
            "factors " + ", ".join(f"{r.parameter} {r.spread_factor:.2g}" for r in
                                   ens[m].ranges().itertuples()) + " (max / min).")
    fig = plt.figure(figsize=(13, 6.5))
    axes = fig.subplots(2, 4).ravel()
    plot_verdict_metrics(ev["verdicts"], ev["shipped"], axes=axes)
    fig.tight_layout()
    sec.figures.append(Figure("ensemble_verdict_metrics", "Each finding's number over the "
                              "ensemble (red: the shipped set).", fig))
    fig, axes = plt.subplots(1, 2, figsize=(13, 4))
    for ax, m in zip(axes, MODELS, strict=True):
        plot_ensemble_ranges(ens[m], ax=ax)
    fig.tight_layout()
    sec.figures.append(Figure("ensemble_parameter_ranges", "Members within their bounds "
                              "(log scale).", fig))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    plot_identifiability(idents["single"], axes=axes)
    fig.tight_layout()
    sec.figures.append(Figure("table1_identifiability_single", "Identifiability of the "
                              "single lay-shaft parameters from Table 1.", fig))
    return sec


build.title = "Robustness: the findings on every set consistent with Table 1"
