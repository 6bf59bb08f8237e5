"""Tests aimed at the surviving mutants of dctvib.linear.steady_state (issue 15).

Every expectation is independent of the code under test: closed forms of a 1-DOF
oscillator ``X = b F / (k - w^2 J + i w c)``, the refusal's field and value written out,
the documented memory and work estimates of :mod:`dctvib.limits` written out by hand
(a refusal exactly at and beside its threshold). Verdicts per mutant:
tools/mutation-steady-state-verdicts.md.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

from dctvib import limits
from dctvib.errors import ExcitationError, InputError, ResonanceError
from dctvib.excitation import EngineModel, Harmonic
from dctvib.linear import steady_state as ss_mod
from dctvib.linear.steady_state import check_speeds, steady_state
from dctvib.model import TorsionalNetwork, assemble

ONE = EngineModel("one", (Harmonic(1.0, 1.0),))          # F = T0, order 1
TWO = EngineModel("two", (Harmonic(2.0, 0.5, 0.3),))     # F = 0.5 T0 exp(0.3 i), order 2


def oscillator(J=0.5, k=2000.0, c=3.0, input_name="engine", coords=None):
    net = (TorsionalNetwork(name="osc").add_inertia("m", J).ground("k", "m", k, c)
           .add_input(input_name, "m"))
    return assemble(net, coords=coords)


def receptance(J, k, c, w):
    """Closed form of the 1-DOF dynamic compliance, rad/(N m)."""
    return 1.0 / (k - w**2 * J + 1j * w * c)


def by_hand(Ks, Js, Cs, Bs=None):
    """A batch of 1-DOF systems built by hand (mesh_torque None), batch shape (len(Ks),)."""
    base = oscillator()
    K, J, C = (np.asarray(v, float)[:, None, None] for v in (Ks, Js, Cs))
    B = np.ones_like(K) if Bs is None else np.asarray(Bs, float)[:, None, None]
    return dataclasses.replace(base, K=K, J=J, C=C, B=B, batch_shape=(len(Ks),),
                               mesh_torque=None)


@pytest.fixture
def limit_reset():
    yield
    limits.set_memory_limit(None)
    limits.set_work_limit(None)


# -- check_speeds ------------------------------------------------------------------------
def test_check_speeds_returns_floats():
    out = check_speeds(np.array([1, 2]))
    assert out.dtype == np.float64 and out.tolist() == [1.0, 2.0]
    assert check_speeds(3).dtype == np.float64


def test_check_speeds_not_a_number_names_value():
    with pytest.raises(ExcitationError) as exc:  # a string is read with its unit
        check_speeds("fast", field="speed_x")
    assert (exc.value.field, exc.value.value) == ("speed_x", "fast")
    assert exc.value.message == "must be a speed in rad/s or rpm, e.g. 157.08 or 1500rpm"
    with pytest.raises(ExcitationError) as exc:
        check_speeds(object(), field="speed_x")
    assert exc.value.message == "must be a number (rad/s)"


def test_check_speeds_negative_names_first_bad_value():
    with pytest.raises(ExcitationError) as exc:
        check_speeds([10.0, -3.0, -5.0])
    assert (exc.value.field, exc.value.value) == ("speed", -3.0)
    assert "finite speed >= 0" in exc.value.message


@pytest.mark.parametrize("speed", [0.0, 1e-300, 0.5, 1.0, 1e6])
def test_check_speeds_accepts_range_ends(speed):
    assert check_speeds(speed) == speed


@pytest.mark.parametrize("speeds, first", [
    ([3.0, np.nextafter(1e6, np.inf)], np.nextafter(1e6, np.inf)),
    ([5e6, 3e6], 5e6),
    ([1.0, 1e-301, 1e-310], 1e-301),
])
def test_check_speeds_refuses_outside_double_range(speeds, first):
    with pytest.raises(ExcitationError) as exc:
        check_speeds(speeds, field="speed_y")
    assert (exc.value.field, exc.value.value) == ("speed_y", first)
    assert exc.value.message.startswith("must be 0 or from 1e-300 to 1e+06 rad/s")


# -- steady_state: closed forms and the fields of the result ------------------------------
def test_default_mean_torque_is_100_nm():
    J, k, c, w = 0.5, 2000.0, 3.0, 37.0
    r = steady_state(oscillator(J, k, c), ONE, w)
    assert r.angle_rad[0, 0] == pytest.approx(100.0 * receptance(J, k, c, w), rel=1e-13)


def test_engine_index_picks_engine_per_variant():
    J, k, c, speed, T0 = 0.5, 2000.0, 3.0, 20.0, 10.0
    r = steady_state(oscillator(J, k, c), [ONE, TWO], speed, T0, engine_index=[1, 0, 1])
    assert r.batch_shape == (3,) and r.engine_index.tolist() == [1, 0, 1]
    x_two = 0.5 * T0 * np.exp(0.3j) * receptance(J, k, c, 2.0 * speed)
    x_one = T0 * receptance(J, k, c, speed)
    np.testing.assert_allclose(r.angle_rad[:, 0, 0], [x_two, x_one, x_two], rtol=1e-13)


def test_input_name_coords_and_meta_reach_the_result():
    ks = np.array([1000.0, 2000.0, 4000.0])
    sys = oscillator(k=ks, input_name="drive", coords={"k_nm_rad": ks})
    r = steady_state(sys, [ONE, TWO], 15.0, 5.0, input="drive", engine_index=[0, 0, 1])
    assert r.input_name == "drive"
    assert list(r.coords) == ["k_nm_rad"]
    np.testing.assert_array_equal(r.coords["k_nm_rad"], ks)
    assert r.meta == {"network": "osc", "engines": "one, two", "input": "drive"}
    np.testing.assert_array_equal(r.to_dataframe()["k_nm_rad"], ks)


def test_system_built_by_hand_without_mesh_operator():
    Ks, Js, Cs = [1000.0, 2000.0, 4000.0], [0.5, 0.2, 1.0], [1.0, 2.0, 3.0]
    r = steady_state(by_hand(Ks, Js, Cs), ONE, 25.0, 4.0)
    assert r.mesh_input is None
    want = [4.0 * receptance(J, k, c, 25.0) for k, J, c in zip(Ks, Js, Cs, strict=True)]
    np.testing.assert_allclose(r.angle_rad[:, 0, 0], want, rtol=1e-13)


def test_rigid_mesh_passes_on_the_input_torque():
    """Input on the pinion p of a rigid mesh p = r w: the mesh passes on
    u - j_p p'' = F + j_p r w^2 X (X the wheel angle), mean T0 (all of it, statically)."""
    jw, jp, ratio, k, c = 0.8, 0.1, 2.5, 3000.0, 4.0
    net = (TorsionalNetwork(name="geared").add_inertia("w", jw).add_inertia("p", jp)
           .gear("mesh", "p", "w", ratio).ground("k", "w", k, c).add_input("engine", "p"))
    w, T0 = 30.0, 50.0
    r = steady_state(assemble(net), ONE, w, T0)
    X = ratio * T0 * receptance(jw + ratio**2 * jp, k, c, w)
    assert r.angle_rad[0, 0] == pytest.approx(X, rel=1e-13)
    tr = r.transmitted_torque()
    m = tr.names.index("mesh")
    Y = T0 + jp * ratio * w**2 * X
    assert tr.mean_torque_nm[m] == pytest.approx(T0, rel=1e-12)
    assert tr.max_torque_nm[m] == pytest.approx(T0 + abs(Y), rel=1e-9)
    assert tr.min_torque_nm[m] == pytest.approx(T0 - abs(Y), rel=1e-9)


# -- refusals of steady_state ------------------------------------------------------------
def test_unknown_solver_named():
    with pytest.raises(ExcitationError) as exc:
        steady_state(oscillator(), ONE, 10.0, solver="magic")
    assert (exc.value.field, exc.value.value) == ("solver", "magic")
    assert exc.value.message == "solver must be 'vectorized' or 'lapack'"


@pytest.mark.parametrize("name", ["K", "J", "C"])
def test_non_finite_matrix_named(name):
    sys = oscillator()
    sys = dataclasses.replace(sys, **{name: np.full((1, 1), np.inf)})
    with pytest.raises(InputError) as exc:
        steady_state(sys, ONE, 10.0)
    assert (exc.value.field, exc.value.value) == ("system", f"{name} not finite")
    assert f"{name} matrix holds inf or NaN" in exc.value.message


def test_shapes_that_do_not_broadcast_named():
    with pytest.raises(ExcitationError) as exc:
        steady_state(oscillator(), ONE, np.ones(3), np.ones(4))
    assert exc.value.field == "shapes"
    assert exc.value.value == {"system": (), "speed": (3,), "engine": (), "torque": (4,)}
    assert "do not broadcast" in exc.value.message


def test_resonance_message_gives_the_natural_frequency_in_hz():
    J, k = 0.5, 2000.0
    wn = np.sqrt(k / J)
    eng = EngineModel("order2", (Harmonic(2.0, 1.0),))
    with pytest.raises(ResonanceError) as exc:
        steady_state(oscillator(J, k, 0.0), eng, wn / 2.0, 10.0)
    hz = float(re.search(r"\(([-+0-9.e]+) Hz\)", exc.value.message).group(1))
    assert hz == pytest.approx(wn / (2 * np.pi), rel=1e-5)  # printed with 6 digits


# -- overflow diagnosis (not a resonance): which input is named, with which value --------
@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_overflow_of_the_torque_named():
    """Z = 2e-8 (well conditioned: 1e8 below the resonance limit) and F = 1e301: X
    overflows. An array mean torque (a scalar is capped at 1e9 N m)."""
    with pytest.raises(InputError) as exc:
        steady_state(oscillator(1.0, 1.0 + 2e-8, 0.0), ONE, 1.0, np.array([1e301]))
    assert not isinstance(exc.value, ResonanceError)
    assert (exc.value.field, exc.value.value) == ("mean_torque", 1e301)
    assert "order 1 at 1 rad/s does not fit in a double" in exc.value.message


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_overflow_of_a_tiny_system_named():
    """J = 1e-295, k - J = 1e-305: X = 1e4 / 1e-305 overflows, while |b F| ||Z|| < 1."""
    J, k = 1e-295, 1e-295 + 1e-305
    with pytest.raises(InputError) as exc:
        steady_state(oscillator(J, k, 0.0), ONE, 1.0, 1e4)
    assert exc.value.field == "system"
    assert exc.value.value == f"stiffness matrix norm {k:.3g} N m/rad"


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_overflow_of_the_speed_named():
    """w = 1e4 x 1e6 rad/s: w^2 J and w c overflow."""
    eng = EngineModel("high", (Harmonic(1e4, 1.0),))
    with pytest.raises(InputError) as exc:
        steady_state(oscillator(1e290, 1.0, 1e300), eng, 1e6, 100.0)
    assert (exc.value.field, exc.value.value) == ("speed", 1e6)


# variant 1 of 3 overflows (diagnosed "mean_torque" from its own K, J, C, b, F); variant 2
# is chosen so that the matrices or forcing of variant 2 (index s - i = -1) would give
# another diagnosis (a resonance, or zero forcing)
_K1 = 1.0 + 2e-8
_VARIANTS = {
    "K": ([3.0, _K1, 1.0], [1.0, 1.0, 1.0], [0.0, 0.0, 0.0], None, [1e301] * 3),
    "J": ([3.0, _K1, _K1], [1.0, 1.0, _K1], [0.0, 0.0, 0.0], None, [1e301] * 3),
    "C": ([1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1e-8, 0.0], None, [1e301] * 3),
    "b": ([3.0, _K1, 3.0], [1.0, 1.0, 1.0], [0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1e301] * 3),
    "F": ([3.0, _K1, 3.0], [1.0, 1.0, 1.0], [0.0, 0.0, 0.0], None, [1.0, 1e301, 0.0]),
}


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize("which", list(_VARIANTS))
def test_overflow_diagnosed_on_the_flagged_variant(which):
    Ks, Js, Cs, Bs, T0 = _VARIANTS[which]
    with pytest.raises(InputError) as exc:
        steady_state(by_hand(Ks, Js, Cs, Bs), ONE, 1.0, np.array(T0))
    assert not isinstance(exc.value, ResonanceError)
    assert (exc.value.field, exc.value.value) == ("mean_torque", 1e301)


# -- chunks and solvers ------------------------------------------------------------------
@pytest.mark.parametrize("elements, sizes", [(1, [1, 1, 1, 1, 1]), (2, [2, 2, 1])])
def test_chunks_are_disjoint_bounded_and_cover_the_batch(monkeypatch, elements, sizes):
    """1 DOF, 1 order: a chunk of CHUNK_ELEMENTS complex entries holds that many variants."""
    calls = []
    real = ss_mod.solve_chunk

    def spy(Kc, *args):
        calls.append(Kc.shape[-1])
        return real(Kc, *args)

    monkeypatch.setattr(ss_mod, "CHUNK_ELEMENTS", elements)
    monkeypatch.setattr(ss_mod, "solve_chunk", spy)
    J, k, c, T0 = 0.5, 2000.0, 3.0, 7.0
    speeds = np.array([10.0, 20.0, 30.0, 40.0, 50.0])
    r = steady_state(oscillator(J, k, c), ONE, speeds, T0)
    assert calls == sizes
    np.testing.assert_allclose(r.angle_rad[:, 0, 0], T0 * receptance(J, k, c, speeds),
                               rtol=1e-13)


def test_resonance_in_a_later_chunk_names_its_variant(monkeypatch):
    monkeypatch.setattr(ss_mod, "CHUNK_ELEMENTS", 2)  # chunks of variants [0 1] [2 3] [4]
    J, k = 0.5, 2000.0
    wn = np.sqrt(k / J)
    with pytest.raises(ResonanceError) as exc:
        steady_state(oscillator(J, k, 0.0), ONE, np.array([10.0, 20.0, 30.0, wn, 50.0]), 1.0)
    assert exc.value.variant == (3,)
    assert exc.value.value == wn


@pytest.mark.parametrize("solver, lapack_calls", [("lapack", True), ("vectorized", False)])
def test_solver_choice_reaches_the_solve(monkeypatch, solver, lapack_calls):
    """solver="lapack" calls numpy.linalg.solve on the stacked matrices (documented);
    "vectorized" does not. Both give the closed form."""
    seen = []
    real = np.linalg.solve

    def spy(a, b):
        seen.append(np.shape(a))
        return real(a, b)

    monkeypatch.setattr(np.linalg, "solve", spy)
    J, k, c, w = 0.5, 2000.0, 3.0, 37.0
    r = steady_state(oscillator(J, k, c), ONE, np.array([w, 2 * w]), 3.0, solver=solver)
    assert bool(seen) is lapack_calls
    if lapack_calls:
        assert seen[0] == (2, 1, 1)  # one stacked call: 2 variants x 1 order
    np.testing.assert_allclose(r.angle_rad[:, 0, 0],
                               3.0 * receptance(J, k, c, np.array([w, 2 * w])), rtol=1e-13)


# -- memory and work refusals (_check_size) -----------------------------------------------
def memory_bytes(N, K, n, M):
    """dctvib.limits.estimate_steady_state written out from its docstring (N n 8M < 2e6)."""
    P = max(16.0, 8.0 * M)
    return 4.0 * N * K * (16.0 * n + 24.0) + 16.0 * N * n * (M + 1.0) + 32.0 * N * n * P


def work_ops(N, K, n, M):
    """dctvib.limits.estimate_steady_state_work written out from its docstring."""
    return N * K * (n**3 + 10.0 * n**2) + 5.0 * (5e4 + 300.0 * N * n * (M + 1.0))


def test_memory_refusal_at_the_limit_names_the_engine(limit_reset):
    need = memory_bytes(1, 1, 1, 1)                       # 704 bytes
    limits.set_memory_limit(need / limits.GIB)            # exactly at the limit: accepted
    steady_state(oscillator(), ONE, 10.0)
    limits.set_memory_limit((need - 1.0) / limits.GIB)    # one byte below: refused
    with pytest.raises(InputError) as exc:
        steady_state(oscillator(), ONE, 10.0)
    assert (exc.value.field, exc.value.value) == ("engine", "one")
    assert ("an engine with 1 orders spanning 1 harmonics of its fundamental order: give "
            "fewer or commensurate orders or raise the limit") in exc.value.message


@pytest.mark.parametrize("n_speeds, field", [(2, "engine"), (3, "speed")])
def test_memory_refusal_names_engine_while_one_variant_is_half(limit_reset, n_speeds, field):
    """Two speeds: one variant is exactly half the memory (the engine is named, >=);
    three: a third (the speeds are named)."""
    need = memory_bytes(n_speeds, 1, 1, 1)
    limits.set_memory_limit((need - 1.0) / limits.GIB)
    with pytest.raises(InputError) as exc:
        steady_state(oscillator(), ONE, np.linspace(10.0, 20.0, n_speeds))
    assert exc.value.field == field
    if field == "speed":
        assert exc.value.value == f"{n_speeds} operating points (1 orders, 1 DOFs)"


@pytest.mark.parametrize("n_speeds, field", [(85, "engine"), (86, "speed")])
def test_work_refusal_names_engine_or_speeds_beside_the_half(limit_reset, n_speeds, field):
    """1 DOF, 1 order: work(N) = 250000 + 3011 N; one variant (253011) is at least half
    the work up to N = 85 (252967.5), not from N = 86 (254473)."""
    w1, wN = work_ops(1, 1, 1, 1), work_ops(n_speeds, 1, 1, 1)
    assert (w1 >= 0.5 * wN) is (field == "engine")
    limits.set_work_limit(wN - 1.0)
    with pytest.raises(InputError) as exc:
        steady_state(oscillator(), ONE, np.linspace(10.0, 20.0, n_speeds))
    assert exc.value.field == field
    if field == "speed":
        assert exc.value.value == f"{n_speeds} operating points (1 orders, 1 DOFs)"
        assert "give fewer speeds or designs or raise the limit" in exc.value.message
    else:
        assert exc.value.value == "one"


def test_work_refusal_exactly_at_the_half_names_the_engine(limit_reset):
    """10 DOFs, 5 orders spanning 15 harmonics, 3 speeds: work(1) = 5e5 is exactly half of
    work(3) = 1e6, so the engine is named."""
    assert 2.0 * work_ops(1, 5, 10, 15) == work_ops(3, 5, 10, 15) == 1e6
    net = TorsionalNetwork(name="chain10")
    for i in range(10):
        net = net.add_inertia(f"m{i}", 1.0)
    net = net.ground("g", "m0", 1000.0, 1.0)
    for i in range(1, 10):
        net = net.couple(f"k{i}", f"m{i - 1}", f"m{i}", 1000.0, 1.0)
    eng = EngineModel("five", tuple(Harmonic(o, 0.1) for o in (1.0, 2.0, 3.0, 4.0, 15.0)))
    limits.set_work_limit(1e6 - 1.0)
    with pytest.raises(InputError) as exc:
        steady_state(assemble(net.add_input("engine", "m0")), eng, np.array([1.0, 2.0, 3.0]))
    assert (exc.value.field, exc.value.value) == ("engine", "five")



@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_overflow_of_a_tiny_system_names_the_largest_column_sum():
    """Two such oscillators side by side, each grounded (K = diag(k, k)): the message
    quotes ||K||_1, the largest column sum of |K| = k, not the sum of all entries (2 k)."""
    J, k = 1e-295, 1e-295 + 1e-305
    net = (TorsionalNetwork(name="two", allow_disconnected=True)
           .add_inertia("a", J).add_inertia("b", J)
           .ground("ka", "a", k, 0.0).ground("kb", "b", k, 0.0).add_input("engine", "a"))
    with pytest.raises(InputError) as exc:
        steady_state(assemble(net), ONE, 1.0, 1e4)
    assert exc.value.field == "system"
    assert exc.value.value == f"stiffness matrix norm {k:.3g} N m/rad"
    assert f"{k:.3g}" != f"{2 * k:.3g}"
