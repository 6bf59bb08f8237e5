"""Issue 11: ``dctvib reproduce`` as a user runs it (a subprocess, start-up included).

Fast: the default (``--workers`` = the usable cores, at most 2; the engagement study and
the ensemble verdicts read from their shipped data when the fingerprints match).
Baseline: the same command with ``--workers 1`` (every section in one process), in the
same run. The issue's goal is a wall time of at most 15 s on the 2-core development
machine; the extra line says whether it is met.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

GOAL_S = 15.0


def _time(args: list[str]) -> float:
    exe = Path(sys.executable).with_name("dctvib")
    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "report"
        t0 = time.perf_counter()
        subprocess.run([str(exe), "reproduce", "--out", str(out), "--quiet", *args],
                       check=True, stdout=subprocess.DEVNULL,
                       env=dict(os.environ, MPLBACKEND="Agg"))
        dt = time.perf_counter() - t0
        shutil.rmtree(out, ignore_errors=True)
    return dt


def run() -> list[dict]:
    fast = _time([])
    base = _time(["--workers", "1"])
    from dctvib.calibration.ensemble import BASE_SET
    from dctvib.findings import verdict_store
    from dctvib.timedomain.engagement.study import engagement_study

    source = engagement_study()[0].info["source"]
    stored = verdict_store.read(verdict_store.shipped_members()[2], BASE_SET, BASE_SET)
    verdicts = "shipped" if stored.why == "" else f"computed ({stored.why})"
    return [{"name": "dctvib reproduce, default workers vs --workers 1",
             "fast_s": fast, "baseline_s": base, "required_ratio": 1.2,
             "extra": f"wall {fast:.1f} s (goal <= {GOAL_S:g} s: "
                      f"{'met' if fast <= GOAL_S else 'NOT met'}); engagement study "
                      f"{source}; ensemble verdicts {verdicts}; {os.cpu_count()} cores"}]
