"""Issue 23.6: an engagement output that was not reached is NaN (JSON null), never the
kernel's -1 flag or a 0 standing for "none" (times of contact, synchronization, ring pass,
dog contact, engaged and complete, and the values taken at those events)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from dctvib.timedomain.engagement import engagement, prepare
from dctvib.timedomain.engagement.layout import N_SUM, S
from dctvib.timedomain.engagement.run import summarize

TIMES = ("contact_time_s", "sync_end_s", "sync_time_s", "ring_pass_time_s",
         "dog_contact_time_s", "engaged_time_s", "complete_time_s")
AT_EVENTS = ("slip_at_sync_start_rad_s", "slip_at_ring_pass_rad_s",
             "dog_contact_slip_rad_s", "dog_contact_sleeve_speed_m_s", "clash_index",
             "clash_slip_threshold_rad_s")


@pytest.fixture(scope="module")
def setup():
    return prepare("single", 4, "inline4", 100.0, 100.0)


def _initial_summary() -> np.ndarray:
    """The summary as the kernel starts it (kernel.run): zeros, -1 on the event times,
    1e300 on the running minimum of the lock ratio."""
    sm = np.zeros(N_SUM)
    for k in ("t_contact", "t_sync", "t_premature", "t_pass", "t_dog", "t_done",
              "t_engaged"):
        sm[S[k]] = -1.0
    sm[S["min_lr"]] = 1e300
    sm[S["slip_dog"]], sm[S["v_dog"]], sm[S["slip_pass"]] = 3.0, 0.2, 4.0  # stale values
    return sm


def test_events_not_reached_are_nan_not_minus_one(setup):
    d = summarize(_initial_summary(), setup)
    for k in (*TIMES, *AT_EVENTS, "min_lock_ratio", "premature_unblock_time_s"):
        assert math.isnan(float(d[k])), (k, d[k])
    assert not bool(d["clash"]) and not bool(d["premature_unblock"])


def test_a_reached_event_keeps_its_value(setup):
    sm = _initial_summary()
    sm[S["t_contact"]], sm[S["t_sync"]] = 0.0, 0.012  # contact at t = 0 is reached
    sm[S["t_dog"]] = 0.03
    d = summarize(sm, setup)
    assert d["contact_time_s"] == 0.0 and d["sync_time_s"] == pytest.approx(0.012,
                                                                             rel=1e-15)
    assert d["dog_contact_slip_rad_s"] == 3.0  # passed through untouched
    assert d["clash_index"] == pytest.approx(
        3.0 / (2.0 * 0.2 / setup.synchronizer.dog_chamfer_lead), rel=1e-15)
    for k in ("ring_pass_time_s", "slip_at_ring_pass_rad_s", "complete_time_s"):
        assert math.isnan(float(d[k])), k


def test_a_default_engagement_reaches_every_event():
    r = engagement("single", 4, "inline4", 100.0, 100.0, compare=False,
                   sample_interval=None)
    s = r.summary
    times = [s[k] for k in TIMES]
    assert all(math.isfinite(t) and t >= 0.0 for t in times), times
    assert s["contact_time_s"] < s["sync_end_s"] <= s["ring_pass_time_s"] \
        <= s["dog_contact_time_s"] <= s["engaged_time_s"] <= s["complete_time_s"]
    d = r.to_dict()
    assert d["premature_unblock_time_s"] is None  # not reached: null, not -1
    text = json.dumps(d, allow_nan=False)
    assert "-1.0," not in text and "-1," not in text


def test_the_table_says_what_a_dash_means(run_cli, monkeypatch):
    """A value the engagement did not reach (here the second bump, replaced by None as
    to_dict gives NaN) shows as '-' with one line saying what that means."""
    from dctvib.timedomain.engagement import result as result_module

    original = result_module.EngagementResult.to_dict

    def without_bump(self):
        d = original(self)
        d["second_bump_force_n"] = None
        return d

    monkeypatch.setattr(result_module.EngagementResult, "to_dict", without_bump)
    r = run_cli("engage", "--harmonics", "off")
    assert r.code == 0, r.err
    line = next(x for x in r.out.splitlines() if x.split()[:1] == ["second_bump_force_n"])
    assert line.split()[1] == "-"
    assert "-: not reached, or not defined for this engagement (NaN in --format csv, null " \
           "in --format json)" in r.out
    monkeypatch.undo()
    r = run_cli("engage", "--harmonics", "off")
    assert "-: not reached" not in r.out  # every value there: no legend
