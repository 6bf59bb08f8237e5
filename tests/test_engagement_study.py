"""The report's engagement study shipped as data (dctvib.timedomain.engagement.study).

The shipped samples stand in for 6 800 event-driven engagements in ``dctvib reproduce``;
these tests make sure they are the ones this installation would compute.
"""

from __future__ import annotations

import gzip

import numpy as np
import pandas as pd
import pytest

from dctvib.errors import InputError
from dctvib.timedomain.engagement import study as S
from dctvib.timedomain.engagement.integrate import run_batch
from dctvib.timedomain.engagement.kernel import S as SLOTS
from dctvib.timedomain.engagement.run import statistics, summarize


@pytest.fixture(scope="module")
def shipped():
    return S.read_study(S.shipped_path())


@pytest.fixture(scope="module")
def current():
    return S.engagement_study()


def test_shipped_study_answers_this_installations_inputs(shipped, current):
    """The shipped samples are for the setups this code prepares (their values'
    fingerprint); whether they are what this code computes from them is
    :func:`test_random_shipped_engagements_recomputed`'s question, answered by running
    them again, not by a hash of the sources (which any edit changes, right or wrong)."""
    _, setups = current
    assert len(setups) == len(S.cases()) == 16
    assert shipped.info["inputs"] == S.inputs_fingerprint(setups, S.cases()), (
        "the shipped engagement study is for other inputs: regenerate it with "
        f"`{S.STUDY_COMMAND}` and commit the file")


def test_shipped_study_has_every_case_with_and_without_harmonics(shipped):
    s = shipped.samples
    for c in S.cases():
        rows = s[(s.study == c.study) & (s.model == c.model) & (s.engine == c.engine)
                 & (s.gear == c.gear)]
        assert (rows.harmonics.sum(), (~rows.harmonics).sum()) == (c.samples, c.samples)
        on, off = rows[rows.harmonics], rows[~rows.harmonics]
        # common random numbers: the same crank angles and dog offsets in both runs
        np.testing.assert_array_equal(on.crank_angle_rad.to_numpy(),
                                      off.crank_angle_rad.to_numpy())
        np.testing.assert_array_equal(on.dog_offset_rad.to_numpy(),
                                      off.dog_offset_rad.to_numpy())
    assert len(s) == 2 * (6 * S.SAMPLES + 10 * S.SWEEP_SAMPLES)


def test_random_shipped_engagements_recomputed(shipped, current):
    """One engagement drawn at random from each case of the shipped file, with and
    without harmonics (32: a wrong change that touches one engine, model or gear alone
    is caught), run again one by one through the kernel: continuous outcomes agree to
    1e-6 (event-located integration at rtol 1e-9; last-bit differences between
    platforms move event times by far less), discrete ones exactly."""
    _, setups = current
    cs = S.cases()
    rng = np.random.default_rng(20261217)
    s = shipped.samples
    groups = s.groupby(["study", "model", "engine", "gear", "harmonics"]).indices
    assert len(groups) == 2 * len(cs)
    for members in groups.values():
        row = s.iloc[int(rng.choice(members))]
        k = next(i for i, c in enumerate(cs) if (c.study, c.model, c.engine, c.gear) ==
                 (row.study, row.model, row.engine, int(row.gear)))
        setup = setups[k]
        if not row.harmonics:
            from dctvib.timedomain.engagement.run import _without_harmonics

            setup = _without_harmonics(setup)
        SM = run_batch([setup.at(float(row.crank_angle_rad), float(row.dog_offset_rad))])
        d = summarize(SM, setup)
        assert int(d["status"][0]) == 0
        for col in ("sync_time_s", "sync_friction_work_j", "dog_contact_slip_rad_s",
                    "complete_time_s", "specific_sync_friction_work_j_mm2",
                    "second_bump_force_n", "min_lock_ratio"):
            # NaN where there is none (no blocking phase: no lock ratio) in both
            assert d[col][0] == pytest.approx(row[col], rel=1e-6, abs=1e-12,
                                              nan_ok=True), col
        assert int(d["ring_releases"][0]) == int(row.ring_releases)
        assert SM[0, SLOTS["w_cone_total"]] == pytest.approx(row.friction_work_j, rel=1e-6)
        assert bool(d["clash"][0]) == bool(row.clash)
        assert bool(d["premature_unblock"][0]) == bool(row.premature_unblock)


def test_statistics_of_a_table_by_hand():
    t = pd.DataFrame({"sync_time_s": [0.1, 0.2, 0.3, 0.4, 1.0],
                      "friction_work_j": [1.0, 2.0, 3.0, 4.0, 5.0],
                      "dog_contact_slip_rad_s": [-3.0, 1.0, 0.0, 2.0, -1.0],
                      "second_bump_force_n": [10.0, 10.0, 10.0, 10.0, 20.0],
                      "min_lock_ratio": [2.0, np.nan, 1.5, 3.0, 2.5],
                      "premature_unblock": [False, False, True, False, False],
                      "clash": [False, True, True, False, False]})
    st = statistics(t)
    assert st["samples"] == 5
    assert st["premature_unblock_probability"] == pytest.approx(0.2)
    assert st["clash_probability"] == pytest.approx(0.4)
    assert st["sync_time_s"]["mean"] == pytest.approx(0.4)
    # 95th percentile, linear interpolation between the 4th and 5th of 5: 0.4 + 0.8 * 0.6
    assert st["sync_time_s"]["p95"] == pytest.approx(0.88)
    assert st["friction_work_j"]["p95"] == pytest.approx(4.8)
    assert st["dog_contact_slip_rad_s"]["mean"] == pytest.approx(1.4)  # of |slip|
    assert st["dog_contact_slip_rad_s"]["p95"] == pytest.approx(2.8)
    assert st["second_bump_force_n"]["mean"] == pytest.approx(12.0)
    assert st["min_lock_ratio"] == 1.5  # NaN (no blocking) ignored


def test_write_read_round_trip_is_exact(tmp_path, shipped):
    small = S.EngagementStudy(shipped.samples.iloc[::97].reset_index(drop=True),
                              shipped.params, {"inputs": "a", "code": "b"})
    f = tmp_path / "study.csv.gz"
    S.write_study(small, f)
    back = S.read_study(f)
    pd.testing.assert_frame_equal(back.samples, small.samples, check_exact=True)
    assert (back.info["inputs"], back.info["code"]) == ("a", "b")


@pytest.mark.parametrize("content", [
    b"not gzip at all", gzip.compress(b"no header\n1,2\n", mtime=0),
    gzip.compress(b'# {"params": "x"}\na,b\n1,2\n', mtime=0)],
    ids=["not-gzip", "no-header", "no-fingerprints"])
def test_unreadable_study_refused(tmp_path, content):
    f = tmp_path / "bad.csv.gz"
    f.write_bytes(content)
    with pytest.raises(InputError) as e:
        S.read_study(f)
    assert e.value.field == "path" and e.value.value == str(f)


def test_inputs_fingerprint_sees_a_changed_input_but_not_round_off(current):
    _, setups = current
    cs = S.cases()
    base = S.inputs_fingerprint(setups, cs)
    from dataclasses import replace

    tweaked = list(setups)
    K = setups[0].K.copy()
    K[0, 0] *= 1.0 + 1e-6  # a real change of a stiffness
    tweaked[0] = replace(setups[0], K=K)
    assert S.inputs_fingerprint(tweaked, cs) != base
    K = setups[0].K * (1.0 + 1e-15)  # round-off
    tweaked[0] = replace(setups[0], K=K)
    assert S.inputs_fingerprint(tweaked, cs) == base
