"""Issue 14: property-based fuzzing of every command's options (in process, cheap cases).

For options drawn from valid and hostile values (empty, NaN, infinities, huge and tiny
numbers, negative counts, malformed ranges, NUL bytes, missing files, FIFOs), every run:

* exits with 0 or 2, never with a traceback;
* on exit 2 prints exactly one stderr line ``dctvib: error: FIELD = VALUE: reason``;
* on exit 0 prints no NaN or infinity in its JSON or CSV output, nor in the named
  output file;
* creates or changes no file in its working folder other than the named outputs (no
  temporary files left behind).

``reproduce`` is fuzzed in test_fuzz_reproduce.py (with a one-section report builder, so
that no example runs a whole report).
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dctvib.cli.main import main

MESSAGE = re.compile(r"^dctvib: error: \S[^=]* = .+: .+$")
#: A progress line (dctvib.progress: "dctvib: COMMAND: done/total ..."), not an error.
PROGRESS = re.compile(r"^dctvib: (?!error:)[\w-]+: ")
NONFINITE = re.compile(r"(?<![A-Za-z_])(nan|NaN|inf|Infinity|-inf)(?![A-Za-z_])")

HOSTILE = ["", " ", "nan", "inf", "-inf", "-1", "0", "1e308", "-1e308", "1e-320", "1e999",
           "abc", "1:2:3:4", "99999999999999999999999", "a\x00b", "--", "missing.toml",
           "fifo.toml", "/dev/zero", "."]

FUZZ = settings(max_examples=int(os.environ.get("DCTVIB_FUZZ_EXAMPLES", "25")),
                deadline=None, derandomize=not os.environ.get("DCTVIB_FUZZ_RANDOM"),
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])


def either(*valid):
    """A valid value (from the strategies or literals given) or a hostile one."""
    parts = [v if isinstance(v, st.SearchStrategy) else st.just(v) for v in valid]
    good = st.one_of(*parts)
    return st.one_of(good, good, good, st.sampled_from(HOSTILE))  # 1 in 4 hostile


def speeds():
    return st.one_of(st.floats(20, 600).map(lambda v: f"{v:.6g}"),
                     st.integers(500, 6000).map(lambda v: f"{v}rpm"))


def small_range(lo=20.0, hi=600.0, n=(2, 6)):
    return st.tuples(st.floats(lo, hi), st.floats(lo, hi), st.integers(*n)).map(
        lambda t: f"{min(t[0], t[1]):.6g}:{max(t[0], t[1]) + 1:.6g}:{t[2]}")


def sets():
    keys = st.sampled_from(["K1", "K2", "J1", "J4", "C1", "C5", "i1", "bogus", ""])
    vals = st.one_of(st.floats(1e-3, 1e5).map(lambda v: f"{v:.6g}"), st.sampled_from(HOSTILE))
    return st.tuples(keys, vals).map(lambda kv: f"{kv[0]}={kv[1]}")


COMMON = {"--model": either("single", "dual", "triple"),
          "--gear": either(*[str(g) for g in range(1, 7)], "7"),
          "--set": either(sets())}

COMMANDS = {
    "models": {"--format": either("table", "json")},
    "modal": {**COMMON, "--vehicle": either("free", "grounded"), "--format": either("json", "csv"),
              "--plot": either("modes.png", "modes.txt")},
    "response": {**COMMON, "--speed": either(speeds()), "--torque": either("50", "150"),
                 "--engine": either("inline4", "inline6", "v8"),
                 "--revolutions": either("1", "2.5"), "--points": either("64", "200"),
                 "--damper": either("linear", "alt1"), "--format": either("json", "csv")},
    "campbell": {**COMMON, "--speed-range": either(small_range()),
                 "--engine": either("inline4", "v8"), "--torque": either("80"),
                 "--dof": either("synchronizer", "engine", "clutch"),
                 "--format": either("json", "csv"), "-q": st.just(None)},
    "sweep-speed": {**COMMON, "--speed-range": either(small_range(50, 200, (3, 5))),
                    "--damper": either("linear", "alt1"), "--torque": either("100"),
                    "--format": either("json", "csv"), "-q": st.just(None)},
    "sweep": {"--vary": either("K1=500:50000", "K2=1000:9000:log", "J4=0.001:0.1"),
              "--samples": either("2", "3", "5"),
              "--sampling": either("lhs", "sobol", "random", "grid"),
              "--seed": either("0", "7"), "--speed": either(speeds()),
              "--speed-range": either(small_range(n=(2, 4))), "--chunk": either("1", "4"),
              "--metric": either("synchronizer_angle_p2p_rad", "bogus_metric"),
              "--out": either("designs.csv", "designs.txt"),
              "--format": either("json", "table"), "-q": st.just(None)},
    "simulate": {**COMMON, "--speed": either(speeds()),
                 "--duration": either("0.005", "0.02"), "--rtol": either("1e-6", "1e-8"),
                 "--atol": either("1e-8"), "--excitation": either("time", "angle"),
                 "--out": either("sim.csv", "sim.bin"), "--format": either("json"),
                 "-q": st.just(None)},
    "engine": {"--engine": either("si-inline4", "inline4", "diesel-inline6"),
               "--speed": either("100", "300"), "--torque": either("100", "250"),
               "--max-order": either("12", "24"), "--points": either("90", "360"),
               "--format": either("json", "csv"), "--out": either("engine.csv")},
    "engage": {"--speed": either(speeds()), "--torque": either("100"),
               "--samples": either("2", "3"), "--seed": either("0", "5"),
               "--rtol": either("1e-6"), "--format": either("json", "csv")},
    "engage-map": {"--vary": either("speed=100,200", "gear=3,4", "speed=100:200:2"),
                   "--samples": either("2"), "--seed": either("0"),
                   "--format": either("json", "csv")},
    "rattle": {"--mesh": either("i1:backlash=1e-4", "i2:backlash=2e-4"),
               # the metrics window (duration - settle) must hold one period of order 2,
               # pi / speed: 0.04 s above 79 rad/s, 0.07 s above 45 rad/s
               "--speed": either(speeds()), "--duration": either("0.05", "0.08"),
               "--settle": either("0.01"), "--format": either("json", "csv")},
    "calibrate": {"--vary": either("K1=1000:10000", "K2=5000:50000:log"),
                  "--starts": either("1"), "--seed": either("0"),
                  "--format": either("json", "csv")},
}

#: Exit codes seen per command (for a look at the mix of accepted and refused cases).
CODES: dict[str, list[int]] = {}

#: Options that name an output file (created on success, never anything else).
OUTPUTS = ("--out", "--plot")


def _snapshot(folder):
    out = {}
    for root, _dirs, files in os.walk(folder):
        for f in files:
            p = os.path.join(root, f)
            st_ = os.lstat(p)
            out[os.path.relpath(p, folder)] = (st_.st_size, st_.st_mtime_ns)
    return out


def _run(argv, folder):
    """main(argv) in ``folder``; returns (code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    old = os.getcwd()
    os.chdir(folder)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(argv)
    finally:
        os.chdir(old)
    return code, out.getvalue(), err.getvalue()


def _check_finite_json(text):
    def refuse(token):
        raise AssertionError(f"non-finite number {token} in JSON output")

    return json.loads(text, parse_constant=refuse)


def check_contract(argv, folder):
    before = _snapshot(folder)
    code, out, err = _run(argv, folder)
    lines = [x for x in err.splitlines() if x.strip()]
    assert "Traceback" not in err, (argv, err[-3000:])
    assert code in (0, 2), (argv, code, err[-3000:])
    named = {argv[i + 1] for i, a in enumerate(argv[:-1]) if a in OUTPUTS}
    after = _snapshot(folder)
    changed = {k for k in set(before) | set(after) if before.get(k) != after.get(k)}
    if code == 2:
        # one error line, last; before it only the progress lines of a run that failed
        # after its work began (calibrate: no start reached the targets), never for bad
        # input (refused before any progress: test_calibrate_refuses_before_progress)
        assert all(PROGRESS.match(x) for x in lines[:-1]), (argv, err)
        assert MESSAGE.match(lines[-1]), (argv, lines[-1])
        assert not changed, (argv, changed)  # a refusal writes nothing
        return code
    assert changed <= named, (argv, changed - named)
    if "--format" in argv and argv[argv.index("--format") + 1] == "json" and out.strip():
        _check_finite_json(out)
    elif "--format" in argv and argv[argv.index("--format") + 1] == "csv":
        assert not NONFINITE.search(out), (argv, NONFINITE.search(out))
    for name in named & changed:
        if name.endswith(".csv"):
            with open(os.path.join(folder, name), encoding="utf-8") as fh:
                assert not NONFINITE.search(fh.read()), (argv, name)
    return code


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    d = tmp_path_factory.mktemp("fuzz")
    os.mkfifo(d / "fifo.toml")
    return d


def _argv(command, spec, draw):
    argv = [command]
    for opt, strategy in spec.items():
        if not draw(st.booleans()):
            continue
        value = draw(strategy)
        argv.append(opt) if value is None else argv.extend([opt, value])
    return argv


def _clean(folder):
    for p in folder.iterdir():
        if p.name != "fifo.toml":
            p.unlink() if not p.is_dir() else None


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_fuzz_command_options(command, folder, monkeypatch):
    # no progress lines on a loaded machine (a calibrate of 30 s prints some before its
    # refusal): the contract's one line of stderr does not depend on the machine's speed
    monkeypatch.setenv("DCTVIB_PROGRESS_INTERVAL", "1e9")
    spec = COMMANDS[command]
    required = {"sweep": "--vary", "engage-map": "--vary", "calibrate": "--vary",
                "rattle": "--mesh"}.get(command)

    @FUZZ
    @given(st.data())
    def run(data):
        argv = _argv(command, spec, data.draw)
        if required and required not in argv and data.draw(st.booleans()):
            argv += [required, data.draw(spec[required])]
        if command in ("simulate", "response", "rattle") and "--speed" not in argv:
            argv += ["--speed", "100"]
        if command == "rattle" and "--duration" not in argv:
            argv += ["--duration", "0.08"]
        _clean(folder)
        CODES.setdefault(command, []).append(check_contract(argv, folder))

    run()


def test_fuzz_reaches_both_outcomes():
    """The fuzzing is not all refusals: most commands also ran to completion (exit 0)
    on some examples (run after the fuzz tests, in file order)."""
    if len(CODES) < len(COMMANDS):
        pytest.skip("the fuzz tests did not all run in this session")
    succeeded = [c for c, codes in CODES.items() if 0 in codes]
    refused_ = [c for c, codes in CODES.items() if 2 in codes]
    assert len(succeeded) >= len(COMMANDS) - 2, CODES
    assert len(refused_) >= len(COMMANDS) - 1, CODES


def test_calibrate_refuses_before_progress(folder, monkeypatch):
    """With a progress line at every update, bad input to calibrate is still one line
    (validated before the fit reports progress); a fit that reaches no target (K1 alone
    cannot move mode 5 to Table 1's 561 Hz) reports its progress, then one error line,
    last: the flake of test_fuzz_command_options[calibrate] under load (a fit past the
    5 s progress interval)."""
    monkeypatch.setenv("DCTVIB_PROGRESS_INTERVAL", "0")
    _clean(folder)
    code, _, err = _run(["calibrate", "--vary", "KX=1000:10000", "--starts", "20"], folder)
    assert code == 2 and len(err.splitlines()) == 1, err
    assert MESSAGE.match(err.strip()) and "parameter = 'KX'" in err, err
    code, _, err = _run(["calibrate", "--vary", "K1=1000:10000", "--starts", "20",
                         "--format", "json"], folder)
    lines = err.splitlines()
    assert code == 2 and len(lines) >= 2, err
    assert all(PROGRESS.match(x) for x in lines[:-1]), err
    assert lines[-2].startswith("dctvib: calibrate: 20/20 starts"), err
    assert MESSAGE.match(lines[-1]) and "targets = " in lines[-1], err
    assert check_contract(["calibrate", "--vary", "K1=1000:10000", "--starts", "20"],
                          folder) == 2
