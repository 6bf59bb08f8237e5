"""Torque passed on by every coupling and gear mesh over the cycle (issue 10: the
torque-reversal check in every linear result), against expectations built here from the
network's definition: statics solved directly, torques on a dense time grid."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.excitation import EngineModel, Harmonic
from dctvib.linear.campbell import campbell
from dctvib.linear.steady_state import steady_state
from dctvib.linear.torque_reversal import torque_reversal
from dctvib.presets import powertrain

PARAMS = "walker2014-table1-fit"


def _dense_reference(pt, engine, speed, T0, points=40001):
    """Mean (statics, ``K q = b T0`` of the grounded model) plus the oscillation on a
    dense grid of one period, for every coupling and rigid mesh, from first principles:
    node angles ``theta = T q``; a coupling's torque delivered downstream is
    ``-(k (theta_b - theta_a) + c (...)')`` (``theta_b = 0`` for a grounded one); a rigid
    mesh passes on what the couplings deliver to its first gear minus ``j theta''``."""
    s = pt.system
    net = pt.network
    K, b = np.asarray(s.K), np.asarray(s.B)[:, s.inputs.index("engine")]
    q0 = np.linalg.solve(K, b * T0)                     # grounded: K is regular
    ss = steady_state(s, engine, speed, T0)
    g = ss.fundamental_order
    t = np.linspace(0.0, 2 * np.pi / (g * speed), points)
    w = ss.omega_rad_s
    ph = np.exp(1j * np.outer(t, w))                    # (P, K)
    q = (ph @ ss.angle_rad).imag + q0                   # (P, n)
    qd = (ph @ (1j * w[:, None] * ss.angle_rad)).imag
    qdd = (ph @ (-(w**2)[:, None] * ss.angle_rad)).imag
    T = np.asarray(s.T)
    nodes = s.nodes
    th, thd, thdd = q @ T.T, qd @ T.T, qdd @ T.T        # (P, N) node angles
    torque = {}
    for c in net.couplings:
        ia = nodes.index(c.a)
        tb = th[:, nodes.index(c.b)] if c.b is not None else 0.0
        tbd = thd[:, nodes.index(c.b)] if c.b is not None else 0.0
        torque[c.name] = -(c.stiffness * (tb - th[:, ia]) + c.damping * (tbd - thd[:, ia]))
    for gr in net.gears:
        n = gr.node
        j = next(i.inertia for i in net.inertias if i.name == n)
        tot = -j * thdd[:, nodes.index(n)]
        for c in net.couplings:
            if c.b == n:
                tot = tot + torque[c.name]
            if c.a == n:
                tot = tot - torque[c.name]
        torque[gr.name] = tot
    return torque


@pytest.mark.parametrize("model", ["single", "dual"])
@pytest.mark.parametrize("gear,speed,eng", [(4, 100.0, "inline4"), (2, 230.0, "v8"),
                                            (6, 80.0, "inline6")])
def test_extremes_equal_a_dense_time_grid(model, gear, speed, eng):
    pt = powertrain(model, PARAMS, gear, vehicle="grounded")
    tr = torque_reversal(pt, eng, speed, 100.0)
    ref = _dense_reference(pt, eng, speed, 100.0)
    assert set(tr.names) == set(ref)
    for k, name in enumerate(tr.names):
        y = ref[name]
        scale = max(np.ptp(y), 1.0)
        # grid error of a 40 001-point period: below 1e-7 of the swing
        assert tr.min_torque_nm[k] == pytest.approx(y.min(), abs=1e-7 * scale), name
        assert tr.max_torque_nm[k] == pytest.approx(y.max(), abs=1e-7 * scale), name
        assert tr.mean_torque_nm[k] == pytest.approx(np.mean(y[:-1]), abs=1e-9 * scale)
        assert bool(tr.torque_reversal[k]) == bool(y.min() < 0 < y.max()), name


def test_statics_the_torque_path_carries_the_mean_torque_times_the_ratio():
    # single lay-shaft in 3rd gear: T0 up to the engaged pair (i1 referred to its input
    # gear), T0 i1 after it (the lay-shaft and the final-drive pinion, i2 referred to the
    # pinion), T0 i1 i2 in the half-shaft; the free model balanced by the road load gives
    # the same statics as the grounded one
    for grounded in (True, False):
        pt = powertrain("single", PARAMS, 3, vehicle="grounded" if grounded else "free")
        d = torque_reversal(pt, "inline4", 150.0, 80.0).as_dict()
        i1, i2 = float(pt.parameters["i1"]), float(pt.parameters["i2"])
        assert i1 > 1.2
        expect = {"K1": 80.0, "K2": 80.0, "i1": 80.0, "K3": 80.0 * i1, "K4": 80.0 * i1,
                  "i2": 80.0 * i1, "K5": 80.0 * i1 * i2}
        for c, v in expect.items():
            assert d[c]["mean_torque_nm"] == pytest.approx(v, rel=1e-10), c


def test_dual_second_layshaft_carries_no_mean_torque_and_reverses():
    pt = powertrain("dual", PARAMS, 4, vehicle="grounded")
    d = torque_reversal(pt, "inline4", 100.0, 100.0).as_dict()
    assert abs(d["i3"]["mean_torque_nm"]) < 1e-9
    assert d["i3"]["torque_reversal"] and d["i3"]["max_torque_nm"] > 0


def test_built_to_reverse_and_built_not_to():
    pt = powertrain("single", PARAMS, 4, vehicle="grounded")
    calm = EngineModel("calm", (Harmonic(2.0, 0.01),))
    rough = EngineModel("rough", (Harmonic(2.0, 3.0),))
    a = torque_reversal(pt, calm, 100.0, 100.0)
    b = torque_reversal(pt, rough, 100.0, 100.0)
    assert not a.torque_reversal.any() and a.warning() is None
    assert b.torque_reversal[list(b.names).index("i1")]
    assert "outside its validity" in b.warning()


def test_batched_over_speeds_equals_a_loop():
    pt = powertrain("dual", PARAMS, 3, vehicle="grounded")
    w = np.linspace(60.0, 400.0, 17)
    batch = torque_reversal(pt, "v8", w, 100.0)
    assert batch.batch_shape == (17,)
    for k, wk in enumerate(w):
        one = torque_reversal(pt, "v8", wk, 100.0)
        # same formulas row by row; a different batch may change the last bit only
        np.testing.assert_allclose(batch.min_torque_nm[k], one.min_torque_nm, rtol=1e-12,
                                   atol=1e-9)
        np.testing.assert_array_equal(batch.torque_reversal[k], one.torque_reversal)


def test_parameter_batch_equals_single_variants():
    k1 = np.array([500.0, 5000.0, 50000.0])
    pt = powertrain("single", PARAMS, 4, "grounded", {"K1": k1})
    res = steady_state(pt.system, "inline4", 100.0, 100.0).transmitted_torque()
    for j, kj in enumerate(k1):
        one = torque_reversal(powertrain("single", PARAMS, 4, "grounded", {"K1": kj}), "inline4",
                              100.0, 100.0)
        np.testing.assert_allclose(res.min_torque_nm[j], one.min_torque_nm, rtol=1e-12,
                                   atol=1e-9)


def test_flexible_mesh_torque_converges_to_the_rigid_mesh():
    rigid = torque_reversal(powertrain("single", PARAMS, 4, vehicle="grounded"), "inline4", 100.0,
                            100.0).as_dict()["i1"]
    errs = []
    for k in (1e7, 1e8, 1e9):
        pt = powertrain("single", PARAMS, 4, "grounded", None, {"i1": {"stiffness": k,
                                                                 "damping": 0.0}})
        d = torque_reversal(pt, "inline4", 100.0, 100.0).as_dict()["i1"]
        assert d["kind"] == "flexible mesh"
        errs.append(abs(d["min_torque_nm"] - rigid["min_torque_nm"]))
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 1e-2 * abs(rigid["min_torque_nm"])


def test_campbell_carries_the_reversal_of_every_speed():
    pt = powertrain("single", PARAMS, 4, vehicle="grounded")
    w = np.linspace(60.0, 300.0, 25)
    r = campbell(pt.system, "inline4", w, 100.0)
    ref = torque_reversal(pt, "inline4", w, 100.0)
    assert r.element_names == ref.names
    np.testing.assert_allclose(r.element_min_torque_nm, ref.min_torque_nm, rtol=1e-12,
                               atol=1e-9)
    ranges = r.reversal_ranges()
    for name, spans in ranges.items():
        e = r.element_names.index(name)
        for lo, hi in spans:
            inside = (w >= lo) & (w <= hi)
            assert (r.element_min_torque_nm[inside, e] < 0).all()
    assert set(ranges) == set(ref.reversing)


def test_physical_engine_steady_state_over_speeds_equals_per_speed_models():
    from dctvib.excitation import engine
    from dctvib.excitation.engine_speeds import engine_for_speeds

    pt = powertrain("single", PARAMS, 4, vehicle="grounded")
    w = np.array([80.0, 200.0, 450.0])
    se = engine_for_speeds("si-inline4", w, 120.0)
    batch = steady_state(pt.system, list(se.engine), w, 120.0, engine_index=se.engine_index)
    for k, wk in enumerate(w):
        one = steady_state(pt.system, engine("si-inline4", speed=wk, torque=120.0),
                           wk, 120.0)
        np.testing.assert_allclose(batch.peak_to_peak("angle", "synchronizer")[k],
                                   one.peak_to_peak("angle", "synchronizer"), rtol=1e-12)


def test_design_sweep_reports_min_torques():
    from dctvib.linear.design_sweep import design_sweep
    from dctvib.linear.design_sweep.space import DesignSpace, Dimension

    space = DesignSpace((Dimension.parse("K1=500:50000"),))
    res = design_sweep("single", space, 8, seed=3)
    df = res.to_dataframe()
    for _, row in df.head(3).iterrows():
        one = torque_reversal(powertrain("single", PARAMS, 4, "grounded", {"K1": row.K1}),
                              "inline4", 100.0, 100.0).as_dict()
        for name in ("K2", "i1", "i2"):
            assert row[f"{name}_min_torque_nm"] == pytest.approx(one[name]["min_torque_nm"],
                                                                 rel=1e-10, abs=1e-8)
        assert row.torque_reversals == sum(v["torque_reversal"] for v in one.values())


def test_a_gear_may_be_first_named_in_several_flexible_meshes():
    # a bull gear driving two pinions through elastic meshes, written bull-first; only a
    # rigid mesh eliminates its first-named gear, so only two rigid ones clash
    from scipy.linalg import eigh

    from dctvib.errors import ModelError
    from dctvib.linear import undamped_modes
    from dctvib.model import TorsionalNetwork, assemble

    Jb, J1, J2, k1, k2, r1, r2 = 2.0, 0.1, 0.05, 4e5, 2e5, 3.0, 5.0
    net = (TorsionalNetwork(name="bull").add_inertia("bull", Jb).add_inertia("p1", J1)
           .add_inertia("p2", J2)
           .gear("m1", "bull", "p1", 1 / r1, stiffness=k1)
           .gear("m2", "bull", "p2", 1 / r2, stiffness=k2))
    f = undamped_modes(assemble(net)).frequency_hz
    # by hand: deflections d_i = theta_b - theta_i / r_i, V = sum k_i d_i^2 / 2
    D = np.array([[1.0, -1 / r1, 0.0], [1.0, 0.0, -1 / r2]])
    K = D.T @ np.diag([k1, k2]) @ D
    lam = eigh(K, np.diag([Jb, J1, J2]), eigvals_only=True)
    ref = np.sqrt(np.clip(lam, 0, None)) / (2 * np.pi)
    np.testing.assert_allclose(np.sort(f)[-2:], np.sort(ref)[-2:], rtol=1e-10)
    with pytest.raises(ModelError, match="rigid gear mesh"):
        (TorsionalNetwork().add_inertia("a", 1.0).add_inertia("b", 1.0)
         .add_inertia("c", 1.0).gear("g1", "a", "b", 2.0).gear("g2", "a", "c", 3.0))
    stiff = net.with_gear("m1", stiffness=None).with_gear("m2", stiffness=None)
    with pytest.raises(ModelError, match="more than one rigid"):
        assemble(stiff)


def _network_case(kind):
    from dctvib.model import TorsionalNetwork

    net = (TorsionalNetwork().add_inertia("A", 0.2).add_inertia("B", 0.05)
           .add_inertia("C", 0.03).couple("K1", "A", "B", 800.0, 0.5).add_input("engine", "A"))
    if kind == "grounded-at-gear":
        # a grounded coupling on the eliminated gear B (twist = theta_B)
        net = net.gear("m1", "B", "C", 2.0).ground("K3", "B", 300.0, 0.2).ground(
            "K2", "C", 500.0, 0.3)
        # by hand, per N m: on theta_C the stiffness 4 k3 + k2 = 1700 N m/rad takes the
        # generalised torque 2, so theta_B = 4/1700, theta_C = 2/1700
        expect = {"K1": 1.0, "K3": 1200 / 1700, "K2": 1000 / 1700, "m1": 500 / 1700}
    else:
        # a two-stage rigid train B -> C -> D
        net = (net.add_inertia("D", 0.02).gear("m1", "B", "C", 2.0).gear("m2", "C", "D", 3.0)
               .ground("K2", "D", 400.0, 0.3))
        expect = {"K1": 1.0, "K2": 6.0, "m1": 1.0, "m2": 2.0}
    return net, expect


@pytest.mark.parametrize("kind", ["grounded-at-gear", "train"])
def test_user_networks_statics_and_oscillation(kind):
    from dctvib.linear.static_torque import static_torques
    from dctvib.model import assemble

    net, expect = _network_case(kind)
    s = assemble(net)
    st = static_torques(s)
    got = dict(zip(s.couplings + s.mesh_torque.names,
                   np.concatenate([st.coupling_torque_nm, st.mesh_torque_nm]), strict=True))
    for k, v in expect.items():
        assert got[k] == pytest.approx(v, rel=1e-12), k
    # oscillation: d'Alembert on each eliminated gear from the node motion (hand-made)
    eng = EngineModel("e", (Harmonic(1.0, 0.3, 0.2), Harmonic(2.0, 0.1)))
    ss = steady_state(s, eng, 40.0, 50.0)
    tr = ss.transmitted_torque()
    t = np.linspace(0.0, 2 * np.pi / 40.0, 20001)
    w = ss.omega_rad_s
    ph = np.exp(1j * np.outer(t, w))
    q = (ph @ ss.angle_rad).imag
    qd = (ph @ (1j * w[:, None] * ss.angle_rad)).imag
    qdd = (ph @ (-(w**2)[:, None] * ss.angle_rad)).imag
    th, thd, thdd = q @ s.T.T, qd @ s.T.T, qdd @ s.T.T
    nodes = s.nodes
    cpl = {c.name: c for c in net.couplings}

    def coupling(name):  # torque it applies to its node a (grounded) or b
        c = cpl[name]
        ia = nodes.index(c.a)
        if c.b is None:
            return -(c.stiffness * th[:, ia] + c.damping * thd[:, ia])
        ib = nodes.index(c.b)
        return -(c.stiffness * (th[:, ib] - th[:, ia]) + c.damping * (thd[:, ib] - thd[:, ia]))

    def on_node(n):
        tot = 0.0
        for name, c in cpl.items():
            if c.b == n:
                tot = tot + coupling(name)
            elif c.a == n:
                tot = tot + coupling(name) * (1.0 if c.b is None else -1.0)
        j = next(i.inertia for i in net.inertias if i.name == n)
        return tot - j * thdd[:, nodes.index(n)]

    mesh = {}
    for g in net.gears:  # upstream first: a mesh passes on what the one before delivers
        mesh[g.name] = on_node(g.node) + sum(g2.ratio * mesh[g2.name] for g2 in net.gears
                                             if g2.reference == g.node)
    for name, y in mesh.items():
        k = tr.names.index(name)
        y = y + expect[name] * 50.0
        assert tr.min_torque_nm[k] == pytest.approx(y.min(), abs=1e-6 * np.ptp(y)), name
        assert tr.max_torque_nm[k] == pytest.approx(y.max(), abs=1e-6 * np.ptp(y)), name
