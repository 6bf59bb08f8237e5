"""Synchronizer engagement: compiled event-driven DOP853 kernel vs SciPy, and a 10 000-sample
Monte Carlo.

Case (the defaults of ``prepare`` / ``dctvib engage``): the paper's single lay-shaft
powertrain in fourth gear engaging fifth, inline-4 harmonics on, 100 rad/s, T_E0 = 100 N m,
the default synchronizer set, crank angle 0, dog offset a quarter pitch.

1. One engagement, summary only.

   - fast: ``integrate.run_one(setup, None)`` (the numba kernel ``kernel.run``), best of
     ``FAST_REPEATS``. A warm-up call compiles the kernel or loads it from numba's cache;
     that time is reported separately and not counted.
   - baseline: the same model at the same tolerances (``integrate.tolerances``) with
     ``scipy.integrate.solve_ivp(method="DOP853")``: a Python loop over phases, one
     ``solve_ivp`` call per phase with the 4 event slots of the phase as terminal events
     (direction +1); the right-hand side, the event functions, the phase transitions and
     the constraint operator are the kernel's own numba helpers (``_deriv``, ``_events``,
     ``_transition``, ``_operator``), called from Python. Best of ``BASE_REPEATS`` after
     one warm-up run. SciPy's error norm is the RMS over all 26 states including the 8
     energy accumulators (atol 1 J), which the kernel leaves out of its norm, so the
     baseline is if anything slightly looser than the kernel.
   - check: sync time, completion time and sync friction work of the baseline against the
     kernel (relative differences printed; both must be within ``AGREE``).

2. The CLI's default Monte Carlo (``dctvib engage --samples 10000``: compare on, 20 000
   engagements, free vehicle): ``monte_carlo`` on its exact path, wall and CPU against
   the issue's 10 s goal on 2 cores; exact path vs integrator per engagement in CPU time
   on the first ``MC_SUBSET`` samples, and the agreement of both with the integrator at
   rtol 1e-12 on 20 of them; the command itself as a subprocess (wall, CPU).

3. The long case (``LONG`` overrides of the default set, grounded: synchronization
   about 0.05-0.1 s, complete about 0.5 s of simulated time): ``monte_carlo`` of 10 000
   on its default exact path
   (wall and CPU, against the issue's 10 s goal on 2 cores), and exact path vs integrator
   (``run_batch`` with ``method``) per engagement in CPU time on the first 500 of the same
   samples, both measured in this run, with the sync-time agreement (and of both against
   the integrator at rtol 1e-12 on 20 samples).
"""

from __future__ import annotations

import time

import numpy as np

REQUIRED_SINGLE = 20
MC_SAMPLES = 10_000
MC_SUBSET = 1000
FAST_REPEATS = 50
BASE_REPEATS = 5
AGREE = 1e-5
MAX_PHASE_SEGMENTS = 1000


def _setup():
    from dctvib.timedomain.engagement import prepare

    return prepare("single", 4, "inline4", 100.0, 100.0)


def _scipy_engagement(setup):
    """One engagement with ``solve_ivp`` (DOP853) between events; returns ``(sm, y, nfev)``."""
    from scipy.integrate import solve_ivp

    from dctvib.timedomain.engagement import integrate
    from dctvib.timedomain.engagement import kernel as kn

    rtol, atol = integrate.tolerances(setup)
    n, i4 = setup.n, int(setup.i4)
    N = n + 3
    NY = 2 * N + kn.N_ACC
    pr, Minv, J, K, C = setup.pr, setup.Minv, setup.J, setup.K, setup.C
    ge, gv, orders, amps, phases = setup.ge, setup.gv, setup.orders, setup.amps, setup.phases
    at, af = setup.actuator.time_s, setup.actuator.force_n
    lw, dl = setup.lw, setup.dl
    tlim = float(pr[kn.P["tlim"]])
    # work arrays exactly as kernel.run sets them up
    A = np.zeros((3, N))
    Bm = np.zeros((3, N))
    MB = np.zeros((N, 3))
    R = np.zeros((3, N))
    Sinv = np.zeros((3, 3))
    lam = np.zeros(3)
    diag = np.zeros(kn.N_DIAG)
    fs = np.zeros(N)
    md = np.zeros(6, dtype=np.int64)
    md[2] = md[3] = md[4] = 1
    g = np.zeros(4)
    fy = np.zeros(NY)
    sm = np.zeros(kn.N_SUM)
    sm[5] = 1e300
    for k in (0, 2, 7, 9, 11, 16, 27):
        sm[k] = -1.0
    y = setup.y0.copy()
    nfev = 0

    def fun(t, yy):
        nonlocal nfev
        nfev += 1
        out = np.empty(NY)
        kn._deriv(t, yy, out, lam, diag, md, pr, Minv, K, C, ge, gv, orders, amps, phases,
                  at, af, MB, R, fs, n, i4, lw, dl)
        return out

    def g_at(t, yy, out):
        """Event values at (t, y): lam and diag need the derivative at that state."""
        kn._deriv(t, yy, fy, lam, diag, md, pr, Minv, K, C, ge, gv, orders, amps, phases,
                  at, af, MB, R, fs, n, i4, lw, dl)
        kn._events(yy, lam, diag, md, pr, n, i4, out)
        return out

    cache = {"t": None, "y": None, "g": np.zeros(4)}
    offset = np.zeros(4)

    def g_cached(t, yy):
        # solve_ivp calls the 4 event functions at the same (t, y) one after the other
        if cache["t"] != t or not np.array_equal(cache["y"], yy):
            g_at(t, yy, cache["g"])
            cache["t"], cache["y"] = t, yy.copy()
        return cache["g"]

    def make_event(k):
        def ev(t, yy):
            return g_cached(t, yy)[k] - offset[k]

        ev.terminal = True
        ev.direction = 1.0
        return ev

    events = [make_event(k) for k in range(4)]

    def transition(k, t):
        kn._transition(k, t, y, md, pr, Minv, A, Bm, MB, R, Sinv, J, K, n, i4, lam, diag, sm,
                       fs, C, ge, gv, orders, amps, phases, at, af, fy, lw, dl)

    kn._operator(md, pr, Minv, A, Bm, MB, R, Sinv, n, i4)
    sm[17] += kn._project(y, md, A, MB, Sinv, J, K, pr, n)
    sm[18] = kn._energy(y, J, K, pr, n)
    t = 0.0
    for _seg in range(MAX_PHASE_SEGMENTS):
        # immediate transitions at the current state (entry conditions), as kernel.run
        g_at(t, y, g)
        for _rep in range(12):
            fired = next((k for k in range(4) if g[k] > 1e-9), -1)
            if fired < 0:
                break
            transition(fired, t)
            if md[0] == kn.COMPLETE:
                break
            g_at(t, y, g)
        if md[0] == kn.COMPLETE:
            break
        # the kernel treats |g| <= 1e-12 at a phase start as exactly 0
        offset[:] = np.where((g > 0.0) & (g <= 1e-12), g, 0.0)
        cache["t"] = None
        sol = solve_ivp(fun, (t, tlim), y, method="DOP853", rtol=rtol, atol=atol,
                        events=events)
        if sol.status != 1:
            raise RuntimeError(f"baseline: no event before t = {sol.t[-1]:.4g} s in phase "
                               f"{int(md[0])} ({sol.message})")
        k = next(k for k in range(4) if len(sol.t_events[k]))
        t = float(sol.t_events[k][0])
        y[:] = sol.y_events[k][0]
        g_at(t, y, g)  # lam, diag and fy at the event state, as the kernel does
        transition(k, t)
        sm[21] += 1
        if md[0] == kn.COMPLETE:
            break
    else:
        raise RuntimeError("baseline: too many phase segments")
    sm[19] = kn._energy(y, J, K, pr, n)
    sm[26] = t
    return sm, y, nfev


def _quantities(sm):
    from dctvib.timedomain.engagement.kernel import S

    return {"sync time": sm[S["t_sync"]] - sm[S["t_contact"]],
            "completion time": sm[S["t_done"]],
            "sync friction work": sm[S["w_sync"]] - sm[S["w_contact"]]}


def _best(f, repeats):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def _single(setup):
    from dctvib.timedomain.engagement import engagement, integrate
    from dctvib.timedomain.engagement.kernel import S

    t0 = time.perf_counter()
    integrate.run_one(setup, None)  # warm-up: compile or load the numba kernel
    compile_s = time.perf_counter() - t0
    fast_s, res = _best(lambda: integrate.run_one(setup, None), FAST_REPEATS)
    status, sm = res[0], res[1]
    if status != 0:
        raise RuntimeError(f"kernel status {status}")
    api_s, _ = _best(lambda: engagement(setup=setup, compare=False, sample_interval=None),
                     FAST_REPEATS)

    t0 = time.perf_counter()
    _scipy_engagement(setup)  # warm-up: numba dispatch for SciPy's array layouts
    base_warm_s = time.perf_counter() - t0
    base_s, (sm_b, _yb, nfev) = _best(lambda: _scipy_engagement(setup), BASE_REPEATS)

    qk, qb = _quantities(sm), _quantities(sm_b)
    rel = {k: abs(qb[k] / qk[k] - 1.0) for k in qk}
    ok = max(rel.values()) <= AGREE
    print("engagement, one (defaults): kernel vs SciPy solve_ivp DOP853 + events")
    print(f"  {'quantity':<20} {'kernel':>16} {'SciPy baseline':>16} {'rel. diff':>10}")
    units = {"sync time": "s", "completion time": "s", "sync friction work": "J"}
    for k in qk:
        print(f"  {k + ' (' + units[k] + ')':<20} {qk[k]:>16.10g} {qb[k]:>16.10g} "
              f"{rel[k]:>10.2e}")
    print(f"  kernel {fast_s * 1e3:.3f} ms (best of {FAST_REPEATS}; {int(sm[S['steps']])} "
          f"steps, {int(sm[S['n_events']])} events), engagement() {api_s * 1e3:.3f} ms, "
          f"SciPy {base_s * 1e3:.1f} ms (best of {BASE_REPEATS}; {nfev} RHS calls), "
          f"ratio {base_s / fast_s:.0f}x")
    extra = ("relative differences baseline vs kernel: "
             + ", ".join(f"{k} {v:.1e}" for k, v in rel.items())
             + f" (all <= {AGREE:g}: {'yes' if ok else 'NO'}); both best of repeats "
             f"(kernel {FAST_REPEATS}, SciPy {BASE_REPEATS}); "
             f"rtol {integrate.tolerances(setup)[0]:g}; "
             f"public engagement(compare=False, sample_interval=None) {api_s * 1e3:.3f} ms; "
             f"numba warm-up (compile or cache load) {compile_s:.2f} s, excluded; "
             f"SciPy warm-up {base_warm_s:.2f} s, excluded")
    row = {"name": "engagement, one (single lay-shaft, gear 4, inline 4, 100 rad/s, 100 N m):"
                   " numba event-driven DOP853 vs SciPy solve_ivp DOP853 + events",
           "fast_s": fast_s if ok else float("inf"), "baseline_s": base_s,
           "required_ratio": REQUIRED_SINGLE, "extra": extra}
    return row, base_s


def _monte_carlo(setup, base_single_s):
    """The CLI's default Monte Carlo, ``monte_carlo(setup, 10 000, seed=0)`` (compare on:
    20 000 engagements, free vehicle) on the exact path, wall and CPU, against the
    integrator per engagement on the first ``MC_SUBSET`` of the same samples (CPU time),
    with the sync-time and friction-work agreement there; then ``dctvib engage --samples
    10000`` as a user runs it (a subprocess, start-up included, wall and CPU)."""
    import numba

    from dctvib.timedomain.engagement import monte_carlo
    from dctvib.timedomain.engagement import run as er
    from dctvib.timedomain.engagement.kernel import S

    t0 = time.perf_counter()
    monte_carlo(setup, 8, seed=1)  # warm-up: compile or load the batch
    compile_s = time.perf_counter() - t0
    c0, t0 = time.process_time(), time.perf_counter()
    mc = monte_carlo(setup, MC_SAMPLES, seed=0)
    wall_s = time.perf_counter() - t0
    cpu_s = time.process_time() - c0
    n_runs = MC_SAMPLES * (1 + (mc.baseline is not None))
    theta, psi = er._samples(setup, MC_SUBSET, 0)
    sub = [setup.at(a, b) for a, b in zip(theta, psi, strict=True)]
    SM_x, SM_i, SM_r, exact_s, integ_s = _both_methods(sub)

    def rel(col0, col1, a, b):
        return np.abs((a[:, S[col1]] - a[:, S[col0]]) / (b[:, S[col1]] - b[:, S[col0]]) - 1)

    d_ts = rel("t_contact", "t_sync", SM_x[:20], SM_r).max()
    d_ws = rel("w_contact", "w_sync", SM_x[:20], SM_r).max()
    d_int = rel("t_contact", "t_sync", SM_i[:20], SM_r).max()
    per_x, per_i = exact_s / MC_SUBSET, integ_s / MC_SUBSET
    cli_wall, cli_cpu = _cli(["engage", "--quiet", "--samples", str(MC_SAMPLES)])
    print(f"engagement Monte Carlo, CLI default: {MC_SAMPLES} samples, seed 0, compare on "
          f"({n_runs} engagements), {numba.get_num_threads()} numba threads; method "
          f"{mc.info['method']}; machine shared (load {_load():.1f})")
    print(f"  monte_carlo(): wall {wall_s:.2f} s, CPU {cpu_s:.2f} s (goal {LONG_GOAL_S:g} s "
          f"wall on 2 cores; CPU / 2 = {cpu_s / 2:.2f} s); batch warm-up {compile_s:.2f} s "
          "excluded")
    print(f"  dctvib engage --samples {MC_SAMPLES} (subprocess, start-up included): wall "
          f"{cli_wall:.2f} s, CPU {cli_cpu:.2f} s")
    print(f"  subset of {MC_SUBSET}, CPU an engagement: exact {per_x * 1e3:.3f} ms, "
          f"integrator {per_i * 1e3:.3f} ms, ratio {per_i / per_x:.1f}x; exact steps "
          f"{SM_x[:, S['exact_steps']].mean():.0f}, integrator steps on the exact path "
          f"{SM_x[:, S['steps']].mean():.1f} an engagement")
    print(f"  vs integrator at rtol 1e-12 (20 samples): exact sync time {d_ts:.1e}, friction "
          f"work {d_ws:.1e}; integrator (default rtol) sync time {d_int:.1e}")
    extra = (f"monte_carlo() {wall_s:.2f} s wall, {cpu_s:.2f} s CPU for {n_runs} "
             f"engagements (goal {LONG_GOAL_S:g} s wall on 2 cores: CPU / 2 "
             f"{'met' if cpu_s / 2 <= LONG_GOAL_S else 'NOT met'}); CLI {cli_wall:.2f} s "
             f"wall, {cli_cpu:.2f} s CPU; CPU an engagement exact {per_x * 1e3:.3f} ms vs "
             f"integrator {per_i * 1e3:.3f} ms ({MC_SUBSET} samples); agreement vs rtol "
             f"1e-12: sync time {d_ts:.1e}, work {d_ws:.1e}; SciPy baseline extrapolated "
             f"to {n_runs} engagements (serial): {base_single_s * n_runs:,.0f} s")
    return {"name": f"engagement Monte Carlo, CLI default ({MC_SAMPLES} samples, compare "
                    "on, free vehicle): exact propagation vs integrator, per engagement",
            "fast_s": per_x * n_runs, "baseline_s": per_i * n_runs, "required_ratio": 1,
            "extra": extra}


def _both_methods(sub):
    """Summaries of ``sub`` by the exact path, by the integrator and (first 20) by the
    integrator at rtol 1e-12, and the CPU time of the first two, s (CPU time of this
    process: the machine is shared, wall time measures the others)."""
    from dctvib.timedomain.engagement import integrate

    t0 = time.process_time()
    SM_x = integrate.run_batch(sub, method="exact")
    exact_s = time.process_time() - t0
    t0 = time.process_time()
    SM_i = integrate.run_batch(sub, method="integrator")
    integ_s = time.process_time() - t0
    SM_r = integrate.run_batch(sub[:20], rtol=1e-12, method="integrator")
    return SM_x, SM_i, SM_r, exact_s, integ_s


def _load() -> float:
    import os

    return os.getloadavg()[0]


def _cli(args: list[str]) -> tuple[float, float]:
    """Wall and CPU (user + system, the child's) of ``dctvib ARGS``, s."""
    import resource
    import subprocess
    import sys
    from pathlib import Path

    exe = str(Path(sys.executable).with_name("dctvib"))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([exe, *args], check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


# on the default walker2014-dct-synchronizer (double cone): sync about 0.05-0.1 s,
# complete about 0.4 s (tests/test_engagement_exact.py's LONG); 3.6 % of 10 000 samples end at the
# event limit, a ring flipping between stop and chamfer (on main as well; docs)
LONG = {"actuator_force": 300.0, "target_open_input_inertia": 0.4, "criteria_time_limit": 2.0}
LONG_SUBSET = 500
LONG_GOAL_S = 10.0


def _long_setup():
    from dctvib.timedomain.engagement import prepare

    return prepare("single", 4, "inline4", 100.0, 100.0, sync_overrides=LONG,
                   vehicle="grounded")


def _long_mc():
    """10 000 long engagements (sync about 0.05-0.1 s, complete about 0.5 s; the CLI's
    grounded default with the ``LONG`` overrides):
    monte_carlo() on the exact path (wall and CPU, all numba threads) against the
    integrator on the first ``LONG_SUBSET`` of the same samples (the same batch kernel,
    exact path off), per engagement in CPU time, measured in this run; agreement of the
    two on that subset and of both with the integrator at rtol 1e-12 on 20 of them."""
    import numba

    from dctvib.timedomain.engagement import integrate, monte_carlo
    from dctvib.timedomain.engagement import run as er
    from dctvib.timedomain.engagement.kernel import S

    setup = _long_setup()
    monte_carlo(setup, 8, seed=1, compare=False)  # warm-up: compile or load
    # monte_carlo's own work (the batch of setup.at(...)), without its refusal of a run
    # that has unfinished samples: some here hit the event limit (see below)
    c0, t0 = time.process_time(), time.perf_counter()
    theta, psi = er._samples(setup, MC_SAMPLES, 0)
    SM_all = integrate.run_batch([setup.at(a, b) for a, b in zip(theta, psi, strict=True)],
                                 method="exact")
    wall_s = time.perf_counter() - t0
    cpu_s = time.process_time() - c0
    done = SM_all[:, S["status"]] == 0
    sub = [setup.at(a, b) for a, b in zip(theta[:LONG_SUBSET], psi[:LONG_SUBSET],
                                          strict=True)]
    SM_x, SM_i, SM_r, exact_sub_s, integ_sub_s = _both_methods(sub)

    def ts(sm):
        return sm[:, S["t_sync"]] - sm[:, S["t_contact"]]

    def rel(a, b):
        return np.abs(a / b - 1.0)

    d_int = rel(ts(SM_x), ts(SM_i))
    d_ref = rel(ts(SM_x[:20]), ts(SM_r))
    d_int_ref = rel(ts(SM_i[:20]), ts(SM_r))
    per_x = exact_sub_s / LONG_SUBSET
    per_i = integ_sub_s / LONG_SUBSET
    t_sync = ts(SM_all[done])
    t_done = SM_all[done, S["t_done"]]
    print(f"engagement Monte Carlo, long case ({LONG}, grounded), {MC_SAMPLES} samples, "
          f"{numba.get_num_threads()} numba threads; machine shared (loaded)")
    print(f"  sync time {t_sync.mean():.3f} s mean, complete {t_done.mean():.3f} s mean "
          "(simulated)")
    print(f"  exact path, {MC_SAMPLES} samples: wall {wall_s:.2f} s, CPU {cpu_s:.2f} s (goal "
          f"{LONG_GOAL_S:g} s wall on 2 cores: CPU / 2 = {cpu_s / 2:.2f} s); "
          f"{int((~done).sum())} did not finish (status "
          f"{sorted(set(SM_all[~done, S['status']].astype(int).tolist()))}; 5: event limit, "
          "a ring that flips between its stop and its chamfer at a zero index force)")
    print(f"  subset of {LONG_SUBSET}, CPU an engagement: exact {per_x * 1e3:.2f} ms, "
          f"integrator {per_i * 1e3:.2f} ms, ratio {per_i / per_x:.1f}x")
    print(f"  sync time, exact vs integrator (default rtol): median {np.median(d_int):.1e}, "
          f"max {d_int.max():.1e} relative over {LONG_SUBSET}; vs integrator at rtol "
          f"1e-12: exact max {d_ref.max():.1e}, integrator (default rtol) max "
          f"{d_int_ref.max():.1e} over 20")
    extra = (f"CPU an engagement: exact {per_x * 1e3:.2f} ms vs integrator "
             f"{per_i * 1e3:.2f} ms on {LONG_SUBSET} samples, ratio {per_i / per_x:.1f}x; "
             f"10 000 exact monte_carlo() {wall_s:.2f} s wall, {cpu_s:.2f} s CPU (goal "
             f"{LONG_GOAL_S:g} s on 2 cores: {'met' if cpu_s / 2 <= LONG_GOAL_S else 'NOT met'}"
             f" by CPU / 2); sync-time agreement vs rtol 1e-12: exact {d_ref.max():.1e}, "
             f"integrator {d_int_ref.max():.1e}")
    return {"name": f"engagement Monte Carlo, long case, {MC_SAMPLES} samples: exact "
                    "propagation vs integrator, per engagement",
            "fast_s": per_x * MC_SAMPLES, "baseline_s": per_i * MC_SAMPLES,
            "required_ratio": 1, "extra": extra}


def run() -> list[dict]:
    setup = _setup()
    single, base_s = _single(setup)
    return [single, _monte_carlo(setup, base_s), _long_mc()]
