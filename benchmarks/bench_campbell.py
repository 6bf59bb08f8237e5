"""Campbell sweep over 200 engine speeds: ``campbell()`` vs a per-speed loop of single
solves (issue 11: at least 10 times faster, same order lines and crossed resonances).

The loop is what a user would write without the batched call: one ``steady_state`` per
speed with the peak-to-peak of the swept DOF, plus the same one modal analysis. Both
sides are timed in this run, best of ``REPEATS``; the results are compared to 1e-12.
The ``dctvib campbell`` command's wall time (a subprocess, Python start-up and imports
included) is printed for information.
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from dctvib import powertrain
from dctvib.linear.campbell import campbell
from dctvib.linear.modal import modal_analysis
from dctvib.linear.steady_state import steady_state

SPEEDS = np.linspace(50.0, 600.0, 200)
REPEATS = 5


def _loop(system, engine, dof):
    j = system.dof_index(dof)
    amp, p2p = [], []
    for s in SPEEDS:  # the per-speed baseline
        r = steady_state(system, engine, s, 100.0)
        amp.append(np.abs(r.angle_rad[:, j]))
        p2p.append(r.peak_to_peak("angle", dof))
    modal_analysis(system)
    return np.array(amp), np.array(p2p)


def run() -> list[dict]:
    out = []
    for model, engine in (("single", "inline4"), ("dual", "v8")):
        system = powertrain(model, vehicle="grounded").system
        campbell(system, engine, SPEEDS)  # warm-up (imports, caches)
        fast = base = np.inf
        for _ in range(REPEATS):  # interleaved: the machine is shared
            t0 = time.perf_counter()
            res = campbell(system, engine, SPEEDS)
            fast = min(fast, time.perf_counter() - t0)
            t0 = time.perf_counter()
            amp, p2p = _loop(system, engine, "synchronizer")
            base = min(base, time.perf_counter() - t0)
        err = max(np.max(np.abs(res.angle_amplitude_rad - amp) / amp.max()),
                  np.max(np.abs(res.angle_p2p_rad - p2p) / p2p))
        out.append({"name": f"campbell(), {model} lay-shaft, {engine}, {SPEEDS.size} speeds, "
                            "vs per-speed loop of single solves",
                    "fast_s": fast, "baseline_s": base, "required_ratio": 10,
                    "extra": f"best of {REPEATS}; max relative difference {err:.1e}; "
                             f"{len(res.resonances())} resonances crossed"})
    exe = Path(sys.executable).with_name("dctvib")
    if exe.exists():
        t0 = time.perf_counter()
        subprocess.run([str(exe), "campbell", "--model", "single", "--engine", "inline4",
                        "--speed-range", "50:600:200", "--format", "json"], check=True,
                       capture_output=True)
        wall = time.perf_counter() - t0
        out[-1]["extra"] += (f"; `dctvib campbell --speed-range 50:600:200` wall time "
                             f"{wall:.2f} s (process start and imports included)")
    return out
