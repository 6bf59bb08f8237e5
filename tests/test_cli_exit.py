"""The console script's quick exit (``cli.main._exit``): the status, everything printed and
the ``atexit`` handlers survive skipping the interpreter's teardown; a thread that is not a
daemon is still waited for."""

from __future__ import annotations

import subprocess
import sys

import pytest

#: atexit handler and a write without newline (left in the buffer), then the CLI
PRELUDE = ("import atexit, sys, threading, time; "
           "atexit.register(lambda: print('handler ran', flush=False)); ")


def _run(body: str, tmp_path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", PRELUDE + body], capture_output=True,
                          text=True, cwd=tmp_path, timeout=120)


@pytest.mark.parametrize("argv, code", [(["modal"], 0), (["modal", "--bogus"], 2)])
def test_status_output_and_exit_handlers_survive_the_quick_exit(tmp_path, argv, code):
    p = _run(f"from dctvib.cli.main import main, run; sys.argv = ['dctvib'] + {argv!r}; "
             "sys.stdout.write('unflushed '); run()", tmp_path)
    assert p.returncode == code, p.stderr
    assert p.stdout.startswith("unflushed ")
    assert p.stdout.rstrip().endswith("handler ran")  # ran last, and its output kept
    if code == 0:  # the whole table: every mode of the default model is printed
        assert p.stdout.count("\n") > 8 and "frequency_hz" in p.stdout
    else:
        assert p.stderr.startswith("dctvib: error: ") and p.stderr.count("\n") == 1


def test_a_running_thread_that_is_not_a_daemon_is_waited_for(tmp_path):
    """The command returns at once (stubbed) while the thread still sleeps: the thread's
    line is printed, so the process waited for it (the quick exit would have ended it)."""
    p = _run("t = threading.Thread(target=lambda: (time.sleep(0.5), print('thread done'))); "
             "t.start(); import dctvib.cli.main as m; m.main = lambda *a: 0; m.run()",
             tmp_path)
    assert p.returncode == 0, p.stderr
    assert "thread done" in p.stdout and p.stdout.rstrip().endswith("handler ran")


def test_a_daemon_thread_does_not_hold_the_exit(tmp_path):
    """The same with a daemon thread: the quick exit ends the process before it prints."""
    p = _run("t = threading.Thread(target=lambda: (time.sleep(5), print('thread done')), "
             "daemon=True); t.start(); import dctvib.cli.main as m; m.main = lambda *a: 3; "
             "m.run()", tmp_path)
    assert p.returncode == 3, p.stderr
    assert "thread done" not in p.stdout and p.stdout.rstrip().endswith("handler ran")


def test_output_that_cannot_be_written_fails_the_exit(tmp_path):
    """Standard output on a full device (/dev/full): exit 120, as Python's own exit."""
    import os

    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}  # buffered
    with open("/dev/full", "w") as full:
        p = subprocess.run([sys.executable, "-c", "import sys, dctvib.cli.main as m; "
                            "m.main = lambda *a: (sys.stdout.write('x' * 10), 0)[1]; m.run()"],
                           stdout=full, stderr=subprocess.PIPE, text=True, timeout=120,
                           cwd=tmp_path, env=env)
    assert p.returncode == 120, p.stderr
