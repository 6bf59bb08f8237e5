"""Issue 23.5: ``dctvib engage`` (one engagement, the defaults) as a user runs it, warm.

Each command is a subprocess, start-up included, median of ``REPEATS`` after one warm-up
(which loads numba's cache, or compiles on a fresh install):

- ``dctvib engage`` (the table, nothing written);
- ``python -c pass`` and ``python -c "import numpy"``, the floor any Python command
  pays, measured in the same run.

The row's "baseline" is the issue's goal (1 s of wall time), not a measurement; the
extra line gives the engage time as a multiple of the ``import numpy`` start-up, the
figure that carries over to a loaded machine, and what the command imports (no pandas,
xarray, matplotlib, SALib, dask or scipy.optimize: ``tests/test_cli_startup.py``).
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

GOAL_S = 1.0
REPEATS = 7


def _median_wall(args: list[str]) -> float:
    # as a user's shell runs it: byte code cached (a session may set
    # PYTHONDONTWRITEBYTECODE, which makes every start-up compile dctvib's sources)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, env=env)  # warm-up
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL, env=env)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def run() -> list[dict]:
    exe = str(Path(sys.executable).with_name("dctvib"))
    engage = _median_wall([exe, "engage"])
    bare = _median_wall([sys.executable, "-c", "pass"])
    numpy = _median_wall([sys.executable, "-c", "import numpy"])
    return [{"name": "dctvib engage (one engagement, warm) against the 1 s goal",
             "fast_s": engage, "baseline_s": GOAL_S, "required_ratio": 1.0,
             "extra": f"median of {REPEATS}; {engage / numpy:.1f}x `python -c 'import "
                      f"numpy'` ({numpy:.3f} s), python -c pass {bare:.3f} s, in this run"}]
