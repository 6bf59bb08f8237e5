"""Shipped parameter ensembles: every member reproduces Table 1, the file regenerates from
its seed, and the batched verdicts equal a loop of single-set report evaluations."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.analysis.calibration.ensemble import (
    CHUNK,
    REGENERATION_RTOL,
    ensemble_bounds,
    ensemble_problem,
    load_ensemble,
    parameter_set_toml,
    regenerate_prefix,
    shipped_ensemble_path,
)
from dctvib.analysis.calibration.verdicts import FINDINGS, evaluate_findings, robustness_label
from dctvib.errors import InputError

MODELS = ("single", "dual")


@pytest.fixture(scope="module")
def ensembles():
    return {m: load_ensemble(m) for m in MODELS}


@pytest.mark.parametrize("model", MODELS)
def test_every_member_reproduces_table1(ensembles, model):
    ens = ensembles[model]
    assert ens.size >= 200
    prob = ensemble_problem(model)
    assert prob.space.names == ens.names
    r = (prob.predict(ens.values) - prob.values) / prob.tolerances   # one batched call
    assert np.max(np.abs(r)) <= 1.0
    b = ensemble_bounds(model)
    lo = np.array([b[n][0] for n in ens.names])
    hi = np.array([b[n][1] for n in ens.names])
    assert np.all((ens.values >= lo * (1 - 1e-9)) & (ens.values <= hi * (1 + 1e-9)))
    assert len(np.unique(ens.values, axis=0)) == ens.size


@pytest.mark.parametrize("model", MODELS)
def test_provenance_header(ensembles, model):
    text = shipped_ensemble_path(model).read_text(encoding="utf-8")
    ens = ensembles[model]
    cmd = f"dctvib calibrate --model {model} --ensemble {ens.size} --seed {ens.meta['seed']}"
    assert cmd in text.splitlines()[2]
    for key in ("seed", "code_version", "sampler", "command", "base_set"):
        assert key in ens.meta
    assert set(ens.meta["bounds"]) == set(ens.names)
    assert all(src for _, _, src in ens.meta["bounds"].values())


@pytest.mark.parametrize("model", MODELS)
def test_regenerating_the_first_chunk_from_the_seed_gives_the_shipped_prefix(ensembles,
                                                                              model):
    """Runs under any numpy / BLAS: a member is the solution nearest to its seeded start,
    not the round-off sensitive end of the solver's path, so the regenerated members are
    the shipped ones (same attempts accepted) to REGENERATION_RTOL (1e-6; the iteration's
    floor is about 2e-8 relative, the file stores 10 significant digits)."""
    ens = ensembles[model]
    rows = regenerate_prefix(ens, CHUNK)
    assert len(rows) == int(np.sum(ens.attempts < CHUNK)) > 0
    np.testing.assert_allclose(rows, ens.values[:len(rows)], rtol=REGENERATION_RTOL, atol=0)


def test_nearest_solution_is_path_independent():
    """Two different solutions of the same targets (two solver paths) move to the same
    nearest point to the start; 1e-6 in unit coordinates (the iteration's floor is 1e-8)."""
    from dctvib.analysis.calibration.solver import batched_lm, nearest_solution

    prob = ensemble_problem("single")
    rng = np.random.default_rng(3)
    z0 = rng.random((1, prob.space.n))
    c = prob.values[None, :]
    a, ca = batched_lm(prob, z0, c)
    b, cb = batched_lm(prob, np.clip(z0 + 0.05 * rng.standard_normal(z0.shape), 0, 1), c)
    assert ca[0] < 1e-20 and cb[0] < 1e-20
    assert np.max(np.abs(a - b)) > 1e-3  # the two paths end at different solutions
    pa, oka = nearest_solution(prob, a, z0, c)
    pb, okb = nearest_solution(prob, b, z0, c)
    assert oka[0] and okb[0]
    np.testing.assert_allclose(pa, pb, atol=1e-6)
    # the fixed point: on the targets, and z - z0 orthogonal to the free directions
    from dctvib.analysis.calibration.solver import central_jacobian

    J = central_jacobian(prob, pa, c)[0]
    _, s, vt = np.linalg.svd(J)
    free = vt[len(s):]
    assert np.max(np.abs(prob.residual(pa, c))) < 1e-8
    assert np.max(np.abs(free @ (pa[0] - z0[0]))) < 1e-6


def test_toml_round_trip(ensembles, tmp_path):
    ens = ensembles["single"]
    path = ens.save(tmp_path / "e.toml")
    back = load_ensemble(path)
    np.testing.assert_array_equal(back.values, ens.values)
    np.testing.assert_array_equal(back.attempts, ens.attempts)
    assert back.names == ens.names and back.meta["bounds"] == ens.meta["bounds"]


def test_batched_verdicts_equal_a_loop_of_single_set_report_evaluations(ensembles, tmp_path):
    from dctvib.reporting.sections import forced_response as fr

    members = [0, 1, 7, 42]
    batch = evaluate_findings({m: ensembles[m].overrides(members) for m in MODELS})
    for i, k in enumerate(members):
        path = tmp_path / f"member{k}.toml"
        path.write_text(parameter_set_toml({m: ensembles[m].member(k) for m in MODELS},
                                           f"member-{k}"))
        single = fr._findings({s.key: s for s in fr.studies(str(path))})
        assert len(single) == len(FINDINGS)
        assert [f.holds for f in single] == [bool(batch.findings[j].holds[i])
                                             for j in range(len(FINDINGS))]
    shipped = evaluate_findings({m: {} for m in MODELS})
    ref = fr._findings({s.key: s for s in fr.studies("walker2014-table1-fit")})
    assert [f.holds for f in ref] == [bool(f.holds[0]) for f in shipped.findings]


def test_labels():
    assert robustness_label(5, 5) == "robust: holds in all"
    assert robustness_label(0, 5) == "robust: fails in all"
    assert robustness_label(3, 5) == "parameter-dependent"


def test_member_parameter_file_reproduces_member_modes(ensembles, tmp_path):
    from dctvib import modal_analysis, powertrain

    ens = ensembles["dual"]
    path = tmp_path / "m.toml"
    path.write_text(ens.parameter_toml(3))
    prob = ensemble_problem("dual")
    f, z = prob.modes(ens.values[3][None])
    res = modal_analysis(powertrain("dual", str(path)).system)
    # batched against one system: the lowest modes' round-off scales with the highest's
    np.testing.assert_allclose(res.frequency_hz[1:], f[0], rtol=1e-10)
    np.testing.assert_allclose(res.damping_ratio[1:], z[0], rtol=1e-10)


def test_bad_ensemble_inputs(run_cli, tmp_path):
    r = run_cli("calibrate", "--ensemble", "3")
    assert r.code == 2 and r.err_lines[0].startswith("dctvib: error: --out = None")
    r = run_cli("calibrate", "--ensemble", "3", "--vary", "K1=1:2", "--out", tmp_path / "e.toml")
    assert r.code == 2 and r.err_lines[0].startswith("dctvib: error: --vary = 'K1=1:2'")
    bad = tmp_path / "bad.toml"
    bad.write_text("[meta]\nmodel = 'single'\n")
    with pytest.raises(InputError):
        load_ensemble(bad)
