"""Calibration and ensemble verdicts (issue 9).

1. Calibration of the single lay-shaft model (15 parameters) to Table 1 from 100 starts:
   batched residuals and Jacobians (lock-step Levenberg-Marquardt over all starts, then
   ``least_squares`` with a batched Jacobian) vs the same starts run one by one through
   ``scipy.optimize.least_squares`` with its own 2-point finite differences. The baseline
   runs the first ``BASELINE_STARTS`` starts and is scaled to 100 (it is linear in the
   number of starts). Required: >= 10x.
2. The Figs. 7-11 findings over the 200-set ensemble in batched calls vs a loop of the
   report's own single-set evaluation (run on ``LOOP_SETS`` sets, scaled to 200); and the
   batched time against the 10 s budget of the issue. Every finding the report evaluates
   over the ensemble (19, the nonlinear ones from the cache): ``bench_ensemble.py``.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

STARTS = 100
BASELINE_STARTS = 10
LOOP_SETS = 5


def _calibration() -> dict:
    from dctvib.calibration import fit_starts
    from dctvib.calibration.ensemble import ensemble_problem
    from dctvib.calibration.solver import solve_one_by_one

    prob = ensemble_problem("single")
    z0 = np.random.default_rng(7).random((STARTS, prob.space.n))
    t0 = time.perf_counter()
    _, r = fit_starts(prob, z0)
    fast = time.perf_counter() - t0
    within = np.max(np.abs(r), axis=1) <= 1
    ok_fast = int(within.sum())
    ok_fast_first = int(within[:BASELINE_STARTS].sum())
    t0 = time.perf_counter()
    z1, _ = solve_one_by_one(prob, z0[:BASELINE_STARTS])
    base = (time.perf_counter() - t0) * STARTS / BASELINE_STARTS
    ok_base = int(np.sum(np.max(np.abs(prob.residual(z1)), axis=1) <= 1))
    return {"name": f"calibration to Table 1 (single, 15 parameters), {STARTS} starts: "
                    "batched vs one-by-one least_squares with finite differences",
            "fast_s": fast, "baseline_s": base, "required_ratio": 10,
            "extra": f"batched: {ok_fast}/{STARTS} starts within tolerance "
                     f"({ok_fast_first}/{BASELINE_STARTS} of the first {BASELINE_STARTS}); "
                     f"one by one: {ok_base}/{BASELINE_STARTS} (baseline timed on the first "
                     f"{BASELINE_STARTS} starts, scaled x{STARTS // BASELINE_STARTS})"}


def _verdicts() -> list[dict]:
    from dctvib.calibration.ensemble import load_ensemble, parameter_set_toml
    from dctvib.findings.verdicts import evaluate_findings
    from dctvib.reporting.sections import forced_response as fr

    ens = {m: load_ensemble(m) for m in ("single", "dual")}
    n = min(e.size for e in ens.values())
    members = {m: e.overrides(np.arange(n)) for m, e in ens.items()}
    evaluate_findings({m: {k: v[:2] for k, v in d.items()} for m, d in members.items()})
    fast = np.inf
    for _ in range(2):
        t0 = time.perf_counter()
        evaluate_findings(members)
        fast = min(fast, time.perf_counter() - t0)
    with tempfile.TemporaryDirectory() as tmp:
        paths = []
        for k in range(LOOP_SETS):
            p = Path(tmp) / f"m{k}.toml"
            p.write_text(parameter_set_toml({m: e.member(k) for m, e in ens.items()}, "m"))
            paths.append(str(p))
        t0 = time.perf_counter()
        for p in paths:
            fr._findings({s.key: s for s in fr.studies(p)})
        base = (time.perf_counter() - t0) * n / LOOP_SETS
    return [{"name": f"Figs. 7-11 findings over {n} ensemble sets: batched vs loop of single-set "
                     "report evaluations", "fast_s": fast, "baseline_s": base,
             "required_ratio": 5,
             "extra": f"loop timed on {LOOP_SETS} sets, scaled to {n}"},
            {"name": f"Figs. 7-11 findings over {n} sets vs the 10 s budget (all: bench_ensemble)",
             "fast_s": fast, "baseline_s": 10.0, "required_ratio": 1,
             "extra": "baseline = the budget (not a measurement): ratio >= 1 means < 10 s"}]


def run() -> list[dict]:
    return [_calibration()] + _verdicts()
