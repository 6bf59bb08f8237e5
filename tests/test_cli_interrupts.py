"""Ctrl-C while pydantic works waits for it to return (dctvib.cli.interrupts), and the
report's workers start with Ctrl-C blocked (dctvib.reporting.parallel).

Each case runs in its own interpreter: the signal handlers of the test process are left
alone. A case sends SIGINT to its own process and keeps Python busy; it reports where the
``KeyboardInterrupt`` arrived.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")

_PRELUDE = textwrap.dedent("""
    import json, os, signal, sys, time, traceback
    from dctvib.cli.interrupts import RETRY_S, hold_interrupts_in_pydantic

    def busy(seconds):
        t = time.monotonic()
        while time.monotonic() - t < seconds:
            pass

    def interrupt():
        os.kill(os.getpid(), signal.SIGINT)

    def interrupt_then_busy(seconds):
        interrupt()
        busy(seconds)

    # a function of a module of the pydantic package, as the hold sees it
    PYD = {"__name__": "pydantic._internal._test_held", "interrupt_then_busy":
           interrupt_then_busy, "interrupt": interrupt}
    exec("def build(s):\\n    interrupt_then_busy(s)\\n    return 'built'\\n"
         "def poke():\\n    interrupt()\\n", PYD)

    out = {}
""")

# a module whose body interrupts itself, then works for 0.3 s and says it finished
_MODULE = textwrap.dedent("""
    import os, signal, time
    os.kill(os.getpid(), signal.SIGINT)
    t = time.monotonic()
    while time.monotonic() - t < 0.3:
        pass
    finished = True
""")


def _run(tmp_path, body: str) -> tuple[dict, str]:
    (tmp_path / "selfinterrupting.py").write_text(_MODULE)
    script = _PRELUDE + textwrap.dedent(body) + "\nprint(json.dumps(out))\n"
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), *sys.path])
    p = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120, env=env)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1]), p.stderr


def test_an_interrupt_in_pydantics_code_is_raised_when_pydantic_has_returned(tmp_path):
    out, _ = _run(tmp_path, """
        with hold_interrupts_in_pydantic():
            try:
                out["result"] = PYD["build"](0.3)
                t = time.monotonic()
                busy(5.0)
                out["where"] = "never"
            except KeyboardInterrupt:
                out["where"] = "after"
                out["late_s"] = time.monotonic() - t
    """)
    assert out["result"] == "built" and out["where"] == "after"
    assert out["late_s"] < 2.0  # looked at again every RETRY_S (0.02 s), not at the end


def test_without_the_hold_pydantics_code_is_interrupted_inside(tmp_path):
    # the control: the case above tests something only because Python's own handler
    # raises inside the function
    out, _ = _run(tmp_path, """
        try:
            out["result"] = PYD["build"](0.3)
        except KeyboardInterrupt:
            out["where"] = "inside"
    """)
    assert out == {"where": "inside"}


def test_a_real_pydantic_model_is_built_whole(tmp_path):
    # SIGINT while pydantic generates a model's schema (a field type's hook, called from
    # pydantic's code): the class is made, then the interrupt arrives
    out, _ = _run(tmp_path, """
        import pydantic

        class Slow:
            @classmethod
            def __get_pydantic_core_schema__(cls, source, handler):
                from pydantic_core import core_schema
                interrupt_then_busy(0.2)
                return core_schema.any_schema()

        with hold_interrupts_in_pydantic():
            try:
                class M(pydantic.BaseModel):
                    x: Slow
                out["built"] = M.__pydantic_complete__
                busy(5.0)
                out["where"] = "never"
            except KeyboardInterrupt as e:
                out["where"] = "after" if "M" in dir() else "inside"
    """)
    assert out == {"built": True, "where": "after"}


def test_elsewhere_an_interrupt_is_raised_at_once_also_in_an_import(tmp_path):
    out, _ = _run(tmp_path, """
        with hold_interrupts_in_pydantic():
            t = time.monotonic()
            try:
                interrupt_then_busy(5.0)
                out["where"] = "never"
            except KeyboardInterrupt:
                out["plain"] = time.monotonic() - t < 1.0
            try:
                import selfinterrupting
                out["where"] = "never"
            except KeyboardInterrupt:
                out["import_finished"] = "selfinterrupting" in sys.modules
    """)
    assert out == {"plain": True, "import_finished": False}


def test_a_held_interrupt_is_raised_when_the_block_ends_and_only_once(tmp_path):
    out, _ = _run(tmp_path, """
        try:
            with hold_interrupts_in_pydantic():
                PYD["poke"]()  # held, and the block ends before the timer looks again
            out["at_exit"] = False
        except KeyboardInterrupt:
            out["at_exit"] = True
        busy(0.1)  # a timer left armed would now kill the process (SIGALRM, SIG_DFL)
        out["disarmed"] = signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
        # two Ctrl-C: the second, outside pydantic, raises; nothing is raised after it
        with hold_interrupts_in_pydantic():
            try:
                PYD["poke"]()
                interrupt_then_busy(1.0)
                out["twice"] = "never"
            except KeyboardInterrupt:
                out["twice"] = "once"
            try:
                busy(0.3)  # the timer would have fired by now
                out["again"] = False
            except KeyboardInterrupt:
                out["again"] = True
        out["timer_off"] = signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
    """)
    assert out == {"at_exit": True, "disarmed": True, "twice": "once", "again": False,
                   "timer_off": True}


def test_an_interrupt_as_the_block_ends_is_raised_once_and_handlers_restored(tmp_path):
    # SIGINT raised from C, then __exit__ called from C: the first Python code to see the
    # signal is __exit__'s own first line, before it marks itself closing
    out, _ = _run(tmp_path, """
        import ctypes, itertools, operator
        raise_ = getattr(ctypes.CDLL(None), "raise")
        h = hold_interrupts_in_pydantic()
        h.__enter__()
        try:
            list(itertools.starmap(operator.call, [(raise_, signal.SIGINT),
                                                   (h.__exit__, None, None, None)]))
            out["raised"] = False
        except KeyboardInterrupt:
            tb, t = [], sys.exc_info()[2]
            while t:
                tb.append(t.tb_frame.f_code.co_name)
                t = t.tb_next
            out["raised"] = tb[-1]
        out["int"] = signal.getsignal(signal.SIGINT) is signal.default_int_handler
        out["alrm"] = signal.getsignal(signal.SIGALRM) == signal.SIG_DFL
    """)
    assert out == {"raised": "__exit__", "int": True, "alrm": True}


def test_a_callers_alarm_is_left_alone(tmp_path):
    out, _ = _run(tmp_path, """
        def mine(signum, frame):
            out["mine"] = True
        signal.signal(signal.SIGALRM, mine)
        with hold_interrupts_in_pydantic():
            out["kept"] = signal.getsignal(signal.SIGINT) is signal.default_int_handler
            signal.setitimer(signal.ITIMER_REAL, 0.05)
            busy(0.3)
        out["still_mine"] = signal.getsignal(signal.SIGALRM) is mine
    """)
    assert out == {"kept": True, "mine": True, "still_mine": True}


def test_handlers_are_restored_and_an_ignored_sigint_is_left_ignored(tmp_path):
    out, _ = _run(tmp_path, """
        with hold_interrupts_in_pydantic():
            out["inside"] = signal.getsignal(signal.SIGINT) is not signal.default_int_handler
        out["int_restored"] = signal.getsignal(signal.SIGINT) is signal.default_int_handler
        out["alrm_restored"] = signal.getsignal(signal.SIGALRM) == signal.SIG_DFL
        try:
            with hold_interrupts_in_pydantic():
                raise ValueError("x")
        except ValueError:
            out["after_error"] = signal.getsignal(signal.SIGINT) is signal.default_int_handler
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        with hold_interrupts_in_pydantic():
            out["ignored_kept"] = signal.getsignal(signal.SIGINT) == signal.SIG_IGN
            interrupt_then_busy(0.2)  # ignored: nothing is raised
    """)
    assert out == {"inside": True, "int_restored": True, "alrm_restored": True,
                   "after_error": True, "ignored_kept": True}


def test_pydantic_frames_under_way_when_the_hold_starts_do_not_count(tmp_path):
    out, _ = _run(tmp_path, """
        def inside():
            with hold_interrupts_in_pydantic():
                try:
                    interrupt_then_busy(5.0)
                    return "never"
                except KeyboardInterrupt:
                    return "at once"
        g = {"__name__": "pydantic._test_caller", "inside": inside}
        exec("def call():\\n    return inside()\\n", g)
        out["where"] = g["call"]()
    """)
    assert out == {"where": "at once"}


def test_a_held_interrupt_waits_for_the_workers_to_start(tmp_path):
    # a Ctrl-C held in pydantic, whose timer fires while reproduce starts its worker: it
    # is raised after the worker has started (the signals are blocked there), so the
    # worker does not print an EOFError from a half-written start
    out, err = _run(tmp_path, """
        import dctvib.reporting.parallel as par
        for i in range(3):
            try:
                with hold_interrupts_in_pydantic():
                    PYD["poke"]()
                    pool = par.start_pool(2)
                    par.stop_pool(pool)
                    busy(1.0)
                out[str(i)] = "never"
            except KeyboardInterrupt:
                tb = traceback.extract_tb(sys.exc_info()[2])
                names = {f.name for f in tb}
                out[str(i)] = ("inside the start" if names & {"_launch", "spawnv_passfds",
                               "submit", "_spawn_process", "start"} else "after")
            out[f"mask{i}"] = signal.SIGINT in signal.pthread_sigmask(signal.SIG_BLOCK, set())
        time.sleep(1.0)  # a worker's own error would be printed by now
    """)
    assert out == {"0": "after", "1": "after", "2": "after",
                   "mask0": False, "mask1": False, "mask2": False}
    assert "Error" not in err and "Traceback" not in err, err


def test_the_workers_of_reproduce_start_with_sigint_blocked(tmp_path):
    # a terminal's Ctrl-C reaches every process of its group: a worker still importing
    # would print its own traceback (dctvib.reporting.parallel._interrupts_blocked). In a
    # fresh interpreter, where multiprocessing's resource tracker is started by start_pool
    # (and unblocks SIGINT when it has started its process)
    if not os.path.exists("/proc/self/status"):
        pytest.skip("no /proc to read a process's signal mask")
    out, _ = _run(tmp_path, """
        from dctvib.reporting.parallel import start_pool, stop_pool
        pool = start_pool(2)
        try:
            pids = list(pool._processes)
            status = open(f"/proc/{pids[0]}/status").read()
            mask = int(next(x for x in status.splitlines() if x.startswith("SigBlk:"))
                       .split()[1], 16)
            out["workers"] = len(pids)
            out["sigint"] = bool(mask & (1 << (signal.SIGINT - 1)))  # from the start
            out["sigalrm"] = bool(mask & (1 << (signal.SIGALRM - 1)))
            here = signal.pthread_sigmask(signal.SIG_BLOCK, set())
            out["here"] = sorted(int(x) for x in here)  # as it was
        finally:
            stop_pool(pool)
    """)
    assert out == {"workers": 1, "sigint": True, "sigalrm": True, "here": []}
