"""Every qualitative finding the report checks, on the ensemble: evaluated, or classified.

:func:`evaluate_all` joins the batched evaluations (:mod:`.verdicts`, Figs. 7-11;
:mod:`.ensemble_findings`, Campbell chart, transient simplification, design sweep, order
phases) with the nonlinear-damper findings (Figs. 12-13, from the shipped cache of
:mod:`.nonlinear_ensemble`, used only if its input fingerprint matches the members).
:data:`NOT_PARAMETER_DEPENDENT` lists the report's findings that need no ensemble, with
the reason, and :data:`NOT_EVALUATED` the parameter-dependent ones that are not
evaluated over the ensemble, with the reason.
"""

from __future__ import annotations

import numpy as np

from . import nonlinear_ensemble as nle
from .ensemble_findings import EXTRA_FINDINGS, extra_findings
from .verdicts import FINDINGS, EnsembleVerdicts, FindingVerdict, evaluate_findings

__all__ = ["evaluate_all", "SECTION_OF", "COMPARATIVE", "NONLINEAR_FINDINGS",
           "NOT_PARAMETER_DEPENDENT",
           "NOT_EVALUATED", "BY_CONSTRUCTION", "INDEPENDENT", "nonlinear_from_cache"]

BY_CONSTRUCTION = "holds by construction"
INDEPENDENT = "independent of the unknown parameters"

#: key -> (section, statement, metric)
NONLINEAR_FINDINGS = {
    "nonlinear_strong_variation": (
        "nonlinear-dampers",
        "The response of element 4 varies strongly across the nonlinear damper "
        "alternatives (largest / smallest >= 1.2; mean torque applied for the staged "
        "dampers, the default).",
        "smaller of the two models' largest / smallest angle p2p over alt1-alt4"),
    "nonlinear_dual_below": (
        "nonlinear-dampers",
        "The dual lay-shaft layout transmits less of the engine harmonics to element 4 for "
        "every damper alternative (default form).",
        "largest dual / single angle p2p over the dampers"),
    "nonlinear_stable": (
        "nonlinear-dampers",
        "Every steady state found is converged and stable (default form).",
        "number of unstable solutions (both models, five dampers)"),
    "nonlinear_strong_variation_eq19": (
        "nonlinear-dampers",
        "The response of element 4 varies strongly across the nonlinear damper "
        "alternatives, with Eq. 19 alone (no mean torque, the paper's form).",
        "smaller of the two models' largest / smallest angle p2p over alt1-alt4"),
    "nonlinear_dual_below_eq19": (
        "nonlinear-dampers",
        "The dual lay-shaft transmits less to element 4 for every damper alternative, with "
        "Eq. 19 alone.",
        "largest dual / single angle p2p over the dampers"),
    "readings_strong_variation": (
        "hysteresis-readings",
        "The response of element 4 varies strongly across the nonlinear damper alternatives "
        "(largest / smallest >= 1.2), under every reading of Eq. 21.",
        "smallest largest / smallest angle p2p (linear, alt1-alt4) over models and "
        "readings"),
    "readings_dual_below": (
        "hysteresis-readings",
        "The dual lay-shaft layout transmits less to element 4 for every damper "
        "alternative, under every reading of Eq. 21.",
        "largest dual / single angle p2p over dampers and readings"),
}

#: The findings that compare the two transmissions (dual against single), set by set.
COMPARATIVE = ("fig7c_v8_half", "dual_below_single", "physical_fig7c_same",
               "phases_ranking_dual", "nonlinear_dual_below", "nonlinear_dual_below_eq19",
               "readings_dual_below")

SECTION_OF = {**{k: "forced-response" for k in FINDINGS},
              **{k: v[0] for k, v in EXTRA_FINDINGS.items()},
              **{k: v[0] for k, v in NONLINEAR_FINDINGS.items()}}

#: (section, finding, label, reason)
NOT_PARAMETER_DEPENDENT = (
    ("free-vibration", "The shipped parameter set reproduces Table 1.", BY_CONSTRUCTION,
     "every ensemble member is selected to reproduce Table 1 within its printed precision "
     "(checked over the whole ensemble in this section); the shipped set is one fit"),
    ("free-vibration / table3-search", "Grounding the vehicle of the same model reproduces "
     "Table 3 (fails); Table 3 breaks the interlacing bound.", BY_CONSTRUCTION,
     "Cauchy interlacing bounds every grounded frequency between two free ones for any "
     "parameter values, and the printed Tables 1 and 3 violate the bound by more than the "
     "print precision: it fails for every parameter set"),
    ("free-vibration", "dctvib's grounded models obey the interlacing bounds.",
     BY_CONSTRUCTION, "a theorem for symmetric K >= 0, J > 0"),
    ("engine-harmonics", "Engine torque fluctuation ranking and torque reversal (Fig. 6).",
     INDEPENDENT, "Table 2 and Eq. 15 only; no driveline parameter enters"),
    ("physical-engine", "Table 2 is inconsistent; the slider-crank engines' spectra.",
     INDEPENDENT, "engine geometry and gas force only; no driveline parameter enters"),
    ("transient", "The transient solver reproduces the full model's linear steady state.",
     INDEPENDENT, "a property of the integrator and its tolerances (checked on the shipped "
                  "set)"),
    ("table3-search", "Reading 2 (another gear): a set reproducing Tables 1 and 3 exists.",
     "search over the ensemble", "an existence question: the search runs over every "
                                 "ensemble member and is reported there"),
)

#: (section, finding, reason) for parameter-dependent findings not evaluated per set
NOT_EVALUATED = (
    ("nonlinear-dampers", "Response curves over engine speed (folds)",
     "an observation without a verdict; one continuation per set would cost ~20 s each"),
    ("hysteresis-readings", "How much the reading changes element 4's response",
     "an observation without a verdict (shipped set)"),
    ("physical-engine", "Misfire and frozen-spectrum observations",
     "observations without a verdict (shipped set)"),
    ("engagement", "Synchronizer engagement findings",
     "time simulations of the engagement per Table 1 set; judged instead over the "
     "ensemble of synchronizers (their assumed values sampled over their ranges) in "
     "the engagement section when its shipped result is current, else on the shipped "
     "set only"),
    ("gear-rattle", "Torque reversal and rattle findings",
     "time simulations with backlash per set; shipped set only"),
)


def nonlinear_from_cache(members, n: int, which: str = "findings"
                         ) -> tuple[dict | None, str]:
    """The cached nonlinear results (``which``: findings or readings) for the first ``n``
    members, or (None, why not)."""
    from ..errors import InputError

    try:
        cached = nle.load_cached(which=which)
    except InputError as exc:
        return None, f"no nonlinear cache ({exc.args[0] if exc.args else exc})"
    if cached.n < n:
        return None, f"the nonlinear cache holds {cached.n} sets, {n} needed"
    if cached.inputs != nle.inputs_fingerprint(members, cached.n, nle.CACHES[which]):
        return None, ("the nonlinear cache was computed for other inputs (members, operating "
                      f"point or damper values): rerun '{nle.COMMAND}'")
    data = {m: {v: {f: a[:n] for f, a in fields.items()} for v, fields in d.items()}
            for m, d in cached.data.items()}
    note = "" if cached.code == nle.code_fingerprint() else (
        " (the harmonic-balance code changed since the cache was written; "
        f"the test suite recomputes members; rerun '{nle.COMMAND}')")
    return nle.NonlinearEnsemble(data, n, cached.inputs, cached.code, which), note


def _reading_verdicts(res, readings) -> tuple[FindingVerdict, ...]:
    v = nle.reading_verdicts(res, readings)
    return tuple(FindingVerdict(k, NONLINEAR_FINDINGS[k][1], NONLINEAR_FINDINGS[k][2],
                                np.asarray(h, bool), np.asarray(m, float))
                 for k, (h, m) in v.items())


def _solve(members, n, params, variants):
    rows = {m: [nle.solve_member(m, {p: v[k] for p, v in members.get(m, {}).items()},
                                 params, variants) for k in range(n)] for m in nle.MODELS}
    return {m: {v[0]: {f: np.array([r[v[0]][f] for r in rows[m]]) for f in rows[m][0][v[0]]}
                for v in variants} for m in nle.MODELS}


def _nonlinear_verdicts(res) -> tuple[FindingVerdict, ...]:
    v = nle.nonlinear_verdicts(res)
    v19 = nle.nonlinear_verdicts(res, kinds=("alt1_no_mean", "alt2", "alt3", "alt4_no_mean"))
    pairs = {"nonlinear_strong_variation": v["nonlinear_strong_variation"],
             "nonlinear_dual_below": v["nonlinear_dual_below"],
             "nonlinear_stable": v["nonlinear_stable"],
             "nonlinear_strong_variation_eq19": v19["nonlinear_strong_variation"],
             "nonlinear_dual_below_eq19": v19["nonlinear_dual_below"]}
    return tuple(FindingVerdict(k, NONLINEAR_FINDINGS[k][1], NONLINEAR_FINDINGS[k][2],
                                np.asarray(h, bool), np.asarray(m, float))
                 for k, (h, m) in pairs.items())


def evaluate_all(members, params: str = "walker2014-table1-fit", nonlinear="cache"
                 ) -> tuple[EnsembleVerdicts, str]:
    """Every evaluated finding on the sets ``members[model]`` (name -> (N,)).

    ``nonlinear``: ``"cache"`` (the shipped cache, if it matches the members),
    ``"solve"`` (harmonic balance per set: for one set, e.g. the shipped one, ``members``
    ``{}``), or None (skip). Returns the verdicts and a note on the nonlinear part.
    """
    base = evaluate_findings(members, params)
    found = list(base.findings) + list(extra_findings(members, params))
    note = ""
    if nonlinear == "solve":
        n = base.n_sets
        res = nle.NonlinearEnsemble(_solve(members, n, params, nle.VARIANTS), n, "", "")
        rd = nle.NonlinearEnsemble(_solve(members, n, params, nle.READING_VARIANTS), n, "",
                                   "", "readings")
        found += _nonlinear_verdicts(res) + _reading_verdicts(res, rd)
    elif nonlinear == "cache":
        res, note = nonlinear_from_cache(members, base.n_sets)
        if res is not None:
            found += _nonlinear_verdicts(res)
            rd, note_r = nonlinear_from_cache(members, base.n_sets, "readings")
            if rd is not None:
                found += _reading_verdicts(res, rd)
            else:
                note += f" (Eq. 21 readings not available, so not evaluated: {note_r})"
        else:
            note = f" (not available, so not evaluated here: {note})"
    return EnsembleVerdicts(tuple(found), base.n_sets), note
