"""The default synchronizer set (walker2014-dct-synchronizer): its file, and what the
docs (how-to/engagement.md, "The default synchronizer and its scenario") say about its
engagements at the report's points."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.synchronizer import (
    DEFAULT_SYNCHRONIZER,
    load_synchronizer,
    lock_ratio,
    shipped_synchronizers,
)
from dctvib.timedomain.engagement import monte_carlo, prepare
from dctvib.timedomain.engagement.study import ENGINES, MODELS, SWEEP_GEARS


def test_default_is_the_walker2014_set_and_the_typical_set_is_still_shipped():
    assert DEFAULT_SYNCHRONIZER == "walker2014-dct-synchronizer"
    assert {"walker2014-dct-synchronizer", "typical-dct-synchronizer"} <= set(
        shipped_synchronizers())
    typical = load_synchronizer("typical-dct-synchronizer")
    assert typical.values["actuator_force"] == 400.0  # its values unchanged
    # the detent values are derived from S2's spring, not published
    assert typical.provenance["sleeve_detent_peak_force"][0] == "assumed"
    assert typical.provenance["sleeve_detent_slide_force"][0] == "assumed"


def test_every_assumed_value_of_the_default_has_a_range_holding_it():
    s = load_synchronizer()
    # the criteria are acceptance limits, not uncertain properties: never sampled
    assumed = [k for k, (p, _) in s.provenance.items()
               if p == "assumed" and not k.startswith("criteria_")]
    assert len(assumed) == 15
    missing = [k for k in assumed if k not in s.ranges]
    assert missing == []
    assert not any(k.startswith("criteria_") for k in s.ranges)
    for k, (lo, hi) in s.ranges.items():
        assert lo <= s.values[k] <= hi, k
    # every note says where the value comes from
    assert all(note for _, note in s.provenance.values())


def test_a_value_chosen_inside_a_published_bound_is_assumed():
    """S17 gives the carbon lining's static friction only as a bound (mu_s >= 0.10); the
    0.12 chosen above it is not a published number: assumed, with the bound as the range's
    low end."""
    s = load_synchronizer()
    prov, note = s.provenance["cone_mu_static"]
    assert prov == "assumed"
    assert "S17" in note
    assert s.ranges["cone_mu_static"][0] == 0.10


def test_every_draw_from_the_ranges_is_a_valid_set():
    """An ensemble samples the ranges independently: every draw (uniform, seeded) and
    every corner of the interacting ring values (chamfer angle, index radius, clearance,
    frictions) is a set that loads (travels in order, static friction >= dynamic) and
    still blocks (lock ratio > 1)."""
    import itertools

    base = load_synchronizer()
    rng = np.random.default_rng(0)
    keys = sorted(base.ranges)
    draws = [{k: rng.uniform(*base.ranges[k]) for k in keys} for _ in range(300)]
    ring = ("ring_index_chamfer_angle", "ring_index_radius", "ring_index_clearance",
            "ring_mu_index", "cone_mu_dynamic", "cone_mu_static", "cone_radius",
            "cone_half_angle")
    for corner in itertools.product(*(base.ranges[k] for k in ring)):
        draws.append(dict(zip(ring, corner, strict=True)))
    for d in draws:
        d = {k: (round(v) if k == "cone_faces" else v) for k, v in d.items()}
        s = base.with_overrides(d)
        v = s.values
        lr = lock_ratio(v["cone_mu_dynamic"], v["cone_radius"], v["cone_half_angle"],
                        v["ring_index_radius"], v["ring_index_chamfer_angle"],
                        v["ring_mu_index"], v["cone_faces"])
        assert lr > 1.0, d


def test_the_hub_vibration_that_sets_the_force_floor():
    """Docs: at gear 4, inline four, 100 rad/s the hub's speed swings by +-11.9 rad/s
    (2 443 rad/s^2 at most) around 17.6 rad/s of mean slip, and carrying the target with
    the hub takes J_t a_4 = 20 N m. Independent of the kernel: the setup's linear
    periodic response per order (Eq. 19) summed over a cycle."""
    s = prepare("single", 4, "inline4", 100.0, 100.0)
    w = s.x_orders * 100.0
    th = np.linspace(0.0, s.cycle_angle, 20001)
    e = np.exp(1j * np.outer(th, s.x_orders))
    v = np.imag(e @ (1j * w * s.X[s.i4]))
    a = np.imag(e @ (-(w**2) * s.X[s.i4]))
    assert np.abs(v).max() == pytest.approx(11.9, abs=0.05)
    assert np.abs(a).max() == pytest.approx(2443.0, rel=2e-3)
    jt = s.info["target_inertia_kg_m2"]
    assert jt * np.abs(a).max() == pytest.approx(20.1, abs=0.1)
    slip = s.info["target_initial_speed_rad_s"] - s.info["hub_mean_speed_rad_s"]
    assert slip == pytest.approx(100.0 / 0.85 - 100.0, rel=1e-9)  # 17.6 rad/s
    assert jt * slip == pytest.approx(0.145, abs=1e-3)  # J_t dw0, kg m^2 rad/s


@pytest.mark.slow
@pytest.mark.parametrize("force", [120.0, 150.0, 400.0])
def test_report_points_engage_at_the_force_range(force):
    """Every engagement of small Monte Carlos at the report's points (operating point:
    both models, three engines; sweep: gears 1-5, inline four) finishes, never unblocks
    prematurely, and synchronizes within the docs' windows: 4-25 ms at the operating
    point (0.1-0.3 s is not reached, see the docs), under 0.13 s at 1 -> 2, at the
    default force 150 N; both scaled by 150 N / F at the ends of its range."""
    ov = {"actuator_force": force}
    points = [(m, 4, e) for m in MODELS for e in ENGINES]
    points += [(m, g, "inline4") for m in MODELS for g in SWEEP_GEARS if g != 4]
    for model, gear, eng in points:
        # monte_carlo raises SolverError when any engagement does not finish
        mc = monte_carlo(prepare(model, gear, eng, 100.0, 100.0, sync_overrides=ov), 8, 0)
        scale = 150.0 / force  # the cone torque goes with the force
        for d in (mc.samples, mc.baseline_samples):
            assert not d.premature_unblock.any(), (model, gear, eng)
            ts = d.sync_time_s
            if gear == 4:
                lo, hi = 0.004 * min(scale, 1.0), 0.025 * max(scale, 1.0)
                assert lo < ts.min() and ts.max() < hi, (model, eng)
            assert ts.max() < 0.13 * scale
