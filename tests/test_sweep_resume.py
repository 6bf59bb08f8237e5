"""Crash-safe design sweeps (issue 11): completed chunks go to a Parquet store as they
finish; ``--resume`` continues a killed run, never recomputing a completed chunk nor
reading a corrupt one, and the result equals an uninterrupted run's exactly. A store of
another sweep is refused, naming what differs. On dask.distributed a killed worker's
chunks are recomputed elsewhere."""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import dctvib
import dctvib.files
from dctvib.errors import InputError
from dctvib.linear.design_sweep import DesignSpace, Dimension, design_sweep
from same_numbers import assert_same_csv, assert_same_metrics

CONSOLE = Path(sys.executable).with_name("dctvib")
SPACE = DesignSpace((Dimension.parse("K1=500:50000:log"), Dimension.parse("C1=0:10"),
                     Dimension.parse("i1=0.69:3.9")))
KW = dict(speed_range=np.linspace(50.0, 400.0, 12), chunk_size=50, seed=4)


def _same(a, b):
    """Equal results. The samples are bit-identical (drawn once, stored exactly); the
    metrics agree to the round-off of a chunk computed in another process or at another
    memory alignment (same_numbers). Completeness is checked separately and exactly."""
    assert list(a.metrics) == list(b.metrics)
    assert_same_metrics(a.metrics, b.metrics)
    for k in a.samples:
        np.testing.assert_array_equal(a.samples[k], b.samples[k])


def test_store_gives_the_same_result_and_resume_reads_it(tmp_path):
    ref = design_sweep("single", SPACE, 420, **KW)
    first = design_sweep("single", SPACE, 420, store=tmp_path / "st", **KW)
    _same(ref, first)
    files = sorted((tmp_path / "st").glob("chunk-*.parquet"))
    assert len(files) == 9 and (tmp_path / "st" / "sweep.json").exists()
    stamp = {p.name: p.stat().st_mtime_ns for p in files}
    calls = []
    again = design_sweep("single", SPACE, 420, store=tmp_path / "st", resume=True,
                         progress=lambda d, t: calls.append(d), **KW)
    _same(ref, again)
    assert calls == [9]  # everything read back, nothing computed
    assert {p.name: p.stat().st_mtime_ns for p in files} == stamp


def test_corrupt_or_partial_chunks_are_recomputed_never_read(tmp_path, monkeypatch):
    st = tmp_path / "st"
    ref = design_sweep("single", SPACE, 300, store=st, **KW)
    good = (st / "chunk-000001.parquet").read_bytes()
    (st / "chunk-000000.parquet").write_bytes(b"not parquet at all")
    (st / "chunk-000001.parquet").write_bytes(good[: len(good) // 2])  # truncated
    # a changed value in a well-formed file (silent corruption): the checksum catches it
    import pyarrow as pa
    import pyarrow.parquet as pq

    t = pq.read_table(st / "chunk-000002.parquet")
    col = t.column(0).to_numpy().copy()
    col[7] = np.nextafter(col[7], np.inf)
    bad = t.set_column(0, t.column_names[0], pa.array(col))
    pq.write_table(bad.replace_schema_metadata(t.schema.metadata),
                   st / "chunk-000002.parquet")
    os.replace(st / "chunk-000004.parquet", st / "chunk-000003.parquet")  # wrong index
    killed = st / ".chunk-000005.parquet.dctvib-tmp-k9x0_abc.parquet"  # a killed writer's
    killed.write_bytes(b"half")
    os.utime(killed, (time.time() - 3600,) * 2)  # written before this process started
    monkeypatch.setattr(dctvib.files, "_cleaned", set())  # as a fresh process
    calls = []
    res = design_sweep("single", SPACE, 300, store=st, resume=True,
                       progress=lambda d, t: calls.append(d), **KW)
    _same(ref, res)
    assert calls[0] == 6 - 5  # chunk 5 only was intact; 0-4 were recomputed
    assert not list(st.glob(".chunk-*"))


@pytest.mark.parametrize("change,field", [
    (dict(seed=5), "seed"),
    (dict(space=DesignSpace((Dimension.parse("K1=500:40000:log"),
                             Dimension.parse("C1=0:10"), Dimension.parse("i1=0.69:3.9")))),
     "space"),
    (dict(speed=120.0), "speed_rad_s"),
    (dict(version="9.9.9"), "dctvib_version"),
])
def test_a_store_of_another_sweep_is_refused(tmp_path, monkeypatch, change, field):
    st = tmp_path / "st"
    design_sweep("single", SPACE, 120, store=st, **KW)
    kw = dict(KW)
    space = change.pop("space", SPACE)
    if "version" in change:
        monkeypatch.setattr(dctvib, "__version__", change.pop("version"))
    kw.update(change)
    with pytest.raises(InputError) as e:
        design_sweep("single", space, 120, store=st, resume=True, **kw)
    assert e.value.field == "--resume" and e.value.value == field
    assert "another sweep" in str(e.value)
    with pytest.raises(InputError) as e:  # an existing store without --resume
        design_sweep("single", SPACE, 120, store=st, **KW)
    assert e.value.field == "--store"


def test_cli_refusals_are_one_line(run_cli, tmp_path):
    args = ["sweep", "--vary", "K1=500:50000:log", "--samples", "60", "--chunk", "20",
            "--quiet", "--store", str(tmp_path / "st")]
    assert run_cli(*args).code == 0
    r = run_cli(*args, "--seed", "2", "--resume")
    assert r.code == 2 and len(r.err_lines) == 1
    assert r.err_lines[0].startswith("dctvib: error: --resume = 'seed': the store holds "
                                     "another sweep: its seed is 0, this run's is 2")
    r = run_cli("sweep", "--vary", "K1=500:50000:log", "--resume")
    assert r.code == 2 and r.err_lines[0].startswith("dctvib: error: --resume = ")


def _sweep_cmd(store: Path, out: Path) -> list[str]:
    return [str(CONSOLE), "sweep", "--vary", "K1=500:50000:log", "--vary", "C1=0:10",
            "--vary", "i1=0.69:3.9", "--samples", "2400", "--chunk", "60", "--seed", "7",
            "--speed-range", "50:400:40", "--quiet", "--format", "json",
            "--store", str(store), "--out", str(out)]


@pytest.mark.slow
@pytest.mark.skipif(not CONSOLE.exists(), reason="console script not installed")
def test_sigkill_at_chunk_boundaries_and_mid_chunk_then_resume(tmp_path):
    """kill -9 the sweep process several times (just after a chunk file appears, and at a
    random moment inside the next chunk), resume each time; the final CSV equals an
    uninterrupted run's (byte for byte as a rule, to a few ulp at worst) and no completed
    chunk was ever rewritten."""
    ref = tmp_path / "ref.csv"
    subprocess.run(_sweep_cmd(tmp_path / "ref-store", ref), check=True,
                   capture_output=True)
    st, out = tmp_path / "st", tmp_path / "out.csv"
    rng = random.Random(11)
    seen: dict[str, tuple[int, int]] = {}
    kills = 0
    for attempt in range(4):
        cmd = _sweep_cmd(st, out) + (["--resume"] if attempt else [])
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        have = len(list(st.glob("chunk-*.parquet"))) if st.exists() else 0
        target = have + rng.randint(1, 6)
        while proc.poll() is None and (not st.exists() or len(
                list(st.glob("chunk-*.parquet"))) < target):
            time.sleep(0.002)
        if proc.poll() is not None:
            break
        if attempt % 2:  # mid-chunk: a random moment after the boundary
            time.sleep(rng.uniform(0.0, 0.05))
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        kills += 1
        for p in st.glob("chunk-*.parquet"):
            s = p.stat()
            key = (s.st_ino, s.st_mtime_ns)
            assert seen.setdefault(p.name, key) == key, f"{p.name} was rewritten"
    assert kills >= 2
    subprocess.run(_sweep_cmd(st, out) + ["--resume"], check=True, capture_output=True)
    # the killed runs' temporaries (a kill mid-chunk-write leaves one) are gone
    assert sorted(p.name for p in st.iterdir() if p.name.startswith(".")) == []
    for name, key in seen.items():  # completed chunks were read, not recomputed
        s = (st / name).stat()
        assert (s.st_ino, s.st_mtime_ns) == key
    same_bytes = out.read_bytes() == ref.read_bytes()  # usual, not required (see _same)
    if not same_bytes:
        assert_same_csv(out, ref)


@pytest.mark.slow
def test_dask_worker_killed_mid_run(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    ref = design_sweep("single", SPACE, 1200, speed_range=np.linspace(50.0, 400.0, 40),
                       chunk_size=40, seed=2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster, \
            distributed.Client(cluster) as client:
        pids = sorted(client.run(os.getpid).values())
        killed = []

        def progress(done, total):
            if done == 3 and not killed:
                os.kill(pids[0], signal.SIGKILL)
                killed.append(pids[0])

        res = design_sweep("single", SPACE, 1200, speed_range=np.linspace(50.0, 400.0, 40),
                           chunk_size=40, seed=2, client=client, progress=progress,
                           store=tmp_path / "st")
        assert killed
        assert pids[0] not in client.run(os.getpid).values()  # that worker is gone
    _same(ref, res)
    assert len(list((tmp_path / "st").glob("chunk-*.parquet"))) == 30
