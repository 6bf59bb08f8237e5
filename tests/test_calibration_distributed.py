"""Multi-start calibration on dask.distributed equals the in-process run."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dctvib.calibration import (
    ModeTarget,
    TargetSet,
    calibrate,
    load_targets,
    make_problem,
)
from dctvib.calibration.space import ParameterSpace

distributed = pytest.importorskip("distributed")

BOUNDS = {"K1": (1000.0, 30000.0), "C1": (0.5, 10.0), "K5": (500.0, 5000.0)}
TRUE = [6200.0, 3.1, 1500.0]


def _targets():
    probe = make_problem("single", ParameterSpace.of(BOUNDS), load_targets("table1", "single"))
    f, z = probe.modes(np.array([TRUE]))
    return TargetSet("synthetic", tuple(ModeTarget(float(a), 1e-3, float(b), 1e-5)
                                        for a, b in zip(f[0], z[0], strict=True)))


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as c:
        yield c


# The same chunks in a dask worker thread: the same numbers up to the last bits, which
# older numpy SIMD loops change with the arrays' memory alignment. An optimiser amplifies
# them: one ulp on the starts moved the end points by up to 9.4e-13 relative, the singular
# values (central differences, step 1e-5) by 7.3e-10 and the frequencies by 3.7e-14
# (measured 2026-12-17). The tolerances are ~1000x those, far inside the 1e-6 recovery.
PARAMETERS_RTOL, FREQUENCY_RTOL, SINGULAR_RTOL = 1e-9, 1e-10, 1e-7
#: a fit's worst error in units of the target's tolerance: round-off about zero
ERROR_RATIO_ATOL = 1e-6


def _same(a, b):
    assert len(a.sets) == len(b.sets) > 0
    for s, t in zip(a.sets, b.sets, strict=True):
        assert list(s.parameters) == list(t.parameters)
        np.testing.assert_allclose([s.parameters[k] for k in s.parameters],
                                   [t.parameters[k] for k in s.parameters],
                                   rtol=PARAMETERS_RTOL, atol=0)
        np.testing.assert_allclose(s.frequency_hz, t.frequency_hz, rtol=FREQUENCY_RTOL,
                                   atol=0)
    np.testing.assert_allclose(a.identifiability.singular_values,
                               b.identifiability.singular_values, rtol=SINGULAR_RTOL,
                               atol=0)


def _same_json(a, b, key=""):
    """Two JSON values equal: the same structure and strings, numbers as in _same."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), key
        for k in a:
            _same_json(a[k], b[k], k)
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), key
        for x, y in zip(a, b, strict=True):
            _same_json(x, y, key)
    elif isinstance(a, float):
        tol = {"frequency_hz": dict(rel=FREQUENCY_RTOL),
               "max_error_ratio": dict(rel=0, abs=ERROR_RATIO_ATOL)}
        assert b == pytest.approx(a, **tol.get(key, dict(rel=PARAMETERS_RTOL))), key
    else:
        assert a == b, key


def test_cluster_result_equals_in_process(cluster):
    # 17 starts: two chunks (16 + 1), two tasks
    t = _targets()
    here = calibrate("single", t, BOUNDS, starts=17, seed=5)
    there = calibrate("single", t, BOUNDS, starts=17, seed=5, scheduler=cluster)
    _same(here, there)
    np.testing.assert_allclose([here.best.parameters[k] for k in BOUNDS], TRUE, rtol=1e-6)
    with distributed.Client(cluster) as client:
        small = calibrate("single", t, BOUNDS, starts=2, seed=5)
        _same(small, calibrate("single", t, BOUNDS, starts=2, seed=5, scheduler=client))


def test_cli_scheduler(cluster, capsys, tmp_path):
    from dctvib.cli.main import main

    tf = tmp_path / "t.toml"
    # the targets are modes of the full model (vehicle free): the file says so
    tf.write_text('[meta]\nvehicle = "free"\n' + "".join(
        f"[[mode]]\nfrequency_hz = {m.frequency_hz!r}\nfrequency_tolerance_hz = 0.001\n"
        for m in _targets().modes))
    args = ["calibrate", "--model", "single", "--targets", str(tf), "--vary",
            "K1=1000:30000", "--vary", "C1=0.5:10", "--vary", "K5=500:5000", "--starts", "2",
            "--seed", "5", "--format", "json"]
    assert main(args) == 0
    here = json.loads(capsys.readouterr().out)
    assert main(args + ["--scheduler", cluster.scheduler_address]) == 0
    there = json.loads(capsys.readouterr().out)
    _same_json(here["sets"], there["sets"])


def test_bad_scheduler_is_one_line_error(capsys):
    from dctvib.cli.main import main

    code = main(["calibrate", "--vary", "K1=1000:30000", "--scheduler", "nowhere"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and err[0].startswith("dctvib: error: --scheduler")
