"""Issue 24 item 11: the time left that the progress line estimates is honest.

``dctvib reproduce`` first estimated "about 384.5 s left" and finished in 97 s: it counted
sections one each, and the first to end is one of the longest. The estimate now follows
the sections' measured costs (``reporting.parallel.predicted_finish``); these tests replay
a run on a scripted clock: the same schedule with every section's cost off by up to
+-30 % (its own noise) and all slower by a uniform factor (a loaded machine), and require
every estimate made while more than 5 % of the run is left to be within a factor 2 of the
true time left (a last section 30 % slow while the others were 30 % fast is off by 1.86);
a recorded real run is replayed the same way. The old count gave 5x on the same sequence.
The commands that can run past 2 s (engage --samples, engage-map) report through the same
class, take --quiet and never write a carriage return to a non-terminal.
"""

from __future__ import annotations

import io
import re

import numpy as np
import pytest

from dctvib import progress as progress_module
from dctvib.progress import MIN_FRACTION, Progress, estimate_left

#: Largest ratio allowed between the estimated and the true time left (either way).
FACTOR = 2.0


class _Clock:
    """A scripted ``time`` module: ``perf_counter`` returns ``now``."""

    def __init__(self):
        self.now = 0.0

    def perf_counter(self):
        return self.now


def test_estimate_is_linear_in_the_work_and_waits_for_a_fraction():
    assert estimate_left(10.0, 25.0, 100.0) == pytest.approx(30.0, rel=1e-12)
    assert estimate_left(10.0, 0.9 * MIN_FRACTION * 100, 100.0) is None  # too early
    assert estimate_left(10.0, 100.0, 100.0) is None and estimate_left(1.0, 1.0, None) is None


def test_plain_line_uses_the_scripted_clock_and_rounds_long_estimates():
    clock = _Clock()
    s = io.StringIO()
    with Progress("job", 100, "cells", stream=s, interval=0.0, clock=clock.perf_counter) as p:
        clock.now = 20.0
        p.update(10)
    line = s.getvalue().splitlines()[0]
    assert line == "dctvib: job: 10/100 cells (10%), 20.0 s elapsed, about 180 s left"


@pytest.mark.parametrize("workers", [1, 2])
@pytest.mark.parametrize("slowdown", [1.0, 4.0])
def test_reproduce_estimate_within_a_factor_on_a_scripted_run(monkeypatch, capsys, workers,
                                                              slowdown):
    from dctvib.cli.commands import reproduce as cmd
    from dctvib.reporting import parallel
    from dctvib.reporting.sections import SECTIONS

    clock = _Clock()
    finish = parallel.predicted_finish(SECTIONS, workers)
    # the true run: the same schedule with every section's cost off by up to +-30 %
    rng = np.random.default_rng(7)
    noisy = {k: v * rng.uniform(0.7, 1.3) for k, v in parallel.COST_S.items()}
    monkeypatch.setattr(parallel, "COST_S", noisy)
    true = {t: slowdown * v for t, v in parallel.predicted_finish(SECTIONS, workers).items()}
    monkeypatch.setattr(parallel, "COST_S", {k: v for k, v in parallel.COST_S.items()})
    monkeypatch.undo()
    monkeypatch.setattr(progress_module, "time", clock)
    order = sorted(true, key=true.get)
    end = true[order[-1]]
    if workers == 1:  # one after the other, each reported as it starts
        events = [(true[order[k - 1]] if k else 0.0, t) for k, t in enumerate(order)]
    else:  # each reported as it ends
        events = [(true[t], t) for t in order]

    def fake(out, params=None, progress=None, **kw):
        for t, title in events:
            clock.now = t
            progress(title)
        clock.now = end

    monkeypatch.setattr("dctvib.reporting.build_report", fake)
    capsys.readouterr()
    cmd._build("unused", "walker2014-table1-fit", False, False, workers, None)
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) >= len(events)
    checked = 0
    for line in lines:
        m = re.search(r", ([\d.]+) s elapsed, about ([\d.]+) s left", line)
        if not m:
            continue
        elapsed, left = float(m.group(1)), float(m.group(2))
        true = end - elapsed
        if true < max(1.0, 0.05 * end):  # the last seconds: a few short sections
            continue
        checked += 1
        assert true / FACTOR <= left <= true * FACTOR, (line, true)
    assert checked >= 5
    # a line at once, before any section has ended (it may take a minute under load)
    assert lines[0] == (f"dctvib: reproduce: 0 sections, 0.0 s elapsed (starting on "
                        f"{workers} process{'es' if workers > 1 else ''})")
    assert re.match(rf"dctvib: reproduce: \d+/{len(finish)} sections \(", lines[1])


#: A real run of ``dctvib reproduce`` (2 processes, the 2-core machine loaded by other
#: jobs, 2026-12-24 20:55 UTC): when each section ended, s, in the order they did. The
#: worker's first task was one that needs the shared results (robustness), not the
#: engagement section the schedule had it start with.
RECORDED_ENDS_S = (20.4, 20.4, 24.0, 26.9, 29.2, 31.8, 37.7, 39.1, 41.9, 42.8, 42.9, 43.7,
                   44.2, 44.5, 44.5, 44.9)


def test_reproduce_estimate_within_a_factor_on_a_recorded_run(monkeypatch, capsys):
    """The recorded section ends replayed on a scripted clock: every estimate made while
    more than 5 % of the run is left (the last seconds are a few short sections) is within
    the factor of the true time left (the first was 2.9 times it: the schedule had the
    worker start before the shared results were ready)."""
    from dctvib.cli.commands import reproduce as cmd
    from dctvib.reporting.sections import SECTIONS

    clock = _Clock()
    monkeypatch.setattr(progress_module, "time", clock)
    titles = [b.title for b in SECTIONS]
    assert len(titles) == len(RECORDED_ENDS_S)
    end = RECORDED_ENDS_S[-1]

    def fake(out, params=None, progress=None, **kw):
        for t, title in zip(RECORDED_ENDS_S, titles, strict=True):
            clock.now = t
            progress(title)  # with 2 processes only the count of ended sections counts

    monkeypatch.setattr("dctvib.reporting.build_report", fake)
    capsys.readouterr()
    cmd._build("unused", "walker2014-table1-fit", False, False, 2, None)
    ratios = []
    for line in capsys.readouterr().err.splitlines():
        m = re.search(r", ([\d.]+) s elapsed, about ([\d.]+) s left", line)
        if m and end - float(m.group(1)) > 0.05 * end:
            ratios.append(float(m.group(2)) / (end - float(m.group(1))))
    assert len(ratios) >= 8
    assert all(1 / FACTOR <= r <= FACTOR for r in ratios), ratios


def test_count_of_sections_was_not_honest():
    """The same scripted run (2 workers, uniform costs) with the old unit, one per
    section: its first estimate is off by more than the factor (why it changed)."""
    from dctvib.reporting import parallel
    from dctvib.reporting.sections import SECTIONS

    finish = parallel.predicted_finish(SECTIONS, 2)
    first = min(finish.values())
    total = max(finish.values())
    counted = estimate_left(first, 1, len(finish))
    assert counted / (total - first) > FACTOR


def _err_without_lines(err: str) -> str:
    return "\n".join(ln for ln in err.splitlines() if not ln.startswith("dctvib: "))


def test_engage_samples_reports_progress_and_takes_quiet(run_cli, monkeypatch):
    monkeypatch.setenv("DCTVIB_PROGRESS_INTERVAL", "0")
    argv = ["engage", "--vehicle", "grounded", "--samples", "200", "--format", "json"]
    r = run_cli(*argv)
    assert r.code == 0, r.err
    lines = [ln for ln in r.err_lines if ln.startswith("dctvib: engage: ")]
    assert lines and lines[-1].startswith("dctvib: engage: 400/400 engagements (100%)")
    assert "\r" not in r.err
    q = run_cli(*argv, "--quiet")
    assert q.code == 0 and q.err == "" and q.out == r.out


def test_engage_map_progress_is_plain_lines_on_a_non_terminal(run_cli, monkeypatch):
    monkeypatch.setenv("DCTVIB_PROGRESS_INTERVAL", "0")
    argv = ["engage-map", "--vary", "speed=80,120", "--samples", "64", "--format", "csv"]
    r = run_cli(*argv)
    assert r.code == 0, r.err
    assert "\r" not in r.err and "\r" not in r.out
    lines = [ln for ln in r.err_lines if ln.startswith("dctvib: engage-map: ")]
    assert lines[-1].startswith("dctvib: engage-map: 2/2 cells (100%)"), r.err
    q = run_cli(*argv, "--quiet")
    assert q.code == 0 and q.err == "" and q.out == r.out


@pytest.mark.parametrize("vehicle,method", [("free", "exact"), ("grounded", "exact"),
                                            ("free", "integrator")])
def test_monte_carlo_batches_give_the_same_samples(vehicle, method):
    from dctvib.timedomain.engagement import monte_carlo, prepare

    setup = prepare("single", 4, "inline4", 100.0, 100.0, vehicle=vehicle)
    calls = []
    a = monte_carlo(setup, 150, 3, compare=False, method=method)
    b = monte_carlo(setup, 150, 3, compare=False, method=method,
                    progress=lambda d, t: calls.append((d, t)))
    # each engagement is integrated alone; batching only changes which call runs it
    assert a.to_dataframe().equals(b.to_dataframe())
    assert a.info["method"] == b.info["method"] == method
    assert calls[-1] == (150, 150) and [d for d, _ in calls] == sorted(d for d, _ in calls)


def test_terminal_bar_shows_the_same_estimate():
    class _Tty(io.StringIO):
        def isatty(self):
            return True

    clock = _Clock()
    s = _Tty()
    with Progress("job", 10, "cells", stream=s, clock=clock.perf_counter) as p:
        clock.now = 4.0
        p.update(2)
        frame = s.getvalue().split("\r")[-1]
    assert "2/10 cells (20%), 4.0 s elapsed, about 16 s left" in frame, frame
    assert "it/s" not in frame and "cells/s" not in frame  # not tqdm's own rate


def test_calibrate_reports_its_starts_and_takes_quiet(run_cli, monkeypatch):
    monkeypatch.setenv("DCTVIB_PROGRESS_INTERVAL", "0")
    argv = ["calibrate", "--vary", "K1=500:50000", "--vary", "C1=0.5:10", "--vary",
            "K3=1e4:1e5", "--vary", "K4=2e4:3e5", "--vary", "J4=0.004:0.04", "--vary",
            "K5=400:4000", "--vary", "C5=8:80", "--starts", "20", "--seed", "1",
            "--format", "json"]
    r = run_cli(*argv)
    assert r.code == 0, r.err
    lines = [ln for ln in r.err_lines if ln.startswith("dctvib: calibrate: ")]
    assert [ln.split()[2] for ln in lines] == ["16/20", "20/20"], r.err
    q = run_cli(*argv, "--quiet")
    assert q.code == 0 and q.err == "" and q.out == r.out


@pytest.mark.slow
def test_engage_map_on_a_cluster_reports_its_cells(run_cli, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setenv("DCTVIB_PROGRESS_INTERVAL", "0")
    r = run_cli("engage-map", "--vary", "speed=80,120", "--samples", "16", "--scheduler",
                "local", "--format", "csv")
    assert r.code == 0, r.err
    lines = [ln for ln in r.err_lines if ln.startswith("dctvib: engage-map: ")]
    assert [ln.split()[2] for ln in lines] == ["1/2", "2/2"], r.err
