"""Sweep stores and output files (issue 24, items 1, 3, 4, 5, 7, 8).

1. a chunk of another sweep copied into a store is refused, naming the file: a chunk's
   checksum covers the sweep's fingerprint (code included), not only its index;
3. a gear-ratio range must be > 0 (``--vary i1=-1:1`` ran and reported);
4. a killed writer's temporary file is removed by the next write into its folder, and
   nothing that merely looks like one;
5. ``--resume`` of a store that does not exist is refused (it silently started one);
7. a ``sweep.json`` that is not a JSON object is one line (a TypeError's traceback);
8. OS errors name the option (``--store``, ``--out``), not ``file``.
Bad input: one line naming the field and the value, exit 2, nothing written.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from dctvib import files
from dctvib.errors import InputError
from dctvib.files import atomic_write
from dctvib.linear.design_sweep import DesignSpace, Dimension, design_sweep
from same_numbers import assert_same_metrics

SPACE = DesignSpace((Dimension.parse("K1=500:50000"), Dimension.parse("C1=0.5:10")))
KW = dict(chunk_size=8, seed=4)
ISSUE_SWEEP = ["sweep", "--vary", "K1=500:50000", "--vary", "C1=0.5:10", "--samples", "64",
               "--chunk", "8", "--quiet"]


def _one_line(r, start: str) -> str:
    """Exit 2, nothing on standard output, one line on standard error starting so."""
    assert r.code == 2, (r.out, r.err)
    assert r.out == "" and len(r.err_lines) == 1, r.err
    assert r.err_lines[0].startswith("dctvib: error: " + start), r.err_lines[0]
    return r.err_lines[0]


def _snapshot(folder: Path) -> dict:
    """Every entry under ``folder``: bytes of files, targets of links, '<dir>' of folders."""
    out = {}
    for p in sorted(folder.rglob("*")):
        key = str(p.relative_to(folder))
        out[key] = (os.readlink(p) if p.is_symlink() else "<dir>" if p.is_dir()
                    else p.read_bytes())
    return out


# -- 1: a chunk of another sweep -------------------------------------------------------------

def test_a_chunk_of_another_sweep_is_refused_naming_it(tmp_path):
    a, b = tmp_path / "A", tmp_path / "B"
    ref = design_sweep("single", SPACE, 64, **KW)
    design_sweep("single", SPACE, 64, store=a, **KW)
    design_sweep("single", SPACE, 64, store=b, **dict(KW, seed=5))  # same shape
    foreign = (b / "chunk-000002.parquet").read_bytes()
    (a / "chunk-000002.parquet").write_bytes(foreign)
    before = _snapshot(a)
    with pytest.raises(InputError) as e:
        design_sweep("single", SPACE, 64, store=a, resume=True, **KW)
    assert e.value.field == "--store" and e.value.value == str(a / "chunk-000002.parquet")
    assert "another sweep (its seed is 5, this store's is 4)" in e.value.message
    assert _snapshot(a) == before  # nothing deleted, nothing written
    (a / "chunk-000002.parquet").unlink()  # the user moves it away: chunk 2 is recomputed
    res = design_sweep("single", SPACE, 64, store=a, resume=True, **KW)
    assert_same_metrics(res.metrics, ref.metrics)


def test_issue_repro_refuses_and_writes_no_csv(run_cli, tmp_path, monkeypatch):
    """The issue's commands: x.csv differed from a run without --store."""
    monkeypatch.chdir(tmp_path)
    assert run_cli(*ISSUE_SWEEP, "--store", "A").code == 0
    assert run_cli(*ISSUE_SWEEP, "--seed", "7", "--store", "B").code == 0
    Path("A/chunk-000002.parquet").write_bytes(Path("B/chunk-000002.parquet").read_bytes())
    r = run_cli(*ISSUE_SWEEP, "--store", "A", "--resume", "--out", "x.csv")
    line = _one_line(r, "--store = 'A/chunk-000002.parquet': a chunk of another sweep")
    assert "its seed is 7, this store's is 0" in line
    assert not Path("x.csv").exists()
    assert Path("A/chunk-000002.parquet").read_bytes() == \
        Path("B/chunk-000002.parquet").read_bytes()


def test_a_chunk_of_the_same_inputs_under_other_code_is_not_used(tmp_path, monkeypatch):
    """The fingerprint covers the code computing the metrics, not only the version: a
    store made by other code is refused (its chunks could differ from a fresh run's)."""
    st = tmp_path / "st"
    design_sweep("single", SPACE, 24, store=st, **KW)
    monkeypatch.setattr(files, "source_fingerprint", lambda *a, **k: "0" * 64)
    with pytest.raises(InputError) as e:
        design_sweep("single", SPACE, 24, store=st, resume=True, **KW)
    assert e.value.field == "--resume" and e.value.value == "code"


def test_a_chunk_from_before_the_fingerprint_is_recomputed(tmp_path):
    """A chunk file written without the sweep's fingerprint (an earlier store format, or
    its metadata lost) is not trusted: recomputed, as a corrupt one."""
    import pyarrow.parquet as pq

    st = tmp_path / "st"
    ref = design_sweep("single", SPACE, 24, store=st, **KW)
    p = st / "chunk-000001.parquet"
    t = pq.read_table(p)
    meta = {k: v for k, v in t.schema.metadata.items() if k != b"dctvib_sweep_id"}
    pq.write_table(t.replace_schema_metadata(meta), p)
    calls = []
    res = design_sweep("single", SPACE, 24, store=st, resume=True,
                       progress=lambda d, n: calls.append(d), **KW)
    assert calls[0] == 2  # chunks 0 and 2 read, chunk 1 recomputed
    assert_same_metrics(res.metrics, ref.metrics)
    assert b"dctvib_sweep_id" in pq.read_table(p).schema.metadata


def test_a_chunk_carries_the_sweeps_id_not_its_whole_fingerprint(tmp_path):
    """A fingerprint grows with the speeds (a slider-crank engine's harmonics at each):
    83 kB at 200 speeds, which every chunk (21 kB of metrics here) carried twice (Parquet
    keeps the Arrow schema, metadata included, besides): 8.6 times the file. A chunk
    carries the sweep's SHA-256 and a summary instead, and a foreign one is still named."""
    import pyarrow.parquet as pq

    kw = dict(chunk_size=8, engine="si-inline4")
    a, b = tmp_path / "A", tmp_path / "B"
    for st, seed in ((a, 4), (b, 5)):
        design_sweep("single", SPACE, 16, store=st, seed=seed,
                     speed_range=np.linspace(50.0, 400.0, 200), **kw)
    assert (a / "sweep.json").stat().st_size > 50_000
    meta = pq.read_metadata(a / "chunk-000001.parquet").metadata
    assert sum(len(k) + len(v) for k, v in meta.items()) < 8_000  # 162 kB before
    assert len(meta[b"dctvib_sweep"]) < 2_000
    (a / "chunk-000001.parquet").write_bytes((b / "chunk-000001.parquet").read_bytes())
    with pytest.raises(InputError) as e:
        design_sweep("single", SPACE, 16, store=a, resume=True, seed=4,
                     speed_range=np.linspace(50.0, 400.0, 200), **kw)
    assert e.value.value == str(a / "chunk-000001.parquet")
    assert "another sweep (its seed is 5, this store's is 4)" in e.value.message


def test_a_resume_with_equal_values_spelled_otherwise_reads_its_chunks(tmp_path):
    """The store is one sweep's whatever the spelling of equal values (500 or 500.0, in
    a script that resumes another's): the chunks are read, as the manifest is accepted."""
    ints = DesignSpace((Dimension("K1", 500, 50000), Dimension("C1", 1, 10)))
    floats = DesignSpace((Dimension("K1", 500.0, 50000.0), Dimension("C1", 1.0, 10.0)))
    st = tmp_path / "st"
    ref = design_sweep("single", ints, 24, store=st, **KW)
    calls = []
    res = design_sweep("single", floats, 24, store=st, resume=True,
                       progress=lambda d, n: calls.append(d), **KW)
    assert calls == [3]  # all three chunks read, none recomputed
    assert_same_metrics(res.metrics, ref.metrics)
    other = tmp_path / "other"  # the same sweep, spelled with floats from the start
    design_sweep("single", floats, 24, store=other, **KW)
    (st / "chunk-000001.parquet").write_bytes((other / "chunk-000001.parquet").read_bytes())
    calls.clear()
    design_sweep("single", ints, 24, store=st, resume=True,
                 progress=lambda d, n: calls.append(d), **KW)
    assert calls == [3]  # a chunk of the same sweep is not foreign


# -- 3: gear ratios --------------------------------------------------------------------------

@pytest.mark.parametrize("symbol,low,high", [("i1", -1.0, 1.0), ("i1", -3.9, -0.69),
                                             ("i2", -4.0, 4.0), ("gear4", -2.0, -1.0)])
def test_a_gear_ratio_range_must_be_positive(symbol, low, high):
    with pytest.raises(InputError) as e:
        design_sweep("single", DesignSpace((Dimension(symbol, low, high),)), 10)
    assert e.value.field == symbol and e.value.value == low
    with pytest.raises(InputError) as e:
        Dimension.parse(f"{symbol}={low:g}:{high:g}")
    assert e.value.field == symbol and e.value.value == low


@pytest.mark.parametrize("rng,value", [("-1:1", "-1.0"), ("0:1", "0.0")])
def test_cli_gear_ratio_range_through_zero_is_one_line(run_cli, rng, value):
    _one_line(run_cli("sweep", "--vary", f"i1={rng}", "--samples", "10", "--quiet"),
              f"i1 = {value}: ")


# -- 4: temporaries of killed writers --------------------------------------------------------

_WRITER = """
import sys, time
from dctvib.files import atomic_write
def hang(tmp):
    open(tmp, "w").write("half a file")
    print(tmp, flush=True)
    time.sleep(600)
atomic_write(sys.argv[1], hang, field="--out")
"""


def _writer(target: Path) -> tuple[subprocess.Popen, Path]:
    """A process writing ``target`` through atomic_write, stopped inside its write;
    returns it and its temporary file."""
    proc = subprocess.Popen([sys.executable, "-c", _WRITER, str(target)],
                            stdout=subprocess.PIPE, text=True)
    tmp = Path(proc.stdout.readline().strip())
    assert tmp.parent == target.parent and tmp.read_text() == "half a file"
    return proc, tmp


def _as_next_process(monkeypatch, started: float | None = None):
    """This process as one started after the writers (a fresh command would be), or at
    ``started`` (s since the epoch)."""
    started = time.time() + 1.0 if started is None else started
    monkeypatch.setattr(files, "_STARTED", started, raising=False)
    monkeypatch.setattr(files, "_cleaned", set(), raising=False)


def test_a_killed_writers_temporary_is_removed_by_the_next_write(run_cli, tmp_path,
                                                                  monkeypatch):
    out = tmp_path / "X.csv"
    proc, tmp = _writer(out)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert tmp.exists()  # as kill -9 left it
    _as_next_process(monkeypatch)
    r = run_cli("engage", "--vehicle", "grounded", "--harmonics", "off", "--drag", "off", "--hub",
                "fixed",
                "--out", str(out))
    assert r.code == 0, r.err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["X.csv"]
    assert tmp.name.startswith(".X.csv" + files.TEMP_MARK)


def test_a_live_writers_temporary_and_lookalikes_are_left_alone(tmp_path, monkeypatch):
    """Only the exact pattern, a regular file of ours, older than this process and not
    locked by a live writer, is removed; a user's file that merely looks similar stays."""
    user = tmp_path / "mine.csv"
    user.write_text("the user's")
    proc, live = _writer(tmp_path / "X.csv")
    try:
        looks = {name: f"user file {i}" for i, name in enumerate([
            ".X.csv.abcdefgh.csv",                   # mkstemp's plain pattern (a user's?)
            "X.csv.dctvib-tmp-abcdefgh.csv",         # not hidden
            ".X.csv.dctvib-tmp-abcdefg.csv",         # seven random characters
            ".X.csv.dctvib-tmp-abcdefgh.csv.bak",    # something after the suffix
            ".X.csv.dctvib-tmp-ABCDEFGH.csv",        # mkstemp never uses capitals
        ])}
        for name, text in looks.items():
            (tmp_path / name).write_text(text)
        (tmp_path / ".Y.csv.dctvib-tmp-abcdefgh.csv").symlink_to(user)  # a link
        (tmp_path / ".Z.csv.dctvib-tmp-abcdefgh.csv").mkdir()  # a folder
        new = tmp_path / ".W.csv.dctvib-tmp-abcdefgh.csv"  # the pattern, but new
        new.write_text("written after this process started")
        old = time.time() - 3600
        for p in tmp_path.iterdir():
            if p != new:
                os.utime(p, (old, old), follow_symlinks=False)
        _as_next_process(monkeypatch, started=old + 1800)  # new is newer than that
        before = _snapshot(tmp_path)
        atomic_write(tmp_path / "X.csv", lambda t: Path(t).write_text("done"))
        after = _snapshot(tmp_path)
        assert after.pop("X.csv") == b"done"
        assert after == before  # the live writer's file included
        assert proc.poll() is None
    finally:
        proc.kill()
        proc.wait()


def test_resume_leaves_a_live_writers_temporary_and_a_users_file_in_the_store(tmp_path,
                                                                                monkeypatch):
    """A resume cleans the store's temporaries as every write does (only stale ones): a
    second process writing a chunk into the same store keeps its temporary (its rename
    would fail), and a user's ``.sweep.json.swp`` (an editor's) stays."""
    st = tmp_path / "st"
    ref = design_sweep("single", SPACE, 24, store=st, **KW)
    (st / "chunk-000001.parquet").unlink()
    swap = st / ".sweep.json.swp"
    swap.write_text("an editor's swap file")
    proc, live = _writer(st / "chunk-000002.parquet")
    try:
        old = time.time() - 3600
        for p in (swap, live):
            os.utime(p, (old, old))
        _as_next_process(monkeypatch)
        res = design_sweep("single", SPACE, 24, store=st, resume=True, **KW)
        assert_same_metrics(res.metrics, ref.metrics)
        assert live.read_text() == "half a file" and proc.poll() is None
        assert swap.read_text() == "an editor's swap file"
    finally:
        proc.kill()
        proc.wait()


def test_a_file_system_without_locks_still_writes(tmp_path, monkeypatch):
    """``flock`` refused (ENOLCK, EOPNOTSUPP: some network file systems) costs only the
    lock, not the write: the file is written, the temporary renamed."""
    import errno

    def refuse(fd, op):
        raise OSError(errno.ENOLCK, os.strerror(errno.ENOLCK))

    monkeypatch.setattr(files.fcntl, "flock", refuse)
    out = atomic_write(tmp_path / "x.csv", lambda t: Path(t).write_text("done"),
                       field="--out")
    assert out.read_text() == "done" and os.listdir(tmp_path) == ["x.csv"]


def test_a_run_killed_while_writing_sweep_json_can_be_started_again(tmp_path, monkeypatch):
    """Killed between mkdir and the rename of sweep.json, a first run leaves a folder
    holding only its temporary: ``--resume`` is refused (no sweep.json) and a fresh start
    must not be refused too ('not empty'), or the user is told to go round in circles."""
    st = tmp_path / "st"
    st.mkdir()
    killed = st / ".sweep.json.dctvib-tmp-k9x0_abc.json"
    killed.write_text('{"half": ')
    os.utime(killed, (time.time() - 3600,) * 2)
    _as_next_process(monkeypatch)
    ref = design_sweep("single", SPACE, 16, **KW)
    res = design_sweep("single", SPACE, 16, store=st, **KW)
    assert_same_metrics(res.metrics, ref.metrics)
    assert not killed.exists() and (st / "sweep.json").is_file()


def test_temporaries_fit_a_long_target_name(tmp_path):
    """A target name of 250 bytes is legal (255 here); its temporary's name is cut to
    fit (mkstemp's was 264 bytes: 'File name too long')."""
    target = tmp_path / ("a" * 246 + ".csv")
    atomic_write(target, lambda t: Path(t).write_text("x"))
    assert [p.name for p in tmp_path.iterdir()] == [target.name]


# -- 5: resume of no store --------------------------------------------------------------------

@pytest.mark.parametrize("make", ["missing", "empty"])
def test_resume_of_no_store_is_refused(run_cli, tmp_path, make):
    st = tmp_path / "st"
    if make == "empty":
        st.mkdir()
    with pytest.raises(InputError) as e:
        design_sweep("single", SPACE, 16, store=st, resume=True, **KW)
    assert e.value.field == "--store" and e.value.value == str(st)
    assert "no sweep store to resume" in e.value.message
    r = run_cli(*ISSUE_SWEEP, "--store", str(st), "--resume")
    _one_line(r, f"--store = '{st}': no sweep store to resume")
    assert (st.exists(), list(st.iterdir()) if st.exists() else []) == (make == "empty", [])


# -- 7: sweep.json not an object ----------------------------------------------------------------

@pytest.mark.parametrize("text", ['[1, "a"]', '"K1"', "3", "null", "[" * 100_000])
def test_a_manifest_that_is_not_an_object_is_one_line(run_cli, tmp_path, text):
    st = tmp_path / "st"
    st.mkdir()
    (st / "sweep.json").write_text(text)
    before = _snapshot(st)
    with pytest.raises(InputError) as e:
        design_sweep("single", SPACE, 16, store=st, resume=True, **KW)
    assert e.value.field == "--store" and e.value.value == str(st)
    r = run_cli(*ISSUE_SWEEP, "--store", str(st), "--resume")
    _one_line(r, f"--store = '{st}': the store's sweep.json is unreadable or not")
    assert _snapshot(st) == before


# -- 8: OS errors name the option ---------------------------------------------------------------

def test_store_as_a_dangling_symlink(run_cli, tmp_path):
    link = tmp_path / "st"
    link.symlink_to(tmp_path / "nowhere")
    _one_line(run_cli(*ISSUE_SWEEP, "--store", str(link)),
              f"--store = '{link}': a symbolic link to ")
    assert link.is_symlink() and not (tmp_path / "nowhere").exists()
    with pytest.raises(InputError) as e:
        design_sweep("single", SPACE, 16, store=link, **KW)
    assert e.value.field == "--store"


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="no /proc")
def test_store_in_proc(run_cli):
    _one_line(run_cli(*ISSUE_SWEEP, "--store", "/proc/dctvib-store"),
              "--store = '/proc/dctvib-store': cannot create the folder")


def test_a_folder_of_a_chunks_name_in_the_store(run_cli, tmp_path):
    st = tmp_path / "st"
    assert run_cli(*ISSUE_SWEEP, "--store", str(st)).code == 0
    (st / "chunk-000000.parquet").unlink()
    (st / "chunk-000000.parquet").mkdir()
    (st / "chunk-000000.parquet" / "notes.txt").write_text("keep")
    (st / "chunk-000003.parquet").write_bytes(b"corrupt: would be deleted, is not yet")
    before = _snapshot(st)
    r = run_cli(*ISSUE_SWEEP, "--store", str(st), "--resume")
    _one_line(r, f"--store = '{st / 'chunk-000000.parquet'}': not a regular file")
    assert _snapshot(st) == before


LONG = "a" * 300 + ".csv"


@pytest.mark.parametrize("args", [
    ISSUE_SWEEP,
    ["engage", "--vehicle", "grounded", "--harmonics", "off", "--drag", "off", "--hub", "fixed"],
    ["engage-map", "--vary", "speed=80:300:2", "--samples", "10"],
    ["rattle", "--mesh", "i1:backlash=0.001", "--duration", "0.1", "--settle", "0.05"],
])
def test_out_with_a_name_too_long_is_refused_before_work(run_cli, tmp_path, monkeypatch,
                                                         args):
    monkeypatch.chdir(tmp_path)
    line = _one_line(run_cli(*args, "--out", LONG), f"--out = '{LONG}': file name too long")
    assert "304 bytes" in line
    assert list(tmp_path.iterdir()) == []


def test_atomic_write_of_a_name_too_long_names_the_field(tmp_path):
    with pytest.raises(InputError) as e:
        atomic_write(tmp_path / LONG, lambda t: Path(t).write_text("x"), field="--out")
    assert (e.value.field, e.value.value) == ("--out", str(tmp_path / LONG))
    assert "file name too long" in e.value.message and list(tmp_path.iterdir()) == []


def test_a_failed_write_names_the_option_and_keeps_the_old_file(run_cli, tmp_path,
                                                                 monkeypatch):
    out = tmp_path / "x.csv"
    out.write_text("previous run")
    real = Path.write_bytes

    def full(self, data):
        if self.name.startswith(".x.csv."):
            real(self, data[:10])
            raise OSError(28, "No space left on device", str(self))
        return real(self, data)

    monkeypatch.setattr(Path, "write_bytes", full)
    r = run_cli(*ISSUE_SWEEP, "--out", str(out))
    assert r.code == 2 and len(r.err_lines) == 1, r.err
    assert r.err_lines[0] == (f"dctvib: error: --out = '{out}': cannot write: No space left "
                              "on device")
    assert out.read_text() == "previous run" and os.listdir(tmp_path) == ["x.csv"]
    with pytest.raises(OSError) as e:  # still an OSError for the Python caller
        atomic_write(out, lambda t: Path(t).write_bytes(b"0123456789abc"), field="--out")
    assert (e.value.errno, e.value.strerror, e.value.filename) == (
        28, "No space left on device", str(out))  # as the OSError it replaces


def test_design_sweeps_are_unchanged_by_the_fingerprinted_chunks(tmp_path):
    """The stored and read-back metrics equal a run without a store."""
    ref = design_sweep("single", SPACE, 40, **KW)
    design_sweep("single", SPACE, 40, store=tmp_path / "st", **KW)
    again = design_sweep("single", SPACE, 40, store=tmp_path / "st", resume=True, **KW)
    assert_same_metrics(again.metrics, ref.metrics)
    for k in ref.samples:
        np.testing.assert_array_equal(again.samples[k], ref.samples[k])


@pytest.mark.parametrize("name,head", [("x.CSV", b"K1,"), ("x.NC", b"CDF")])
def test_out_suffix_in_capitals_writes_that_format(run_cli, tmp_path, monkeypatch, name,
                                                   head):
    """``--out`` is checked without regard to case (check_output_path): x.CSV is then a
    CSV, not a NetCDF file under a .CSV name."""
    monkeypatch.chdir(tmp_path)
    r = run_cli("sweep", "--vary", "K1=500:50000", "--samples", "8", "--quiet",
                "--out", name)
    assert r.code == 0, r.err
    assert Path(name).read_bytes().startswith(head)


def test_a_store_of_an_earlier_dctvib_says_so(tmp_path):
    """A store whose fingerprint has no ``code`` key (made before chunks carried the code
    fingerprint) is refused as an earlier version's, not as "its code is null"."""
    import json

    st = tmp_path / "st"
    design_sweep("single", SPACE, 16, store=st, **KW)
    manifest = json.loads((st / "sweep.json").read_text())
    manifest.pop("code")
    (st / "sweep.json").write_text(json.dumps(manifest))
    before = _snapshot(st)
    with pytest.raises(InputError) as e:
        design_sweep("single", SPACE, 16, store=st, resume=True, **KW)
    assert e.value.field == "--store" and "made by an earlier dctvib" in e.value.message
    assert _snapshot(st) == before
