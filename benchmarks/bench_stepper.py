"""The shared DOP853 stepper (``analysis.stepper``) vs the hand-written steps it replaced.

Issue 25 item 5: one compiled stepper for the transient, engagement and rattle kernels,
"nothing measurably slower than today". The baseline is each kernel as it was before the
stepper (its own DOP853 loop over the tableau's arrays), read from git at
:data:`OLD_REV` (the last commit of ``main`` before it; a git checkout is needed) with
absolute imports; the right-hand sides, events and transitions they call are today's.
Both are called on the same inputs through the same public path in the same process,
alternating, ``REPEATS`` times each:

- transient default: ``simulate`` of the single lay-shaft model (as ``bench_transient``:
  inline-4 at 100 rad/s, 100 N m, 10 s, 1 ms samples, default tolerances), the old
  ``integrate_chunk`` and ``initial_step`` swapped in for the new;
- one engagement: ``engagement.integrate.run_one(setup)`` of ``prepare("single", 4,
  "inline4", 100, 100)`` (the integrator, no samples), old ``kernel.run`` swapped in;
- sampled engagement: the same with ``sample_interval`` = 1e-4 s (dense output at every
  sample and the diagnostics there);
- rattle: ``rattle(system, loads, 1 s)`` as ``bench_rattle`` (1 mrad of backlash on i1,
  rtol 1e-10), old ``integrate_rattle`` swapped in.

Reported: fast = median new time, baseline = median old time, and in ``extra`` the
median and range of the per-pair ratios new/old; required: new/old <= 1.03 (ratio
old/new >= 0.97). Every pair's outputs must be bit-identical (else RuntimeError).
Compilation (or the load from numba's cache) is done by a warm-up call of each, not
counted. Timings on a loaded machine are noisy; the pairs are interleaved for that.
"""

from __future__ import annotations

import importlib.util
import re
import statistics
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

REPEATS = 9
MIN_SAMPLE_S = 0.2  # a timed sample repeats a case's call to last at least this long
REQUIRED = 0.97  # old / new, i.e. new at most 3 % slower
SAMPLE_S = 1e-4
HERE = Path(__file__).parent


#: The last commit of ``main`` with the hand-written steps (before the shared stepper).
OLD_REV = "766bee1"
_TAB = "from dctvib.timedomain.stepper.dop853 import TABLEAU"
_OLD_IMPORTS = (  # relative imports of the old kernels -> absolute, tableau moved since
    (r"^from \.\.\.compiled import", "from dctvib.compiled import"),
    (r"^from \. import _dop853_tableau as tab",
     "from dctvib.timedomain.stepper import tableau as tab"),
    (r"^from \.\.transient\.kernel import TABLEAU, rhs",
     _TAB + "\nfrom dctvib.timedomain.transient.kernel import rhs"),
    (r"^from \.\.transient\.kernel import TABLEAU", _TAB),
    (r"^from \.\.law_kernel import", "from dctvib.timedomain.law_kernel import"),
    (r"^from \.(\w+) import", r"from dctvib.timedomain.engagement.\1 import"),
)


def _old(name):
    """The kernel ``analysis/<name>/kernel.py`` of :data:`OLD_REV`, read from git, its
    relative imports made absolute (the right-hand sides, events and transitions it calls
    are today's), written to a folder of the user's cache (kept while unchanged, so that
    numba's cache of it stays valid) and imported."""
    key = f"_old_kernel_{name}"
    if key in sys.modules:
        return sys.modules[key]
    src = subprocess.run(["git", "show", f"{OLD_REV}:src/dctvib/analysis/{name}/kernel.py"],
                         cwd=HERE, check=True, capture_output=True, text=True).stdout
    for pattern, repl in _OLD_IMPORTS:
        src = re.sub(pattern, repl, src, flags=re.MULTILINE)
    folder = Path(tempfile.gettempdir()) / f"dctvib-bench-old-kernels-{OLD_REV}"
    folder.mkdir(exist_ok=True)
    path = folder / f"{name}.py"
    if not path.is_file() or path.read_text() != src:
        path.write_text(src)
    spec = importlib.util.spec_from_file_location(key, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[key] = mod
    spec.loader.exec_module(mod)
    return mod


@contextmanager
def _swapped(module, **attrs):
    saved = {k: getattr(module, k) for k in attrs}
    for k, v in attrs.items():
        setattr(module, k, v)
    try:
        yield
    finally:
        for k, v in saved.items():
            setattr(module, k, v)


def _transient_case():
    from dctvib.presets import powertrain
    from dctvib.timedomain.stepper.dop853 import TABLEAU
    from dctvib.timedomain.transient import kernel, operating_point, powertrain_loads, simulate

    pt = powertrain("single")
    op = operating_point(pt, speed=100.0, torque=100.0)
    loads = powertrain_loads(pt, "inline4", speed=100.0, torque=100.0, incline=op.incline)
    old = _old("transient")

    def chunk(*args):
        return old.integrate_chunk(*args, *TABLEAU)

    def new():
        return simulate(pt.system, loads, 10.0, sample_interval=1e-3).angle_rad

    def base():
        with _swapped(kernel, integrate_chunk=chunk, initial_step=old.initial_step):
            return new()

    return new, base


def _engagement_case(sample):
    from dctvib.timedomain.engagement import integrate, prepare

    setup = prepare("single", 4, "inline4", 100.0, 100.0)
    old = _old("engagement")

    def new():
        return integrate.run_one(setup, sample)

    def base():
        with _swapped(integrate, run=old.run):
            return new()

    return new, base


def _rattle_case():
    from dctvib import powertrain
    from dctvib.timedomain.rattle import rattle
    from dctvib.timedomain.rattle import run as rr
    from dctvib.timedomain.transient import operating_point, powertrain_loads

    pt = powertrain("single", meshes={"i1": {"backlash": 0.001}})
    op = operating_point(pt, speed=100.0, torque=100.0, balance="incline")
    loads = powertrain_loads(pt, "inline4", speed=100.0, torque=100.0, incline=op.incline)
    old = _old("rattle")

    def new():
        r = rattle(pt.system, loads, 1.0)
        return r.angle_rad, r.speed_rad_s, r.event_time_s, r.event_twist_rate_rad_s

    def base():
        with _swapped(rr, integrate_rattle=old.integrate_rattle):
            return new()

    return new, base


def _same(a, b):
    if isinstance(a, tuple | list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray):
        return a.shape == b.shape and np.array_equal(a, b, equal_nan=True)
    return a == b or (a != a and b != b)


def _pairs(new, base):
    new()  # warm-up: compile or load from numba's cache
    base()
    t0 = time.process_time()
    new()
    calls = max(1, round(MIN_SAMPLE_S / (time.process_time() - t0)))
    tn, tb = [], []
    for r in range(REPEATS):
        order = (new, base) if r % 2 == 0 else (base, new)
        out = {}
        for f in order:
            t0 = time.process_time()
            for _ in range(calls):
                out[f] = f()
            (tn if f is new else tb).append((time.process_time() - t0) / calls)
        if not _same(out[new], out[base]):
            raise RuntimeError("the shared stepper's result differs from the old kernel's")
    return tn, tb, calls


def run() -> list[dict]:
    import os

    cases = [("transient default (10 s, single)", _transient_case()),
             ("one engagement (integrator, no samples)", _engagement_case(None)),
             (f"sampled engagement ({SAMPLE_S:g} s samples)", _engagement_case(SAMPLE_S)),
             ("rattle (1 s, i1 backlash 1 mrad)", _rattle_case())]
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    out = []
    for name, (new, base) in cases:
        tn, tb, calls = _pairs(new, base)
        ratios = sorted(a / b for a, b in zip(tn, tb, strict=True))
        out.append({"name": f"stepper: {name}", "fast_s": statistics.median(tn),
                    "baseline_s": statistics.median(tb), "required_ratio": REQUIRED,
                    "extra": f"new/old per pair: median {statistics.median(ratios):.3f}, "
                             f"range {ratios[0]:.3f}-{ratios[-1]:.3f}; best of each "
                             f"{min(tn) / min(tb):.3f} ({REPEATS} pairs of {calls} calls, "
                             f"results bit-identical; load average {load:.1f})"})
    return out
