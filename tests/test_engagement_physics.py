"""Engagement physics: energy balance, convergence of switching times, coupling to the
powertrain, dog indexing, reproducible and batched Monte Carlo."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.timedomain.engagement import engagement, monte_carlo, prepare
from dctvib.timedomain.engagement.integrate import no_exact, run_batch, run_one


@pytest.mark.parametrize("model,vehicle", [("single", "free"), ("dual", "free"),
                                           ("single", "grounded")])
def test_energy_balance(model, vehicle):
    """Engine + road + actuator work = change of kinetic and elastic energy + damper,
    cone, drag and detent dissipation + impact losses, to 1e-6 of the engine work."""
    r = engagement(model, 3, "inline4", 100.0, 100.0, vehicle=vehicle, compare=False,
                   sample_interval=None)
    s = r.summary
    scale = abs(s["engine_work_j"]) + abs(s["actuator_work_j"])
    assert s["friction_work_j"] > 0 and s["drag_work_j"] > 0 and s["impact_loss_j"] >= 0
    assert abs(s["energy_residual_j"]) <= 1e-6 * scale


def test_switching_times_converge():
    times = []
    for rtol in (1e-6, 1e-8, 1e-10, 1e-12):
        s = engagement("single", 4, "inline4", 100.0, 100.0, rtol=rtol, compare=False,
                       sample_interval=None).summary
        times.append([s["sync_time_s"], s["ring_pass_time_s"], s["complete_time_s"]])
    t = np.array(times)
    d = np.abs(np.diff(t, axis=0)).max(axis=1)
    assert d[-1] <= 1e-9 and d[-1] <= d[0]


def test_slip_carries_the_hub_oscillation_at_the_engine_orders():
    """During speed synchronization the target decelerates smoothly, so the slip's
    oscillation is the hub's: a fit of the slip to a line plus orders 2 and 4 (inline 4)
    gives the hub amplitude of the linear steady state (independent path: the setup's
    per-order solution) within 10 %."""
    # the typical set's single 30 mm cone at 60 N: T_c = 1.6 N m, over 35 ms of sync
    setup = prepare("single", 4, "inline4", 100.0, 100.0,
                    synchronizer="typical-dct-synchronizer",
                    sync_overrides={"actuator_force": 60.0})
    r = engagement(setup=setup, compare=False, sample_interval=2e-4)
    t, slip = r.time_s, r.series["slip_rad_s"]
    t0, t1 = r.phases[1]["start_s"], r.phases[1]["end_s"]
    m = (t > t0 + 1e-3) & (t < t1 - 1e-3)
    assert t1 - t0 > 0.035  # > 1.1 periods of order 2 (31.4 ms)
    W = 100.0
    cols = [np.ones(m.sum()), t[m]]
    for o in (2.0, 4.0):
        cols += [np.sin(o * W * t[m]), np.cos(o * W * t[m])]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), slip[m], rcond=None)
    amp2 = np.hypot(coef[2], coef[3])
    hub2 = abs(2 * W * setup.X[setup.i4, 0])
    assert amp2 == pytest.approx(hub2, rel=0.1)
    assert hub2 > 1.0  # a real oscillation, rad/s
    # with the harmonics off the same fit finds none
    r0 = engagement(setup=setup, compare=True, sample_interval=2e-4).baseline
    m0 = (r0.time_s > t0 + 1e-3) & (r0.time_s < r0.phases[1]["end_s"] - 1e-3)
    c0, *_ = np.linalg.lstsq(np.column_stack(
        [np.ones(m0.sum()), r0.time_s[m0], np.sin(2 * W * r0.time_s[m0]),
         np.cos(2 * W * r0.time_s[m0])]), r0.series["slip_rad_s"][m0], rcond=None)
    assert np.hypot(c0[2], c0[3]) < 0.05 * hub2


def test_small_target_inertia_leaves_the_powertrain_undisturbed():
    """As the engaged inertias tend to zero, the hub speed tends to the powertrain's own
    steady state without any engagement."""
    devs = []
    for scale in (1.0, 1e-2, 1e-4):
        setup = prepare("single", 4, "inline4", 100.0, 100.0, drag=False, sync_overrides={
            "target_gear_inertia": 0.002 * scale, "target_open_input_inertia": 0.010 * scale,
            "ring_inertia": 1.2e-4 * scale, "actuator_force": 400.0 * scale,
            "sleeve_detent_peak_force": 50.0 * scale, "sleeve_detent_slide_force": 2.0 * scale,
            "sleeve_mass": 0.25 * scale})
        r = engagement(setup=setup, compare=False, sample_interval=1e-4)
        w = 2 * 100.0 * np.array([1.0, 2.0])  # orders 2 and 4 of the inline 4
        free = setup.v_mean[setup.i4] + np.imag(
            (setup.X[setup.i4] * 1j * w) @ np.exp(1j * np.outer(w, r.time_s)))
        devs.append(np.max(np.abs(r.series["synchronizer_speed_rad_s"] - free)))
    assert devs[1] < 0.05 * devs[0] and devs[2] < 0.05 * devs[1]


def test_aligned_dog_offset_gives_no_second_bump():
    s_al = engagement("single", 4, "inline4", 100.0, 100.0, dog_offset=0.0, compare=False,
                      sample_interval=None).summary
    s_off = engagement("single", 4, "inline4", 100.0, 100.0, dog_offset=0.08,
                       compare=False, sample_interval=None).summary
    assert s_al["dog_aligned"] and s_al["second_bump_force_n"] == 0.0
    assert not s_off["dog_aligned"] and s_off["second_bump_force_n"] > 0.0
    # the indexing lasts as long as the sleeve needs to turn the gear into the gap
    assert s_off["engaged_time_s"] > s_off["dog_contact_time_s"]
    assert s_al["engaged_time_s"] == s_al["dog_contact_time_s"]


def test_monte_carlo_reproducible_and_batched_equals_single_runs():
    setup = prepare("dual", 4, "inline4", 100.0, 100.0)
    a = monte_carlo(setup, 40, seed=7, compare=False)
    b = monte_carlo(setup, 40, seed=7, compare=False)
    c = monte_carlo(setup, 40, seed=8, compare=False)
    assert a.samples.equals(b.samples)
    assert not np.array_equal(a.samples["crank_angle_rad"], c.samples["crank_angle_rad"])
    # the compiled parallel batch against one call per engagement
    setups = [setup.at(th, ps) for th, ps in zip(a.samples["crank_angle_rad"][:6],
                                                  a.samples["dog_offset_rad"][:6],
                                                  strict=True)]
    for method in ("integrator", "exact"):
        SM = run_batch(setups, method=method)
        for k, s in enumerate(setups):
            sm = run_one(s, None, method=method)[1]
            np.testing.assert_array_equal(SM[k], sm)  # same arithmetic, bit for bit


def test_crank_angle_matters_only_with_harmonics():
    s = [engagement("single", 4, "inline4", 100.0, 100.0, crank_angle=a, compare=False,
                    sample_interval=None).summary["sync_time_s"] for a in (0.0, 1.0)]
    s0 = [engagement("single", 4, "inline4", 100.0, 100.0, crank_angle=a, harmonics=False,
                     compare=False, sample_interval=None).summary["sync_time_s"]
          for a in (0.0, 1.0)]
    assert abs(s[0] - s[1]) > 1e-4
    assert s0[0] == pytest.approx(s0[1], rel=1e-12)


@pytest.mark.parametrize("damper", ["alt1", "alt3", "alt4"])
def test_nonlinear_dampers_energy_and_periodic_start(damper):
    """With the paper's nonlinear dampers (Eqs. 20-21) the energy balance still closes
    (the law's work counted), and the fitted start state is the powertrain's periodic
    orbit: integrated one excitation period with the actuator off it comes back."""
    from dctvib.timedomain.engagement.integrate import tolerances
    from dctvib.timedomain.engagement.kernel import N_DIAG, N_SUM, P, run

    setup = prepare("single", 4, "inline4", 100.0, 100.0, damper=damper)
    s = engagement(setup=setup, compare=False, sample_interval=None).summary
    assert s["damper_law_work_j"] != 0.0
    assert abs(s["energy_residual_j"]) <= 1e-6 * abs(s["engine_work_j"])
    period = 2 * np.pi / (2.0 * 100.0)  # inline 4: order 2 at 100 rad/s
    y = setup.y0.copy()
    pr = setup.pr.copy()
    pr[P["tlim"]] = period
    rtol, atol = tolerances(setup)
    run(y, pr, setup.Minv, setup.J, setup.K, setup.C, setup.ge, setup.gv, setup.orders,
        setup.amps, setup.phases, np.zeros(1), np.zeros(1), setup.i4, rtol, atol,
        np.zeros(0), np.zeros((0, y.size)), np.zeros((0, N_DIAG)),
        np.zeros(2, dtype=np.int64), np.zeros(2), np.zeros(N_SUM), 10**6, 10, setup.lw,
        setup.dl, *no_exact())
    n = setup.n
    N = n + 3
    speeds0, speeds1 = setup.y0[N:N + n], y[N:N + n]
    # the hub speed swings by ~20 rad/s over the cycle; it returns to 5e-3 rad/s (what is
    # left of the slow 2 Hz vehicle mode after the 4 s warm-up, ~1e-3 rad/s measured)
    assert np.max(np.abs(speeds1 - speeds0)) < 5e-3
    lin = prepare("single", 4, "inline4", 100.0, 100.0)
    assert abs(setup.X[setup.i4, 0]) != pytest.approx(abs(lin.X[lin.i4, 0]), rel=0.05)


def test_engagement_map_on_dask_equals_in_process():
    """The map's cells evaluated on a dask.distributed cluster equal the in-process ones
    (same seeds: common random numbers in every cell)."""
    distributed = pytest.importorskip("dask.distributed")
    from dctvib.timedomain.engagement import engagement_map

    grid = {"actuator_force": [200.0, 600.0], "damper": ["linear", "alt1"]}
    local = engagement_map(grid, samples=12, seed=3)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        remote = engagement_map(grid, samples=12, seed=3, scheduler=cluster.scheduler_address)
    a, b = local.to_dataframe(), remote.to_dataframe()
    assert len(a) == 4
    # the same cells in a dask worker thread: equal up to the last bits that older numpy
    # SIMD loops change with memory alignment, which an event-located integration turns
    # into at most 5.2e-11 relative in a cell's statistics (one ulp on an input, measured
    # 2026-12-17); counts and probabilities are the same
    import pandas as pd

    pd.testing.assert_frame_equal(a, b, check_exact=False, rtol=1e-8, atol=1e-12)
    for c in ["actuator_force", "damper", *(c for c in a.columns if c.endswith("_probability"))]:
        assert a[c].equals(b[c]), c
    by = a.set_index(["actuator_force", "damper"])
    assert by.loc[(600.0, "linear"), "sync_time_mean_s"] < by.loc[(200.0, "linear"),
                                                                  "sync_time_mean_s"]


def test_premature_unblocking_when_the_ring_cannot_block():
    """Lock ratio below 1 (a single 30 mm cone at friction 0.07: T_c / T_i = 0.92): the
    index torque turns the ring while the cone still slips, the sleeve passes with slip;
    with the shipped double cone (lock ratio 3.1) and no harmonics, never."""
    weak = engagement("single", 4, "inline4", 100.0, 100.0, harmonics=False, compare=False,
                      sample_interval=None,
                      sync_overrides={"cone_mu_dynamic": 0.07, "cone_mu_static": 0.08,
                                      "cone_faces": 1, "cone_radius": 0.030})
    s = weak.summary
    assert s["lock_ratio"] < 1 and s["premature_unblock"] and s["ring_passed_with_slip"]
    assert s["premature_unblock_time_s"] == pytest.approx(s["contact_time_s"], abs=1e-3)
    assert abs(s["slip_at_ring_pass_rad_s"]) > 1.0
    ok = engagement("single", 4, "inline4", 100.0, 100.0, harmonics=False, compare=False,
                    sample_interval=None).summary
    assert ok["lock_ratio"] > 1 and not ok["premature_unblock"]
