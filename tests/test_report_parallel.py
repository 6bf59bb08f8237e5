"""The report built by several processes (dctvib.reporting.parallel) equals the one built
in one process, and a failing section stops it cleanly."""

from __future__ import annotations

import pytest

from dctvib.errors import InputError
from dctvib.reporting import build_report
from dctvib.reporting import parallel as P
from dctvib.reporting.document import Section
from dctvib.reporting.sections import (
    SECTIONS,
    engine_harmonics,
    hysteresis_readings,
    nonlinear,
    parameters,
    robustness,
    summary,
    table3_search,
)
from same_numbers import assert_same_csv


def failing_section(ctx):
    """A section that refuses its input (module level: a spawned worker imports it)."""
    raise InputError("refused on purpose", field="section", value="failing")


failing_section.title = "Failing"


def quick_section(ctx):
    return Section("quick", "Quick")


def marking_section(ctx):
    """Needs no shared result; writes its process id to the file the shared result
    waits for (report_task_helpers.MARK)."""
    import os
    from pathlib import Path

    from report_task_helpers import MARK

    Path(os.environ[MARK]).write_text(str(os.getpid()), encoding="utf-8")
    sec = Section("marks", "Marks")
    sec.paragraphs.append(str(os.getpid()))
    return sec


def test_plan_keeps_chained_sections_together_and_starts_with_the_longest():
    tasks = P.plan(SECTIONS)
    flat = sorted(i for t in tasks for i in t)
    assert flat == list(range(len(SECTIONS)))  # every section exactly once
    where = {i: k for k, t in enumerate(tasks) for i in t}
    a, b = SECTIONS.index(nonlinear.build), SECTIONS.index(hysteresis_readings.build)
    assert where[a] == where[b] and tasks[where[a]].index(a) < tasks[where[a]].index(b)
    cost = [sum(P.COST_S.get(P._module(SECTIONS[i]), 1.0) for i in t) for t in tasks]
    assert cost == sorted(cost, reverse=True)
    # the summary needs nothing of another section's: the shared verdicts cover it
    assert len(tasks[where[SECTIONS.index(summary.build)]]) == 1


def test_shared_results_are_what_the_sections_read():
    module, name = P.SHARED[0].split(":")
    assert module == robustness.__name__ and getattr(robustness, name) is \
        robustness.ensemble_verdicts


def test_two_processes_write_the_same_report_as_one(tmp_path):
    secs = [summary.build, parameters.build, engine_harmonics.build, table3_search.build]
    one = build_report(tmp_path / "one", sections=secs, workers=1)
    two = build_report(tmp_path / "two", sections=secs, workers=2)
    assert one.files == two.files and one.sections == two.sections
    assert one.findings == two.findings and one.categories == two.categories
    # a section run in another process: the same numbers up to the last bits, which older
    # numpy SIMD loops change with memory alignment (1.5e-16 relative seen with numpy
    # 1.26); the joint search's error columns are (f - target) / 0.5 Hz, so an ulp of a
    # 561 Hz frequency is 2.3e-13 of them: 1e-12 of each column's scale
    for f in one.files:
        if f.endswith(".csv"):
            assert_same_csv(tmp_path / "one" / f, tmp_path / "two" / f, rtol=1e-12)
    # the pages differ only in the time they were generated
    strip = [line for line in (tmp_path / "one" / "index.html").read_text().splitlines()
             if "UTC" not in line]
    assert strip == [line for line in (tmp_path / "two" / "index.html").read_text()
                     .splitlines() if "UTC" not in line]


def test_a_failing_section_in_a_worker_is_raised_and_leaves_nothing(tmp_path):
    out = tmp_path / "rep"
    with pytest.raises(InputError) as e:
        # equal costs: tasks in order, the first to the worker, the rest to this process
        build_report(out, sections=[failing_section, quick_section, quick_section],
                     workers=2)
    assert e.value.field == "section" and e.value.value == "failing"
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []  # no temporary folder left behind


@pytest.mark.parametrize("bad", [0, -1, 2.5, True, "2"])
def test_workers_must_be_a_positive_whole_number(tmp_path, bad):
    with pytest.raises(InputError) as e:
        build_report(tmp_path / "rep", sections=[quick_section], workers=bad)
    assert e.value.field == "workers"


def test_shared_by_names_every_section_that_reads_the_shared_verdicts():
    """A section reading the ensemble verdicts but missing from SHARED_BY would compute
    them again in each process (slow, not wrong); one listed but not reading them costs
    a needless computation. The list must match the sources."""
    import inspect

    from dctvib.reporting import sections

    readers = {P._module(b) for b in sections.SECTIONS
               if "attach(" in inspect.getsource(inspect.getmodule(b))
               or "ensemble_verdicts(" in inspect.getsource(inspect.getmodule(b))}
    assert readers == set(P.SHARED_BY)


def test_every_section_has_a_title_for_the_progress_line():
    """``dctvib reproduce`` names each section as it finishes (``build.title``); a missing
    one printed the bare function name ``build``."""
    titles = [getattr(b, "title", None) for b in SECTIONS]
    assert all(isinstance(t, str) and t and t != "build" for t in titles), titles
    assert len(set(titles)) == len(titles)


def test_workers_build_sections_while_the_shared_results_are_computed(tmp_path,
                                                                       monkeypatch):
    """The shared result here returns only after a worker has built a section that does
    not read it (else it fails after 120 s), and the sections that read it get it in
    whichever process they run."""
    import os

    import report_task_helpers as H

    monkeypatch.setenv(H.MARK, str(tmp_path / "mark"))
    monkeypatch.setattr(P, "SHARED", ("report_task_helpers:shared_waits_for_a_worker",))
    monkeypatch.setattr(P, "SHARED_BY", frozenset({"report_task_helpers"}))
    secs = [H.reads_shared_a, H.reads_shared_b, marking_section, H.reads_shared_a,
            H.reads_shared_b]
    build_report(tmp_path / "rep", sections=secs, workers=2)
    page = (tmp_path / "rep" / "index.html").read_text(encoding="utf-8")
    assert page.count(f"shared from {os.getpid()}") == 4 and "missing" not in page
    assert (tmp_path / "mark").read_text() != str(os.getpid())  # built by the worker


def test_a_workers_sections_are_reported_as_they_finish(tmp_path, monkeypatch):
    """The progress of a section a worker built is reported when the worker finishes it,
    while this process is still building its own (which waits for that report)."""
    import report_task_helpers as H

    flag = tmp_path / "reported"
    monkeypatch.setenv(H.REPORTED, str(flag))
    titles = []

    def progress(title):
        titles.append(title)
        if title == "built_by_the_worker":
            flag.write_text("yes")

    build_report(tmp_path / "rep", sections=[H.built_by_the_worker, H.waits_until_reported],
                 workers=2, progress=progress)
    assert titles == ["built_by_the_worker", "waits_until_reported"]


def test_one_core_makes_this_process_use_one_thread():
    """Within limits.one_core (the report's calling process while its workers run) the
    cores counted are 1, so a speed sweep's Floquet multipliers and an engagement batch
    start no threads beside the workers; outside, the machine's again."""
    import threading

    from dctvib.limits import one_core, usable_cores

    outside = usable_cores()
    seen = []
    with one_core():
        assert usable_cores() == 1
        t = threading.Thread(target=lambda: seen.append(usable_cores()))
        t.start()
        t.join()
    assert usable_cores() == outside
    assert seen == [outside]  # a context variable: other threads are not limited


def test_within_one_core_the_floquet_multipliers_use_no_threads(monkeypatch):
    import concurrent.futures

    import numpy as np

    import dctvib.nonlinear.harmonic_balance.continuation as CT
    from dctvib.limits import one_core, usable_cores

    pools = []
    real = concurrent.futures.ThreadPoolExecutor

    class Counted(real):
        def __init__(self, *args, **kwargs):
            pools.append(args)
            super().__init__(*args, **kwargs)

    monkeypatch.setattr(concurrent.futures, "ThreadPoolExecutor", Counted)
    monkeypatch.setattr(CT, "floquet_multipliers", lambda ns, w, s: np.array([0.5j, 0.1]))
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    with one_core():
        out = CT._max_multipliers(None, np.array([1.0, 2.0, 3.0]), np.zeros((3, 1, 2)))
    assert out.tolist() == [0.5, 0.5, 0.5] and pools == []
    if usable_cores() >= 2:  # outside: two threads on a machine that has them
        CT._max_multipliers(None, np.array([1.0, 2.0, 3.0]), np.zeros((3, 1, 2)))
        assert len(pools) == 1
