"""Modal-analysis tests added after the mutation run of dctvib.linear.modal (issue 15,
tools/mutation-modal-verdicts.md); every expectation is written out here: closed forms of
1- and 2-DOF systems, invariants (mass normalisation, rigid rotations), the state matrix
typed out by hand."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from dctvib.errors import SolverError
from dctvib.linear import modal_analysis, undamped_modes
from dctvib.linear.modal import OSCILLATORY, OVERDAMPED, RIGID
from dctvib.model import TorsionalNetwork, assemble

TWO_PI = 2.0 * math.pi


# --------------------------------------------------------------------------------------
# the refusal of an eigenvalue lost to round-off (_eig_deflated)
# --------------------------------------------------------------------------------------
def _stiff_damper(j, c, k=1.0, name="stiff damper"):
    """One inertia j (kg m^2) grounded by a spring k (N m/rad) and a damper c (N m s/rad)."""
    return assemble(TorsionalNetwork(name=name).add_inertia("a", j)
                    .ground("g", "a", stiffness=k, damping=c))


def _skip_unless_lost():
    """The precondition of the two tests below: this LAPACK returns the slow root of
    A = [[0, 1], [-1e7, -1e14]] as exactly 0 (lost); one that resolved it would need no
    refusal, so the tests would not apply."""
    ev = np.linalg.eigvals(np.array([[0.0, 1.0], [-1e7, -1e14]]))
    slow = ev[np.argmin(np.abs(ev))]
    if not (slow.imag == 0.0 and slow.real == 0.0):
        pytest.skip(f"this LAPACK resolves the slow root ({slow!r})")


def test_an_eigenvalue_lost_to_round_off_is_refused_naming_the_system():
    """j = 1e-7, c = 1e7, k = 1: A = [[0, 1], [-1e7, -1e14]] has the roots -1e14 and
    -k / c = -1e-7, 21 decades below the largest, far beyond double precision (eig returns
    it as exactly 0, checked here on A typed out): the analysis refuses, naming the system,
    with max |A| = c / j = 1e14 1/s in the message."""
    _skip_unless_lost()
    with pytest.raises(SolverError) as exc:
        modal_analysis(_stiff_damper(1e-7, 1e7))
    assert exc.value.field == "modal"
    assert exc.value.value == "stiff damper"
    assert exc.value.message == (
        "an eigenvalue is too small to resolve against the largest (1e+14 1/s): the "
        "parameters span too many decades for a meaningful modal analysis in double "
        "precision")


def test_an_eigenvalue_lost_to_round_off_is_refused_naming_the_variant():
    """A (2, 3) batch of the system above in which only variant (1, 1) has j = 1e-7 and
    c = 1e7 (the others j = 1, c = 1, k = 1: an ordinary damped pair): the refusal names
    that variant by its batch index and quotes the largest |A| of the batch, 1e14 1/s."""
    _skip_unless_lost()
    j = np.ones((2, 3))
    c = np.ones((2, 3))
    j[1, 1], c[1, 1] = 1e-7, 1e7
    s = _stiff_damper(j, c)
    assert s.batch_shape == (2, 3)
    with pytest.raises(SolverError) as exc:
        modal_analysis(s)
    assert exc.value.field == "variant"
    assert exc.value.value == [1, 1]
    assert "(1e+14 1/s)" in exc.value.message
    # without the bad variant the batch solves: each variant is w_n = 1 rad/s, zeta = 0.5
    j[1, 1], c[1, 1] = 1.0, 1.0
    m = modal_analysis(_stiff_damper(j, c))
    np.testing.assert_allclose(m.undamped_frequency_hz, 1.0 / TWO_PI, rtol=1e-12)
    np.testing.assert_allclose(m.damping_ratio, 0.5, rtol=1e-12)


# --------------------------------------------------------------------------------------
# systems with rigid modes only (_eig_deflated, m == 0)
# --------------------------------------------------------------------------------------
def _dampers_only(c):
    """Three inertias joined by dampers (N m s/rad) without springs: no stiff coupling,
    so every mode is a rigid rotation and each DOF may turn alone."""
    return assemble(TorsionalNetwork(name="dampers").add_inertia("a", 1.0)
                    .add_inertia("b", 2.0).add_inertia("c", 3.0)
                    .couple("ab", "a", "b", 0.0, c).couple("bc", "b", "c", 0.0, 2.0))


def _assert_dof_rotations(shape):
    """The 3 x 3 mode shapes are the rotations of the single DOFs (a permutation of I)."""
    z = np.asarray(shape)
    assert z.shape == (3, 3)
    assert np.all(z.imag == 0)
    assert np.all(np.sum(z.real == 1.0, axis=0) == 1)  # one DOF a mode turns, ...
    assert np.sum(z.real == 0.0) == 6  # ... the others stand still, ...
    assert sorted(np.argmax(z.real, axis=0)) == [0, 1, 2]  # ... a different DOF each


def test_a_system_without_springs_has_the_single_dof_rotations_as_modes():
    """Three rigid modes, 0 Hz, no damping ratio; their shapes are the three DOFs turning
    one at a time (no spring couples them), each exactly 1 on its DOF and 0 elsewhere.
    (Three, not two: with an even number of rigid modes the shapes repeat, bug B1 in
    tools/mutation-modal-verdicts.md.)"""
    m = modal_analysis(_dampers_only(1.0))
    assert list(m.kind) == [RIGID] * 3
    assert np.all(m.frequency_hz == 0) and np.all(m.undamped_frequency_hz == 0)
    assert np.all(m.damping_ratio == 0) and np.all(m.eigenvalue == 0)
    _assert_dof_rotations(m.shape)


def test_a_batch_without_springs_has_the_single_dof_rotations_in_every_variant():
    """The same for a batch of two damper values: each variant on its own."""
    m = modal_analysis(_dampers_only(np.array([1.0, 5.0])))
    assert m.shape.shape == (2, 3, 3)
    for i in range(2):
        assert list(m.kind[i]) == [RIGID] * 3
        _assert_dof_rotations(m.shape[i])


# --------------------------------------------------------------------------------------
# two overdamped modes of one coupled chain (_pair_overdamped)
# --------------------------------------------------------------------------------------
def test_two_coupled_overdamped_modes_pair_their_own_roots():
    """Ground -k1- j1 -k2- j2 with stiffness-proportional damping c_i = b k_i, b = 1 s:
    C = b K, so the damped modes are the undamped ones, w^2 the roots of
    j1 j2 w^4 - (j1 k2 + j2 (k1 + k2)) w^2 + k1 k2 = 0 and zeta = b w / 2 (2.0 and 6.3,
    both overdamped). The slow roots of the two modes (-1.07 and -1.01 1/s) lie closer to
    each other than to their own fast roots (-14.6, -158 1/s), and the shapes of the two
    modes are not orthogonal (J != I): only pairing by shape gives each mode its own
    roots. The reported eigenvalue of an overdamped mode is its slow root
    -zeta w + w sqrt(zeta^2 - 1), as for a single overdamped mode."""
    j1, j2, k1, k2, b = 1.0, 2.0, 100.0, 50.0, 1.0
    net = (TorsionalNetwork(name="chain").add_inertia("a", j1).add_inertia("b", j2)
           .ground("k1", "a", k1, b * k1).couple("k2", "a", "b", k2, b * k2))
    m = modal_analysis(assemble(net))
    p = (j1 * k2 + j2 * (k1 + k2)) / (j1 * j2)
    q = k1 * k2 / (j1 * j2)
    w = np.sqrt([(p - math.sqrt(p * p - 4 * q)) / 2, (p + math.sqrt(p * p - 4 * q)) / 2])
    zeta = b * w / 2
    slow = -zeta * w + w * np.sqrt(zeta**2 - 1)
    assert list(m.kind) == [OVERDAMPED, OVERDAMPED]
    assert np.all(m.frequency_hz == 0)
    # 2 x 2 eigenproblem, roots of O(1..100): 1e-10 relative
    np.testing.assert_allclose(m.undamped_frequency_hz, w / TWO_PI, rtol=1e-10)
    np.testing.assert_allclose(m.damping_ratio, zeta, rtol=1e-10)
    assert np.all(m.eigenvalue.imag == 0)
    # the slow root is a difference of close numbers (-84 + 83 for mode 2): 1e-8 relative
    np.testing.assert_allclose(m.eigenvalue.real, slow, rtol=1e-8)
    # with C = b K both roots of a mode share the undamped shape: K phi = w^2 J phi
    K = np.array([[k1 + k2, -k2], [-k2, k2]])
    J = np.diag([j1, j2])
    for i in range(2):
        phi = m.shape[:, i].real
        np.testing.assert_allclose(K @ phi, w[i] ** 2 * J @ phi, rtol=0,
                                   atol=1e-9 * w[i] ** 2)


# --------------------------------------------------------------------------------------
# undamped_modes
# --------------------------------------------------------------------------------------
def _chain(ja=1.0, jb=2.0, ka=100.0, kb=50.0):
    """Ground -ka- ja -kb- jb (kg m^2, N m/rad), undamped."""
    return assemble(TorsionalNetwork(name="chain").add_inertia("a", ja).add_inertia("b", jb)
                    .ground("ka", "a", ka, 0.0).couple("kb", "a", "b", kb, 0.0))


def test_undamped_modes_of_single_precision_matrices_are_solved_in_double():
    """J and K handed over in float32 (values 1, 2, 150, -50, 50: exact in float32) give
    the double-precision closed-form frequencies of the chain and J-orthonormal shapes,
    not single-precision ones (a float32 Cholesky factor would be off by ~1e-8)."""
    s = _chain()
    s32 = dataclasses.replace(s, J=np.asarray(s.J, np.float32), K=np.asarray(s.K, np.float32))
    u = undamped_modes(s32)
    p, q = (1.0 * 50 + 2.0 * 150) / 2.0, 100.0 * 50 / 2.0
    w = np.sqrt([(p - math.sqrt(p * p - 4 * q)) / 2, (p + math.sqrt(p * p - 4 * q)) / 2])
    # 2 x 2 problem in double precision: 1e-13 relative
    np.testing.assert_allclose(u.frequency_hz, w / TWO_PI, rtol=1e-13)
    phi = np.asarray(u.shape)
    np.testing.assert_allclose(phi.T @ np.asarray(s.J) @ phi, np.eye(2), rtol=0, atol=1e-13)


def test_undamped_rigid_shapes_of_three_free_pairs_are_mass_normalised():
    """Three free pairs of different inertias (so R^T J R is a full 3 x 3 matrix for any
    orthonormal null-space basis R): phi_r^T J phi_r = I, K phi_r = 0, and the elastic
    frequencies are sqrt(k (1/ja + 1/jb)) / 2 pi of each pair."""
    pairs = (("a", "b", 1.0, 2.0, 1000.0), ("c", "d", 3.0, 0.5, 600.0),
             ("e", "f", 0.2, 7.0, 50.0))
    net = TorsionalNetwork(name="three pairs", allow_disconnected=True)
    for x, y, jx, jy, k in pairs:
        net = net.add_inertia(x, jx).add_inertia(y, jy).couple(x + y, x, y, k, 0.0)
    s = assemble(net)
    u = undamped_modes(s)
    J, K = np.asarray(s.J), np.asarray(s.K)
    phi = np.asarray(u.shape)
    phi_r = phi[:, :3]
    # O(1) entries: 1e-12
    np.testing.assert_allclose(phi_r.T @ J @ phi_r, np.eye(3), rtol=0, atol=1e-12)
    np.testing.assert_allclose(K @ phi_r, 0.0, rtol=0, atol=1e-9)
    np.testing.assert_allclose(phi.T @ J @ phi, np.eye(6), rtol=0, atol=1e-12)
    want = sorted(math.sqrt(k * (1 / jx + 1 / jy)) for _, _, jx, jy, k in pairs)
    np.testing.assert_allclose(u.frequency_hz[:3], 0.0, atol=0)
    np.testing.assert_allclose(u.frequency_hz[3:], np.array(want) / TWO_PI, rtol=1e-12)


def test_undamped_frequencies_clip_negative_round_off_to_zero():
    """Ground -1e-12- ja=1 -1e12- jb=3 (N m/rad, kg m^2): the soft mode (w^2 = 1e-12 / 4)
    is 24 decades below the stiff one, whose round-off (eps * 1.3e12 ~ 3e-4) swamps it:
    its computed w^2 may come out negative and must give 0 Hz, not NaN; the stiff mode is
    sqrt(1e12 (1 + 1/3)) / 2 pi."""
    u = undamped_modes(_chain(ka=1e-12, kb=1e12, ja=1.0, jb=3.0))
    f = np.asarray(u.frequency_hz)
    assert np.all(np.isfinite(f)) and np.all(f >= 0)
    assert f[0] <= math.sqrt(1e-15 * 1e12 * (1 + 1 / 3)) / TWO_PI  # round-off level
    # the stiff mode, relative round-off of the eigenproblem: 1e-12
    np.testing.assert_allclose(f[1], math.sqrt(1e12 * (1 + 1 / 3.0)) / TWO_PI, rtol=1e-12)


# --------------------------------------------------------------------------------------
# modal_analysis: slow modes (thresholds are relative to each eigenvalue, not absolute)
# --------------------------------------------------------------------------------------
def _oscillator(j, k, c, name="oscillator"):
    return assemble(TorsionalNetwork(name=name).add_inertia("a", j)
                    .ground("g", "a", stiffness=k, damping=c))


def test_a_very_slow_lightly_damped_oscillator_is_oscillatory():
    """j = 1, k = 1e-14, c = 1e-8: w_n = sqrt(k / j) = 1e-7 rad/s, zeta = c / (2 sqrt(k j))
    = 0.05, w_d = w_n sqrt(1 - zeta^2): the real/complex decision and the damping ratio
    are relative to the eigenvalue itself, so a slow mode is a mode like any other."""
    m = modal_analysis(_oscillator(1.0, 1e-14, 1e-8))
    wn, zeta = 1e-7, 0.05
    assert list(m.kind) == [OSCILLATORY]
    # 2 x 2 eigenproblem: 1e-10 relative
    np.testing.assert_allclose(m.undamped_frequency_hz, wn / TWO_PI, rtol=1e-10)
    np.testing.assert_allclose(m.damping_ratio, zeta, rtol=1e-10)
    np.testing.assert_allclose(m.frequency_hz, wn * math.sqrt(1 - zeta**2) / TWO_PI,
                               rtol=1e-10)
    np.testing.assert_allclose(m.eigenvalue, -zeta * wn + 1j * wn * math.sqrt(1 - zeta**2),
                               rtol=1e-10)


def test_a_slow_overdamped_oscillator_keeps_its_own_w_n_and_zeta():
    """j = 1, k = 0.01, c = 1: w_n = 0.1 rad/s (below 1) and zeta = c / (2 sqrt(k j)) = 5;
    roots -zeta w_n +/- w_n sqrt(zeta^2 - 1), the slow one reported."""
    m = modal_analysis(_oscillator(1.0, 0.01, 1.0))
    wn, zeta = 0.1, 5.0
    assert list(m.kind) == [OVERDAMPED]
    np.testing.assert_allclose(m.undamped_frequency_hz, wn / TWO_PI, rtol=1e-10)
    np.testing.assert_allclose(m.damping_ratio, zeta, rtol=1e-10)
    assert m.frequency_hz[0] == 0.0
    # the slow root -0.5 + 0.4899 is a difference of close numbers: 1e-8 relative
    np.testing.assert_allclose(m.eigenvalue.real, -zeta * wn + wn * math.sqrt(zeta**2 - 1),
                               rtol=1e-8)


def test_an_undamped_chain_has_no_negative_damping_ratio():
    """Ground -14- 8.29 -58555- 4.15 -4906- 5.54 (N m/rad, kg m^2), no damper: C = 0, so
    every eigenvalue is +/- i w and zeta = 0; the eigensolver's round-off (here it puts
    the real parts of all three pairs slightly on the positive side, zeta ~ -1e-17 to
    -5e-15) must not show as negative damping. w_n is that of the undamped problem
    (another code path, the symmetric eigenproblem)."""
    net = (TorsionalNetwork(name="undamped").add_inertia("a", 8.29).add_inertia("b", 4.15)
           .add_inertia("c", 5.54).ground("k0", "a", 14.0, 0.0)
           .couple("k1", "a", "b", 58555.0, 0.0).couple("k2", "b", "c", 4906.0, 0.0))
    s = assemble(net)
    m = modal_analysis(s)
    zeta = np.asarray(m.damping_ratio)
    assert np.all(zeta >= 0.0)
    assert np.all(zeta <= 1e-12)  # round-off only: 1e-16 |A| / |lambda| at most ~1e-13
    # eigenvalues spanning ~2 decades: 1e-10 relative
    np.testing.assert_allclose(m.undamped_frequency_hz, undamped_modes(s).frequency_hz,
                               rtol=1e-10)


def test_every_mode_of_a_non_proportionally_damped_chain_is_an_eigenpair():
    """Ground -(k1 = 100, c1 = 30)- j1 = 1 -(k2 = 50, c2 = 0.5)- j2 = 2: one oscillatory
    and one overdamped mode (roots -4.96 and -24.4 1/s, whose shapes differ since C is not
    proportional to K or J). Each reported (lambda, shape) solves
    (lambda^2 J + lambda C + K) phi = 0, with J, C, K typed out here."""
    net = (TorsionalNetwork(name="nonprop").add_inertia("a", 1.0).add_inertia("b", 2.0)
           .ground("k1", "a", 100.0, 30.0).couple("k2", "a", "b", 50.0, 0.5))
    m = modal_analysis(assemble(net))
    J = np.diag([1.0, 2.0])
    C = np.array([[30.5, -0.5], [-0.5, 0.5]])
    K = np.array([[150.0, -50.0], [-50.0, 50.0]])
    assert sorted(m.kind) == [OSCILLATORY, OVERDAMPED]
    for i in range(2):
        lam, phi = m.eigenvalue[i], m.shape[:, i]
        scale = (abs(lam) ** 2 * 2.0 + abs(lam) * 31.0 + 200.0) * np.linalg.norm(phi)
        # backward-stable eigensolver on a 4 x 4 matrix: residual 1e-12 of the scale
        assert np.linalg.norm((lam**2 * J + lam * C + K) @ phi) <= 1e-12 * scale
    # the overdamped mode reports its slow root, -4.958 1/s, not the fast one, -24.4 1/s
    od = int(np.flatnonzero(m.kind == OVERDAMPED)[0])
    assert -6.0 < m.eigenvalue[od].real < -4.0


def test_eigenvalues_that_do_not_form_modes_are_refused(monkeypatch):
    """Fault injection: an eigensolver that returns two lower-half-plane eigenvalues for a
    1-DOF system (no upper one, no real pair: no mode can be formed) makes the analysis
    refuse naming the system, instead of returning an invalid mode."""

    def bad_eig(a):
        return np.array([-1.0 - 5.0j, -2.0 - 3.0j]), np.eye(2, dtype=complex)

    s = _oscillator(1.0, 25.0, 1.0, name="osc")
    monkeypatch.setattr(np.linalg, "eig", bad_eig)
    with pytest.raises(SolverError) as exc:
        modal_analysis(s)
    assert (exc.value.field, exc.value.value) == ("modal", "osc")
    assert exc.value.message == "eigenvalues could not be sorted into modes (defective system?)"


def test_modes_of_equal_w_n_are_ordered_by_damped_frequency():
    """Two decoupled oscillators of equal w_n = sqrt(16 / 1) = 4 rad/s, c = 4 (zeta 0.5,
    oscillatory) and c = 10 (zeta 1.25, overdamped): both w_n come out equal (to the last
    bit on x86-64 LAPACK), and the modes are in lexicographic order of (w_n, w_d), so the
    overdamped one (w_d = 0) cannot come after the oscillatory one of the same w_n."""
    net = (TorsionalNetwork(name="tie", allow_disconnected=True).add_inertia("a", 1.0)
           .add_inertia("b", 1.0).ground("ga", "a", 16.0, 4.0).ground("gb", "b", 16.0, 10.0))
    m = modal_analysis(assemble(net))
    np.testing.assert_allclose(m.undamped_frequency_hz, 4.0 / TWO_PI, rtol=1e-12)
    key = list(zip(m.undamped_frequency_hz.tolist(), m.frequency_hz.tolist(), strict=True))
    assert key == sorted(key)
    by_kind = dict(zip(m.kind.tolist(), m.damping_ratio.tolist(), strict=True))
    np.testing.assert_allclose([by_kind[OSCILLATORY], by_kind[OVERDAMPED]], [0.5, 1.25],
                               rtol=1e-12)


# --------------------------------------------------------------------------------------
# rigid_basis through the analyses
# --------------------------------------------------------------------------------------
def test_undamped_modes_of_a_system_without_springs_are_mass_normalised_rotations():
    """Three inertias (1, 2, 3 kg m^2) joined by dampers only: three rigid modes, exactly
    0 Hz, J-orthonormal (phi^T J phi = I; J is diagonal, so phi = diag(1 / sqrt(j)))."""
    s = _dampers_only(1.0)
    u = undamped_modes(s)
    assert np.all(np.asarray(u.frequency_hz) == 0.0)
    phi = np.asarray(u.shape)
    # O(1) entries: 1e-12
    np.testing.assert_allclose(phi.T @ np.asarray(s.J) @ phi, np.eye(3), rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.abs(phi), np.diag(1 / np.sqrt([1.0, 2.0, 3.0])), rtol=0,
                               atol=1e-12)


def test_a_batch_whose_number_of_rigid_modes_changes_is_refused():
    """A gear tie-up: a and b coupled directly and through a rigid mesh g = i a.
    D = [[-1, 1], [-i, 1]]: for i = 1 the two rows agree (rank 1: the pair turns freely,
    one rigid mode), for i = 2 the loop locks it (rank 2: none). A batch over i = (1, 2)
    cannot be solved in one call: both analyses refuse, naming the counts 0 and 1."""
    net = (TorsionalNetwork(name="tie-up").add_inertia("a", 1.0).add_inertia("b", 2.0)
           .add_inertia("g", 0.5).gear("m", "g", "a", np.array([1.0, 2.0]))
           .couple("ab", "a", "b", 100.0, 0.0).couple("gb", "g", "b", 50.0, 0.0))
    s = assemble(net)
    for analysis in (modal_analysis, undamped_modes):
        with pytest.raises(SolverError) as exc:
            analysis(s)
        assert (exc.value.field, exc.value.value) == ("rigid_modes", [0, 1])
        assert exc.value.message == "the number of rigid-body modes differs across the batch"
    # each ratio alone is fine: one 0 Hz mode for i = 1, none for i = 2
    for i, n0 in ((1.0, 1), (2.0, 0)):
        one = assemble(net.with_gear("m", ratio=i))
        assert int(np.sum(np.asarray(undamped_modes(one).frequency_hz) == 0.0)) == n0


def test_meshes_whose_ratios_agree_to_round_off_are_one_tie_up():
    """a drives g and h through rigid meshes of ratio 3000 and 3000 (1 + 1e-12); g and h
    are coupled to b (100 and 50 N m/rad). Both rows of D are (-3000, 1) up to 1e-12
    relative, below the rank tolerance (1e-10 of the largest singular value, 4243): one
    tie-up, so the pair keeps its rigid mode (0 Hz) and the elastic one is
    w^2 = (k1 + k2) (i^2 / J_a + 1 / j_b), J_a = 1 + 2 i^2 1e-6 kg m^2."""
    i = 3000.0
    net = (TorsionalNetwork(name="twin meshes").add_inertia("a", 1.0).add_inertia("b", 2.0)
           .add_inertia("g", 1e-6).add_inertia("h", 1e-6).gear("mg", "g", "a", i)
           .gear("mh", "h", "a", i * (1 + 1e-12))
           .couple("gb", "g", "b", 100.0, 0.0).couple("hb", "h", "b", 50.0, 0.0))
    s = assemble(net)
    ja = 1.0 + 2 * i**2 * 1e-6
    want = math.sqrt(150.0 * (i**2 / ja + 1 / 2.0)) / TWO_PI
    u = undamped_modes(s)
    assert u.frequency_hz[0] == 0.0
    # the ratios' 1e-12 mismatch and the 2 x 2 problem: 1e-9 relative
    np.testing.assert_allclose(u.frequency_hz[1], want, rtol=1e-9)
    m = modal_analysis(s)
    assert list(m.kind) == [RIGID, OSCILLATORY]
    np.testing.assert_allclose(m.undamped_frequency_hz[1], want, rtol=1e-9)


def test_a_spring_across_a_one_to_one_mesh_carries_no_twist():
    """g = 1.0 a through a rigid mesh and a spring between g and a: its relative-angle row
    is 0 (no twist can load it), so the single DOF a is free: one rigid mode, 0 Hz."""
    net = (TorsionalNetwork(name="spring on a 1:1 mesh").add_inertia("a", 1.0)
           .add_inertia("g", 0.5).gear("m", "g", "a", 1.0).couple("ga", "g", "a", 100.0, 0.0))
    s = assemble(net)
    assert np.all(np.asarray(s.D) == 0)
    assert np.asarray(undamped_modes(s).frequency_hz).tolist() == [0.0]
    m = modal_analysis(s)
    assert list(m.kind) == [RIGID] and m.undamped_frequency_hz[0] == 0.0


def test_the_rank_of_each_variant_is_judged_on_its_own_scale():
    """The twin meshes above in a batch with a second variant of ratios 1 and 1 + 1e-8:
    there the rows (-1, 1) and (-(1 + 1e-8), 1) differ by 1e-8, 100 times the tolerance
    of that variant's own scale (1e-10 x 2), so its loop locks (no rigid mode), while the
    first variant keeps one: the batch is refused, naming the counts 0 and 1 (a tolerance
    taken from the largest variant, 4e-7, would call both variants free)."""
    i = np.array([3000.0, 1.0])
    net = (TorsionalNetwork(name="twin meshes").add_inertia("a", 1.0).add_inertia("b", 2.0)
           .add_inertia("g", 1e-6).add_inertia("h", 1e-6).gear("mg", "g", "a", i)
           .gear("mh", "h", "a", i * np.array([1 + 1e-12, 1 + 1e-8]))
           .couple("gb", "g", "b", 100.0, 0.0).couple("hb", "h", "b", 50.0, 0.0))
    with pytest.raises(SolverError) as exc:
        undamped_modes(assemble(net))
    assert (exc.value.field, exc.value.value) == ("rigid_modes", [0, 1])
