"""Ctrl-C during start-up waits for the import under way (dctvib.cli.interrupts).

Each case runs in its own interpreter: the signal handlers of the test process are left
alone. A case sends SIGINT to its own process and then keeps Python busy; it reports
where the ``KeyboardInterrupt`` arrived.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")

_PRELUDE = textwrap.dedent("""
    import json, os, signal, sys, time
    from dctvib.cli.interrupts import RETRY_S, hold_interrupts_in_imports

    def busy(seconds):
        t = time.monotonic()
        while time.monotonic() - t < seconds:
            pass

    def interrupt_then_busy(seconds):
        os.kill(os.getpid(), signal.SIGINT)
        busy(seconds)

    out = {}
""")

# a module whose body interrupts itself, then works for 0.3 s and says it finished
_MODULE = textwrap.dedent("""
    import os, signal, sys, time
    os.kill(os.getpid(), signal.SIGINT)
    t = time.monotonic()
    while time.monotonic() - t < 0.3:
        pass
    finished = True
""")


def _run(tmp_path, body: str) -> dict:
    (tmp_path / "selfinterrupting.py").write_text(_MODULE)
    script = _PRELUDE + textwrap.dedent(body) + "\nprint(json.dumps(out))\n"
    p = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120, env=_env(tmp_path))
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1])


def _env(tmp_path):
    import os

    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), *sys.path])
    return env


def test_an_interrupt_during_an_import_is_raised_when_the_import_has_finished(tmp_path):
    out = _run(tmp_path, """
        with hold_interrupts_in_imports():
            try:
                import selfinterrupting
                t_done = time.monotonic()
                busy(5.0)
                out["where"] = "never"
            except KeyboardInterrupt:
                out["where"] = "after"
                out["late_s"] = time.monotonic() - t_done
        out["finished"] = getattr(sys.modules.get("selfinterrupting"), "finished", False)
    """)
    assert out["where"] == "after" and out["finished"] is True
    assert out["late_s"] < 2.0  # looked at again every RETRY_S (0.02 s), not at the end


def test_without_the_hold_the_same_import_is_interrupted_inside(tmp_path):
    # the control: the case above tests something only because Python's own handler
    # raises inside the module body
    out = _run(tmp_path, """
        try:
            import selfinterrupting
            out["where"] = "never"
        except KeyboardInterrupt:
            out["where"] = "inside"
        out["finished"] = "selfinterrupting" in sys.modules
    """)
    assert out == {"where": "inside", "finished": False}


def test_outside_imports_an_interrupt_is_raised_at_once(tmp_path):
    out = _run(tmp_path, """
        with hold_interrupts_in_imports():
            t = time.monotonic()
            try:
                interrupt_then_busy(5.0)
                out["where"] = "never"
            except KeyboardInterrupt:
                out["where"] = "at once"
                out["after_s"] = time.monotonic() - t
    """)
    assert out["where"] == "at once" and out["after_s"] < 1.0


def test_pydantics_code_is_not_interrupted_either(tmp_path):
    # pydantic-core builds a model's validator in compiled code that calls Python; a
    # KeyboardInterrupt there panics (a Rust backtrace, not dctvib's one line)
    out = _run(tmp_path, """
        g = {"__name__": "pydantic._internal._test_held", "interrupt_then_busy":
             interrupt_then_busy}
        exec("def build():\\n    interrupt_then_busy(0.3)\\n    return 'built'\\n", g)
        with hold_interrupts_in_imports():
            try:
                out["result"] = g["build"]()
                busy(5.0)
                out["where"] = "never"
            except KeyboardInterrupt:
                out["where"] = "after"
    """)
    assert out == {"result": "built", "where": "after"}


def test_handlers_are_restored_and_an_ignored_sigint_is_left_ignored(tmp_path):
    out = _run(tmp_path, """
        with hold_interrupts_in_imports():
            out["inside"] = signal.getsignal(signal.SIGINT) is not signal.default_int_handler
        out["int_restored"] = signal.getsignal(signal.SIGINT) is signal.default_int_handler
        out["alrm_restored"] = signal.getsignal(signal.SIGALRM) == signal.SIG_DFL
        out["timer_off"] = signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        with hold_interrupts_in_imports():
            out["ignored_kept"] = signal.getsignal(signal.SIGINT) == signal.SIG_IGN
            interrupt_then_busy(0.2)  # ignored: nothing is raised
    """)
    assert out == {"inside": True, "int_restored": True, "alrm_restored": True,
                   "timer_off": True, "ignored_kept": True}


def test_imports_already_under_way_when_the_hold_starts_do_not_count(tmp_path):
    # dctvib's command run from a module's body: that import does not hold interrupts
    (tmp_path / "runs_dctvib.py").write_text(textwrap.dedent("""
        import time
        from dctvib.cli.interrupts import hold_interrupts_in_imports
        import os, signal
        where = "never"
        with hold_interrupts_in_imports():
            try:
                os.kill(os.getpid(), signal.SIGINT)
                t = time.monotonic()
                while time.monotonic() - t < 5.0:
                    pass
            except KeyboardInterrupt:
                where = "at once"
    """))
    out = _run(tmp_path, """
        import runs_dctvib
        out["where"] = runs_dctvib.where
    """)
    assert out == {"where": "at once"}


def test_the_workers_of_reproduce_start_with_sigint_blocked():
    # a terminal's Ctrl-C reaches every process of its group: a worker still importing
    # would print its own traceback (dctvib.reporting.parallel._interrupts_blocked)
    from dctvib.reporting.parallel import start_pool, stop_pool

    pool = start_pool(2)
    try:
        pids = list(pool._processes)
        assert len(pids) == 1
        status = open(f"/proc/{pids[0]}/status").read() if sys.platform == "linux" else ""
        if not status:
            pytest.skip("no /proc to read a process's signal mask")
        blocked = int(next(x for x in status.splitlines() if x.startswith("SigBlk:"))
                      .split()[1], 16)
        bit = 1 << (2 - 1)  # SIGINT is 2
        assert blocked & bit, status  # blocked from the start (ignored only later)
        import signal

        # and the calling process's mask is as it was
        assert signal.SIGINT not in signal.pthread_sigmask(signal.SIG_BLOCK, set())
    finally:
        stop_pool(pool)
