"""Issue 14: one test per serious failure found by fuzzing (each failed before the fix:
a traceback, a silent NaN, nonsense accepted, a runaway allocation, a blocking read)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from same_numbers import assert_same_metrics

#: The one-line message contract: ``dctvib: error: FIELD = VALUE: reason``.
MESSAGE = re.compile(r"^dctvib: error: \S[^=]* = .+: .+$")


def refused(res, *needles):
    """Exit 2 with one stderr line in the message format (naming every needle)."""
    assert res.code == 2, (res.code, res.out[-500:], res.err[-2000:])
    assert len(res.err_lines) == 1, res.err
    assert MESSAGE.match(res.err_lines[0]), res.err_lines[0]
    assert "Traceback" not in res.err
    for n in needles:
        assert n in res.err_lines[0], (n, res.err_lines[0])
    return res.err_lines[0]


# --- extreme numbers -------------------------------------------------------------------

@pytest.mark.parametrize("argv, needle", [
    (["response", "--vehicle", "grounded", "--speed", "1e-320"], "--speed"),
    (["campbell", "--vehicle", "grounded", "--speed-range", "1e-320:1e-319:3"], "--speed-range"),
    (["sweep-speed", "--speed-range", "1:1e308:5"], "--speed-range"),
    (["simulate", "--speed", "100", "--duration", "1e308"], "duration"),
    (["simulate", "--speed", "100", "--duration", "1e6"], "integrator steps"),
    (["simulate", "--speed", "100", "--rtol", "1e308", "--duration", "0.01"], "rtol"),
    (["modal", "--set", "K1=1e308"], "K1"),
    (["modal", "--set", "J1=1e-320"], "J1"),
    (["response", "--vehicle", "grounded", "--speed", "100", "--set", "J1=1e-320"], "J1"),
])
def test_extreme_numbers_refused(run_cli, argv, needle):
    refused(run_cli(*argv), needle)


@pytest.mark.parametrize("argv", [
    ["sweep", "--vary", "K1=500:50000", "--samples", "4", "--seed", "-1"],
    ["engage", "--vehicle", "grounded", "--samples", "2", "--seed", "-1"],
    ["sweep", "--vary", "K1=500:50000", "--samples", "99999999999999999999999"],
])
def test_negative_and_huge_integers_refused(run_cli, argv):
    refused(run_cli(*argv))


# --- nonsense accepted before ----------------------------------------------------------

@pytest.mark.parametrize("argv, needle", [
    (["sweep", "--vary", "K1=500:50000", "--samples", "4", "--speed-range", "0:100:5"],
     "speed"),
    (["sweep", "--vary", "mV=1:2", "--samples", "4"], "mV"),
    (["sweep", "--vary", "K1=500:50000", "--samples", "4", "--out", ""], "--out"),
    (["sweep", "--vary", "K1=500:50000", "--samples", "4", "--metric", ""], "--metric"),
    (["sweep", "--vary", "K1=500:50000", "--samples", "4", "--metric="], "--metric"),
    (["modal", "--plot", ""], "--plot"),
])
def test_nonsense_options_refused(run_cli, argv, needle):
    refused(run_cli(*argv), needle)


def test_engine_amplitude_1e200_refused(run_cli, tmp_path):
    f = tmp_path / "e.toml"
    f.write_text("orders = [2.0, 4.0]\namplitudes = [1e200, 0.7]\n")
    refused(run_cli("response", "--vehicle", "grounded", "--speed", "100", "--engine", str(f)),
            "amplitudes[0]")


@pytest.mark.parametrize("entry, needle", [
    ('{ value = 10000, unit = "lbf ft/deg" }', "unit"),
    ("{ value = true }", "value"),
    ("1e308", "K1"),
])
def test_parameter_file_values_refused(run_cli, tmp_path, entry, needle):
    f = tmp_path / "p.toml"
    f.write_text(f'extends = "walker2014-table1-fit"\n[common]\nK1 = {entry}\n')
    refused(run_cli("modal", "--params", str(f)), needle)


def test_damping_ratios_are_never_negative_round_off(run_cli):
    # undamped couplings: every ratio is exactly 0 (eig gives -1e-15 .. -1e-9 round-off)
    res = run_cli("modal", "--vehicle", "grounded", "--set", "C1=0", "--set", "C5=0",
                  "--format", "json")
    assert res.code == 0, res.err
    zeta = [m["damping_ratio"] for m in json.loads(res.out)["modes"]]
    assert zeta and all(z == 0.0 for z in zeta), zeta


# --- deep TOML, FIFOs, devices ---------------------------------------------------------

DEEP = "x = " + "[" * 3000 + "]" * 3000 + "\n"


@pytest.mark.parametrize("option", ["--params", "--engine", "--damper"])
def test_deeply_nested_toml_refused(run_cli, tmp_path, option):
    f = tmp_path / "deep.toml"
    f.write_text(DEEP)
    argv = ["response", "--vehicle", "grounded", "--speed", "100", option,
            str(f)] if option != "--params" else \
        ["modal", "--params", str(f)]
    refused(run_cli(*argv), str(f))


def test_deeply_nested_tables_refused(run_cli, tmp_path):
    f = tmp_path / "tables.toml"
    f.write_text("a" + ".a" * 2000 + " = 1\n")
    refused(run_cli("modal", "--params", str(f)), "nested")


@pytest.mark.parametrize("argv", [
    ["response", "--vehicle", "grounded", "--speed", "100", "--engine", "{f}"],
    ["engine", "--engine", "si-inline4", "--pressure-trace", "{f}"],
    ["response", "--vehicle", "grounded", "--speed", "100", "--damper", "{f}"],
    ["modal", "--params", "{f}"],
])
def test_fifo_and_device_inputs_are_not_read(run_cli, tmp_path, argv):
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    for f in (str(fifo), "/dev/zero"):  # a FIFO would block; /dev/zero never ends
        refused(run_cli(*[a.format(f=f) for a in argv]), "not a regular file")


# --- scheduler, interrupts, messages ---------------------------------------------------

@pytest.mark.parametrize("address", ["garbage", "127.0.0.1", "tcp://", "tls://127.0.0.1:1"])
def test_bad_scheduler_addresses(run_cli, address):
    refused(run_cli("sweep", "--vary", "K1=500:50000", "--samples", "4",
                    "--scheduler", address), "--scheduler")


def test_a_refused_scheduler_leaves_dask_as_it_was():
    """A failed connection must not make dask.distributed the process's default
    scheduler (xarray's netCDF writer then tried to reach the refused address)."""
    import dask

    from dctvib.cluster import connect
    from dctvib.errors import InputError

    before = dask.config.get("scheduler", None)
    with pytest.raises(InputError):
        connect("tls://127.0.0.1:1", timeout_s=2.0)
    assert dask.config.get("scheduler", None) == before


@pytest.mark.parametrize("address", ["tls://127.0.0.1:1", "tcp://127.0.0.1:1"])
def test_a_failed_connection_leaves_no_client_for_the_garbage_collector(address):
    """A Client that failed to connect, left in a reference cycle, was closed by the
    garbage collector at a moment of its choosing: inside the next Client's start, which
    deadlocked distributed 2024.1 (a hung test). dctvib closes it before it says no."""
    import gc

    distributed = pytest.importorskip("distributed")
    from dctvib.cluster import connect
    from dctvib.errors import InputError

    gc.collect()
    with pytest.raises(InputError):
        connect(address, timeout_s=1.0)
    # gc.get_objects() holds unreachable objects until they are collected
    left = [o for o in gc.get_objects()
            if isinstance(o, distributed.Client) and o.status != "closed"]
    assert left == []


@pytest.mark.parametrize("argv", [
    ["sweep", "--vary", "K1=500:50000", "--samples", "4"],
    ["engage-map", "--vary", "speed=100,200", "--samples", "2"],
    ["calibrate", "--vary", "K1=1000:10000", "--starts", "2"],
])
def test_scheduler_without_distributed_says_what_to_install(run_cli, monkeypatch, argv):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import fails as if absent
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    line = refused(run_cli(*argv, "--scheduler", "tcp://127.0.0.1:8786"))
    assert "pip install 'dctvib[distributed]'" in line


def test_interrupt_is_one_line_exit_2(run_cli, monkeypatch):
    from dctvib.cli import main as main_mod

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    # during start-up: click, the commands (and numpy, scipy) are imported inside main
    monkeypatch.setattr(main_mod, "_group", interrupted)
    refused(run_cli("modal"), "interrupt")
    monkeypatch.undo()
    import dctvib.cli.commands as commands_mod

    monkeypatch.setattr(type(main_mod.cli), "_load", interrupted)
    monkeypatch.setattr(type(main_mod.cli), "_loaded", False)
    if hasattr(commands_mod, "load"):  # one command's module imported at a time
        monkeypatch.setattr(commands_mod, "load", interrupted)
    monkeypatch.setattr(main_mod.cli, "commands", {})  # not loaded yet
    refused(run_cli("modal"), "interrupt")
    monkeypatch.undo()
    monkeypatch.setattr(type(main_mod.cli), "invoke", interrupted)  # while running
    refused(run_cli("modal"), "interrupt")


def test_interrupt_of_the_real_command_at_start_up(tmp_path):
    """SIGINT to a starting ``dctvib`` process (while it imports): one line, exit 2."""
    import signal
    import time

    # the script imports the console script's module, says so, and runs the command.
    # Before that no dctvib code can act on a signal: before the interpreter runs Python
    # code a SIGINT kills it, and during the import of dctvib.cli.main itself (the
    # package's __init__, errors, main: about 1-7 ms, more on a loaded machine, 0.05 s
    # seen in a CI run of 2026-12-17) Python prints its traceback. Everything the command
    # imports after that (click, numpy, pydantic's models, the command) is covered.
    script = ("import sys; from dctvib.cli.main import run; sys.stdout.write('r'); "
              "sys.stdout.flush(); sys.argv = ['dctvib', 'modal']; run()")
    for delay in (0.05, 0.3):
        p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, cwd=tmp_path,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        assert p.stdout.read(1) == "r"
        time.sleep(delay)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
        if p.returncode == 0:  # finished before the signal: nothing to check
            continue
        lines = [x for x in err.splitlines() if x.strip()]
        assert p.returncode == 2 and len(lines) == 1, err
        assert lines[0].startswith("dctvib: error: interrupt = "), err


@pytest.mark.parametrize("argv, start", [
    (["modal", "--bogus"], "option = '--bogus'"),
    (["bogus"], "command = 'bogus'"),
    (["modal", "--gear"], "--gear = "),
    (["modal", "--gear", "x"], "--gear = 'x'"),
    (["simulate"], "--speed = "),
    (["modal", "extra"], "argument = 'extra'"),
    (["engine", "--max-order", "1e9"], "--max-order = '1e9'"),
])
def test_click_usage_errors_in_the_message_format(run_cli, argv, start):
    line = refused(run_cli(*argv))
    assert line.startswith("dctvib: error: " + start), line


def test_os_errors_name_the_users_path_not_a_temporary_file(run_cli, tmp_path,
                                                           monkeypatch):
    # -q: the error line is the question, not the progress lines a slow first compile
    # (or this interval of 0 s) puts on standard error before it
    monkeypatch.setenv("DCTVIB_PROGRESS_INTERVAL", "0")
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    target = ro / "x.csv"
    try:
        if os.access(ro, os.W_OK):  # running as root: permissions do not bind
            target = "/proc/x.csv"
        line = refused(run_cli("simulate", "--speed", "100", "--duration", "0.01", "-q",
                               "--out", str(target)), str(target))
    finally:
        ro.chmod(0o700)
    assert ".x.csv." not in line  # the temporary file's name


def test_no_arguments_prints_usage(run_cli):
    res = run_cli()
    assert res.code == 0 and res.out.startswith("Usage: dctvib") and not res.err


# --- bounded memory --------------------------------------------------------------------

def test_memory_limit_refuses_with_the_input_and_the_estimate(run_cli, monkeypatch, tmp_path):
    f = tmp_path / "e.toml"
    n = 5000
    f.write_text(f"orders = {[0.5 * (k + 1) for k in range(n)]}\n"
                 f"amplitudes = {[0.01] * n}\n")
    monkeypatch.setenv("DCTVIB_MEMORY_LIMIT_GIB", "2")
    line = refused(run_cli("campbell", "--vehicle", "grounded", "--speed-range", "50:400:4000",
                           "--engine", str(f),
                           "-q"), "speed")
    # 4000 speeds x 5000 orders: the solve's amplitudes 4 N K (16 n + 24) bytes = 7.7 GiB
    # (n = 5 DOFs) and the trigonometric coefficients 16 N n (M + 1) = 1.5 GiB
    assert "needs about 9.3 GiB, above the 2 GiB memory limit" in line
    # one speed of the same engine is small (the exact peak-to-peak works in chunks of
    # its grid): it runs
    r = run_cli("response", "--vehicle", "grounded", "--speed", "100", "--engine", str(f))
    assert r.code == 0, r.err
    monkeypatch.setenv("DCTVIB_MEMORY_LIMIT_GIB", "nonsense")
    refused(run_cli("response", "--vehicle", "grounded", "--speed", "100"),
            "DCTVIB_MEMORY_LIMIT_GIB")


def test_limit_from_environment_setter_and_address_space(monkeypatch):
    from dctvib import limits

    monkeypatch.setenv(limits.ENV_VAR, "3")
    assert limits.memory_limit_bytes() == 3 * 2**30
    limits.set_memory_limit(0.5)
    try:
        assert limits.memory_limit_bytes() == 2**29
        with pytest.raises(limits.InputError):
            limits.check_memory("n", 1, 2**29 + 1)
        limits.check_memory("n", 1, 2**29)  # at the limit: accepted
        with pytest.raises(limits.InputError):
            limits.set_memory_limit(float("nan"))
    finally:
        limits.set_memory_limit(None)
    monkeypatch.delenv(limits.ENV_VAR)
    import resource

    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    phys = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    expect = 0.5 * min(phys, soft) if soft != resource.RLIM_INFINITY else 0.5 * phys
    assert limits.memory_limit_bytes() == max(0.25 * 2**30, expect)


def test_design_sweep_chunks_to_stay_within_the_limit():
    """A speed range too large for one chunk of designs is split into smaller chunks:
    the metrics are the same (each design is solved on its own) and more chunks
    are used."""
    from dctvib import limits
    from dctvib.linear.design_sweep import DesignSpace, Dimension, design_sweep

    space = DesignSpace((Dimension.parse("K1=500:50000"),))
    speeds = np.linspace(50.0, 400.0, 20000)
    ref = design_sweep("single", space, 6, speed_range=speeds, seed=3)
    # one design's range: solve 4 (16 n + 24) K S bytes = 4 * 104 * 2 * 20000 = 16.6 MB
    # and coefficients 16 S n (M + 1) = 16 * 20000 * 5 * 3 = 4.8 MB; once per chunk the
    # peak-to-peak grid, 32 bytes x 2e6 points = 64 MB. A 200 MiB limit: the budget (half,
    # less the grid) holds 1 design a chunk
    limits.set_memory_limit(200 / 1024)
    try:
        small = design_sweep("single", space, 6, speed_range=speeds, seed=3)
    finally:
        limits.set_memory_limit(None)
    assert ref.meta["chunks"] == 1 and small.meta["chunks"] == 6
    assert list(small.metrics) == list(ref.metrics)
    assert_same_metrics(ref.metrics, small.metrics)  # six chunks against one


LARGE_CASES = [
    ["response", "--vehicle", "grounded", "--speed", "1e-3", "--damper", "alt3"],
    ["sweep", "--vary", "K1=500:50000", "--vary", "K2=1000:9000", "--samples", "100000",
     "--sampling", "grid", "-q"],
    ["campbell", "--vehicle", "grounded", "--engine", "{engine}", "--speed-range", "50:400:4000",
     "-q"],
    ["sweep-speed", "--engine", "{engine}", "--speed-range", "50:400:4000", "-q"],
    ["rattle", "--mesh", "i1:backlash=1e-4", "--speed", "100", "--duration", "1e6"],
]


@pytest.mark.parametrize("argv", LARGE_CASES, ids=lambda a: " ".join(a[:4]))
def test_large_cases_refused_under_an_address_space_limit(argv, tmp_path):
    """Run in a subprocess limited to 3 GiB of address space (no DCTVIB_MEMORY_LIMIT_GIB):
    the default limit follows RLIMIT_AS and every case is refused up front with exit 2,
    not killed by the kernel or stopped by a MemoryError traceback."""
    f = tmp_path / "e.toml"
    n = 5000
    f.write_text(f"orders = {[0.5 * (k + 1) for k in range(n)]}\n"
                 f"amplitudes = {[0.01] * n}\n")
    args = [a.format(engine=f) for a in argv]
    code = textwrap.dedent(f"""
        import resource, sys
        resource.setrlimit(resource.RLIMIT_AS, (3 * 2**30, resource.RLIM_INFINITY))
        from dctvib.cli.main import main
        sys.exit(main({args!r}))
    """)
    env = {k: v for k, v in os.environ.items() if k != "DCTVIB_MEMORY_LIMIT_GIB"}
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, env=env, cwd=tmp_path)
    lines = [x for x in proc.stderr.splitlines() if x.strip()]
    assert proc.returncode == 2, proc.stderr[-2000:]
    assert len(lines) == 1 and MESSAGE.match(lines[0]), proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr


# --- bounded work ----------------------------------------------------------------------

def test_work_limit_refuses_with_the_input_and_the_estimate(run_cli, monkeypatch, tmp_path):
    """5000 commensurate orders (0.5 .. 2500, M = 5000 harmonics) at 1000 speeds: the
    solves need 1000 x 5000 x (5^3 + 10 5^2) = 1.9e9 operations, the exact peak-to-peak
    5 x (5e4 + 5000 signals x 300 x 5001) = 3.75e10: refused up front (the memory limit
    raised so that the work limit is the one tested), naming the speeds and the
    estimate."""
    import time

    f = tmp_path / "e.toml"
    n = 5000
    f.write_text(f"orders = {[0.5 * (k + 1) for k in range(n)]}\n"
                 f"amplitudes = {[0.01] * n}\n")
    monkeypatch.setenv("DCTVIB_MEMORY_LIMIT_GIB", "1000")
    t0 = time.perf_counter()
    line = refused(run_cli("campbell", "--vehicle", "grounded", "--engine", str(f),
                           "--speed-range", "50:400:1000",
                           "-q"), "speed", "1000 operating points (5000 orders, 5 DOFs)")
    assert time.perf_counter() - t0 < 10.0  # refused up front, not after minutes of work
    m = re.search(r"needs about ([0-9.e+]+) operations \(about 7 minutes\), above the "
                  r"work limit of 1e\+10 operations \(DCTVIB_MAX_WORK\)", line)
    assert m, line
    assert float(m.group(1)) == pytest.approx(1.9e9 + 3.75e10, rel=0.02)


@pytest.mark.parametrize("argv, needle", [
    (["sweep-speed", "--engine", "{e500}", "--speed-range", "50:400:200", "--damper",
      "alt1", "-q"], "engine"),                                 # HBM with >= 500 harmonics
    (["sweep", "--vary", "K1=500:50000", "--samples", "10000000", "-q"], "samples"),
    (["sweep-speed", "--speed-range", "50:400:100000", "--damper", "alt1", "-q"],
     "n_points"),
    (["sweep-speed", "--speed-range", "50:400:100000", "-q"], "n_points"),  # linear
    (["calibrate", "--vary", "K1=1000:10000", "--starts", "10000"], "starts"),
    (["response", "--vehicle", "grounded", "--speed", "100", "--damper", "alt1", "--engine",
      "{e5000}"],
     "engine"),                                 # one HBM solve with >= 5000 harmonics
])
def test_abusive_work_refused(run_cli, tmp_path, argv, needle):
    files = {}
    for n in (500, 5000):
        files[f"e{n}"] = f = tmp_path / f"e{n}.toml"
        f.write_text(f"orders = {[0.5 * (k + 1) for k in range(n)]}\n"
                     f"amplitudes = {[0.01] * n}\n")
    line = refused(run_cli(*[a.format(**files) for a in argv]), needle)
    assert "DCTVIB_MAX_WORK" in line


@pytest.mark.parametrize("argv, needle", [
    (["engage", "--vehicle", "grounded", "--samples", "1000000"],
     "samples"),             # 2e6 engagements: 1e12
    (["engage-map", "--vary", "speed=100:200:100", "--samples", "1000"], "cells"),
])
def test_monte_carlo_work_refused_before_any_engagement(run_cli, argv, needle):
    """About 5e5 operations an engagement (4 ms measured): a million samples, run on the
    engine orders and on the mean torque alone, need 1e12 operations; 100 cells of 1000
    samples 5e10. Refused up front (no engagement computed: the refusal is immediate)."""
    import time

    t0 = time.perf_counter()
    line = refused(run_cli(*argv), needle, "DCTVIB_MAX_WORK")
    assert time.perf_counter() - t0 < 20.0  # far less than the hours of the work itself
    ops = float(re.search(r"needs about ([0-9.e+]+) operations", line).group(1))
    assert ops == pytest.approx(1e12 if argv[0] == "engage" else 5e10, rel=0.05)


def test_work_limit_from_environment_and_setter(run_cli, monkeypatch):
    from dctvib import limits

    assert limits.work_limit() == limits.MAX_WORK == 1e10
    # a default response (one speed: the engine dominates): 2 orders x (5^3 + 10 5^2)
    # + 5 x (5e4 + 5 x 300 x 3) = 2.7e5 > 1e3
    monkeypatch.setenv(limits.WORK_ENV_VAR, "1e3")
    line = refused(run_cli("response", "--vehicle", "grounded", "--speed", "100"), "engine",
                   "DCTVIB_MAX_WORK")
    assert "above the work limit of 1e+03" in line
    monkeypatch.setenv(limits.WORK_ENV_VAR, "-3")
    refused(run_cli("response", "--vehicle", "grounded", "--speed", "100"), "DCTVIB_MAX_WORK")
    monkeypatch.delenv(limits.WORK_ENV_VAR)
    limits.set_work_limit(1e5)
    try:
        with pytest.raises(limits.InputError):
            limits.check_work("n", 1, 1e5 * (1 + 1e-12))
        limits.check_work("n", 1, 1e5)  # at the limit: accepted
        with pytest.raises(limits.InputError):
            limits.check_work("n", 1, float("nan"))
        with pytest.raises(limits.InputError):
            limits.set_work_limit(True)
    finally:
        limits.set_work_limit(None)
    assert limits.work_limit() == 1e10


def test_default_runs_are_far_below_the_work_limit(monkeypatch):
    """Every estimate made by default commands stays 100 times below the limit: run them
    with the limit lowered to 1e8 operations (1 % of the default)."""
    from dctvib.cli.main import main

    monkeypatch.setenv("DCTVIB_MAX_WORK", "1e8")
    for argv in (["response", "--vehicle", "grounded", "--speed", "100"], ["modal"],
                 ["campbell", "--vehicle", "grounded", "--speed-range", "50:400:50", "-q"],
                 ["sweep-speed", "--speed-range", "50:400:20", "-q"],
                 ["sweep", "--vary", "K1=500:50000", "--samples", "8", "-q"]):
        assert main(argv + ["--format", "json"] if argv[0] != "modal" else argv) == 0, argv


# --- overflow is not a resonance -------------------------------------------------------

def test_exact_undamped_resonance_is_reported_as_a_resonance():
    """C = 0 and order 2 of inline4 exactly at the first elastic natural frequency: the
    dynamic stiffness is singular to round-off; the message says resonance."""
    import dataclasses

    from dctvib import powertrain
    from dctvib.errors import ResonanceError
    from dctvib.linear.modal import undamped_modes
    from dctvib.linear.steady_state import steady_state

    s = powertrain("single", vehicle="grounded").system
    s0 = dataclasses.replace(s, C=np.zeros_like(s.C))
    f = undamped_modes(s0).frequency_hz
    for fn in f[f > 0][:3]:
        with pytest.raises(ResonanceError) as e:
            steady_state(s0, "inline4", 2 * np.pi * fn / 2.0)
        assert "undamped resonance" in str(e.value) and "overflow" not in str(e.value)


def test_overflow_is_reported_as_overflow_not_resonance():
    """Matrices scaled by 1e-306 (finite, same modes) and a torque of 1e9 N m: the
    response (about 1e9 / 1e-302 rad) does not fit in a double. The message says overflow
    and names the system, not a resonance."""
    import dataclasses

    from dctvib import powertrain
    from dctvib.errors import InputError, ResonanceError
    from dctvib.linear.steady_state import steady_state

    s = powertrain("single", vehicle="grounded").system
    tiny = dataclasses.replace(s, K=s.K * 1e-306, J=s.J * 1e-306, C=s.C * 1e-306)
    with pytest.raises(InputError) as e:
        steady_state(tiny, "inline4", 100.0, torque=1e9)
    assert not isinstance(e.value, ResonanceError)
    assert e.value.field == "system" and "overflow: values too large to represent" in str(
        e.value) and "resonance)" in str(e.value)  # "... not a resonance)"
    # the same system at a normal torque is fine: the scaling itself is not the problem
    r = steady_state(tiny, "inline4", 100.0, torque=1e-9)
    assert np.isfinite(r.angle_rad).all()


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # inf x 0 on the way, on purpose
@pytest.mark.parametrize("where, field", [("K", "system"), ("torque", "mean_torque")])
def test_non_finite_inputs_reported_as_overflow(monkeypatch, where, field):
    """Inputs that are themselves non-finite when they reach the solve (monkeypatched
    past the input checks) give the overflow message naming them."""
    import dataclasses

    from dctvib import powertrain
    from dctvib.errors import InputError, ResonanceError
    from dctvib.linear import steady_state as mod

    s = powertrain("single", vehicle="grounded").system
    if where == "K":
        K = s.K.copy()
        K[0, 0] = np.inf
        s = dataclasses.replace(s, K=K)
    else:
        monkeypatch.setattr(mod, "_check_torques", lambda t, field="mean_torque":
                            np.asarray(np.inf))
    with pytest.raises(InputError) as e:
        mod.steady_state(s, "inline4", 100.0)
    assert not isinstance(e.value, ResonanceError)
    assert e.value.field == field and "overflow" in str(e.value)
