"""Progress of long runs (issue 11): a plain periodic line on a non-terminal stderr, with
the work done, the total and the time left; nothing with --quiet; never on stdout, and a
failing run still ends with its one error line."""

from __future__ import annotations

import io

import pytest

from dctvib.progress import Progress


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_plain_lines_when_not_a_terminal():
    s = io.StringIO()
    with Progress("job", 10, "chunk", stream=s, interval=0.0) as p:
        p.update(2)
        p.update(5, note="H = 16")
    lines = s.getvalue().splitlines()
    assert lines[0].startswith("dctvib: job: 2/10 chunk (20%)")
    assert "s left" in lines[0]
    assert lines[1].startswith("dctvib: job: 5/10 chunk (50%)") and "(H = 16)" in lines[1]
    assert lines[-1].startswith("dctvib: job: 5/10 chunk")  # the final line


def test_interval_limits_the_lines(monkeypatch):
    monkeypatch.setenv("DCTVIB_PROGRESS_INTERVAL", "3600")
    s = io.StringIO()
    with Progress("job", 100, stream=s) as p:
        for i in range(100):
            p.update(i + 1)
    assert s.getvalue() == ""  # a run shorter than one interval prints nothing


def test_quiet_and_failure_print_nothing_more():
    s = io.StringIO()
    with Progress("job", 10, stream=s, quiet=True, interval=0.0) as p:
        p.update(3)
    assert s.getvalue() == ""
    s = io.StringIO()
    with pytest.raises(RuntimeError), Progress("job", 10, stream=s, interval=0.0) as p:
        p.update(3)
        raise RuntimeError
    assert len(s.getvalue().splitlines()) == 1  # no final line after a failure


def test_terminal_gets_a_tqdm_bar():
    s = _Tty()
    with Progress("job", 4, "chunk", stream=s) as p:
        p.update(1)
        p.update(4)
    assert "job" in s.getvalue() and "4/4" in s.getvalue()


@pytest.mark.parametrize("argv,desc", [
    (["campbell", "--vehicle", "grounded", "--speed-range", "50:600:300"], "campbell"),
    (["sweep", "--vary", "K1=500:50000:log", "--samples", "300", "--chunk", "100"], "sweep"),
    (["simulate", "--duration", "0.05", "--speed", "100"], "simulate"),
])
def test_commands_report_progress_on_stderr_only(run_cli, monkeypatch, argv, desc):
    monkeypatch.setenv("DCTVIB_PROGRESS_INTERVAL", "0")
    r = run_cli(*argv)
    assert r.code == 0, r.err
    assert any(ln.startswith(f"dctvib: {desc}: ") for ln in r.err_lines), r.err
    assert f"dctvib: {desc}:" not in r.out
    q = run_cli(*argv, "--quiet")
    assert q.code == 0 and q.err == ""
    # the same output (but the solver's wall time that simulate prints last)
    assert q.out.splitlines()[:-1] == r.out.splitlines()[:-1]


def test_failing_sweep_ends_with_its_error_line(run_cli, monkeypatch):
    monkeypatch.setenv("DCTVIB_PROGRESS_INTERVAL", "0")
    r = run_cli("sweep", "--vary", "K1=1:2", "--dof", "flux", "--samples", "10")
    assert r.code == 2
    assert len(r.err_lines) == 1 and r.err_lines[0].startswith("dctvib: error: dof = ")


def test_sweep_speed_reports_speed_and_harmonics(run_cli, monkeypatch):
    monkeypatch.setenv("DCTVIB_PROGRESS_INTERVAL", "0")
    r = run_cli("sweep-speed", "--damper", "alt1", "--speed-range", "80:120:5",
                "--format", "json")
    assert r.code == 0, r.err
    lines = [ln for ln in r.err_lines if ln.startswith("dctvib: sweep-speed: ")]
    assert lines and "rad/s" in lines[-1] and "H = " in r.err
    assert lines[-1].startswith("dctvib: sweep-speed: 40/40 rad/s (100%)")
