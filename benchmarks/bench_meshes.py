"""Steady state (Eq. 19) of the powertrain with flexible gear meshes, 20 000 variants batched
vs a Python loop of single-variant calls.

Case: ``powertrain("single", vehicle="grounded", meshes={"i1": "default", "i2": "default"},
overrides={"K1": np.linspace(500, 5e4, 20000)})`` (the grounded single lay-shaft model of
Eqs. 16-18 with meshes i1 and i2 flexible, ISO 6336 default stiffness and damping, so two
more DOFs than the rigid-mesh model), inline-4 engine orders at 100 rad/s, T_E0 = 100 N m.

- fast: one call ``steady_state(system, "inline4", 100.0, 100.0)`` on the batch, best of
  ``REPEATS``.
- baseline: ``steady_state(system.variant(i), "inline4", 100.0, 100.0)`` for one variant at
  a time in a Python loop. The single-variant systems are cut from the batch
  (``AssembledSystem.variant``) before the timing; the loop is timed on the first
  ``N_LOOP`` variants and scaled linearly to ``N`` (best of ``REPEATS``).
- check: the loop's complex order amplitudes of every DOF equal the batch's (max relative
  difference printed, must be <= ``AGREE``).
"""

from __future__ import annotations

import time

import numpy as np

from dctvib import powertrain
from dctvib.linear.steady_state import steady_state

N = 20_000
N_LOOP = 1_000
SPEED, TORQUE = 100.0, 100.0
REPEATS = 3
REQUIRED = 20
AGREE = 1e-12


def run() -> list[dict]:
    over = {"K1": np.linspace(500.0, 5e4, N)}
    meshes = {"i1": "default", "i2": "default"}
    system = powertrain("single", vehicle="grounded", meshes=meshes, overrides=over).system
    rigid_n = powertrain("single", vehicle="grounded").system.n

    steady_state(system.variant(0), "inline4", SPEED, TORQUE)  # warm-up (imports, caches)
    fast = np.inf
    for _ in range(REPEATS):  # best of REPEATS: the machine is shared
        t0 = time.perf_counter()
        res = steady_state(system, "inline4", SPEED, TORQUE)
        fast = min(fast, time.perf_counter() - t0)

    variants = [system.variant(i) for i in range(N_LOOP)]  # outside the timing
    base = np.inf
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        loop = [steady_state(v, "inline4", SPEED, TORQUE) for v in variants]
        base = min(base, (time.perf_counter() - t0) * N / N_LOOP)
    X_loop = np.stack([r.angle_rad for r in loop])          # (N_LOOP, orders, n)
    X_batch = res.angle_rad[:N_LOOP]
    scale = np.max(np.abs(X_batch), axis=(1, 2), keepdims=True)
    err = float(np.max(np.abs(X_loop - X_batch) / scale))
    ok = err <= AGREE

    print(f"steady state with flexible meshes i1, i2 ({system.n} DOFs, rigid meshes "
          f"{rigid_n}), {N} K1 variants, inline 4, {SPEED:g} rad/s, {TORQUE:g} N m")
    print(f"  batched {fast:.3f} s ({N / fast:,.0f} variants/s), loop "
          f"{base / N * 1e3:.3f} ms per variant -> {base:.1f} s for {N} (timed on "
          f"{N_LOOP}, scaled), ratio {base / fast:.0f}x; max relative |loop - batch| "
          f"{err:.1e}")
    return [{"name": f"steady state, flexible meshes i1+i2, {N} variants (K1 500-5e4 N m/rad),"
                     " batched vs loop of single-variant steady_state",
             "fast_s": fast if ok else float("inf"), "baseline_s": base,
             "required_ratio": REQUIRED,
             "extra": f"loop timed on the first {N_LOOP} variants and scaled linearly to "
                      f"{N} (variants cut with system.variant(i) before the timing); best "
                      f"of {REPEATS} runs each; max relative |loop - batched| of the order "
                      f"amplitudes {err:.1e} (<= {AGREE:g}: {'yes' if ok else 'NO'}); "
                      f"{system.n} DOFs with the meshes flexible ({rigid_n} rigid)"}]
