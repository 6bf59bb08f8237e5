"""The report's parameter-dependent findings beyond Figs. 7-11, on a whole ensemble at once.

:mod:`.verdicts` evaluates the forced-response findings (Figs. 7, 9-11); this module adds
the other findings whose truth depends on the unknown parameters, each tested as its
report section tests it on one set, batched over the sets (``members[model]``: parameter
name -> array (N,); parameters not given keep the base set's values):

- Campbell chart: the crossing nearest the operating speed (100 rad/s) is engine order 2
  with the second grounded mode, within :data:`CAMPBELL_NEAR` (one batched modal analysis
  per model, damped natural frequencies as in :mod:`dctvib.linear.campbell`).
- Transient simplification: the grounded model (Eqs. 16-19) gives the full model's steady
  oscillation of element 4 within ``SIMPLIFICATION_TOL`` per order, judged by the exact
  linear theory of the balanced full model (its linearised road load included), which
  the report's simulation reproduces to ``NUMERICAL_TOL`` (batched solves).
- Design sweep: K1 is the parameter with the largest |Spearman rho| with the
  synchronizer's peak-to-peak acceleration over the paper's K1, C1, i1 ranges, per model;
  :data:`DESIGNS` Latin-hypercube designs per set (the report's shipped-set study uses
  4096; the sample is the same plan, seed 0, so the two agree to sampling error).
- Physical engines: Fig. 7's ranking with the slider-crank engines and their V8's dual /
  single ratio against Table 2's (one batched steady-state call per model).
- Engine-order phases: over every phase combination (:data:`PHASE_STEPS` per free phase)
  the engine ranges of element 4's angle peak-to-peak do not overlap (inline 4 > inline 6
  > V8) and the dual's range lies below the single's for every engine (exact peak-to-peak
  of the superposed order phasors, :func:`dctvib.linear.periodic.peak_to_peak`).

Each returns ``{key: (holds (N,), metric (N,))}``; :func:`extra_findings` collects them as
:class:`.verdicts.FindingVerdict` with statement and metric description.
"""

from __future__ import annotations

import itertools

import numpy as np

from ..parameters import operating_point
from .verdicts import FindingVerdict

__all__ = ["EXTRA_FINDINGS", "campbell_verdict", "simplification_verdict",
           "design_sweep_verdict", "phase_verdict", "physical_engine_verdict",
           "extra_findings", "DESIGNS",
           "PHASE_STEPS", "CAMPBELL_NEAR"]

MODELS = ("single", "dual")
SYNC = "synchronizer"
DESIGNS = 128
PHASE_STEPS = 12
CAMPBELL_NEAR = 0.10
CAMPBELL_RANGE_RAD_S = (10.0, 600.0)

#: key -> (report section, statement, metric description)
EXTRA_FINDINGS = {
    "campbell_order2_mode2": (
        "campbell",
        "The paper's operating point (100 rad/s, inline four) lies close to a resonance: "
        "engine order 2 meets the second grounded mode (nearest crossing, within 10 %).",
        "relative distance of the order-2 / mode-2 crossing from 100 rad/s (single and dual, "
        "the larger)"),
    "transient_simplification": (
        "transient",
        "When the mean engine torque balances the vehicle's resistance, the grounded model "
        "(Eqs. 16-19) gives the synchronizer's steady oscillation of the full model "
        "(linear theory of the balanced full model; simulated on the shipped set).",
        "largest relative per-order difference full (linear) vs grounded"),
    "design_k1_strongest_single": (
        "design-sweep",
        "Abstract: the torsional damper stiffness K1 has the strongest influence on the "
        "forced vibration (single lay-shaft, operating point).",
        "|rho(K1)| minus the largest |rho| of C1, i1 (Spearman, sync. p2p acceleration)"),
    "design_k1_strongest_dual": (
        "design-sweep",
        "Abstract: the torsional damper stiffness K1 has the strongest influence on the "
        "forced vibration (dual lay-shaft, operating point).",
        "|rho(K1)| minus the largest |rho| of C1, i1 (Spearman, sync. p2p acceleration)"),
    "physical_fig7_ranking": (
        "physical-engine",
        "Fig. 7's ranking (the four-cylinder engine gives the largest response of element "
        "4, the V8 the smallest) holds with the slider-crank engines.",
        "smallest ratio si-inline4 / si-inline6, si-inline6 / si-v8 angle p2p (> 1: holds)"),
    "physical_fig7c_same": (
        "physical-engine",
        "Fig. 7(c) with the slider-crank V8: the difference between the transmissions is "
        "the same as with Table 2's V8 (dual / single within 0.05).",
        "|dual / single (si-v8) - dual / single (Table 2 V8)| of the angle p2p"),
    "phases_ranking_dual": (
        "engine-phases",
        "The engine ranking of Fig. 7 (inline four > inline six > V8 at element 4) and the "
        "dual-below-single comparison hold for every choice of the order phases.",
        "smallest ratio lower range end / upper range end over the ordered pairs (> 1: "
        "holds)"),
}


def _grounded(model, members, params, extra=None):
    from ..presets import powertrain

    op = operating_point()
    o = {k: np.asarray(v, float) for k, v in members.get(model, {}).items()}
    if extra:
        o = {k: v[:, None] for k, v in o.items() if k not in extra}
        o.update({k: np.asarray(v, float)[None, :] for k, v in extra.items()})
    return powertrain(model, params, op["gear"], vehicle="grounded", overrides=o or None)


def _n(members) -> int:
    for m in MODELS:
        for v in members.get(m, {}).values():
            return len(v)
    return 1


def campbell_verdict(members, params="walker2014-table1-fit"):
    """Nearest crossing to the operating speed is order 2 x mode 2 within 10 %, both
    models. Metric: the larger relative distance of that crossing, (-)."""
    from ..excitation import engine
    from ..linear.modal import modal_analysis

    op = operating_point()
    w0 = float(op["engine_speed_rad_s"])
    orders = engine(op["engine"]).orders.astype(float)
    n = _n(members)
    holds, metric = np.ones(n, bool), np.zeros(n)
    for m in MODELS:
        f = np.atleast_2d(modal_analysis(_grounded(m, members, params).system).frequency_hz)
        f = np.broadcast_to(f, (n, f.shape[-1]))
        speed = 2 * np.pi * f[:, None, :] / orders[None, :, None]  # (N, orders, modes)
        inside = (speed >= CAMPBELL_RANGE_RAD_S[0]) & (speed <= CAMPBELL_RANGE_RAD_S[1])
        rel = np.where(inside, np.abs(speed - w0) / w0, np.inf).reshape(n, -1)
        k = np.argmin(rel, axis=1)
        o2 = int(np.flatnonzero(orders == 2.0)[0])
        target = o2 * f.shape[-1] + 1  # order 2, mode 2
        d = rel[:, target]
        holds &= (k == target) & (d <= CAMPBELL_NEAR)
        metric = np.maximum(metric, d)
    return {"campbell_order2_mode2": (holds, metric)}


def _rigid_ratio(system) -> np.ndarray:
    """Wheel speed / engine speed of each free system (N,): the rigid-body
    mode with the engine at 1 (K r = 0), read at the road-load input."""
    K = np.asarray(system.K, float)
    K = K.reshape((-1,) + K.shape[-2:])
    ie = system.dofs.index("engine")
    rest = [i for i in range(K.shape[-1]) if i != ie]
    Kr = K[:, rest][:, :, rest]
    r_rest = np.linalg.solve(Kr, -K[:, rest, ie][..., None])[..., 0]
    r = np.zeros((K.shape[0], K.shape[-1]))
    r[:, ie] = 1.0
    r[:, rest] = r_rest
    b = np.asarray(system.B)[..., system.input_index("road_load")]
    return np.sum(r * np.broadcast_to(b.reshape((-1, r.shape[-1])), r.shape), axis=-1)


def simplification_verdict(members, params="walker2014-table1-fit"):
    """Exact linear theory of the balanced full model against the grounded model, per
    order of the inline four (batched). Metric: the larger of the two models' largest
    relative per-order difference (-)."""
    from ..excitation import RoadLoad, engine
    from ..linear.steady_state import steady_state
    from ..presets import powertrain
    from ..timedomain.transient.simplification import SIMPLIFICATION_TOL

    op = operating_point()
    eng = engine(op["engine"])
    w0, T0 = float(op["engine_speed_rad_s"]), float(op["mean_torque_nm"])
    n = _n(members)
    worst = np.zeros(n)
    for m in MODELS:
        o = {k: np.asarray(v, float) for k, v in members.get(m, {}).items()} or None
        full = powertrain(m, params, op["gear"], overrides=o)
        s = full.system
        road = RoadLoad.from_parameters(full.parameters)
        rho = np.broadcast_to(_rigid_ratio(s), (n,))
        cv = np.broadcast_to(road.dtorque_dspeed(w0 * rho), (n,))  # wheel speed
        iv, i4 = s.dofs.index("vehicle"), s.dofs.index(SYNC)
        J = np.broadcast_to(s.J, (n, s.n, s.n))
        C = np.broadcast_to(s.C, (n, s.n, s.n)).copy()
        C[:, iv, iv] += cv
        K = np.broadcast_to(s.K, (n, s.n, s.n))
        w = eng.orders * w0
        Z = (K[:, None] - w[None, :, None, None] ** 2 * J[:, None]
             + 1j * w[None, :, None, None] * C[:, None])
        b = np.broadcast_to(np.asarray(s.B)[..., s.input_index("engine")].reshape(
            (-1, s.n)), (n, s.n))
        F = eng.complex_amplitudes(T0)
        rhs = np.broadcast_to(F[None, :, None] * b[:, None, :], Z.shape[:-1])
        X = np.linalg.solve(Z, rhs[..., None])[..., 0][..., i4]  # (N, orders)
        g = steady_state(_grounded(m, members, params).system, eng, w0, T0)
        G = np.asarray(g.angle_rad)[..., g.dof_index(SYNC)].reshape(-1, len(w))
        G = np.broadcast_to(G, X.shape)
        worst = np.maximum(worst, np.max(np.abs(X - G) / np.abs(G), axis=1))
    return {"transient_simplification": (worst <= SIMPLIFICATION_TOL, worst)}


def _spearman_rows(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Spearman rho of x (D,) with each row of y (N, D) (no ties: continuous metrics)."""
    from ..results.ranks import average_ranks

    rx = average_ranks(x)
    ry = average_ranks(y, axis=1)
    rx = (rx - rx.mean()) / rx.std()
    ry = (ry - ry.mean(axis=1, keepdims=True)) / ry.std(axis=1, keepdims=True)
    return (ry * rx[None, :]).mean(axis=1)


def design_sweep_verdict(members, params="walker2014-table1-fit", designs: int = DESIGNS):
    """K1 has the largest |Spearman rho| with the synchronizer's peak-to-peak acceleration
    over the report's design space (K1, C1, i1), per model and set."""
    from ..linear.design_sweep import DesignSpace, Dimension, Scale
    from ..linear.steady_state import steady_state

    op = operating_point()
    k1, c1 = op["K1_values_n_m_per_rad"], op["C1_values_n_m_s_per_rad"]
    space = DesignSpace((Dimension("K1", min(k1), max(k1), Scale.LOG),
                         Dimension("C1", min(c1), max(c1)), Dimension("i1", 0.69, 3.9)))
    x = space.sample(designs, seed=0)
    n = _n(members)
    out = {}
    for m in MODELS:
        mem = {k: v for k, v in members.get(m, {}).items()} or {
            "J1": np.array([_base_value(m, "J1", params)])}
        pt = _grounded(m, {m: mem}, params, extra=x)
        r = steady_state(pt.system, op["engine"], op["engine_speed_rad_s"],
                         op["mean_torque_nm"])
        y = np.broadcast_to(r.peak_to_peak("acceleration", SYNC), (n, designs))
        rho = {p: np.abs(_spearman_rows(np.asarray(x[p], float), y)) for p in x}
        margin = rho["K1"] - np.maximum(rho["C1"], rho["i1"])
        out[f"design_k1_strongest_{m}"] = (margin > 0, margin)
    return out


def _base_value(model, name, params):
    from ..parameters import load_parameter_set

    return load_parameter_set(params).tables[model][name].value


def _phase_grid(k: int, steps: int) -> np.ndarray:
    axis = np.linspace(0.0, 2 * np.pi, steps, endpoint=False)
    rest = np.array(list(itertools.product(axis, repeat=k - 1))) if k > 1 else np.zeros((1, 0))
    return np.concatenate([np.zeros((len(rest), 1)), rest], axis=1)


def phase_verdict(members, params="walker2014-table1-fit", steps: int = PHASE_STEPS):
    """Engine ranges over the phases ordered (inline4 > inline6 > V8) and dual below single
    for every engine, per set. Metric: smallest lower-end / upper-end ratio."""
    from ..excitation import ENGINES
    from ..linear.periodic import peak_to_peak
    from ..linear.steady_state import steady_state

    op = operating_point()
    w0, T0 = float(op["engine_speed_rad_s"]), float(op["mean_torque_nm"])
    n = _n(members)
    lo, hi = {}, {}
    for m in MODELS:
        system = _grounded(m, members, params).system
        for name, eng in ENGINES.items():
            r = steady_state(system, eng, w0, T0)
            X = np.asarray(r.angle_rad)[..., r.dof_index(SYNC)].reshape(-1, len(eng.orders))
            X = np.broadcast_to(X, (n, len(eng.orders)))
            grid = _phase_grid(len(eng.orders), steps)  # (P, K)
            Y = X[:, None, :] * np.exp(1j * grid)[None, :, :]  # (N, P, K)
            w = eng.orders * w0
            period = 2 * np.pi / (eng.fundamental_order() * w0)
            p = peak_to_peak(Y[..., None], w, np.full(Y.shape[:2], period))[..., 0]
            lo[m, name], hi[m, name] = p.min(axis=1), p.max(axis=1)
    ratios = []
    for m in MODELS:
        ratios += [lo[m, "inline4"] / hi[m, "inline6"], lo[m, "inline6"] / hi[m, "v8"]]
    ratios += [lo["single", e] / hi["dual", e] for e in ENGINES]
    metric = np.min(ratios, axis=0)
    return {"phases_ranking_dual": (metric > 1.0, metric)}


def physical_engine_verdict(members, params="walker2014-table1-fit"):
    """Fig. 7 with the slider-crank engines (spectra frozen at the operating point, as the
    physical-engine section does), per set: ranking si-inline4 > si-inline6 > si-v8 in
    both models, and the V8's dual / single ratio within 0.05 of Table 2's V8."""
    from ..excitation import ENGINES
    from ..excitation.slider_crank.presets import physical_engine
    from ..linear.steady_state import steady_state

    op = operating_point()
    w0, T0 = float(op["engine_speed_rad_s"]), float(op["mean_torque_nm"])
    names = ("si-inline4", "si-inline6", "si-v8")
    engines = [physical_engine(n).engine_model(w0, T0) for n in names] + [ENGINES["v8"]]
    n = _n(members)
    p = {}
    for m in MODELS:
        col = {m: {k: np.asarray(v, float)[:, None] for k, v in members.get(m, {}).items()}}
        r = steady_state(_grounded(m, col, params).system, engines, w0, T0)
        p[m] = np.broadcast_to(np.asarray(r.peak_to_peak("angle", SYNC)).reshape(
            -1, len(engines)), (n, len(engines)))
    ratio = np.min([np.minimum(p[m][:, 0] / p[m][:, 1], p[m][:, 1] / p[m][:, 2])
                    for m in MODELS], axis=0)
    diff = np.abs(p["dual"][:, 2] / p["single"][:, 2] - p["dual"][:, 3] / p["single"][:, 3])
    return {"physical_fig7_ranking": (ratio > 1.0, ratio),
            "physical_fig7c_same": (diff < 0.05, diff)}


def extra_findings(members, params="walker2014-table1-fit") -> tuple[FindingVerdict, ...]:
    """All of :data:`EXTRA_FINDINGS` on the sets, as FindingVerdicts."""
    res = {}
    for f in (campbell_verdict, simplification_verdict, design_sweep_verdict,
              physical_engine_verdict, phase_verdict):
        res.update(f(members, params))
    return tuple(FindingVerdict(k, EXTRA_FINDINGS[k][1], EXTRA_FINDINGS[k][2],
                                np.asarray(res[k][0], bool), np.asarray(res[k][1], float))
                 for k in EXTRA_FINDINGS)
