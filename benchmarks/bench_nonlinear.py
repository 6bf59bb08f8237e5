"""Benchmarks of issue 5: harmonic balance and its continuation against time integration.

1. One periodic steady state of damper alternative 4 (single lay-shaft, grounded,
   inline 4, 100 N m, 100 rad/s): harmonic balance (harmonics converged to 1e-5) against
   plain time integration (DOP853, rtol 1e-11) until successive periods agree (estimated
   remaining error 1e-9); the accuracy reached by both is printed.
2. A 200-speed response curve (50-300 rad/s): pseudo-arc-length continuation with
   Floquet stability, against time integration to steady state at each of the 200
   speeds. The baseline is timed on a subset of speeds and scaled to 200 (said in the
   output).

3. Issue 11: ``sweep-speed`` over 50-600 rad/s at the default accuracy (200 nominal
   points, harmonics converged to 1e-4) for each damper ``alt1``-``alt4``: wall and CPU
   time (goal: under 15 s each), against time integration to steady state per speed
   (timed at one speed, scaled to the 200 speeds). The ``dctvib sweep-speed`` command
   itself (a subprocess, start-up included) is timed for ``alt3``.

BLAS threads are limited to one (set before numpy is imported) so that the timings are
not dominated by thread contention on shared machines; both paths run under the same
setting.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from dctvib.nonlinear.harmonic_balance import continue_speed, periodic_response  # noqa: E402
from dctvib.presets import powertrain  # noqa: E402
from dctvib.presets.dampers import damper, damper_system  # noqa: E402

SPEED, TORQUE = 100.0, 100.0
WIDE = (50.0, 600.0, 200)
WIDE_BASELINE_SPEED = 300.0
CURVE = (50.0, 300.0, 200)
BASELINE_SUBSET = (60.0, 180.0)


def _system(name: str = "alt4"):
    pt = powertrain("single", vehicle="grounded")
    return pt, damper_system(pt, damper(name, float(pt.parameters.values["K1"])))


def _timed(f):
    t0 = time.perf_counter()
    out = f()
    return time.perf_counter() - t0, out


def run() -> list[dict]:
    pt, system = _system()
    periodic_response(system, "inline4", speed=SPEED, torque=TORQUE)  # warm caches
    fast, hb = _timed(lambda: periodic_response(system, "inline4", speed=SPEED, torque=TORQUE))
    base, td = _timed(lambda: periodic_response(system, "inline4", speed=SPEED, torque=TORQUE,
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
    fast_c, curve = _timed(lambda: continue_speed(system, "inline4", lo, hi, torque=TORQUE,
                                                  n_points=n, linear_system=pt.system))
    per = []
    for sp in BASELINE_SUBSET:
        t, _ = _timed(lambda sp=sp: periodic_response(system, "inline4", speed=sp, torque=TORQUE,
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
    lo, hi, n = WIDE
    for name in ("alt1", "alt2", "alt3", "alt4"):
        pt, system = _system(name)
        c0 = time.process_time()
        wall, curve = _timed(lambda pt=pt, system=system: continue_speed(
            system, "inline4", lo, hi, torque=TORQUE, n_points=n, linear_system=pt.system))
        cpu = time.process_time() - c0
        t1, _ = _timed(lambda system=system: periodic_response(
            system, "inline4", speed=WIDE_BASELINE_SPEED, torque=TORQUE, method="time",
            shooting=False))
        out.append({
            "name": f"sweep-speed {name} {lo:g}-{hi:g} rad/s ({n} points nominal): "
                    "continuation vs time integration per speed",
            "fast_s": wall, "baseline_s": t1 * n, "required_ratio": 1,
            "extra": f"wall {wall:.2f} s, CPU {cpu:.2f} s (goal < 15 s: "
                     f"{'OK' if wall < 15 else 'SHORT'}; wall above CPU means other "
                     f"processes held the cores); {len(curve.speed_rad_s)} points, "
                     f"H = {curve.harmonics}, folds {len(curve.turning_points)}; time "
                     f"integration {t1:.2f} s at {WIDE_BASELINE_SPEED:g} rad/s, x {n}",
        })
    exe = Path(sys.executable).with_name("dctvib")
    if exe.exists():
        t0 = time.perf_counter()
        subprocess.run([str(exe), "sweep-speed", "--model", "single", "--damper", "alt3",
                        "--speed-range", f"{lo:g}:{hi:g}:{n}", "--format", "json",
                        "--quiet"], check=True, capture_output=True,
                       env={k: v for k, v in os.environ.items()
                            if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")})
        out[-2]["extra"] += (f"; `dctvib sweep-speed --damper alt3 --speed-range "
                             f"{lo:g}:{hi:g}:{n}` wall {time.perf_counter() - t0:.2f} s "
                             "(BLAS threads as the user has them)")
    return out
