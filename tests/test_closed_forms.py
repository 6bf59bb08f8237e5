"""Free vibration of small networks against closed-form solutions.

Every case is built with the public builder (``TorsionalNetwork``), assembled and
solved with ``modal_analysis`` (damped, state space) and ``undamped_modes``; the
results are compared with textbook formulas for the same system.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dctvib.linear import modal_analysis, undamped_modes
from dctvib.linear.modal import OSCILLATORY, OVERDAMPED, RIGID
from dctvib.model import TorsionalNetwork, assemble

TWO_PI = 2.0 * math.pi
RTOL = 1e-9


def modes(net: TorsionalNetwork):
    system = assemble(net)
    return system, modal_analysis(system), undamped_modes(system)


# --------------------------------------------------------------------------------------
# two inertias, free-free
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize(("J1", "J2", "k", "c"), [
    (0.17, 0.19, 4500.0, 4.7),
    (2.0, 0.05, 1.2e5, 0.0),
    (10.0, 3.0, 800.0, 12.0),
])
def test_two_inertia_free_free(J1, J2, k, c):
    net = (TorsionalNetwork().add_inertia("a", J1).add_inertia("b", J2)
           .couple("k", "a", "b", stiffness=k, damping=c))
    system, res, und = modes(net)
    m_eff = J1 * J2 / (J1 + J2)
    wn = math.sqrt(k * (1.0 / J1 + 1.0 / J2))
    zeta = c / (2.0 * math.sqrt(k * m_eff))
    wd = wn * math.sqrt(1.0 - zeta**2)

    assert system.n_rigid == 1
    assert list(res.kind) == [RIGID, OSCILLATORY]
    # rigid-body mode: 0 Hz, no damping, both inertias turn together
    # exact: modal_analysis sets rigid-body eigenvalues to 0 (np.where(rigid, 0.0, lam))
    assert res.frequency_hz[0] == 0.0
    assert res.undamped_frequency_hz[0] == 0.0
    assert res.damping_ratio[0] == 0.0
    np.testing.assert_allclose(np.abs(res.shape[:, 0]), [1.0, 1.0], rtol=1e-6)
    # the elastic mode
    np.testing.assert_allclose(res.undamped_frequency_hz[1], wn / TWO_PI, rtol=RTOL)
    np.testing.assert_allclose(res.frequency_hz[1], wd / TWO_PI, rtol=RTOL)
    np.testing.assert_allclose(res.damping_ratio[1], zeta, rtol=RTOL, atol=1e-15)
    np.testing.assert_allclose(res.eigenvalue[1], complex(-zeta * wn, wd), rtol=RTOL)
    # node of the mode: J1 theta1 + J2 theta2 = 0 (momentum conserved)
    s = res.shape[:, 1]
    np.testing.assert_allclose(J1 * s[0] + J2 * s[1], 0.0, atol=1e-9)
    assert np.max(np.abs(s)) == 1.0  # exact: _normalise_shapes puts 1+0j at the max entry
    # undamped eigenproblem: same frequency, 0 for the rigid mode
    np.testing.assert_allclose(und.frequency_hz, [0.0, wn / TWO_PI], rtol=RTOL, atol=0.0)
    # mass-normalised shapes
    phi = und.shape
    np.testing.assert_allclose(phi.T @ system.J @ phi, np.eye(2), atol=1e-12)


# --------------------------------------------------------------------------------------
# single grounded inertia
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize(("J", "k", "c"), [(2.0, 800.0, 10.0), (0.012, 34000.0, 0.3),
                                           (135.0, 1270.0, 25.7), (1.0, 50.0, 0.0)])
def test_grounded_single_inertia(J, k, c):
    net = TorsionalNetwork().add_inertia("a", J).ground("k", "a", stiffness=k, damping=c)
    system, res, und = modes(net)
    wn = math.sqrt(k / J)
    zeta = c / (2.0 * math.sqrt(k * J))
    wd = wn * math.sqrt(1.0 - zeta**2)
    assert system.n_rigid == 0
    np.testing.assert_allclose(system.K, [[k]], rtol=0)
    np.testing.assert_allclose(system.C, [[c]], rtol=0)
    assert res.kind[0] == OSCILLATORY
    np.testing.assert_allclose(res.undamped_frequency_hz[0], wn / TWO_PI, rtol=RTOL)
    np.testing.assert_allclose(res.damping_ratio[0], zeta, rtol=RTOL, atol=1e-15)
    np.testing.assert_allclose(res.frequency_hz[0], wd / TWO_PI, rtol=RTOL)
    np.testing.assert_allclose(und.frequency_hz[0], wn / TWO_PI, rtol=RTOL)
    assert res.shape[0, 0] == 1.0


# --------------------------------------------------------------------------------------
# overdamped: a real eigenvalue pair
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("zeta", [1.2, 2.5, 25.0])
def test_overdamped_single_inertia(zeta):
    J, k = 2.0, 800.0
    c = zeta * 2.0 * math.sqrt(k * J)
    net = TorsionalNetwork().add_inertia("a", J).ground("k", "a", stiffness=k, damping=c)
    _, res, und = modes(net)
    wn = math.sqrt(k / J)
    assert res.kind[0] == OVERDAMPED
    assert res.frequency_hz[0] == 0.0  # no oscillation
    np.testing.assert_allclose(res.undamped_frequency_hz[0], wn / TWO_PI, rtol=1e-9)
    np.testing.assert_allclose(res.damping_ratio[0], zeta, rtol=1e-9)
    assert res.damping_ratio[0] > 1.0
    # the reported eigenvalue is one of the two real roots -zeta wn +/- wn sqrt(zeta^2 - 1)
    roots = -zeta * wn + np.array([1.0, -1.0]) * wn * math.sqrt(zeta**2 - 1.0)
    assert res.eigenvalue[0].imag == 0.0
    assert np.min(np.abs(roots - res.eigenvalue[0].real)) <= 1e-9 * wn
    # damping does not enter the undamped problem
    np.testing.assert_allclose(und.frequency_hz[0], wn / TWO_PI, rtol=1e-9)


@pytest.mark.parametrize(("J", "k"), [(2.0, 800.0), (0.3, 1e4), (1.0, 1.0)])
def test_critically_damped_single_inertia(J, k):
    """zeta = 1: a double real root -w_n (defective); reported with zeta 1 and w_n."""
    c = 2.0 * math.sqrt(k * J)
    _, res, _ = modes(TorsionalNetwork().add_inertia("a", J).ground("k", "a", k, c))
    wn = math.sqrt(k / J)
    np.testing.assert_allclose(res.damping_ratio[0], 1.0, rtol=1e-6)
    np.testing.assert_allclose(res.undamped_frequency_hz[0], wn / TWO_PI, rtol=1e-6)
    assert res.frequency_hz[0] <= 1e-6 * wn
    assert res.kind[0] in (OVERDAMPED, OSCILLATORY)


def test_several_overdamped_modes_pair_their_own_roots():
    """Two decoupled overdamped oscillators and one lightly damped one (plus a free pair).

    Sorting the real roots by magnitude alone would pair the two slow roots together;
    each mode must get w_n = sqrt(k/J) and zeta = c / (2 sqrt(k J)) of its own oscillator.
    """
    osc = [("a", 1.0, 1.0, 100.0), ("b", 1.0, 100.0, 1000.0), ("c", 2.0, 400.0, 300.0),
           ("d", 0.5, 5000.0, 2.0)]
    net = TorsionalNetwork(allow_disconnected=True)
    for name, J, k, c in osc:
        net = net.add_inertia(name, J).ground(f"k_{name}", name, stiffness=k, damping=c)
    net = net.add_inertia("e", 1.0).add_inertia("f", 3.0).couple("k_ef", "e", "f", 30.0, 0.5)
    _, res, und = modes(net)

    expected = sorted([(math.sqrt(k / J), c / (2 * math.sqrt(k * J))) for _, J, k, c in osc]
                      + [(0.0, 0.0),
                         (math.sqrt(30.0 * (1 + 1 / 3.0)),
                          0.5 / (2 * math.sqrt(30.0 * 0.75)))])
    wn = np.array([e[0] for e in expected])
    zeta = np.array([e[1] for e in expected])
    np.testing.assert_allclose(res.undamped_frequency_hz, wn / TWO_PI, rtol=1e-8)
    np.testing.assert_allclose(res.damping_ratio, zeta, rtol=1e-8)
    np.testing.assert_allclose(und.frequency_hz, wn / TWO_PI, rtol=1e-8)
    assert list(res.kind) == [RIGID if z == 0 else (OVERDAMPED if z > 1 else OSCILLATORY)
                              for z in zeta]
    assert np.all(res.frequency_hz[res.kind != OSCILLATORY] == 0.0)
    # each overdamped mode's shape lives on its own inertia only
    for m in np.flatnonzero(res.kind == OVERDAMPED):
        mag = np.abs(res.shape[:, m])
        assert np.sort(mag)[-2] <= 1e-9


def test_all_real_eigenvalues_do_not_crash():
    """A system whose state matrix has only real eigenvalues (real eigenvectors)."""
    net = TorsionalNetwork().add_inertia("a", 2.0).ground("k", "a", stiffness=800.0,
                                                           damping=200.0)
    res = modal_analysis(assemble(net))
    assert np.iscomplexobj(res.shape)
    assert res.shape[0, 0] == 1.0
    assert np.all(np.isfinite(res.damping_ratio))


# --------------------------------------------------------------------------------------
# three equal inertias
# --------------------------------------------------------------------------------------
def test_three_inertia_free_free_chain():
    J, k = 0.4, 2500.0
    net = (TorsionalNetwork().add_inertia("a", J).add_inertia("b", J).add_inertia("c", J)
           .couple("k1", "a", "b", k).couple("k2", "b", "c", k))
    _, res, und = modes(net)
    expected = np.sqrt([0.0, k / J, 3.0 * k / J]) / TWO_PI
    np.testing.assert_allclose(res.frequency_hz, expected, rtol=RTOL, atol=0.0)
    np.testing.assert_allclose(und.frequency_hz, expected, rtol=RTOL, atol=0.0)
    assert list(res.kind) == [RIGID, OSCILLATORY, OSCILLATORY]
    np.testing.assert_allclose(res.damping_ratio, 0.0, atol=1e-12)
    # shapes: (1, 1, 1), (1, 0, -1), (1, -2, 1) scaled so the largest entry is 1
    np.testing.assert_allclose(res.shape[:, 0].real, [1, 1, 1], atol=1e-7)
    s2 = res.shape[:, 1].real
    np.testing.assert_allclose(s2 / s2[0], [1, 0, -1], atol=1e-9)
    np.testing.assert_allclose(res.shape[:, 2].real, [-0.5, 1, -0.5], atol=1e-9)


def test_three_inertia_fixed_free_chain():
    """ground -k- J -k- J -k- J (fixed-free, equal elements):
    w_r = 2 sqrt(k/J) sin((2r - 1) pi / 14)."""
    J, k = 0.3, 1200.0
    net = (TorsionalNetwork().add_inertia("a", J).add_inertia("b", J).add_inertia("c", J)
           .ground("k0", "a", k).couple("k1", "a", "b", k).couple("k2", "b", "c", k))
    _, res, und = modes(net)
    r = np.arange(1, 4)
    expected = 2.0 * np.sqrt(k / J) * np.sin((2 * r - 1) * np.pi / 14.0) / TWO_PI
    np.testing.assert_allclose(res.frequency_hz, expected, rtol=RTOL)
    np.testing.assert_allclose(und.frequency_hz, expected, rtol=RTOL)
    assert np.all(res.kind == OSCILLATORY)


# --------------------------------------------------------------------------------------
# geared systems: reflected inertia i^2 J and reflected stiffness i^2 k
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("i", [2.7, 0.35, -1.8])
def test_geared_pair_spring_on_reference(i):
    """Spring to ground on A, B geared to A (theta_B = i theta_A): w^2 = k / (J_A + i^2 J_B)."""
    JA, JB, k = 0.05, 0.8, 3000.0
    net = (TorsionalNetwork().add_inertia("A", JA).add_inertia("B", JB)
           .gear("g", "B", "A", i).ground("k", "A", k))
    system, res, und = modes(net)
    assert system.dofs == ("A",)
    # T^T J T of two scalars: a couple of roundings each side, 1e-14 is ~45 ulp
    np.testing.assert_allclose(system.J, [[JA + i**2 * JB]], rtol=1e-14)
    w = math.sqrt(k / (JA + i**2 * JB))
    np.testing.assert_allclose(res.frequency_hz[0], w / TWO_PI, rtol=RTOL)
    np.testing.assert_allclose(und.frequency_hz[0], w / TWO_PI, rtol=RTOL)
    # the gear constraint's entries are the ratio itself (no arithmetic): 1e-15 ~ 4 ulp
    np.testing.assert_allclose(system.T[:, 0], [1.0, i], rtol=1e-15)


@pytest.mark.parametrize("i", [2.7, 0.35, -1.8])
def test_geared_pair_spring_on_follower(i):
    """Spring to ground on the geared node A (theta_A = i theta_B): w^2 = i^2 k / (J_B + i^2 J_A),
    i.e. k / (J_A + J_B / i^2) seen from A."""
    JA, JB, k = 0.05, 0.8, 3000.0
    net = (TorsionalNetwork().add_inertia("A", JA).add_inertia("B", JB)
           .gear("g", "A", "B", i).ground("k", "A", k))
    system, res, und = modes(net)
    assert system.dofs == ("B",)
    # T^T K T of a scalar: two roundings each side, 1e-14 is ~45 ulp
    np.testing.assert_allclose(system.K, [[i**2 * k]], rtol=1e-14)
    w = math.sqrt(i**2 * k / (JB + i**2 * JA))
    np.testing.assert_allclose(w, math.sqrt(k / (JA + JB / i**2)), rtol=1e-14)
    np.testing.assert_allclose(res.frequency_hz[0], w / TWO_PI, rtol=RTOL)
    np.testing.assert_allclose(und.frequency_hz[0], w / TWO_PI, rtol=RTOL)


@pytest.mark.parametrize("i", [3.9, 0.69, -2.0])
def test_geared_free_free_two_inertia(i):
    """J1 -k,c- A, A = i * B: a two-inertia chain with J2 = J_A + J_B / i^2 seen from A."""
    J1, JA, JB, k, c = 0.17, 0.0024, 0.014, 12800.0, 3.0
    net = (TorsionalNetwork().add_inertia("e", J1).add_inertia("A", JA).add_inertia("B", JB)
           .gear("g", "A", "B", i).couple("k", "e", "A", k, c))
    system, res, _ = modes(net)
    J2 = JA + JB / i**2
    m_eff = J1 * J2 / (J1 + J2)
    wn = math.sqrt(k / m_eff)
    zeta = c / (2 * math.sqrt(k * m_eff))
    assert system.n_rigid == 1
    assert res.frequency_hz[0] == 0.0 and res.kind[0] == RIGID
    np.testing.assert_allclose(res.undamped_frequency_hz[1], wn / TWO_PI, rtol=RTOL)
    np.testing.assert_allclose(res.damping_ratio[1], zeta, rtol=1e-8)
    np.testing.assert_allclose(res.frequency_hz[1], wn * math.sqrt(1 - zeta**2) / TWO_PI,
                               rtol=RTOL)
    # rigid-body shape: B turns 1/i times e
    s = res.shape[:, 0]
    np.testing.assert_allclose(s[1] / s[0], 1.0 / i, rtol=1e-6)


# --------------------------------------------------------------------------------------
# rigid-body modes
# --------------------------------------------------------------------------------------
def test_rigid_body_modes_are_zero_hz():
    """Two free sub-systems and one grounded: exactly two rigid modes at 0 Hz."""
    net = (TorsionalNetwork(allow_disconnected=True)
           .add_inertia("a", 1.0).add_inertia("b", 2.0).couple("kab", "a", "b", 500.0, 1.0)
           .add_inertia("c", 0.5).add_inertia("d", 0.7).add_inertia("x", 0.6)
           .gear("g", "d", "c", 1.5).couple("kdx", "d", "x", 800.0, 2.0)
           .add_inertia("e", 0.3).ground("ke", "e", 900.0, 0.4))
    system, res, und = modes(net)
    assert system.n_rigid == 2
    assert system.n == 5
    assert list(res.kind).count(RIGID) == 2
    rigid = res.kind == RIGID
    assert np.all(res.frequency_hz[rigid] == 0.0)
    assert np.all(res.undamped_frequency_hz[rigid] == 0.0)
    assert np.all(res.damping_ratio[rigid] == 0.0)
    assert np.all(res.frequency_hz[~rigid] > 0.1)
    assert np.all(und.frequency_hz[:2] == 0.0)
    assert np.all(und.frequency_hz[2:] > 0.1)


def test_gear_only_network_is_one_rigid_mode():
    net = TorsionalNetwork().add_inertia("a", 2.0).add_inertia("b", 1.0).gear("g", "b", "a", 2.0)
    system, res, und = modes(net)
    assert system.n == 1 and system.n_rigid == 1
    np.testing.assert_allclose(system.J, [[2.0 + 4.0 * 1.0]])
    assert res.kind[0] == RIGID and res.frequency_hz[0] == 0.0
    assert und.frequency_hz[0] == 0.0


def test_shaft_in_parallel_with_a_gear_mesh_locks_the_rigid_mode():
    """A shaft between two nodes geared with i != 1 (a tie-up loop) has no rigid-body mode:
    its twist is (i - 1) theta, a spring to ground in effect: w^2 = (i-1)^2 k / (J_c + i^2 J_d)."""
    i, Jc, Jd, k = 1.5, 0.5, 0.7, 800.0
    net = (TorsionalNetwork().add_inertia("c", Jc).add_inertia("d", Jd)
           .gear("g", "d", "c", i).couple("k", "c", "d", k))
    _, res, und = modes(net)
    w = math.sqrt((i - 1) ** 2 * k / (Jc + i**2 * Jd))
    assert list(res.kind) == [OSCILLATORY]
    np.testing.assert_allclose(res.frequency_hz[0], w / TWO_PI, rtol=RTOL)
    np.testing.assert_allclose(und.frequency_hz[0], w / TWO_PI, rtol=RTOL)
