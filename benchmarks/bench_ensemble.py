"""Every parameter-dependent finding of the report over the 200-set ensembles (issue 9).

``evaluate_all`` as the report's robustness section runs it: the Figs. 7-11 studies, the
Campbell, transient-simplification, design-sweep and order-phase findings (batched
steady-state and modal calls) and the nonlinear-damper findings from the shipped cache
(read, fingerprint-checked against the members, evaluated). Timed after one warm-up call
(imports, numba caches), best of two.

1. Against the issue's budget of 10 s (baseline = the budget, not a measurement).
2. The nonlinear part without the cache: the harmonic balance of ``LOOP_SETS`` sets
   (7 variants x 2 models each), scaled to 200, against reading the cache.
"""

from __future__ import annotations

import time

import numpy as np

LOOP_SETS = 2


def run() -> list[dict]:
    from dctvib.calibration.ensemble import load_ensemble
    from dctvib.findings import nonlinear_ensemble as nle
    from dctvib.findings.all_verdicts import evaluate_all, nonlinear_from_cache

    ens = {m: load_ensemble(m) for m in ("single", "dual")}
    n = min(e.size for e in ens.values())
    members = {m: e.overrides(np.arange(n)) for m, e in ens.items()}
    ev, note = evaluate_all(members)
    fast = np.inf
    for _ in range(2):
        t0 = time.perf_counter()
        ev, note = evaluate_all(members)
        fast = min(fast, time.perf_counter() - t0)
    t0 = time.perf_counter()
    nonlinear_from_cache(members, n)
    cached = time.perf_counter() - t0
    t0 = time.perf_counter()
    for k in range(LOOP_SETS):
        for m in ("single", "dual"):
            nle.solve_member(m, {p: v[k] for p, v in members[m].items()})
    solve = (time.perf_counter() - t0) * n / LOOP_SETS
    return [{"name": f"all {len(ev.findings)} evaluated findings over {n} ensemble sets "
                     "vs the issue's 10 s budget", "fast_s": fast, "baseline_s": 10.0,
             "required_ratio": 1,
             "extra": "baseline = the budget (not a measurement): ratio >= 1 means < 10 s"
                      + (f"; nonlinear cache NOT used{note}" if note else "")},
            {"name": f"nonlinear findings over {n} sets: shipped cache vs harmonic balance",
             "fast_s": cached, "baseline_s": solve, "required_ratio": 1,
             "extra": f"harmonic balance timed on {LOOP_SETS} sets, scaled to {n}"}]
