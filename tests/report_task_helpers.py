"""Section builders and a shared result for tests/test_report_parallel.py, in a module of
their own so that the test can name them as the sections that read the shared result
(:data:`dctvib.reporting.parallel.SHARED_BY` holds module names). Module level: the
report's spawned worker imports them."""

from __future__ import annotations

import os
import time
from pathlib import Path

from dctvib.reporting.document import Section

#: Environment variable naming the file a section that needs no shared result writes.
MARK = "DCTVIB_TEST_REPORT_MARK"


def _wait_for(path: str, timeout_s: float, failure: str) -> None:
    """Return once the file ``path`` exists; AssertionError(``failure``) after
    ``timeout_s`` seconds."""
    deadline = time.monotonic() + timeout_s
    while not Path(path).exists():
        if time.monotonic() > deadline:
            raise AssertionError(failure)
        time.sleep(0.02)


def shared_waits_for_a_worker(ctx) -> None:
    """The shared result; computed only once a worker has built a section (the file
    :data:`MARK` exists), so it fails unless the workers work while it is computed."""
    _wait_for(os.environ[MARK], 120.0,
              "no worker built a section while the shared results were computed")
    ctx.cache["token"] = f"shared from {os.getpid()}"


def reads_shared_a(ctx) -> Section:
    sec = Section("reads-a", "Reads A")
    sec.paragraphs.append(ctx.cache.get("token", "missing"))
    return sec


def reads_shared_b(ctx) -> Section:
    sec = Section("reads-b", "Reads B")
    sec.paragraphs.append(ctx.cache.get("token", "missing"))
    return sec


#: Environment variable naming the file the test's progress callback writes once the
#: worker's section (:func:`built_by_the_worker`) is reported.
REPORTED = "DCTVIB_TEST_REPORT_REPORTED"


def built_by_the_worker(ctx) -> Section:
    """A quick section, the first task: the started worker takes it."""
    return Section("quick", "Quick")


def waits_until_reported(ctx) -> Section:
    """The calling process's section: returns only once the worker's section has been
    reported as done (the file :data:`REPORTED` exists), so it fails if finished
    sections of a worker are reported only when this process is free."""
    _wait_for(os.environ[REPORTED], 60.0,
              "the worker's finished section was not reported while this process was busy")
    return Section("waited", "Waited")
