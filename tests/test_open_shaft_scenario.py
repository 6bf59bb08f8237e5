"""Issue 23.1: the open-shaft scenario as a named option (``open_shaft="dragged"`` the
default, ``"coasting"``; ``--open-shaft`` on engage and engage-map).

Coasting, the open input shaft still turns at the speed of the gear it last carried
(gear 3 when gear 4 drives and 5 is pre-selected). Published synchronization times are
0.1-0.3 s (S8 of /work/shared/research/synchronizer.md); the point stated in the docs
that reaches them: the paper's point (single, inline four, 100 rad/s, 100 N m), coasting,
the open-shaft inertia at the top of its range (0.020 kg m^2), the force at the bottom
of its range (120 N)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dctvib.errors import InputError
from dctvib.timedomain.engagement import OpenShaft, engagement, prepare

POINT = ("single", 4, "inline4", 100.0, 100.0)
PUBLISHED_SYNC_TIME_S = (0.1, 0.3)  # S8


def _run(open_shaft="coasting", sync=None, **kw):
    return engagement(*POINT, compare=False, sample_interval=None, open_shaft=open_shaft,
                      sync_overrides=sync, **kw).summary


def test_the_coasting_shaft_keeps_the_gear_it_last_carried_synchronized():
    """Independent of the formula: at the coasting speed, gear 3 (the one it carried)
    would be engaged without slip, and gear 5 starts at the slip of gear 3 against 5."""
    s = prepare(*POINT, open_shaft="coasting")
    w_in = s.info["open_shaft_speed_rad_s"]
    assert s.info["open_shaft"] == "coasting"
    at3 = prepare(*POINT, target_gear=3, open_shaft_speed=w_in, harmonics=False)
    hub = at3.info["hub_mean_speed_rad_s"]
    assert at3.info["target_initial_speed_rad_s"] == pytest.approx(hub, rel=1e-12)
    assert w_in == pytest.approx(144.0, rel=1e-3)  # docs: 1.44 x 100 rad/s
    dragged = prepare(*POINT)
    assert dragged.info["open_shaft"] == "dragged"
    assert dragged.info["open_shaft_speed_rad_s"] == 100.0
    # the target's speed scales with the open shaft's: slip = hub - r_5 w_in
    assert at3.info["open_shaft"] == "given"  # an open_shaft_speed, not a scenario
    r5 = dragged.info["target_initial_speed_rad_s"] / 100.0
    assert s.info["target_initial_speed_rad_s"] == pytest.approx(r5 * w_in, rel=1e-12)


def test_coasting_sync_time_and_work_are_the_closed_form_with_the_hub_fixed():
    """Hub fixed, no harmonics, no drag: t_s = J_t dw0 / T_c and W = J_t dw0^2 / 2."""
    s = _run(hub="fixed", harmonics=False, drag=False)
    jt, dw0, tc = s["target_inertia_kg_m2"], s["slip_at_sync_start_rad_s"], \
        s["cone_torque_nm"]
    assert dw0 == pytest.approx(69.4, abs=0.1)  # docs: 69 rad/s of slip at gear 4 -> 5
    assert s["sync_time_s"] == pytest.approx(jt * abs(dw0) / tc, rel=1e-6)
    assert s["sync_friction_work_j"] == pytest.approx(0.5 * jt * dw0**2, rel=1e-6)
    assert s["sync_time_s"] == pytest.approx(0.061, abs=0.001)  # docs: 61 ms
    assert s["sync_friction_work_j"] == pytest.approx(20.0, abs=0.5)  # docs: 20 J


def test_the_stated_point_synchronizes_in_the_published_range():
    """Coasting, target_open_input_inertia 0.020 kg m^2, 120 N, the inline four's
    harmonics, eight start angles over the engine cycle: 0.1-0.3 s (S8), 30-40 J, no
    premature unblocking, no clash, the ring never released."""
    cycle = prepare(*POINT).info["cycle_angle_rad"]
    sync = {"target_open_input_inertia": 0.020, "actuator_force": 120.0}
    times = []
    for angle in np.arange(8) * cycle / 8:
        s = _run(sync=sync, crank_angle=float(angle))
        times.append(s["sync_time_s"])
        assert 30.0 < s["sync_friction_work_j"] < 40.0
        assert not s["premature_unblock"] and not s["clash"] and s["ring_releases"] == 0
    lo, hi = PUBLISHED_SYNC_TIME_S
    assert lo < min(times) and max(times) < hi, times
    # the dragged default at the same point is an order of magnitude faster (docs)
    assert _run("dragged", sync=sync)["sync_time_s"] < 0.05


def test_the_default_is_the_dragged_shaft_bit_for_bit():
    a = engagement(*POINT, compare=False, sample_interval=None).summary
    b = _run("dragged")
    c = engagement(*POINT, compare=False, sample_interval=None,
                   open_shaft_speed=100.0).summary
    for k in ("sync_time_s", "sync_friction_work_j", "complete_time_s", "clash_index"):
        assert a[k] == b[k] == c[k], k


def test_open_shaft_refusals():
    with pytest.raises(InputError) as e:
        prepare(*POINT, open_shaft="coast")
    assert e.value.field == "open_shaft" and "dragged, coasting" in str(e.value)
    with pytest.raises(InputError) as e:
        prepare(*POINT, open_shaft=OpenShaft.COASTING, open_shaft_speed=120.0)
    assert e.value.field == "open_shaft_speed"
    with pytest.raises(InputError) as e:  # 6 -> 5: the shaft of 5 last carried 7
        prepare("single", 6, "inline4", 100.0, 100.0, open_shaft="coasting")
    assert e.value.field == "open_shaft" and e.value.value == "coasting"


def test_cli_open_shaft_on_engage_and_engage_map(run_cli):
    import json

    r = run_cli("engage", "--open-shaft", "coasting", "--harmonics", "off", "--format",
                "json")
    assert r.code == 0, r.err
    d = json.loads(r.out)
    assert d["open_shaft"] == "coasting" and math.isclose(d["sync_time_s"], 0.059,
                                                          abs_tol=0.002)
    r = run_cli("engage", "--open-shaft", "coasting", "--open-shaft-speed", "100")
    assert r.code == 2 and r.err_lines == [
        "dctvib: error: open_shaft_speed = 100.0: give either open_shaft='coasting' or an "
        "open_shaft_speed"]
    r = run_cli("engage", "--open-shaft", "neutral")
    assert r.code == 2 and r.err_lines[0].startswith("dctvib: error: --open-shaft = "
                                                     "'neutral': ")
    r = run_cli("engage-map", "--vary", "open_shaft=dragged,coasting", "--samples", "2",
                "--format", "json", "--quiet")
    assert r.code == 0, r.err
    cells = json.loads(r.out)["cells"]
    assert [c["open_shaft"] for c in cells] == ["dragged", "coasting"]
    assert cells[1]["sync_time_mean_s"] > 2.5 * cells[0]["sync_time_mean_s"]
    r = run_cli("engage-map", "--vary", "speed=100", "--open-shaft", "coasting",
                "--samples", "2", "--format", "json", "--quiet")
    assert r.code == 0, r.err
    one = json.loads(r.out)["cells"][0]
    assert one["sync_time_mean_s"] == pytest.approx(cells[1]["sync_time_mean_s"],
                                                    rel=1e-12)


def test_open_shaft_option_and_a_varied_open_shaft_together_are_refused(run_cli):
    r = run_cli("engage-map", "--vary", "open_shaft=dragged,coasting", "--samples", "2",
                "--open-shaft", "coasting")
    assert r.code == 2
    assert r.err.strip() == ("dctvib: error: --open-shaft = 'coasting': give either "
                             "--open-shaft or --vary open_shaft=...")
