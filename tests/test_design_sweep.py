"""Design sweeps: sampling plans, agreement with direct per-design solves, chunking,
distribution on dask, sensitivities, and the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dctvib.cli.main import main
from dctvib.errors import InputError
from dctvib.linear.design_sweep import (
    DesignSpace,
    Dimension,
    Sampling,
    Scale,
    SweepResult,
    design_sweep,
)
from dctvib.linear.steady_state import steady_state
from dctvib.presets import powertrain
from same_numbers import assert_same_metrics

SPACE = DesignSpace((Dimension("K1", 500.0, 50_000.0, Scale.LOG), Dimension("C1", 0.0, 10.0)))


def test_parse_dimension():
    d = Dimension.parse("K1=500:50000:log")
    assert (d.symbol, d.low, d.high, d.scale) == ("K1", 500.0, 50000.0, Scale.LOG)
    assert Dimension.parse("C1=0:10").scale is Scale.LINEAR


@pytest.mark.parametrize("text", ["K9=1:2", "K1=5:2", "K1=0:10:log", "K1=1:2:cubic", "K1",
                                  "K1=a:b", "K1=-5:10", "i1=0:1:log"])
def test_bad_dimension(text):
    with pytest.raises(InputError):
        Dimension.parse(text)


def test_latin_hypercube_is_stratified_in_log_space():
    n = 64
    v = SPACE.sample(n, Sampling.LHS, seed=3)
    u = (np.log(v["K1"]) - np.log(500.0)) / (np.log(50_000.0) - np.log(500.0))
    # exactly one sample in each of the n equal-probability strata, per dimension
    assert sorted(np.floor(u * n).astype(int)) == list(range(n))
    assert sorted(np.floor(v["C1"] / 10.0 * n).astype(int)) == list(range(n))


def test_grid_and_sobol_counts():
    g = SPACE.sample(5, Sampling.GRID)
    assert len(g["K1"]) == 25 and len(set(np.round(g["K1"], 6))) == 5
    assert np.isclose(g["K1"].min(), 500.0) and np.isclose(g["K1"].max(), 50_000.0)
    s = SPACE.sample(100, Sampling.SOBOL, seed=1)
    assert len(s["C1"]) == 100 and 0 <= s["C1"].min() and s["C1"].max() <= 10


def test_metrics_equal_direct_solves():
    res = design_sweep("dual", SPACE, 12, speed=120.0, torque=80.0, engine="inline6")
    j = powertrain("dual", vehicle="grounded").system.dof_index("synchronizer")
    for i in (0, 5, 11):
        pt = powertrain("dual", vehicle="grounded",
                        overrides={"K1": res.samples["K1"][i], "C1": res.samples["C1"][i]})
        ss = steady_state(pt.system, "inline6", 120.0, 80.0)
        assert np.isclose(res.metrics["synchronizer_angle_p2p_rad"][i], ss.angle_p2p_rad[j],
                          rtol=1e-12, atol=0)
        assert np.isclose(res.metrics["synchronizer_acceleration_p2p_rad_s2"][i],
                          ss.acceleration_p2p_rad_s2[j], rtol=1e-12)


def test_chunking_does_not_change_results():
    a = design_sweep("single", SPACE, 40, chunk_size=7)
    b = design_sweep("single", SPACE, 40, chunk_size=1000)
    assert a.meta["chunks"] == 6 and b.meta["chunks"] == 1
    # each design's solve sees the same inputs in any chunk: the same numbers to the
    # round-off of another batch shape (same_numbers)
    assert_same_metrics(a.metrics, b.metrics)


def test_speed_envelope_bounds_operating_point():
    speeds = np.array([60.0, 100.0, 140.0])
    res = design_sweep("single", SPACE, 30, speed=100.0, speed_range=speeds)
    bound = res.metrics["synchronizer_acceleration_bound_max_rad_s2"]
    p2p = res.metrics["synchronizer_acceleration_p2p_rad_s2"]
    assert np.all(bound >= p2p * (1 - 1e-12))  # 2 sum|a_k| bounds the peak-to-peak
    assert set(np.unique(res.metrics["worst_speed_rad_s"])) <= set(speeds)


def test_dask_matches_local():
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        d = design_sweep("dual", SPACE, 50, chunk_size=16, client=client)
    loc = design_sweep("dual", SPACE, 50, chunk_size=16)
    assert d.meta["scheduler"] == "dask"
    for k in loc.samples:
        np.testing.assert_array_equal(d.samples[k], loc.samples[k])
    # the same chunks in another thread: equal up to the last bits, which older numpy
    # SIMD loops can change with the arrays' memory alignment (same_numbers)
    assert_same_metrics(loc.metrics, d.metrics)


def test_sensitivity_ranks_monotone_driver_first():
    rng = np.random.default_rng(0)
    x1, x2 = rng.random(500), rng.random(500)
    res = SweepResult({"a": x1, "b": x2}, {"y": np.exp(3 * x1)})
    s = res.sensitivity("y")
    assert s.parameter[0] == "a" and np.isclose(s.spearman_rho[0], 1.0)
    assert abs(s.set_index("parameter").spearman_rho["b"]) < 0.15
    with pytest.raises(InputError):
        res.sensitivity("nope")


def test_symbol_of_other_model_rejected():
    with pytest.raises(InputError):
        design_sweep("single", DesignSpace((Dimension("J5C", 0.001, 0.01),)), 4)


def test_cli_sweep_json_and_csv(tmp_path, capsys):
    out = tmp_path / "s.csv"
    rc = main(["sweep", "--model", "dual", "--vary", "K1=500:50000:log", "--vary", "C1=0:10",
               "--samples", "64", "--format", "json", "--out", str(out)])
    assert rc == 0
    data = json.loads(capsys.readouterr().out)
    assert data["n_designs"] == 64
    assert {r["parameter"] for r in data["sensitivity"]} == {"K1", "C1"}
    assert out.read_text().splitlines()[0].startswith("K1,C1,mode1_frequency_hz")
    assert len(out.read_text().splitlines()) == 65


@pytest.mark.parametrize("args", [
    ["--vary", "K1=5:2"],
    ["--vary", "Kx=1:2"],
    ["--vary", "K1=1:2", "--set", "K1=3"],
    ["--vary", "K1=1:2", "--speed", "-1"],
    ["--vary", "K1=1:2", "--speed-range", "300:100"],
    ["--vary", "K1=1:2", "--out", "x.txt"],
    ["--vary", "K1=1:2", "--dof", "flux"],
])
def test_cli_sweep_bad_input(args, capsys):
    rc = main(["sweep", "--samples", "4", *args])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.startswith("dctvib: error:") and len(err.strip().splitlines()) == 1


def test_result_exports_and_plot(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    res = design_sweep("single", SPACE, 16)
    ds = res.to_xarray()
    assert ds.sizes["design"] == 16 and "synchronizer_angle_p2p_rad" in ds
    path = tmp_path / "s.nc"
    ds.to_netcdf(path)
    assert path.stat().st_size > 0
    axes = res.plot("synchronizer_angle_p2p_rad").axes
    assert len(axes) == 2 and axes[0].get_xscale() == "log"  # K1 sampled on a log scale
    assert axes[1].get_xscale() == "linear"  # C1 sampled linearly
    best = res.best("synchronizer_angle_p2p_rad", 3)
    assert list(best["synchronizer_angle_p2p_rad"]) == sorted(
        res.metrics["synchronizer_angle_p2p_rad"])[:3]
