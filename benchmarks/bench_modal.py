"""Batched modal analysis over 10 000 gear-ratio variants vs a Python loop of single calls.

Issue 2: the batched path must be at least 10 times faster.
"""

from __future__ import annotations

import time

import numpy as np

from dctvib import modal_analysis, powertrain

N = 10_000


def run() -> list[dict]:
    ratios = np.linspace(0.5, 4.0, N)
    system = powertrain("single", overrides={"i1": ratios}).system
    fast = np.inf
    for _ in range(3):  # best of three: the machine may be shared
        t0 = time.perf_counter()
        batch = modal_analysis(system)
        fast = min(fast, time.perf_counter() - t0)

    singles = [system.variant(i) for i in range(N)]  # built outside the timing
    base = np.inf
    for _ in range(2):
        t0 = time.perf_counter()
        loop_f = np.array([modal_analysis(s).frequency_hz for s in singles])
        base = min(base, time.perf_counter() - t0)
    err = np.max(np.abs(loop_f - batch.frequency_hz))
    return [{"name": f"modal analysis, {N} variants, batched vs loop of single calls",
             "fast_s": fast, "baseline_s": base, "required_ratio": 10,
             "extra": f"best of 3 (batched) and 2 (loop) runs; max |batched - loop| = "
                      f"{err:.2e} Hz; "
                      f"{N / fast:,.0f} variants/s batched, {N / base:,.0f} variants/s loop"}]
