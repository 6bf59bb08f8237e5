"""Transient simulation: compiled DOP853 kernel vs plain SciPy RK45 with a Python RHS (issue 4).

Case: 10 s of the full single lay-shaft model (Eqs. 1-13, 15), inline-4 harmonics at
100 rad/s, T_E0 = 100 N m, fourth gear, incline solved so that the load balances, from the
steady pre-wound state. Accuracy: max |error| of element 4's angle (rad) over the run
against a reference at rtol = atol = 1e-13; both timed runs must be within 1e-6 rad.

- fast: ``simulate`` with its defaults (numba DOP853, rtol = atol = 1e-10), best of 3. The
  numba kernel is compiled (or loaded from its cache) by a warm-up run first; the
  compile/load time is reported separately and not counted.
- baseline: ``scipy.integrate.solve_ivp(method="RK45")`` with a plain Python right-hand side
  (numpy matrix products), rtol = atol = 1e-8, the loosest decade meeting 1e-6 rad (at 1e-7
  it misses it); its cost is set by the stability limit of the 560 Hz mode, so it barely
  changes with the tolerance. One run (it takes seconds).

The two share the same output grid (1 ms).
"""

from __future__ import annotations

import time

import numpy as np

REQUIRED = 10
ACCURACY_RAD = 1e-6
DURATION = 10.0
DT = 1e-3


def _setup():
    from dctvib.presets import powertrain
    from dctvib.timedomain.transient import operating_point, powertrain_loads

    pt = powertrain("single")
    op = operating_point(pt, speed=100.0, torque=100.0)
    loads = powertrain_loads(pt, "inline4", speed=100.0, torque=100.0, incline=op.incline)
    return pt, loads


def _baseline_rhs(pt, loads):
    s = pt.system
    n = s.n
    Minv, K, C, B = np.linalg.inv(s.J), s.K, s.C, s.B
    eng, road = loads[0], loads[1]
    orders, amps, phases = eng.engine.orders, eng.engine.amplitudes, eng.engine.phases
    T0, W, Ts, a = eng.mean_torque, eng.speed, road.static, road.drag

    def f(t, y):
        q, v = y[:n], y[n:]
        te = T0 + T0 * np.sum(amps * np.sin(orders * W * t + phases))
        w = v[-1]
        tv = Ts + a * w * abs(w)
        return np.concatenate([v, Minv @ (B @ np.array([te, -tv]) - K @ q - C @ v)])

    return f


def run() -> list[dict]:
    from scipy.integrate import solve_ivp

    from dctvib.timedomain.transient import simulate

    pt, loads = _setup()
    t0 = time.perf_counter()
    simulate(pt.system, loads, 0.01)  # warm-up: compile or load the numba kernel
    compile_s = time.perf_counter() - t0

    ref = simulate(pt.system, loads, DURATION, rtol=1e-13, atol=1e-13, sample_interval=DT)
    fast_times, fast = [], None
    for _ in range(3):
        t0 = time.perf_counter()
        fast = simulate(pt.system, loads, DURATION, sample_interval=DT)
        fast_times.append(time.perf_counter() - t0)
    fast_s = min(fast_times)
    err_fast = float(np.max(np.abs(fast.angle_rad[:, 3] - ref.angle_rad[:, 3])))

    f = _baseline_rhs(pt, loads)
    y0 = np.concatenate([ref.angle_rad[0], ref.speed_rad_s[0]])
    t0 = time.perf_counter()
    sol = solve_ivp(f, (0.0, DURATION), y0, method="RK45", rtol=1e-8, atol=1e-8,
                    t_eval=ref.time_s)
    base_s = time.perf_counter() - t0
    if not sol.success:
        raise RuntimeError(f"baseline failed: {sol.message}")
    err_base = float(np.max(np.abs(sol.y[3] - ref.angle_rad[:, 3])))

    ok = err_fast <= ACCURACY_RAD and err_base <= ACCURACY_RAD
    extra = (f"element-4 angle error vs rtol=1e-13 reference: fast {err_fast:.2e} rad, "
             f"baseline {err_base:.2e} rad (both must be <= {ACCURACY_RAD:g}: "
             f"{'yes' if ok else 'NO'}); {DURATION / fast_s:,.0f} simulated s per s fast "
             f"({fast.stats.n_steps} steps, {fast.stats.nfev} evaluations), "
             f"{DURATION / base_s:.2f} simulated s per s baseline ({sol.nfev} evaluations); "
             f"numba warm-up (compile or cache load) {compile_s:.2f} s, excluded")
    print(f"transient: {DURATION / fast_s:,.0f} simulated s/s (fast), "
          f"{DURATION / base_s:.2f} simulated s/s (baseline), ratio {base_s / fast_s:.0f}x")
    return [{"name": "transient 10 s single lay-shaft, inline 4 at 100 rad/s: numba DOP853 "
                     "vs SciPy RK45 (Python RHS) at 1e-6 rad",
             "fast_s": fast_s if ok else float("inf"), "baseline_s": base_s,
             "required_ratio": REQUIRED, "extra": extra}]
