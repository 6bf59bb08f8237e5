"""Build the report's sections in worker processes, two at a time on a two-core machine.

The sections are independent of each other except where a later section reads what an
earlier one left in ``ctx.cache`` (:data:`CHAINS`): such sections form one task, run in
order in one process. What nearly every section reads (:data:`SHARED`, the ensemble
verdicts) is computed once, in the calling process, and handed to every task. The calling
process and ``workers - 1`` started ones (``spawn``: no numba or BLAS threads are forked;
one thread per library pool) each take the next task, longest first (:data:`COST_S`), as
they become free; each writes its tables (CSV) and figures (PNG) into the report's
temporary folder itself and sends back the section without its matplotlib figures. The
report is the same, section for section and file for file, as when the sections run one
after the other in one process: every section is deterministic and builds its own inputs.
"""

from __future__ import annotations

import os
import signal
from collections.abc import Callable, Sequence
from pathlib import Path

from .document import Figure, ReportContext, Section, SectionBuilder

__all__ = ["CHAINS", "COST_S", "default_workers", "plan", "run_parallel", "write_section"]

#: (earlier, later) section modules: the later one reads the earlier one's ``ctx.cache``.
CHAINS = (("nonlinear", "hysteresis_readings"),)

#: Results most sections share (``module:function`` taking the context and keeping its
#: result in ``ctx.cache``): computed once in the calling process while the workers
#: start, and handed to every task (the ensemble verdicts are about 0.1 MB pickled).
SHARED = ("dctvib.reporting.sections.robustness:ensemble_verdicts",)
#: The section modules that read :data:`SHARED` (it is computed only if one is built).
SHARED_BY = frozenset({"summary", "robustness", "forced_response", "engine_phases",
                       "physical_engine", "campbell_chart", "transient", "design_sweep",
                       "nonlinear", "hysteresis_readings"})

#: Seconds each section took (numerics plus figures) in one process on the idle 2-core
#: development machine (2026-12-17); used only to start the longest tasks first.
#: Sections not listed count as 1 s.
COST_S = {"summary": 3.0, "robustness": 7.2, "free_vibration": 1.5, "forced_response": 3.4,
          "engine_phases": 0.6, "physical_engine": 2.4, "campbell_chart": 1.8,
          "transient": 2.4, "design_sweep": 3.0, "nonlinear": 5.4,
          "hysteresis_readings": 0.8, "engagement": 2.8, "gear_rattle": 2.0}


def default_workers() -> int:
    """Worker processes for :func:`dctvib.reporting.build_report` by default: the cores
    this process may use, at most 2 (one report has about two sections' worth of
    parallel work that dominates)."""
    from ..limits import usable_cores

    return min(2, usable_cores())


def _module(build: SectionBuilder) -> str:
    return getattr(build, "__module__", "").rsplit(".", 1)[-1]


def plan(builders: Sequence[SectionBuilder]) -> list[list[int]]:
    """Tasks: lists of indices into ``builders`` run in order in one process, chained by
    :data:`CHAINS`, ordered by decreasing cost (:data:`COST_S`)."""
    names = [_module(b) for b in builders]
    task_of = list(range(len(builders)))
    for first, later in CHAINS:
        if first in names and later in names:
            a, b = names.index(first), names.index(later)
            task_of[b] = task_of[a]
    tasks: dict[int, list[int]] = {}
    for i, t in enumerate(task_of):
        tasks.setdefault(t, []).append(i)
    cost = {t: sum(COST_S.get(names[i], 1.0) for i in idx) for t, idx in tasks.items()}
    return [tasks[t] for t in sorted(tasks, key=lambda t: (-cost[t], t))]


def write_section(sec: Section, folder: Path) -> tuple[Section, list[str]]:
    """Write a section's tables (``<name>.csv``) and figures (``<name>.png``, 110 dpi)
    into ``folder`` and close its figures; returns the section with the figure objects
    dropped (captions and names kept) and the names of the files written."""
    import matplotlib.pyplot as plt

    files = []
    for t in sec.tables:
        t.frame.to_csv(folder / f"{t.name}.csv", index=False)
        files.append(f"{t.name}.csv")
    figures = []
    for f in sec.figures:
        f.figure.savefig(folder / f"{f.name}.png", dpi=110, bbox_inches="tight")
        plt.close(f.figure)
        files.append(f"{f.name}.png")
        figures.append(Figure(f.name, f.caption, None))
    sec.figures = figures
    return sec, files


_CTX: ReportContext | None = None


def _init_worker() -> None:
    """A worker ignores Ctrl-C (the parent stops it), draws with Agg and imports the
    sections while the calling process computes the shared results."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401

    from . import sections  # noqa: F401


def _shared(ctx: ReportContext) -> dict:
    """Compute :data:`SHARED` into ``ctx.cache``; returns the entries they added."""
    import importlib

    before = set(ctx.cache)
    for ref in SHARED:
        module, name = ref.split(":")
        getattr(importlib.import_module(module), name)(ctx)
    return {k: v for k, v in ctx.cache.items() if k not in before}


def _run_task(builders: list[SectionBuilder], params: str, folder: str,
              local: ReportContext | None = None, shared: dict | None = None):
    """Run ``builders`` in order in ``local`` (the calling process's context for this
    report) or else in this worker process's context; returns
    ``[(section, files), ...]``; ``shared``: cache entries computed by the caller."""
    global _CTX
    if isinstance(local, ReportContext):
        ctx = local
    else:
        if _CTX is None or _CTX.params != params:
            _CTX = ReportContext(params=params)
        ctx = _CTX
        for k, v in (shared or {}).items():
            ctx.cache.setdefault(k, v)
    return [write_section(b(ctx), Path(folder)) for b in builders]


def run_parallel(builders: Sequence[SectionBuilder], params: str, folder: Path,
                 workers: int, progress: Callable[[str], None] | None = None
                 ) -> tuple[list[Section], list[str]]:
    """Run every section in ``workers`` processes: this one and ``workers - 1`` started
    ones, each taking the next task (longest first) as it becomes free. Returns the
    sections in the order of ``builders`` and the files written (in that order).
    ``progress`` is called with each section's title as its task finishes. A failure in
    any section stops the others and is raised here."""
    import multiprocessing
    import threading
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures.process import BrokenProcessPool

    from ..analysis.harmonic_balance.threads import single_blas_thread
    from ..errors import SolverError

    queue = list(plan(builders))
    lock = threading.Lock()
    done: dict[int, tuple[Section, list[str]]] = {}
    futures = []
    failed = threading.Event()  # a worker's task raised: start nothing more

    def take() -> list[int] | None:
        with lock:
            return queue.pop(0) if queue and not failed.is_set() else None

    def finished(idx, results) -> None:
        for i, out in zip(idx, results, strict=True):
            done[i] = out
            if progress:
                progress(getattr(builders[i], "title", builders[i].__name__))

    pool = ProcessPoolExecutor(max_workers=workers - 1,
                               mp_context=multiprocessing.get_context("spawn"),
                               initializer=_init_worker)

    shared: dict = {}

    def feed(prev=None) -> None:  # the pool takes the next task whenever it is free
        if prev is not None and not prev.cancelled() and prev.exception() is not None:
            failed.set()
        idx = take()
        if idx is not None:
            fut = pool.submit(_run_task, [builders[i] for i in idx], params, str(folder),
                              None, shared)
            fut.idx = idx
            with lock:
                futures.append(fut)
            fut.add_done_callback(feed)

    try:
        with _single_threaded_children():
            starting = [pool.submit(int) for _ in range(workers - 1)]  # start them now
        ctx = ReportContext(params=params)
        if any(_module(b) in SHARED_BY for b in builders):
            shared.update(_shared(ctx))
        for f in starting:
            f.result()
        for _ in range(workers - 1):
            feed()
        with single_blas_thread():  # the cores are taken: no BLAS threads beside them
            while (idx := take()) is not None:  # this process works through the rest
                finished(idx, _run_task([builders[i] for i in idx], params, str(folder),
                                        local=ctx))
        while True:  # then waits for the pool's tasks (they may still submit more)
            with lock:
                pending = [f for f in futures if not getattr(f, "collected", False)]
            if not pending:
                break
            for f in pending:
                results = f.result()
                f.collected = True
                finished(f.idx, results)
    except BrokenProcessPool as exc:  # killed (out of memory?) or could not start
        raise SolverError(f"a worker process building the report ended abruptly ({exc}); "
                          "run with --workers 1 to build it in one process",
                          field="workers", value=workers) from None
    finally:
        _stop(pool)
    sections = [done[i][0] for i in range(len(builders))]
    files = [f for i in range(len(builders)) for f in done[i][1]]
    return sections, files


#: Thread pools of the libraries below, one thread each in a worker: the workers
#: already use the cores, and spinning BLAS or numba threads beside them only cost time.
_THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                     "NUMBA_NUM_THREADS")


class _single_threaded_children:
    """Within the block, processes started get one thread per library pool (the
    variables are read when a library loads); this process's environment is restored
    after."""

    def __enter__(self):
        self.saved = {k: os.environ.get(k) for k in _THREAD_VARIABLES}
        for k in _THREAD_VARIABLES:
            os.environ[k] = "1"

    def __exit__(self, *exc):
        for k, v in self.saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
        return False


def _stop(pool) -> None:
    """Shut the pool down at once: cancel what has not started and end the workers
    (after an error or an interrupt the others' work is not wanted)."""
    procs = list(getattr(pool, "_processes", {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=5)
