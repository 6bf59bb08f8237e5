"""Benchmarks of issue 5: harmonic balance and its continuation against time integration.

1. One periodic steady state of damper alternative 4 (single lay-shaft, grounded,
   inline 4, 100 N m, 100 rad/s): harmonic balance (harmonics converged to 1e-5) against
   plain time integration (DOP853, rtol 1e-11) until successive periods agree (estimated
   remaining error 1e-9); the accuracy reached by both is printed.
2. A 200-speed response curve (50-300 rad/s): pseudo-arc-length continuation with
   Floquet stability, against time integration to steady state at each of the 200
   speeds. The baseline is timed on a subset of speeds and scaled to 200 (said in the
   output).

BLAS threads are limited to one (set before numpy is imported) so that the timings are
not dominated by thread contention on shared machines; both paths run under the same
setting.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import time  # noqa: E402

import numpy as np  # noqa: E402

from dctvib.analysis.harmonic_balance import continue_speed, periodic_response  # noqa: E402
from dctvib.presets import powertrain  # noqa: E402
from dctvib.presets.dampers import damper, damper_system  # noqa: E402

SPEED, TORQUE = 100.0, 100.0
CURVE = (50.0, 300.0, 200)
BASELINE_SUBSET = (60.0, 180.0)


def _system():
    pt = powertrain("single", grounded=True)
    return pt, damper_system(pt, damper("alt4", float(pt.parameters.values["K1"])))


def _timed(f):
    t0 = time.perf_counter()
    out = f()
    return time.perf_counter() - t0, out


def run() -> list[dict]:
    pt, system = _system()
    periodic_response(system, "inline4", TORQUE, SPEED)  # warm caches
    fast, hb = _timed(lambda: periodic_response(system, "inline4", TORQUE, SPEED))
    base, td = _timed(lambda: periodic_response(system, "inline4", TORQUE, SPEED,
                                                method="time", shooting=False))
    k = hb.dof("synchronizer")
    dq = abs(hb.angle_p2p_rad[k] / td.angle_p2p_rad[k] - 1)
    da = abs(hb.acceleration_p2p_rad_s2[k] / td.acceleration_p2p_rad_s2[k] - 1)
    out = [{
        "name": "alt4 steady state at 100 rad/s: HBM vs time integration",
        "fast_s": fast, "baseline_s": base, "required_ratio": 50,
        "extra": f"HBM H = {hb.harmonics}, residual {hb.residual:.1e}; time integration "
                 f"{td.meta['periods_integrated']} periods; element 4 p2p angle / "
                 f"acceleration differ by {dq:.1e} / {da:.1e} (relative)",
    }]
    lo, hi, n = CURVE
    fast_c, curve = _timed(lambda: continue_speed(system, "inline4", TORQUE, lo, hi,
                                                  n_points=n, linear_system=pt.system))
    per = []
    for sp in BASELINE_SUBSET:
        t, _ = _timed(lambda sp=sp: periodic_response(system, "inline4", TORQUE, sp,
                                                      method="time", shooting=False))
        per.append(t)
    base_c = float(np.mean(per)) * n
    out.append({
        "name": f"{n}-speed response curve: continuation vs time integration per speed",
        "fast_s": fast_c, "baseline_s": base_c, "required_ratio": 50,
        "extra": f"continuation: {len(curve.speed_rad_s)} points, H = {curve.harmonics}, "
                 f"folds {len(curve.turning_points)}; baseline timed at speeds "
                 f"{BASELINE_SUBSET} rad/s ({', '.join(f'{t:.1f} s' for t in per)}) and "
                 f"scaled to {n} speeds",
    })
    return out
