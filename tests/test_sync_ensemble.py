"""The synchronizer ensemble: Sobol' indices through the wrapper on the Ishigami
function, the design's determinism per seed, the findings' per-member tests on hand-made
cases, a tiny ensemble end to end and its file."""

import dataclasses
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from dctvib.errors import InputError
from dctvib.findings import sync_ensemble as se
from dctvib.synchronizer import load_synchronizer

RANGED = Path(__file__).parent / "data" / "synchronizer-with-ranges.toml"


def test_sobol_indices_of_ishigami_match_the_closed_form():
    from SALib.sample import sobol

    # Ishigami a = 7, b = 0.1 on [-pi, pi]^3 (Ishigami & Homma 1990): S1 = 0.3139,
    # 0.4424, 0; ST = 0.5576, 0.4424, 0.2437 (Sobol' & Levitan 1999)
    names = ["x1", "x2", "x3"]
    bounds = [[-np.pi, np.pi]] * 3
    X = sobol.sample({"num_vars": 3, "names": names, "bounds": bounds}, 4096,
                     calc_second_order=False, scramble=True, seed=1)
    y = np.sin(X[:, 0]) + 7 * np.sin(X[:, 1]) ** 2 + 0.1 * X[:, 2] ** 4 * np.sin(X[:, 0])
    t = se.sobol_indices({"y": y}, names, bounds, seed=1).set_index("parameter")
    # tolerance: 4096 base samples, the estimators' standard error is about 0.01-0.02
    assert t.S1.to_numpy() == pytest.approx([0.3139, 0.4424, 0.0], abs=0.04)
    assert t.ST.to_numpy() == pytest.approx([0.5576, 0.4424, 0.2437], abs=0.04)
    assert (t.S1_conf > 0).all() and (t.S1_conf < 0.1).all()


def test_members_that_did_not_complete_drop_their_saltelli_blocks_only():
    """A failed member (NaN) removes its block of D + 2 rows: on Ishigami with 3 % of the
    blocks dropped the indices stay within the estimators' error of the closed form, the
    note counts them and they equal SALib on the complete blocks alone; with more
    than half the blocks gone no index is given."""
    from SALib.sample import sobol

    names = ["x1", "x2", "x3"]
    bounds = [[-np.pi, np.pi]] * 3
    X = sobol.sample({"num_vars": 3, "names": names, "bounds": bounds}, 4096,
                     calc_second_order=False, scramble=True, seed=1)
    y = np.sin(X[:, 0]) + 7 * np.sin(X[:, 1]) ** 2 + 0.1 * X[:, 2] ** 4 * np.sin(X[:, 0])
    rng = np.random.default_rng(0)
    bad = rng.choice(4096, 123, replace=False)
    y_nan = y.copy()
    y_nan[bad * 5 + rng.integers(0, 5, bad.size)] = np.nan  # one member in each block
    t = se.sobol_indices({"y": y_nan}, names, bounds, seed=1).set_index("parameter")
    assert t.S1.to_numpy() == pytest.approx([0.3139, 0.4424, 0.0], abs=0.04)
    assert t.ST.to_numpy() == pytest.approx([0.5576, 0.4424, 0.2437], abs=0.04)
    assert t.note.iloc[0].startswith("123 of 4096 Saltelli blocks left out (123 members")
    # the same as SALib on the complete blocks alone
    keep = np.setdiff1d(np.arange(4096), bad)
    ref = se.sobol_indices({"y": y.reshape(-1, 5)[keep].ravel()}, names, bounds, seed=1)
    np.testing.assert_allclose(t.ST.to_numpy(), ref.ST.to_numpy(), rtol=1e-12)
    y_nan[: 5 * 2100] = np.nan
    t = se.sobol_indices({"y": y_nan}, names, bounds, seed=1)
    assert t.S1.isna().all() and "too few left" in t.note.iloc[0]


def test_a_constant_output_has_no_indices_and_says_so():
    t = se.sobol_indices({"p": np.zeros(40)}, ["a", "b"], [[0, 1], [0, 1]])
    assert t.S1.isna().all() and (t.note == "constant over the members").all()


def test_design_is_seeded_sampled_over_the_ranges_and_marks_the_verdict_members():
    sync = load_synchronizer(RANGED)
    a, b = se.design(sync, 8, seed=3), se.design(sync, 8, seed=3)
    pd.testing.assert_frame_equal(a, b)
    assert not se.design(sync, 8, seed=4).equals(a)
    d = len(sync.ranges)
    assert d == 10 and len(a) == 8 * (d + 2)
    assert int(a.verdict_member.sum()) == 8
    for k, (lo, hi) in sync.ranges.items():
        assert lo <= a[k].min() and a[k].max() <= hi
    with pytest.raises(InputError) as e:
        se.design(sync, 6)
    assert e.value.field == "base"
    with pytest.raises(InputError) as e:
        se.design(dataclasses.replace(sync, ranges={}), 8)
    assert e.value.field == "synchronizer"


def _tabs(rel_single, rel_dual, p_on=0.0, p_off=0.0):
    """Case tables of one member: relative p95 effect per engine (inline4, inline6,
    v8), without harmonics p95 = 1."""
    tabs = {}
    for m, rel in (("single", rel_single), ("dual", rel_dual)):
        for e, r in zip(se.ENGINES, rel, strict=True):
            for h in (True, False):
                v = 1.0 + r if h else 1.0
                tabs[m, e, h] = pd.DataFrame({
                    "sync_time_p95_s": [v], "friction_work_p95_j": [v],
                    "sync_time_mean_s": [v], "friction_work_mean_j": [v],
                    "premature_unblock_probability": [p_on if h else p_off],
                    "clash_probability": [0.0]})
    return tabs


VIB = {"single/inline4": 3.0, "single/inline6": 1.0, "single/v8": 2.0,
       "dual/inline4": 2.0, "dual/inline6": 1.0, "dual/v8": 1.5}


def test_findings_per_member_on_hand_made_cases():
    holds, metric = se.evaluate_findings(_tabs((0.3, 0.01, 0.1), (0.2, 0.005, 0.05)), VIB)
    assert holds["harmonics_change_engagement"][0] and \
        metric["harmonics_change_engagement"][0] == pytest.approx(0.3)
    assert holds["no_unblock_no_clash"][0]
    assert holds["dual_smaller_effect"][0]
    assert metric["dual_smaller_effect"][0] == pytest.approx(-0.005)
    assert holds["largest_vibration_engine_most"][0]
    assert metric["largest_vibration_engine_most"][0] == pytest.approx(0.15)
    holds, _ = se.evaluate_findings(_tabs((0.05, 0.01, 0.08), (0.06, 0.0, 0.01),
                                          p_on=0.1), VIB)
    assert holds["harmonics_change_engagement"][0]  # by the probability's change
    assert not holds["no_unblock_no_clash"][0]
    assert not holds["dual_smaller_effect"][0]
    assert not holds["largest_vibration_engine_most"][0]  # v8 beats inline4 in single


@pytest.fixture(scope="module")
def tiny():
    return se.sync_ensemble(RANGED, base=2, engagements=3, use_shipped=False)


def test_a_tiny_ensemble_is_deterministic_and_complete(tiny):
    again = se.sync_ensemble(RANGED, base=2, engagements=3, use_shipped=False)
    pd.testing.assert_frame_equal(tiny.cases, again.cases)
    d = len(tiny.names)
    assert len(tiny.members) == 2 * (d + 2)
    # every member has the Sobol' case; the verdict members every case both ways
    sob = tiny.cases[(tiny.cases.model == "single") & (tiny.cases.engine == "inline4")
                     & tiny.cases.harmonics]
    assert sorted(sob.member) == list(range(2 * (d + 2)))
    assert len(tiny.cases) == 2 * (d + 2) - 2 + 2 * 12
    assert tiny.info["inputs"] == again.info["inputs"] and tiny.info["code"]
    assert "members (2 for the verdicts), 3 engagements each" in repr(tiny)


def test_the_verdicts_use_the_one_vocabulary_and_the_sobol_table_every_value(tiny):
    v = tiny.verdict_table()
    assert list(v.finding) == list(se.FINDINGS)
    assert set(v.label) <= {"robust: holds in all", "robust: fails in all",
                            "parameter-dependent"}
    assert (v.members == 2).all()
    s = tiny.sobol()
    assert set(s.parameter) == set(tiny.names) and set(s.output) == set(se.OUTPUTS)


def test_the_ensemble_file_reads_back_bit_for_bit(tiny, tmp_path):
    p = tmp_path / "e.csv.gz"
    se.write_ensemble(tiny, p)
    back = se.read_ensemble(p)
    pd.testing.assert_frame_equal(back.cases, tiny.cases)
    pd.testing.assert_frame_equal(back.members, tiny.members)
    assert back.info["inputs"] == tiny.info["inputs"]
    with pytest.raises(InputError) as e:
        se.read_ensemble(tmp_path / "missing.csv.gz")
    assert e.value.field == "path"


def test_the_shipped_ensemble_of_the_default_set_holds_this_codes_numbers():
    """The shipped ensemble's members recomputed with this code: members 1, 700 and 1471
    (the Sobol' case) and member 0's verdict cases with and without harmonics, on the
    same random inputs (crank angles and dog offsets as fractions of the pitch, drawn
    from member 0's first case), every output to 1e-6 relative, the peak power to 1e-4
    (the round-off of another numpy / numba moves the post-sync chatter and the
    step-grid maxima; a wrong change of the physics moves them by 1e-3 and more).
    Engagements that do not complete are few (the force floor with a heavy open shaft,
    where the ring chatters to the event limit) and the Sobol' table says how many
    blocks it left out."""
    from dctvib.timedomain.engagement import prepare
    from dctvib.timedomain.engagement.run import _samples, _without_harmonics

    sync = load_synchronizer()
    if not sync.ranges:
        pytest.skip("the default synchronizer set gives no value a range yet")
    f = se.shipped_path(sync.name)
    ens = se.read_ensemble(f)
    info = ens.info
    members = se.design(sync, info["base"], info["seed"])
    names = [c for c in members.columns if c not in ("member", "verdict_member")]
    assert len(members) == len(ens.members)
    np.testing.assert_allclose(ens.members[names].to_numpy(float),
                               members[names].to_numpy(float), rtol=1e-15)

    def setup_of(k, model="single", engine="inline4"):
        over = {n: float(members.loc[k, n]) for n in names}
        return prepare(model, 4, engine, 100.0, 100.0, params=info["params"],
                       synchronizer=sync, sync_overrides=over)

    s0 = setup_of(0)
    th, ps = _samples(s0, info["engagements"], info["seed"])
    frac = ps / s0.synchronizer.dog_pitch
    cases = ens.cases.set_index(["member", "model", "engine", "harmonics"])
    checked = 0
    for k, h in ((1, True), (700, True), (1471, True), (0, True), (0, False)):
        s = setup_of(k)
        s = s if h else _without_harmonics(s)
        got = se._case_stats(s, th, frac * s.synchronizer.dog_pitch)
        row = cases.loc[(k, "single", "inline4", h)]
        assert got["failed"] == row.failed
        for q in (*se.OUTPUTS, "sync_time_p95_s", "friction_work_p95_j"):
            # the peak power is a maximum over the step ends, whose grid moves with the
            # round-off of another numpy / numba (3.6e-6 relative with the lower bounds);
            # the cone's total work includes the chatter after synchronization (1.8e-9);
            # a change of the physics (1 % of a friction coefficient) moves them by 1e-3
            rel = 1e-4 if q.startswith("peak_") else 1e-6
            assert got[q] == pytest.approx(float(row[q]), rel=rel, abs=1e-15, nan_ok=True), q
        checked += 1
    assert checked == 5
    failed = ens.cases.groupby("member").failed.sum()
    assert (failed > 0).mean() < 0.01
    sob = ens.sobol()
    if (failed > 0).any():
        blocks = sob[sob.output == "sync_time_mean_s"].note.iloc[0]
        assert "Saltelli blocks left out" in blocks


def test_an_effect_is_sized_by_its_magnitude_when_the_harmonics_lower_a_statistic():
    # every effect negative: the dual's -0.2 is a SMALLER effect than the single's -0.3,
    # and the largest-vibration engine (inline4) has the largest effect, -0.3
    holds, metric = se.evaluate_findings(_tabs((-0.3, -0.01, -0.1), (-0.2, -0.005, -0.05)),
                                         VIB)
    assert holds["dual_smaller_effect"][0]
    assert metric["dual_smaller_effect"][0] == pytest.approx(-0.005)
    assert holds["largest_vibration_engine_most"][0]
    assert metric["largest_vibration_engine_most"][0] == pytest.approx(0.15)
    # a small negative effect is not a larger one than a big positive one
    holds, _ = se.evaluate_findings(_tabs((0.3, 0.01, 0.1), (-0.4, 0.005, 0.05)), VIB)
    assert not holds["dual_smaller_effect"][0]


def test_a_whole_number_value_takes_every_whole_number_of_its_range_equally_often():
    sync = load_synchronizer(RANGED)
    sync = dataclasses.replace(sync, ranges={**sync.ranges, "dog_teeth": (26.0, 28.0)})
    d = se.design(sync, 64, seed=0)
    teeth = d.dog_teeth.to_numpy()
    assert set(np.unique(teeth)) == {26.0, 27.0, 28.0}
    # 64 (D + 2) scrambled Sobol' points: each third holds its share to a few points
    # (rounding a sample of [26, 28] would give 1/4, 1/2, 1/4)
    for v in (26.0, 27.0, 28.0):
        assert np.mean(teeth == v) == pytest.approx(1 / 3, abs=0.03)
    assert np.mean(d.dog_teeth[d.verdict_member] == 27.0) == pytest.approx(1 / 3, abs=0.05)


def test_no_finished_member_gives_no_verdict_not_robust(tiny):
    cases = tiny.cases.copy()
    cases.loc[cases.model == "dual", "failed"] = 1  # every verdict member has a failure
    v = dataclasses.replace(tiny, cases=cases).verdict_table()
    assert (v.members == 0).all() and v.fraction.isna().all()
    assert (v.label == "no verdict").all()


def test_the_design_rows_feed_the_indices_in_salibs_order():
    # an additive function of two of the sampled values on their ranges (normalized):
    # y = 3 u_radius + u_mass gives S1 = ST = 0.9, 0.1 and 0 for the other eight values
    sync = load_synchronizer(RANGED)
    d = se.design(sync, 1024, seed=0)
    names = [c for c in d.columns if c not in ("member", "verdict_member")]
    bounds = [list(sync.ranges[k]) for k in names]

    def u(k):
        lo, hi = sync.ranges[k]
        return (d[k].to_numpy() - lo) / (hi - lo)

    y = 3 * u("cone_radius") + u("sleeve_mass")
    t = se.sobol_indices({"y": y}, names, bounds).set_index("parameter")
    want = {k: 0.0 for k in names} | {"cone_radius": 0.9, "sleeve_mass": 0.1}
    # 1024 base samples: the estimators' error is about 0.01 here
    for k, v in want.items():
        assert t.S1[k] == pytest.approx(v, abs=0.03), k
        assert t.ST[k] == pytest.approx(v, abs=0.03), k
