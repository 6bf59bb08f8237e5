"""Exact propagation of the linear engagement phases (analysis.engagement.exact and
.propagate): the operator against the kernel's right-hand side, the exponentials against
SciPy, agreement with the integrator, a closed form, and the fallback."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from dctvib.synchronizer import ramp
from dctvib.timedomain.engagement import monte_carlo, prepare
from dctvib.timedomain.engagement.dynamics import _deriv, _operator
from dctvib.timedomain.engagement.exact import _configs, augmented_operator, exact_tables
from dctvib.timedomain.engagement.integrate import method_used, run_batch
from dctvib.timedomain.engagement.kernel import N_DIAG, P, S
from dctvib.timedomain.engagement.propagate import TAYLOR_LEVEL

# on the default walker2014-dct-synchronizer (double cone): sync 0.05-0.4 s, every sample
# complete (a force near the set's 120 N floor with a heavy target chatters to the event
# limit)
LONG = {"actuator_force": 300.0, "target_open_input_inertia": 0.4, "criteria_time_limit": 2.0}


def _long(**kw):
    kw.setdefault("vehicle", "grounded")
    return prepare("single", 4, "inline4", 100.0, 100.0, sync_overrides=LONG, **kw)


@pytest.mark.parametrize("drag_reference,vehicle", [("housing", "grounded"),
                                                    ("slip", "grounded"),
                                                    ("housing", "free")])
def test_operator_is_the_kernels_right_hand_side(drag_reference, vehicle):
    """F Z against _deriv at random states, every covered configuration: accelerations
    and cone power to 1e-12 of their scale (round-off of two sums of the same terms).
    Free vehicle: the road load linearised about w0 plus its remainder r (the state the
    walk holds over a step) is the quadratic law of Eq. 13 exactly."""
    setup = _long(drag_reference=drag_reference, vehicle=vehicle)
    if vehicle == "free":
        assert setup.pr[P["rd"]] > 0 and setup.pr[P["wroad"]] > 0
    n, N = setup.n, setup.n + 3
    H = setup.orders.size
    rng = np.random.default_rng(1)
    F_act = float(setup.actuator.force_n[-1])
    for key, _ in _configs():
        Fm = augmented_operator(setup, key)
        md = np.array([*key, 0], dtype=np.int64)
        A, Bm, R = np.zeros((3, N)), np.zeros((3, N)), np.zeros((3, N))
        MB, Si = np.zeros((N, 3)), np.zeros((3, 3))
        _operator(md, setup.pr, setup.Minv, A, Bm, MB, R, Si, n, setup.i4)
        for _ in range(3):
            t = 0.05 + rng.uniform(0, 0.1)
            y = setup.y0.copy()
            y[:2 * N] += rng.normal(0, 0.1, 2 * N)
            out = np.empty_like(y)
            _deriv(t, y, out, np.zeros(3), np.zeros(N_DIAG), md, setup.pr, setup.Minv,
                   setup.K, setup.C, setup.ge, setup.gv, setup.orders, setup.amps,
                   setup.phases, np.array([0.0]), np.array([F_act]), MB, R, np.zeros(N), n,
                   setup.i4, setup.lw, setup.dl)
            Z = np.zeros(Fm.shape[0])
            Z[:2 * N] = y[:2 * N]
            a = setup.orders * setup.pr[22] * t + setup.phases
            Z[2 * N:2 * N + 2 * H:2] = np.cos(a)
            Z[2 * N + 1:2 * N + 2 * H:2] = np.sin(a)
            w = y[N + n] + setup.pr[30] if drag_reference == "housing" else \
                y[N + n] - y[N + setup.i4]
            wv = setup.gv @ y[N:N + n]
            w0, rd = setup.pr[P["wroad"]], setup.pr[P["rd"]]
            Z[-4], Z[-3] = 1.0, np.sign(w)
            Z[-2] = rd * wv * abs(wv) - rd * (w0 * abs(w0) + 2 * abs(w0) * (wv - w0))
            dZ = Fm @ Z
            scale = np.abs(out[N:2 * N]).max()
            np.testing.assert_allclose(dZ[N:2 * N], out[N:2 * N], rtol=0, atol=1e-12 * scale)
            np.testing.assert_allclose(dZ[-1], out[2 * N + 3], rtol=1e-12, atol=1e-12)


def test_exponentials_equal_scipy_expm():
    """Balanced Taylor + squaring against scipy.linalg.expm to 1e-13 of the largest
    entry, coarsest and finest levels."""
    setup = _long()
    x = exact_tables(setup)
    for c, (key, _) in enumerate(_configs()):
        Fm = augmented_operator(setup, key)
        for k in (0, 3, 20):
            ref = expm(Fm * x.h * 2.0 ** -k)
            assert np.abs(x.E[c, k] - ref).max() <= 1e-13 * np.abs(ref).max()


@pytest.mark.parametrize("vehicle", ["free", "grounded"])
def test_taylor_series_at_the_refinement_level(vehicle):
    """Where the event refinement switches to the degree-5 Taylor series of the state
    (h 2^-TAYLOR_LEVEL), the series equals the exponential there to round-off, 1e-15 of
    the state's scale, every configuration (its truncation is about 1e-18)."""
    setup = _long(vehicle=vehicle)
    x = exact_tables(setup)
    s = x.h * 2.0 ** -TAYLOR_LEVEL
    Z = np.abs(np.concatenate([setup.y0[:2 * (setup.n + 3)],
                               np.ones(x.F.shape[1] - 2 * (setup.n + 3))])) + 1e-3
    for c in range(x.F.shape[0]):
        term = np.diag(Z)
        acc = term.copy()
        for j in range(1, 6):
            term = x.F[c] @ term * s / j
            acc += term
        ref = x.E[c, TAYLOR_LEVEL] @ np.diag(Z)
        assert np.abs(acc - ref).max() <= 1e-15 * np.abs(ref).max()


def _agree(setups, rtol=1e-12):
    """Exact path (the integrator in its other phases at ``rtol``) against the integrator
    at rtol 1e-12: sync time and sync friction work to 1e-9 relative. (What follows
    synchronization, the ring's and the dogs' chatter, is sensitive to the round-off of
    the state: event counts, and whether the end stop is reached in the time limit,
    differ between integrator tolerances too, and are not compared.)"""
    ex = run_batch(setups, rtol=rtol, method="exact")
    ref = run_batch(setups, rtol=1e-12, method="integrator")
    assert np.all(ex[:, S["t_sync"]] > 0) and np.all(ref[:, S["t_sync"]] > 0)
    assert np.all(ex[:, S["exact_steps"]] > 0)
    ts = lambda sm: sm[:, S["t_sync"]] - sm[:, S["t_contact"]]  # noqa: E731
    ws = lambda sm: sm[:, S["w_sync"]] - sm[:, S["w_contact"]]  # noqa: E731
    np.testing.assert_allclose(ts(ex), ts(ref), rtol=1e-9, atol=0)
    np.testing.assert_allclose(ws(ex), ws(ref), rtol=1e-9, atol=0)
    return ex, ref


@pytest.mark.parametrize("case", [
    dict(),
    dict(model="dual"),
    dict(gear=2),
    dict(engine="inline6"),
    dict(engine="v8"),
    dict(harmonics=False),
    dict(drag=False),
    dict(drag_reference="slip"),
    dict(actuator=ramp(100.0, 0.02)),
])
def test_exact_agrees_with_the_integrator(case):
    """Long engagements (sync 0.04-2 s), 3 random crank angles and dog offsets each."""
    kw = dict(case)
    model, gear, engine = kw.pop("model", "single"), kw.pop("gear", 4), \
        kw.pop("engine", "inline4")
    setup = prepare(model, gear, engine, 100.0, 100.0, sync_overrides=LONG,
                    vehicle="grounded", **kw)
    rng = np.random.default_rng(3)
    setups = [setup.at(a, b) for a, b in zip(rng.uniform(0, setup.cycle_angle, 3),
                                             rng.uniform(-0.05, 0.05, 3), strict=True)]
    ex, _ = _agree(setups)
    ts = ex[:, S["t_sync"]] - ex[:, S["t_contact"]]
    assert np.all((ts > 0.04) & (ts < 2.0))


@pytest.mark.parametrize("model,overrides", [("single", {}), ("dual", {}),
                                             ("single", LONG)])
def test_free_vehicle_agrees(model, overrides):
    """Free vehicle: the road drag r_d w|w| linearised about the mean vehicle speed, its
    remainder held over each exact step, against the integrator on the quadratic law
    (1e-9 relative), with every phase of the default stepped exactly (no integrator
    step at the CLI's default, 150 N from t = 0)."""
    setup = prepare(model, 4, "inline4", 100.0, 100.0, vehicle="free",
                    sync_overrides=overrides)
    assert setup.pr[P["rd"]] > 0 and np.any(setup.gv != 0)
    rng = np.random.default_rng(5)
    setups = [setup.at(a, b) for a, b in zip(rng.uniform(0, setup.cycle_angle, 3),
                                             rng.uniform(-0.05, 0.05, 3), strict=True)]
    ex, _ = _agree(setups)
    if not overrides:
        assert np.all(ex[:, S["steps"]] == 0)  # the integrator took no step


def test_todays_default_agrees():
    setup = prepare("single", 4, "inline4", 100.0, 100.0, vehicle="grounded")
    setups = [setup.at(a, 0.02) for a in (0.0, 1.0, 2.5)]
    _agree(setups)
    # at the default tolerance the integrator's phases before contact leave the exact
    # path 1.6e-9 from the rtol-1e-12 reference at most over 40 samples (the integrator
    # alone: 5e-8); 5e-9 here
    ex = run_batch(setups, method="exact")
    ref = run_batch(setups, rtol=1e-12, method="integrator")
    np.testing.assert_allclose(ex[:, S["t_sync"]] - ex[:, S["t_contact"]],
                               ref[:, S["t_sync"]] - ref[:, S["t_contact"]], rtol=5e-9)


def test_closed_form_hub_fixed():
    """Hub fixed, no harmonics, no drag: the target decelerates at T_c / J_t, so
    t_s = J_t dw / T_c and W = J_t dw^2 / 2 (1e-11 relative)."""
    setup = prepare("single", 4, "inline4", 100.0, 100.0, sync_overrides=LONG, hub="fixed",
                    harmonics=False, drag=False)
    sm = run_batch([setup], method="exact")[0]
    assert sm[S["exact_steps"]] > 0
    Jt = setup.info["target_inertia_kg_m2"]
    dw = abs(sm[S["slip_contact"]])
    Tc = setup.pr[3] * LONG["actuator_force"]
    assert sm[S["t_sync"]] - sm[S["t_contact"]] == pytest.approx(Jt * dw / Tc, rel=1e-11)
    assert sm[S["w_sync"]] - sm[S["w_contact"]] == pytest.approx(0.5 * Jt * dw**2,
                                                                 rel=1e-11)


def test_fallback_is_said():
    """Where a nonlinear term is present the integrator runs and the result says so."""
    assert method_used(_long()) == ("exact", None)
    assert method_used(_long(), "integrator") == ("integrator", None)
    assert method_used(_long(vehicle="free")) == ("exact", None)
    quad = prepare("single", 4, "inline4", 100.0, 100.0,
                   sync_overrides={"drag_quadratic": 1e-6})
    used, why = method_used(quad)
    assert used == "integrator" and "quadratic drag on the target" in why
    mc = monte_carlo(quad, 2, seed=0, compare=False)
    assert mc.info["method"] == "integrator" and mc.info["method_note"] == why
    assert np.all(mc.samples["sync_time_s"] > 0)
    grounded = prepare("single", 4, "inline4", 100.0, 100.0, vehicle="grounded")
    mc = monte_carlo(grounded, 3, seed=0, compare=False)
    assert mc.info["method"] == "exact" and mc.info["method_note"] is None
    ref = monte_carlo(grounded, 3, seed=0, compare=False, method="integrator")
    np.testing.assert_allclose(mc.samples["sync_time_s"], ref.samples["sync_time_s"],
                               rtol=1e-8)
