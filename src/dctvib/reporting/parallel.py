"""Build the report's sections in worker processes, two at a time on a two-core machine.

The sections are independent of each other except where a later section reads what an
earlier one left in ``ctx.cache`` (:data:`CHAINS`): such sections form one task, run in
order in one process. What nearly every section reads (:data:`SHARED`, the ensemble
verdicts) is computed once, in the calling process, and handed to every task; until it is
ready the workers take the tasks that do not read it (:data:`SHARED_BY`). The calling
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

__all__ = ["CHAINS", "COST_S", "build_section", "default_workers", "plan", "run_parallel",
           "predicted_finish", "start_pool", "stop_pool", "write_section"]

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

#: Seconds each section took (numerics plus figures) in one process on the 2-core
#: development machine (each section built, then written, in order; 2026-12-17 after the
#: cloned ticks and shared text of the figures, the ensemble verdicts read from their
#: store, the machine in one of its slower hours, which scales every entry alike); used
#: only to start the longest tasks first. Sections not listed count as 1 s.
COST_S = {"summary": 0.58, "parameters": 0.01, "free_vibration": 0.9,
          "engine_harmonics": 0.15, "forced_response": 2.17, "robustness": 3.4,
          "table3_search": 0.18, "engine_phases": 0.54, "physical_engine": 2.05,
          "campbell_chart": 0.61, "transient": 1.91, "design_sweep": 2.46, "nonlinear": 5.07,
          "hysteresis_readings": 0.7, "engagement": 1.55, "gear_rattle": 1.49}


def default_workers() -> int:
    """Worker processes for :func:`dctvib.reporting.build_report` by default: the cores
    this process may use, at most 2 (one report has about two sections' worth of
    parallel work that dominates)."""
    from ..limits import usable_cores

    return min(2, usable_cores())


def _module(build: SectionBuilder) -> str:
    return getattr(build, "__module__", "").rsplit(".", 1)[-1]


#: Seconds the shared results (:data:`SHARED`) take in the calling process before it
#: builds a section (measured with the entries of :data:`COST_S`, 2026-12-24, on a
#: loaded machine, scaled to them: 1.3 s against their sum of 14.4 s).
SHARED_COST_S = 2.3
#: Seconds before a started worker takes its first task (spawn and the sections' imports):
#: about 1.5 s measured on a loaded machine, 2026-12-24, scaled to :data:`COST_S` as
#: :data:`SHARED_COST_S` is (2.3 / 1.3). Later than the shared results, as the runs show:
#: the worker's first task is one that needs them (1.5 s unscaled made the first
#: estimate of a 45 s run 2.9 times the time left).
WORKER_START_S = 1.5 * 2.3 / 1.3


def predicted_finish(builders: Sequence[SectionBuilder], workers: int) -> dict[str, float]:
    """When each section should end (s after the start) by :data:`COST_S`, for the
    progress estimate of ``dctvib reproduce``: in order in one process (``workers`` 1),
    else the schedule of :func:`run_parallel` replayed with those costs (the workers
    take the tasks that need no shared result once started, :data:`WORKER_START_S`, this
    process the rest after :data:`SHARED_COST_S`). Keys are the section titles."""
    names = [_module(b) for b in builders]
    titles = [getattr(b, "title", b.__name__) for b in builders]
    cost = [COST_S.get(n, 1.0) for n in names]
    finish: dict[str, float] = {}
    if workers <= 1 or len(builders) <= 1:
        t = SHARED_COST_S if any(n in SHARED_BY for n in names) else 0.0
        for title, c in zip(titles, cost, strict=True):
            t += c
            finish[title] = t
        return finish
    queue = plan(builders)
    needs = [any(names[i] in SHARED_BY for i in task) for task in queue]
    shared = SHARED_COST_S if any(needs) else 0.0
    free = [WORKER_START_S] * (workers - 1) + [shared]  # the pool's workers, then this one
    while queue:
        p = min(range(workers), key=lambda k: (free[k], k))
        k = next((j for j in range(len(queue)) if free[p] >= shared or not needs[j]), None)
        if k is None:  # a worker waits for the shared results
            free[p] = shared
            continue
        needs.pop(k)
        t = free[p]
        for i in queue.pop(k):
            t += cost[i]
            finish[titles[i]] = t
        free[p] = t
    return finish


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
    into ``folder``, format its tables for the page (``Table.html``) and close its
    figures; returns the section with the figure objects dropped (captions and names
    kept) and the names of the files written.

    A figure is saved at its own size, not cropped to its contents (``bbox_inches="tight"``
    draws it twice: about 3 s of the report's 13 s of figures, measured 2026-12-17), so
    each section lays its figures out to fit, with fixed margins
    (:func:`dctvib.plotting.layout.fixed_margins`); :func:`.figures.write_figure` repairs
    a drawing that other parameters broke (a title over its axis's offset text; a label
    outside the canvas or over another panel, or drawing on the image's edge).
    ``tests/test_report_layout.py`` checks that the fixed margins are no tighter than
    ``tight_layout``'s."""
    import matplotlib.pyplot as plt

    from .figures import write_figure
    from .table_html import table_html

    files = []
    for t in sec.tables:
        t.frame.to_csv(folder / f"{t.name}.csv", index=False)
        files.append(f"{t.name}.csv")
        t.html = table_html(t)  # formatted here, in parallel with the other sections
    figures = []
    for f in sec.figures:
        write_figure(f.figure, folder / f"{f.name}.png")
        plt.close(f.figure)
        files.append(f"{f.name}.png")
        figures.append(Figure(f.name, f.caption, None))
    sec.figures = figures
    return sec, files


def build_section(build: SectionBuilder, ctx: ReportContext) -> Section:
    """``build(ctx)``, its figures made in the report's matplotlib style
    (:func:`.figures.report_style`)."""
    from .figures import report_style

    with report_style():
        return build(ctx)


_CTX: ReportContext | None = None


def _init_worker() -> None:
    """A worker ignores Ctrl-C (the parent stops it; SIGINT is blocked from the worker's
    start, :func:`start_pool`, and stays so), draws with Agg and imports the sections;
    then it builds the sections that need no shared result while the calling process
    computes them."""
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
    return [write_section(build_section(b, ctx), Path(folder)) for b in builders]


def run_parallel(builders: Sequence[SectionBuilder], params: str, folder: Path,
                 workers: int, progress: Callable[[str], None] | None = None,
                 pool=None) -> tuple[list[Section], list[str]]:
    """Run every section in ``workers`` processes: this one and ``workers - 1`` started
    ones, each taking the next task (longest first) as it becomes free. Returns the
    sections in the order of ``builders`` and the files written (in that order).
    ``progress`` is called with each section's title as its task finishes; ``pool``: the
    workers started earlier by :func:`start_pool` (else started here; stopped here in
    either case). A failure in any section stops the others and is raised here."""
    import threading
    from concurrent.futures.process import BrokenProcessPool

    from ..errors import SolverError
    from ..limits import one_core
    from ..nonlinear.harmonic_balance.threads import single_blas_thread

    queue = list(plan(builders))
    lock = threading.Lock()
    done: dict[int, tuple[Section, list[str]]] = {}
    futures = []
    failed = threading.Event()  # a worker's task raised: start nothing more
    ready = threading.Event()  # the shared results are computed
    idle = [0]  # workers waiting for a task that needs them
    needs = [any(_module(builders[i]) in SHARED_BY for i in t) for t in queue]

    def take_locked(shared_ok: bool) -> list[int] | None:
        """The next task (longest first), among those that need no shared result until
        they are computed."""
        if failed.is_set():
            return None
        for k in range(len(queue)):
            if shared_ok or not needs[k]:
                needs.pop(k)
                return queue.pop(k)
        return None

    def take() -> list[int] | None:
        with lock:
            return take_locked(True)

    reported = threading.RLock()  # one section's progress at a time, from either thread

    def finished(idx, results) -> None:
        with reported:
            for i, out in zip(idx, results, strict=True):
                done[i] = out
                if progress:
                    progress(getattr(builders[i], "title", builders[i].__name__))

    def collect(fut) -> None:
        """Take a worker's finished task (its results and progress) once: as it finishes
        (its callback) or when this process waits for it, whichever comes first."""
        with reported:
            if getattr(fut, "collected", False):
                return
            fut.collected = True
            results = fut.result()
            finished(fut.idx, results)

    shared: dict = {}
    submit_errors: list[BaseException] = []  # a submission from a callback that failed

    def feed(prev=None) -> None:  # the pool takes the next task whenever it is free
        if prev is not None and not prev.cancelled():
            if prev.exception() is not None:
                failed.set()
            else:  # its sections count as done now, not when this process is free
                try:
                    collect(prev)
                except BaseException as exc:  # a progress callback failed: raised in main
                    submit_errors.append(exc)
                    failed.set()
        with lock:
            idx = take_locked(ready.is_set())
            if idx is None:
                idle[0] += not ready.is_set()  # fed again once the shared are ready
                return
            # under the lock: a task taken before the shared results are ready gets an
            # empty dict of its own, one taken after gets them complete
            try:
                fut = pool.submit(_run_task, [builders[i] for i in idx], params,
                                  str(folder), None, shared if ready.is_set() else {})
            except BaseException as exc:  # shut down, or a worker died: raised in main
                submit_errors.append(exc)
                failed.set()
                return
            fut.idx = idx
            futures.append(fut)
        fut.add_done_callback(feed)

    try:
        if pool is None:
            pool = start_pool(workers)
        for _ in range(workers - 1):  # each worker a task that needs no shared result
            feed()                    # if there is one
        ctx = ReportContext(params=params)
        if any(_module(b) in SHARED_BY for b in builders):
            # a worker may already be building a section: no BLAS or other threads here
            with single_blas_thread(), one_core():
                shared.update(_shared(ctx))
        with lock:
            ready.set()
            waiting, idle[0] = idle[0], 0
        for _ in range(waiting):
            feed()
        with single_blas_thread(), one_core():  # the cores are taken: no threads beside them
            while (idx := take()) is not None:  # this process works through the rest
                finished(idx, _run_task([builders[i] for i in idx], params, str(folder),
                                        local=ctx))
        while True:  # then waits for the pool's tasks (they may still submit more)
            with lock:
                pending = [f for f in futures if not getattr(f, "collected", False)]
            if not pending:
                break
            for f in pending:
                f.result()  # waits; raises the task's error
                collect(f)
        if submit_errors:
            raise submit_errors[0]
    except BrokenProcessPool as exc:  # killed (out of memory?) or could not start
        raise SolverError(f"a worker process building the report ended abruptly ({exc}); "
                          "run with --workers 1 to build it in one process",
                          field="workers", value=workers) from None
    finally:
        failed.set()  # callbacks of futures still running submit nothing more
        if pool is not None:
            stop_pool(pool)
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


class _interrupts_blocked:
    """Within the block, SIGINT and SIGALRM are blocked in this thread: a Ctrl-C (or the
    command line's timer for one held back, :mod:`dctvib.cli.interrupts`) waits until the
    block ends, then Python raises it as usual; processes started within inherit the
    blocked signals through fork and exec. A terminal's Ctrl-C goes to every process of
    its group; a worker starting (unpickling its task, importing the sections) would
    otherwise print its own ``KeyboardInterrupt`` traceback, or an ``EOFError`` if the
    interrupt stopped this process while it wrote to the worker. The signals stay blocked
    in the workers (they ignore SIGINT and use no timer). A signal the kernel hands to
    another thread of this process that does not block it (once numpy is imported, its
    BLAS threads) still reaches Python at once: ``dctvib reproduce`` starts its workers
    before numpy is imported, while its only thread is this one; a program calling
    :func:`dctvib.reporting.build_report` with several workers may see a worker's
    traceback after a Ctrl-C in the moment the worker starts."""

    _SIGNALS = frozenset({signal.SIGINT, signal.SIGALRM})

    def __enter__(self):
        # the mask as it is first: pthread_sigmask runs pending handlers after changing
        # it, and a handler raising then must not leave the signals blocked
        self.saved = signal.pthread_sigmask(signal.SIG_BLOCK, set())
        try:
            self.block()
        except BaseException:
            signal.pthread_sigmask(signal.SIG_SETMASK, self.saved)
            raise
        return self

    def block(self) -> None:
        """Block the signals (again: multiprocessing's resource tracker unblocks SIGINT
        after it has started its process)."""
        signal.pthread_sigmask(signal.SIG_BLOCK, self._SIGNALS)

    def __exit__(self, *exc):
        signal.pthread_sigmask(signal.SIG_SETMASK, self.saved)
        return False


def start_pool(workers: int):
    """Start ``workers - 1`` worker processes now (``spawn``, one thread per library pool,
    :func:`_init_worker` importing the sections), so that they start while this process
    still imports; hand the pool to :func:`run_parallel`, or :func:`stop_pool` it. The
    workers start with SIGINT (and SIGALRM) blocked (:class:`_interrupts_blocked`); a
    Ctrl-C meanwhile reaches this process when they have started (or, if it came first,
    when multiprocessing's resource tracker has, which unblocks SIGINT itself), and stops
    them."""
    pool = None
    try:
        # the variables are read as the workers start, and the pool starts a worker per
        # submission; the pool's queues need multiprocessing's resource tracker, which
        # unblocks SIGINT once it has started its own process
        with _single_threaded_children(), _interrupts_blocked() as blocked:
            # imported with the signals blocked: an interrupt in the middle of
            # multiprocessing's first import leaves multiprocessing.context half made
            # (its reduction module keeps it), and every later pool fails on it
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor
            from multiprocessing import resource_tracker

            resource_tracker.ensure_running()
            blocked.block()
            pool = ProcessPoolExecutor(max_workers=workers - 1,
                                       mp_context=multiprocessing.get_context("spawn"),
                                       initializer=_init_worker)
            for _ in range(workers - 1):
                pool.submit(int)
    except BaseException:
        if pool is not None:
            stop_pool(pool)
        raise
    return pool


def stop_pool(pool) -> None:
    """Shut the pool down at once: cancel what has not started and end the workers
    (after an error or an interrupt the others' work is not wanted)."""
    procs = list((getattr(pool, "_processes", None) or {}).values())  # None once shut
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=5)
