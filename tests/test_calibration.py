"""Calibration to target modes and identifiability: synthetic recovery, a toy model with a
known unidentifiable combination, the CLI contract and bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dctvib.calibration import (
    ModeTarget,
    TargetSet,
    Variable,
    calibrate,
    load_targets,
    make_problem,
    targets_from_dict,
)
from dctvib.calibration.space import ParameterSpace
from dctvib.errors import ConvergenceError, InputError, ParameterError
from dctvib.model import TorsionalNetwork

TRUE = {"K1": 6200.0, "C1": 3.1, "K2": 15000.0, "K5": 1500.0, "C5": 31.0}
BOUNDS = {"K1": (1000.0, 30000.0), "C1": (0.5, 10.0), "K2": (5000.0, 40000.0),
          "K5": (500.0, 5000.0), "C5": (5.0, 80.0)}


def synthetic_targets(model: str, values: dict, ftol=1e-3, ztol=1e-5) -> TargetSet:
    """Exact modes of the set ``values`` (base set otherwise) as targets."""
    space = ParameterSpace.of({k: (v * 0.5, v * 2.0) for k, v in values.items()})
    probe = make_problem(model, space, load_targets("table1", model))
    f, z = probe.modes(np.array([list(values.values())]))
    return TargetSet("synthetic", tuple(ModeTarget(float(a), ftol, float(b), ztol)
                                        for a, b in zip(f[0], z[0], strict=True)))


def test_table1_targets_are_the_printed_precision():
    for model, f in (("single", [2, 33, 77, 266, 561]), ("dual", [2, 33, 84, 383, 524])):
        t = load_targets("table1", model)
        vals, tols, _, damp = t.vector()
        np.testing.assert_array_equal(vals[~damp], f)
        assert np.all(tols[~damp] == 0.5) and np.allclose(tols[damp], 0.0005)


def test_synthetic_recovery_of_identifiable_parameters():
    targets = synthetic_targets("single", TRUE)
    res = calibrate("single", targets, BOUNDS, starts=6, seed=3)
    ident = res.identifiability
    assert ident.identifiable.all()
    assert not ident.free.any()
    for name, v in TRUE.items():
        assert res.best.parameters[name] == pytest.approx(v, rel=1e-6)
    assert res.best.max_error_ratio < 1e-3


def test_free_parameters_are_reported_free_not_recovered():
    # 12 unknowns from 10 targets: at least two combinations are left open
    true = dict(TRUE, J1=0.2, J2=0.15, K3=40000.0, K4=90000.0, J4=0.01, J5B=0.6, J3B=0.012)
    targets = synthetic_targets("single", true)
    bounds = {k: (v / 3, v * 3) for k, v in true.items()}
    res = calibrate("single", targets, bounds, starts=4, seed=1)
    ident = res.identifiability
    assert ident.free.sum() >= len(true) - len(targets.labels)
    for name, ok in zip(ident.parameters, ident.identifiable, strict=True):
        if ok:
            assert res.best.parameters[name] == pytest.approx(true[name], rel=1e-6)
    assert not ident.identifiable.all()
    # a free direction really is free: moving along it leaves the targets unchanged
    prob = make_problem("single", ParameterSpace.of(bounds), targets)
    x = np.array([res.best.parameters[n] for n in ident.parameters])
    k = int(np.flatnonzero(ident.free)[0])
    y0 = prob.predict(x[None])[0] / prob.tolerances
    y1 = prob.predict((x * np.exp(1e-4 * ident.directions[k]))[None])[0] / prob.tolerances
    # second order only: far below the first-order change along the stiffest direction
    assert np.max(np.abs(y1 - y0)) < 1e-3 * 1e-4 * ident.singular_values[0]


def series_springs(v):
    """a -(k0, c0)- b -(k1 in series with k2, no inertia between; c)- c."""
    keff = v["k1"] * v["k2"] / (v["k1"] + v["k2"])
    return (TorsionalNetwork(name="series springs")
            .add_inertia("a", 1.0).add_inertia("b", 0.5).add_inertia("c", 2.0)
            .couple("k0", "a", "b", v["k0"], v["c0"]).couple("k12", "b", "c", keff, v["c"]))


@pytest.mark.parametrize("k1,k2", [(3000.0, 3000.0), (2000.0, 8000.0)])
def test_toy_series_springs_one_unidentifiable_combination(k1, k2):
    base = {"k0": 1000.0, "k1": k1, "k2": k2, "c0": 2.0, "c": 3.0}
    space = ParameterSpace.of({"k0": (100.0, 1e4), "k1": (500.0, 5e4), "k2": (500.0, 5e4)})
    probe = make_problem(series_springs, space, TargetSet("toy", (ModeTarget(1.0, 1.0, 0.1, 1.0),
                                                                   ModeTarget(2.0, 1.0, 0.1, 1.0))),
                         base=base)
    f, z = probe.modes(np.array([[1000.0, k1, k2]]))
    targets = TargetSet("toy", tuple(ModeTarget(float(a), 1e-3, float(b), 1e-5)
                                     for a, b in zip(f[0], z[0], strict=True)))
    res = calibrate(series_springs, targets, space.variables, base=base, starts=3, seed=0,
                    rank_tol=1e-8)
    ident = res.identifiability
    rel = ident.relative_singular_values
    assert rel[-1] < 1e-8 and rel[-2] > 1e-3          # exactly one free combination
    x = np.array([res.best.parameters[n] for n in ident.parameters])
    expected = np.array([0.0, x[1], -x[2]]) / np.hypot(x[1], x[2])  # d(k1 k2/(k1+k2)) = 0
    assert abs(abs(ident.directions[-1] @ expected) - 1.0) < 1e-6
    assert list(ident.identifiable) == [True, False, False]
    keff = x[1] * x[2] / (x[1] + x[2])
    assert keff == pytest.approx(k1 * k2 / (k1 + k2), rel=1e-6)
    assert res.best.parameters["k0"] == pytest.approx(1000.0, rel=1e-6)


def test_table1_fit_reproduces_within_tolerance_and_sets_are_distinct():
    res = calibrate("dual", "table1", ["K1=500:50000", "C1=0.5:10", "K3=1e4:1e5",
                                        "K4=2e4:2e5", "J4=0.005:0.05", "K5=400:4000",
                                        "C5=8:80"], starts=8, seed=2)
    assert res.sets
    t = load_targets("table1", "dual")
    for s in res.sets:
        assert np.all(np.abs(s.frequency_hz - [m.frequency_hz for m in t.modes]) <= 0.5 + 1e-9)
        assert np.all(np.abs(s.damping_ratio - [m.damping_ratio for m in t.modes])
                      <= 0.0005 + 1e-12)
    if len(res.sets) > 1:
        a = np.array([list(s.parameters.values()) for s in res.sets])
        assert np.min(np.max(np.abs(np.log(a[:, None] / a[None])), axis=2)
                      + np.eye(len(a)) * 9) > 1e-7


def test_robust_loss_runs():
    res = calibrate("single", synthetic_targets("single", TRUE), BOUNDS, starts=2, seed=0,
                    loss="soft_l1")
    assert res.best.parameters["K1"] == pytest.approx(TRUE["K1"], rel=1e-6)


def test_cli_json_contract(run_cli, tmp_path):
    out = tmp_path / "fit.json"
    r = run_cli("calibrate", "--model", "single", "--targets", "table1", "--vary",
                "K1=500:50000", "--vary", "C1=0.5:10", "--vary", "K4=2e4:3e5", "--vary",
                "K3=1e4:1e5", "--vary", "J4=0.004:0.04", "--vary", "K5=400:4000", "--vary",
                "C5=8:80", "--starts", "4", "--seed", "1", "--format", "json", "--out", out)
    assert r.code == 0, r.err
    d = json.loads(r.out)
    assert {"model", "gear", "targets", "sets", "identifiability"} <= set(d)
    assert d["model"] == "single" and d["gear"] == 4 and len(d["targets"]) == 5
    assert set(d["sets"][0]["parameters"]) == {"K1", "C1", "K4", "K3", "J4", "K5", "C5"}
    assert len(d["sets"][0]["modes"]) == 5
    assert set(d["sets"][0]["modes"][0]) == {"frequency_hz", "damping_ratio"}
    idf = d["identifiability"]
    assert len(idf["singular_values"]) == 7 and len(idf["directions"]) == 7
    assert idf["parameters"] == ["K1", "C1", "K4", "K3", "J4", "K5", "C5"]
    assert json.loads(out.read_text()) == d


def write(tmp_path, text, name="t.toml"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


MODE = "[[mode]]\nfrequency_hz = 33.0\nfrequency_tolerance_hz = {ft}\n"


@pytest.mark.parametrize("text,field", [
    (MODE.format(ft=0.0), "mode[1].frequency_tolerance_hz"),
    (MODE.format(ft=-1.0), "mode[1].frequency_tolerance_hz"),
    (MODE.format(ft=0.5) + "damping_ratio = 0.1\ndamping_tolerance = 0\n",
     "mode[1].damping_tolerance"),
    (MODE.format(ft=0.5) + "shape = 1\n", "mode[1].shape"),
    ("[[modes]]\nfrequency_hz = 1\n", "modes"),
    (MODE.format(ft=0.5) + "damping_ratio = 0.1\n", "mode[1].damping_tolerance"),
    (MODE.format(ft=0.5) + MODE.replace("33.0", "20.0").format(ft=0.5), "mode[2].frequency_hz"),
])
def test_bad_target_files(tmp_path, run_cli, text, field):
    path = write(tmp_path, text)
    with pytest.raises(InputError) as e:
        targets_from_dict(__import__("tomllib").loads(text))
    assert e.value.field == field
    r = run_cli("calibrate", "--targets", path, "--vary", "K1=500:50000")
    assert r.code == 2 and len(r.err_lines) == 1
    assert r.err_lines[0].startswith(f"dctvib: error: {field} = ")


def test_more_target_modes_than_the_model_has(tmp_path, run_cli):
    text = "".join(MODE.replace("33.0", f"{f:.1f}").format(ft=0.5) for f in range(1, 8))
    r = run_cli("calibrate", "--targets", write(tmp_path, text), "--vary", "K1=500:50000")
    assert r.code == 2 and "only 5 elastic modes" in r.err


@pytest.mark.parametrize("args,start", [
    (["--vary", "K1=5000:500"], "dctvib: error: K1 = '5000:500': bounds need LOW < HIGH"),
    (["--vary", "K1=500:500"], "dctvib: error: K1 = '500:500'"),
    (["--vary", "K1=500:50000", "--start", "K1=10"], "dctvib: error: start K1 = 10.0"),
    (["--vary", "Kx=1:2"], "dctvib: error: parameter = 'Kx'"),
    (["--vary", "K1=500"], "dctvib: error: --vary = 'K1=500'"),
    (["--vary", "K1=0:100:log"], "dctvib: error: K1 = '0:100': a log-scaled"),
    (["--vary", "K1=500:5000", "--set", "K1=600"], "dctvib: error: --set = 'K1'"),
    (["--vary", "K1=500:5000", "--targets", "nope.toml"], "dctvib: error: --targets = "),
    ([], "dctvib: error: --vary = None"),
])
def test_bad_cli_input(run_cli, args, start):
    r = run_cli("calibrate", *args)
    assert r.code == 2 and len(r.err_lines) == 1
    assert r.err_lines[0].startswith(start), r.err


def test_unreachable_target_says_how_close(run_cli, tmp_path):
    out = tmp_path / "never.json"
    r = run_cli("calibrate", "--vary", "K1=500:50000", "--starts", "2", "--out", out)
    assert r.code == 2 and len(r.err_lines) == 1
    assert "no parameter set within the bounds reaches the targets" in r.err
    assert "closest:" in r.err and "tolerances off" in r.err
    assert not out.exists()
    with pytest.raises(ConvergenceError) as e:
        calibrate("single", "table1", ["K1=500:50000"], starts=2)
    assert e.value.residual > 1


def test_variable_validation():
    with pytest.raises(InputError):
        Variable("K1", 1.0, 2.0, start=3.0)
    with pytest.raises(ParameterError):
        calibrate("single", "table1", {"J1": (-1.0, 1.0)}, starts=1)


def test_plots_draw():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dctvib.calibration.ensemble import load_ensemble

    res = calibrate("single", synthetic_targets("single", TRUE), BOUNDS, starts=2, seed=0)
    res.plot()
    res.identifiability.plot()
    load_ensemble("single").plot()
    assert len(res.identifiability.to_dataframe()) == len(TRUE)
    plt.close("all")
