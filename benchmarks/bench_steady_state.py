"""Batched steady state (Eq. 19) for 100 000 variants vs a Python loop of single solves,
and the steady state with the synchronizer's peak-to-peak vs the solve alone.

Issue 3: the amplitude at element 4 of 100 000 variants (random K1, C1, i1, each
with one of the three Table 2 engines) in one batched call must be at least 20
times faster than a loop of per-variant ``numpy.linalg.solve`` calls (one per
engine order). The loop is timed on a subset and scaled linearly. The batched
call uses the default vectorised solver; the time of ``solver="lapack"``
(``numpy.linalg.solve`` on the stacked matrices) is printed for comparison.

Issue 11: the same 100 000 variants with the synchronizer's exact peak-to-peak angle
(``periodic.trig_peak_to_peak``) must cost at most twice the solve alone (ratio >= 0.5,
goal >= 200 000 variants/s); the previous fine-grid search is timed on the same DOF for
comparison.
"""

from __future__ import annotations

import time

import numpy as np

from dctvib import powertrain
from dctvib.excitation import ENGINES
from dctvib.excitation.engine_batch import EngineBatch
from dctvib.linear.periodic import peak_to_peak_grid
from dctvib.linear.steady_state import steady_state

N = 100_000
N_LOOP = 5_000
SPEED, TORQUE = 100.0, 100.0
REPEATS = 3


def run() -> list[dict]:
    rng = np.random.default_rng(3)
    over = {"K1": rng.uniform(500.0, 50_000.0, N), "C1": rng.uniform(0.5, 10.0, N),
            "i1": rng.uniform(0.69, 3.9, N)}
    system = powertrain("single", vehicle="grounded", overrides=over).system
    engines = EngineBatch.of(list(ENGINES.values()), rng.integers(0, 3, N))
    j = system.dof_index("synchronizer")
    col = system.input_index("engine")

    fast = np.inf
    for _ in range(REPEATS):  # best of REPEATS: the machine is shared
        t0 = time.perf_counter()
        res = steady_state(system, engines, SPEED, TORQUE)
        amp = np.abs(res.angle_rad[..., j])  # (N, K) amplitude per order at element 4
        fast = min(fast, time.perf_counter() - t0)

    lapack = np.inf  # the same batch through numpy.linalg.solve on stacked arrays
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        steady_state(system, engines, SPEED, TORQUE, solver="lapack")
        lapack = min(lapack, time.perf_counter() - t0)

    # baseline: per-variant, per-order solves; inputs prepared outside the timing
    J, C, K, B = system.J, system.C, system.K, system.B[..., :, col]
    table = list(ENGINES.values())
    idx = engines.index
    base = np.inf
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        loop = np.zeros((N_LOOP, res.n_orders))
        for v in range(N_LOOP):
            e = table[idx[v]]
            for k, (n, a, p) in enumerate(zip(e.orders, e.amplitudes, e.phases,
                                              strict=True)):
                w = n * SPEED
                Z = K[v] - w**2 * J[v] + 1j * w * C[v]
                x = np.linalg.solve(Z, B[v] * (a * TORQUE * np.exp(1j * p)))
                loop[v, k] = abs(x[j])
        base = min(base, (time.perf_counter() - t0) * N / N_LOOP)
    err = np.max(np.abs(loop - amp[:N_LOOP]) / np.max(amp[:N_LOOP], axis=1, keepdims=True))
    # steady state with the synchronizer's peak-to-peak vs the solve alone (issue 11)
    solve, with_p2p = np.inf, np.inf
    for _ in range(REPEATS):  # interleaved, best of REPEATS: the machine is shared
        t0 = time.perf_counter()
        steady_state(system, engines, SPEED, TORQUE)
        solve = min(solve, time.perf_counter() - t0)
        t0 = time.perf_counter()
        r = steady_state(system, engines, SPEED, TORQUE)
        p2p = r.peak_to_peak("angle", "synchronizer")
        with_p2p = min(with_p2p, time.perf_counter() - t0)
    t0 = time.perf_counter()
    old = peak_to_peak_grid(r.angle_rad[..., j:j + 1], r.omega_rad_s, r.period_s)[..., 0]
    grid = time.perf_counter() - t0
    diff = np.abs(p2p - old) / old
    return [{"name": f"steady state with synchronizer peak-to-peak, {N} variants, vs the "
                     "solve alone (ratio >= 0.5: at most 2x the solve)",
             "fast_s": with_p2p, "baseline_s": solve, "required_ratio": 0.5,
             "extra": f"{N / with_p2p:,.0f} variants/s with p2p (goal >= 200,000), "
                      f"{N / solve:,.0f} variants/s solve alone; p2p alone "
                      f"{with_p2p - solve:.3g} s; previous grid search on the same DOF "
                      f"{grid:.3g} s; equal to it within 1e-12 for "
                      f"{np.mean(diff <= 1e-12):.4%} of the variants, larger elsewhere "
                      f"(max +{diff.max():.1e}: it had polished a lower local extreme)"},
            {"name": f"steady state at element 4, {N} variants x 3 engines' orders, batched "
                     "vs loop of per-variant numpy.linalg.solve",
             "fast_s": fast, "baseline_s": base, "required_ratio": 20,
             "extra": f"loop timed on {N_LOOP} variants and scaled linearly to {N}; "
                      f"best of {REPEATS} runs each; "
                      f"max relative |batched - loop| = {err:.1e}; "
                      f"{N / fast:,.0f} variants/s batched, {N / base:,.0f} variants/s "
                      f"loop; solver='lapack' (batched numpy.linalg.solve) {lapack:.3g} s, "
                      f"ratio {base / lapack:.1f}x"}]
