"""The report's ensemble verdicts shipped as data (dctvib.findings.verdict_store).

``dctvib reproduce`` reads them instead of computing them; these tests make sure they are
what this installation computes, and that anything that does not match is computed.
"""

from __future__ import annotations

import gzip
import json

import numpy as np
import pytest

from dctvib.calibration.ensemble import BASE_SET
from dctvib.findings import verdict_store as V
from dctvib.reporting.document import ReportContext
from dctvib.reporting.sections import robustness


@pytest.fixture(scope="module")
def members():
    ens, n, members = V.shipped_members()
    assert n == min(e.size for e in ens.values()) == 200
    assert {m: e.overrides(np.arange(n)) for m, e in ens.items()}.keys() == members.keys()
    return members


def _shipped_doc() -> dict:
    with gzip.open(V.store_path().open("rb")) as f:
        return json.loads(f.read().decode("utf-8"))


@pytest.fixture(scope="module")
def stored(members):
    """The shipped store read as though it had been written by this code: whether its
    numbers are what this code computes is :func:`test_stored_verdicts_are_what_this_code_
    computes`'s question, answered by recomputing them, not by a hash of the sources (which
    any edit changes, right or wrong)."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(V, "code_fingerprint", lambda: _shipped_doc()["code"])
        return V.read(members, BASE_SET, BASE_SET)


@pytest.fixture
def code_as_stored(monkeypatch):
    """:func:`dctvib.findings.verdict_store.read` as for a store this code wrote
    (the reading logic under test, whatever has been edited since)."""
    monkeypatch.setattr(V, "code_fingerprint", lambda: _shipped_doc()["code"])


def _same(a, b, rtol):
    assert [f.key for f in a.findings] == [f.key for f in b.findings]
    assert a.n_sets == b.n_sets
    for fa, fb in zip(a.findings, b.findings, strict=True):
        assert (fa.statement, fa.metric_name) == (fb.statement, fb.metric_name)
        np.testing.assert_array_equal(fa.holds, fb.holds, err_msg=fa.key)
        # atol: two metrics are small differences of O(1) ratios (transient_simplification,
        # 3e-5 to 1e-4; physical_fig7c_same, 3e-6 to 3e-5), whose round-off on another
        # machine or numpy is absolute: 1-2 ulp on the members moved them by up to 2.8e-10
        # relative (measured 2026-12-17), too close to rtol = 1e-9; 1e-12 is ~100x the
        # round-off of an O(1) ratio and far below their thresholds (0.05 and 1e-3)
        np.testing.assert_allclose(fa.metric, fb.metric, rtol=rtol, atol=1e-12,
                                   equal_nan=True, err_msg=fa.key)


def test_shipped_store_answers_the_shipped_members_and_set(stored):
    assert stored.why == "", (f"the shipped ensemble verdicts are stale ({stored.why}): "
                              f"regenerate them with `{V.COMMAND}` and commit the file")
    assert stored.members is not None and stored.shipped is not None


def test_stored_verdicts_are_what_this_code_computes(members, stored, monkeypatch):
    """Recomputed from scratch: the same findings, verdicts exactly and metrics to 1e-9
    (batched linear algebra: last digits may differ between library versions; the
    nonlinear metrics of the shipped set come from Newton iterations converged to 1e-10
    of the residual's scale, so 1e-7 there)."""
    # the note says whether the nonlinear cache's code fingerprint is current, which any
    # edit of the harmonic balance changes, right or wrong: compared as for a current
    # cache (tests/test_ensemble_nonlinear.py recomputes the cache's numbers)
    from dctvib.findings import nonlinear_ensemble as nle

    code = nle.load_cached().code
    monkeypatch.setattr(nle, "code_fingerprint", lambda: code)
    verdicts, note, shipped = V.compute(members, BASE_SET, BASE_SET)
    assert note == stored.note
    _same(verdicts, stored.members, 1e-9)
    linear = [f.key for f in shipped.findings if not f.key.startswith(("nonlinear",
                                                                     "readings"))]
    _same(type(shipped)(tuple(f for f in shipped.findings if f.key in linear), 1),
          type(shipped)(tuple(f for f in stored.shipped.findings if f.key in linear), 1),
          1e-9)
    _same(shipped, stored.shipped, 1e-7)


def test_set_fingerprint_is_the_values_not_the_file(tmp_path):
    same = tmp_path / "same.toml"
    same.write_text(f'extends = "{BASE_SET}"\n', encoding="utf-8")
    other = tmp_path / "other.toml"
    other.write_text(f'extends = "{BASE_SET}"\n[single]\nJ1 = {{ value = 0.3, unit = '
                     '"kg m^2" }\n', encoding="utf-8")
    assert V.set_fingerprint(str(same)) == V.set_fingerprint(BASE_SET)
    assert V.set_fingerprint(str(other)) != V.set_fingerprint(BASE_SET)
    # a vehicle value alone (the road load enters the transient-simplification verdict)
    car = tmp_path / "car.toml"
    car.write_text(f'extends = "{BASE_SET}"\n[vehicle]\nCD = {{ value = 0.9, unit = "1" }}\n',
                   encoding="utf-8")
    assert V.set_fingerprint(str(car)) != V.set_fingerprint(BASE_SET)


def test_members_fingerprint_sees_one_value_changed(members):
    changed = {m: {k: np.array(v, float) for k, v in d.items()} for m, d in members.items()}
    k = sorted(changed["dual"])[0]
    changed["dual"][k][17] = np.nextafter(changed["dual"][k][17], np.inf)
    assert V.members_fingerprint(changed, BASE_SET) != V.members_fingerprint(members,
                                                                             BASE_SET)


def test_other_parameter_values_recompute_the_shipped_part(members, tmp_path,
                                                          code_as_stored):
    other = tmp_path / "other.toml"
    other.write_text(f'extends = "{BASE_SET}"\n[single]\nJ1 = {{ value = 0.3, unit = '
                     '"kg m^2" }\n', encoding="utf-8")
    got = V.read(members, BASE_SET, str(other))
    assert got.members is not None and got.shipped is None
    assert "values differ" in got.why
    # the report section then computes the shipped set's part and says so
    ev = robustness.ensemble_verdicts(ReportContext(params=str(other)))
    assert ev["source"].startswith("the members' read from the shipped store")
    assert ev["shipped"]["fig7_inline4_largest"].holds.shape == (1,)


def test_stale_or_broken_store_is_not_read(members, tmp_path, code_as_stored):
    doc = _shipped_doc()
    stale = tmp_path / "stale.json.gz"
    stale.write_bytes(gzip.compress(json.dumps({**doc, "code": "0" * 64}).encode()))
    got = V.read(members, BASE_SET, BASE_SET, path=stale)
    assert got.members is None and got.shipped is None and "code changed" in got.why
    other = tmp_path / "other.json.gz"
    other.write_bytes(gzip.compress(json.dumps({**doc, "members": "0" * 64}).encode()))
    assert "other members" in V.read(members, BASE_SET, BASE_SET, path=other).why
    cut = tmp_path / "cut.json.gz"
    cut.write_bytes(V.store_path().read_bytes()[:1000])
    got = V.read(members, BASE_SET, BASE_SET, path=cut)
    assert got.members is None and "no readable store" in got.why


def test_code_fingerprint_covers_the_numerics_not_the_report(tmp_path, monkeypatch):
    """On a package tree of its own: an edit of a numeric source or of the data the
    verdicts read changes the fingerprint; an edit of the report, the plots, the
    engagement study's data or the store itself does not."""
    files = {"linear/steady_state.py": "a", "model/assembly.py": "b",
             "reporting/sections/x.py": "c", "plotting/y.py": "d", "cli/z.py": "e",
             "data/ensembles/walker2014-nonlinear-findings.toml": "f",
             "data/parameters/set.toml": "g", "data/engagement/study.csv.gz": "h",
             "data/rattle/study.csv": "i",
             "data/ensembles/walker2014-ensemble-verdicts.json.gz": "j"}
    for rel, text in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    monkeypatch.setattr(V.resources, "files", lambda pkg: tmp_path)
    base = V.code_fingerprint()
    counts = {}
    for rel, text in files.items():
        (tmp_path / rel).write_text(text + " edited")
        counts[rel] = V.code_fingerprint() != base
        (tmp_path / rel).write_text(text)
    assert V.code_fingerprint() == base
    assert counts == {"linear/steady_state.py": True, "model/assembly.py": True,
                      "reporting/sections/x.py": False, "plotting/y.py": False,
                      "cli/z.py": False,
                      "data/ensembles/walker2014-nonlinear-findings.toml": True,
                      "data/parameters/set.toml": True,
                      "data/engagement/study.csv.gz": False, "data/rattle/study.csv": False,
                      "data/ensembles/walker2014-ensemble-verdicts.json.gz": False}
