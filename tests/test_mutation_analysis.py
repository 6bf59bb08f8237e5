"""Analysis-layer tests added after the mutation run of 2026-12-17 (tools/mutation.sh,
CONTRIBUTING.md "Mutation testing"); expectations written out here."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.linear.dynamic_stiffness import AMPLIFICATION_LIMIT, solve_chunk


def test_resonance_flag_uses_the_norm_bound_by_hand():
    """Two decoupled DOFs at w = 50 rad/s: j = (4, 1) kg m^2, c = (0, 200) N m s/rad,
    k = (1e4 + d, 0) N m/rad, forcing (1, 0). Z_11 = k_1 - w^2 j_1 = d exactly (2500 * 4 =
    1e4), so x_1 = 1 / d and the test ratio is ||Z||_1 ||x||_1 / ||F||_1 with the bound
    ||K|| + w^2 ||J|| + w ||C|| = 1e4 + 1e4 + 1e4 = 3e4: 3e4 * 2^22 = 1.26e11 is above the
    limit 1e11 (flagged), 3e4 * 2^21 = 6.3e10 below it (not flagged)."""
    assert AMPLIFICATION_LIMIT == 1e11
    deltas = (2.0**-22, 2.0**-21)
    c = len(deltas)
    Kc = np.zeros((2, 2, c))
    Kc[0, 0] = [1e4 + d for d in deltas]
    Jc = np.zeros((2, 2, c))
    Jc[0, 0], Jc[1, 1] = 4.0, 1.0
    Cc = np.zeros((2, 2, c))
    Cc[1, 1] = 200.0
    w = np.full((c, 1), 50.0)
    bF = np.zeros((2, c, 1), complex)
    bF[0] = 1.0
    mask = np.ones((c, 1), bool)
    for solver in ("vectorized", "lapack"):
        X, flag = solve_chunk(Kc, Jc, Cc, w, bF, mask, solver=solver)
        assert flag.tolist() == [[True], [False]]
        # x_1 = 1 / d: the solve is exact here (one division by an exact d)
        np.testing.assert_allclose(X[:, 0, 0].real, [1 / d for d in deltas], rtol=1e-12)
        assert np.all(X[:, 0, 1] == 0)


def _two_free_pairs(k_ab=1000.0):
    from dctvib.model import TorsionalNetwork, assemble

    net = TorsionalNetwork(name="two pairs", allow_disconnected=True)
    for name, j in (("a", 1.0), ("b", 2.0), ("c", 3.0), ("d", 0.5)):
        net = net.add_inertia(name, j)
    net = net.couple("ab", "a", "b", k_ab, 0.0).couple("cd", "c", "d", 600.0, 0.0)
    return assemble(net)


def test_undamped_rigid_shapes_of_two_free_subsystems_are_mass_normalised():
    """Two free pairs: two rigid modes, phi_r^T J phi_r = I, each a rigid rotation of the
    network (K phi_r = 0); the elastic frequencies are the pairs' sqrt(k (1/j1 + 1/j2)) / 2 pi."""
    from dctvib.linear import undamped_modes

    s = _two_free_pairs()
    u = undamped_modes(s)
    J = np.asarray(s.J)
    phi = np.asarray(u.shape)
    phi_r = phi[:, :2]
    # J-orthonormality of O(1) entries: 1e-12
    np.testing.assert_allclose(phi_r.T @ J @ phi_r, np.eye(2), rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.asarray(s.K) @ phi_r, 0.0, rtol=0, atol=1e-9)
    want = sorted([np.sqrt(1000.0 * (1 / 1.0 + 1 / 2.0)), np.sqrt(600.0 * (1 / 3.0 + 1 / 0.5))])
    f = np.asarray(u.frequency_hz)
    np.testing.assert_allclose(f[:2], 0.0, atol=0)
    np.testing.assert_allclose(f[2:], np.array(want) / (2 * np.pi), rtol=1e-12)


def test_undamped_modes_keep_the_batch_coordinates():
    from dctvib.linear import undamped_modes
    from dctvib.presets import powertrain

    s = powertrain("single", vehicle="grounded", overrides={"K2": [1e4, 2e4]}).system
    u = undamped_modes(s)
    assert list(u.coords) == ["K2"]
    np.testing.assert_array_equal(u.coords["K2"], [1e4, 2e4])


def test_state_matrix_of_one_oscillator_and_of_a_preset():
    """One DOF: A = [[0, 1], [-k/j, -c/j]]; a preset: the eigenvalues of A are the modal
    analysis's poles (another code path: the deflated eigenproblem)."""
    from dctvib.linear import modal_analysis
    from dctvib.linear.modal import state_matrix
    from dctvib.model import TorsionalNetwork, assemble
    from dctvib.presets import powertrain

    net = TorsionalNetwork(name="one").add_inertia("m", 2.0).couple("s", "m", None, 50.0, 3.0)
    np.testing.assert_allclose(state_matrix(assemble(net)),
                               [[0.0, 1.0], [-25.0, -1.5]], rtol=1e-15, atol=0)
    s = powertrain("single", vehicle="grounded", overrides={"K2": [1e4, 2e4]}).system
    A = state_matrix(s)
    assert A.shape == (2, 10, 10)
    m = modal_analysis(s)
    for i in range(2):
        ev = np.linalg.eigvals(A[i])
        lam = np.asarray(m.variant(i).eigenvalue).ravel()
        assert lam.size == 5
        # every modal pole (|lambda| up to ~1e4 rad/s) is an eigenvalue of A, by another
        # eigen-solver: 1e-8 relative
        for x in lam:
            assert np.min(np.abs(ev - x)) <= 1e-8 * abs(x)


def test_steady_state_size_refusal_names_the_speeds(monkeypatch):
    """With a memory limit between the need of 1 and of n operating points, n speeds
    are refused naming "speed" and the size of the problem (inline4: 2 orders; grounded
    single lay-shaft model: 5 DOFs)."""
    from dctvib.errors import InputError
    from dctvib.excitation import ENGINES
    from dctvib.limits import GIB, estimate_steady_state
    from dctvib.linear.steady_state import steady_state
    from dctvib.presets import powertrain

    s = powertrain("single", vehicle="grounded").system
    n = 400
    while estimate_steady_state(1, 2, 5, 2) >= 0.5 * estimate_steady_state(n, 2, 5, 2):
        n *= 4  # enough speeds that they, not the engine, make it large
    need = estimate_steady_state(n, 2, 5, 2)
    monkeypatch.setenv("DCTVIB_MEMORY_LIMIT_GIB", repr(0.9 * need / GIB))
    with pytest.raises(InputError) as exc:
        steady_state(s, ENGINES["inline4"], np.linspace(100.0, 600.0, n))
    assert exc.value.field == "speed"
    assert exc.value.value == f"{n} operating points (2 orders, 5 DOFs)"
    assert "give fewer speeds or designs" in exc.value.message


def test_steady_state_size_refusal_names_the_engine():
    """Orders 0.001 and 9999 per revolution: the period spans 9999 / 0.001 = 9 999 000
    harmonics of the fundamental order, whose grid alone is far above any memory limit,
    at a single speed: the engine is named, not the speed."""
    from dctvib.errors import InputError
    from dctvib.excitation import EngineModel, Harmonic
    from dctvib.linear.steady_state import steady_state
    from dctvib.presets import powertrain

    e = EngineModel("odd", (Harmonic(0.001, 0.1), Harmonic(9999.0, 0.1)))
    with pytest.raises(InputError) as exc:
        steady_state(powertrain("single", vehicle="grounded").system, e, 100.0)
    assert (exc.value.field, exc.value.value) == ("engine", "odd")
    assert "an engine with 2 orders spanning 9999000 harmonics" in exc.value.message


def test_steady_state_mean_torque_arrays_and_their_checks():
    """An array of mean torques pairs with the speeds and gives, point by point, what the
    scalar calls give (the response is linear in T_E0: another code path); bad torques are
    refused naming mean_torque: booleans and text are not numbers, NaN is not finite, and a
    scalar above 1e9 N m is too large."""
    from dctvib.errors import ExcitationError
    from dctvib.excitation import ENGINES
    from dctvib.linear.steady_state import steady_state
    from dctvib.presets import powertrain

    s = powertrain("single", vehicle="grounded").system
    e = ENGINES["inline4"]
    speeds = np.array([100.0, 200.0])
    both = steady_state(s, e, speeds, torque=np.array([50.0, 100.0]))
    for i, (w, t) in enumerate(((100.0, 50.0), (200.0, 100.0))):
        one = steady_state(s, e, w, torque=t)
        # the same solve per point, batched or not: 1e-12 relative
        np.testing.assert_allclose(np.asarray(both.angle_p2p_rad)[i],
                                   np.asarray(one.angle_p2p_rad).reshape(-1), rtol=1e-12)
    for bad, words in ((np.array([True, False]), "must be a number (N m)"),
                       (np.array(["a"]), "must be a number (N m)"),
                       (np.array([100.0, np.nan]), "must be a finite torque"),
                       (np.array([[100.0], [np.nan]]), "must be a finite torque"),
                       (2e9, "must not exceed")):
        with pytest.raises(ExcitationError) as exc:
            steady_state(s, e, speeds, torque=bad)
        assert exc.value.field == "mean_torque" and words in exc.value.message
        if words == "must be a finite torque":
            assert np.isnan(exc.value.value)  # the first bad entry
        else:
            assert exc.value.value is bad


def test_lapack_and_vectorized_solvers_agree_on_a_coupled_batch():
    """Three coupled 2-DOF variants at two frequencies (so that n, c and K differ): both
    solvers give Z^-1 F of each variant and frequency, checked against a per-matrix
    numpy.linalg.solve written out here."""
    rng = np.random.default_rng(7)
    n, c, nk = 2, 3, 2
    Kc = np.empty((n, n, c))
    Jc = np.empty((n, n, c))
    Cc = np.empty((n, n, c))
    for v in range(c):
        k = rng.uniform(1e3, 5e3)
        Kc[..., v] = k * np.array([[2.0, -1.0], [-1.0, 1.0]])
        Jc[..., v] = np.diag(rng.uniform(0.1, 1.0, n))
        Cc[..., v] = rng.uniform(0.5, 2.0) * np.array([[1.0, -1.0], [-1.0, 1.0]])
    w = rng.uniform(10.0, 300.0, (c, nk))
    bF = rng.normal(size=(n, c, nk)) + 1j * rng.normal(size=(n, c, nk))
    mask = np.ones((c, nk), bool)
    want = np.empty((c, nk, n), complex)
    for v in range(c):
        for j in range(nk):
            Z = Kc[..., v] - w[v, j] ** 2 * Jc[..., v] + 1j * w[v, j] * Cc[..., v]
            want[v, j] = np.linalg.solve(Z, bF[:, v, j])
    for solver in ("lapack", "vectorized"):
        X, flag = solve_chunk(Kc, Jc, Cc, w, bF, mask, solver=solver)
        assert X.shape == (c, nk, n) and not flag.any()
        # well-conditioned 2 x 2 solves: 1e-10 relative
        np.testing.assert_allclose(X, want, rtol=1e-10, atol=0)


def test_resonance_flag_per_variant_and_pivot_of_one():
    """Variant 0: Z = K - w^2 J = 0 exactly (k = 1, j = 1, w = 1), no damping: an exactly
    singular solve, flagged. Variant 1: Z = I (k = 2, j = 1, w = 1: every pivot exactly 1),
    a perfectly conditioned solve x = F, not flagged. Each variant is judged on its own."""
    Kc = np.zeros((2, 2, 2))
    Kc[..., 0] = np.eye(2)
    Kc[..., 1] = 2 * np.eye(2)
    Jc = np.zeros((2, 2, 2))
    Jc[...] = np.eye(2)[..., None]
    Cc = np.zeros((2, 2, 2))
    w = np.ones((2, 1))
    bF = np.ones((2, 2, 1), complex)
    mask = np.ones((2, 1), bool)
    X, flag = solve_chunk(Kc, Jc, Cc, w, bF, mask)
    assert flag.tolist() == [[True], [False]]
    np.testing.assert_array_equal(X[1, 0], [1.0, 1.0])


# --- overflow_cause: resonance or values too large (added after the full run) ----------

def _cause(K, J, C, w, bF):
    from dctvib.linear.dynamic_stiffness import overflow_cause

    return overflow_cause(np.array(K, float), np.array(J, float), np.array(C, float), w,
                          np.array(bF, complex))


def test_overflow_cause_names_each_non_finite_input_on_its_own():
    ok = [[1.0]]
    assert _cause([[np.inf]], ok, ok, 1.0, [1.0]) == "system"
    assert _cause(ok, [[np.nan]], ok, 1.0, [1.0]) == "system"
    assert _cause(ok, ok, [[-np.inf]], 1.0, [1.0]) == "system"
    assert _cause(ok, ok, ok, np.inf, [1.0]) == "speed"
    assert _cause(ok, ok, ok, 1.0, [np.nan]) == "mean_torque"


def test_overflow_cause_speed_when_only_the_bound_overflows():
    """K = 1e308, J = 1, w = 1e154: Z = K - w^2 J = 0 is finite but the bound
    ||K|| + w^2 ||J|| = 2e308 is not: the speed is to blame."""
    assert _cause([[1e308]], [[1.0]], [[0.0]], 1e154, [1.0]) == "speed"


@pytest.mark.parametrize("k, f, cause", [
    (1.0, 1.0, "mean_torque"),   # bound 1, |F| 1: the tie |F| = 1 / bound is the torque's
    (4.0, 1.0, "mean_torque"),   # |F| = 1 >= 1/4
    (4.0, 0.25, "mean_torque"),  # |F| = 1/4 >= 1/4 (tie, exact in binary)
    (4.0, 0.125, "system"),      # |F| = 1/8 < 1/4
    (1.0, 1e6, "mean_torque"),   # amplification 1 whatever |F|: never called a resonance
])
def test_overflow_cause_of_a_well_conditioned_one_dof_system(k, f, cause):
    """One DOF, J = C = 0: Z = bound = k, so the normalised solution is exactly 1 (no
    resonance) and the cause is the forcing when |F| >= 1 / bound, else the system."""
    assert _cause([[k]], [[0.0]], [[0.0]], 1.0, [f]) == cause


def _two_dof_amplification(K, J, C, w, bF):
    """||x||_1 of the normalised system, written out: bound = max column sums (1-norms)
    ||K|| + w^2 ||J|| + w ||C||, Z = K - w^2 J + i w C (2 x 2, solved by Cramer's rule),
    x = (Z / bound)^-1 F / ||F||_1."""
    col = lambda A: max(abs(A[0][0]) + abs(A[1][0]), abs(A[0][1]) + abs(A[1][1]))  # noqa: E731
    bound = col(K) + w * w * col(J) + w * col(C)
    Z = [[K[i][j] - w * w * J[i][j] + 1j * w * C[i][j] for j in range(2)] for i in range(2)]
    nb = abs(bF[0]) + abs(bF[1])
    det = Z[0][0] * Z[1][1] - Z[0][1] * Z[1][0]
    x0 = (bF[0] * Z[1][1] - Z[0][1] * bF[1]) / det
    x1 = (Z[0][0] * bF[1] - Z[1][0] * bF[0]) / det
    return bound * (abs(x0) + abs(x1)) / nb


@pytest.mark.parametrize("layout, d, resonance", [
    ("upper", 1.8e-8, False), ("upper", 1.5e-8, True),
    ("lower", 7e-7, False), ("lower", 5e-7, True)])
def test_overflow_cause_amplification_limit_on_both_sides(layout, d, resonance):
    """w = 50 rad/s, Z_11 = (1e4 + d) - 2500 * 4 = d (exact to 1e-4 of d): a near
    resonance whose amplification is 5-18 % below or above the limit 1e11 (the margin is
    far beyond round-off and each term of the bound, each column sum, the sign and size
    of i w C matters: nonsymmetric matrices, complex forcing). Below the limit the cause
    is the values (|F| >= 1 / bound: the torque); above it, a resonance (None)."""
    if layout == "upper":  # Z upper triangular: K_12, J_12 shift row and column sums
        K, J, C, F = [[1e4 + d, 1e4], [0, 0]], [[4, 3], [0, 1]], [[0, 0], [0, 200]], \
            [0.2, 1j]
    else:  # Z lower triangular: C_21 makes C's column and row sums differ
        K, J, C, F = [[1e4 + d, 0], [0, 0]], [[4, 0], [0, 1]], [[0, 0], [200, 200]], \
            [1.0, 0.0]
    amp = _two_dof_amplification(K, J, C, 50.0, F)
    assert (amp > 1.04 * AMPLIFICATION_LIMIT) if resonance else \
        (amp < 0.96 * AMPLIFICATION_LIMIT)
    assert _cause(K, J, C, 50.0, F) == (None if resonance else "mean_torque")


def test_overflow_cause_exact_resonance_and_zero_inputs_are_resonances():
    """Z = 4 - 2^2 * 1 = 0 exactly: singular, a resonance; a zero system or zero forcing
    gives nothing to blame on the values."""
    assert _cause([[4.0]], [[1.0]], [[0.0]], 2.0, [1.0]) is None
    assert _cause([[0.0]], [[0.0]], [[0.0]], 2.0, [1.0]) is None
    assert _cause([[4.0]], [[1.0]], [[1.0]], 2.0, [0.0]) is None


def test_overflow_cause_amplification_exactly_at_the_limit_is_not_a_resonance():
    """K = 1e11 + 1, J = 1e11 - 1, w = 1 (integers, exact): Z = 2 and bound = 2e11, so the
    normalised solution is 1 / 1e-11 = 1e11 exactly (checked here): at the limit, not
    above it, so the values are to blame."""
    k, j = 1e11 + 1, 1e11 - 1
    assert (k - j, k + j) == (2.0, 2e11)
    assert abs(1.0 / complex(2.0 / 2e11)) == AMPLIFICATION_LIMIT
    assert _cause([[k]], [[j]], [[0.0]], 1.0, [1.0]) == "mean_torque"
