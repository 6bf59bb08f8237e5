"""The preset matrices against the paper's equations written out by hand.

J, K, C and the input matrix B of ``powertrain(...).system`` are compared, term by
term, with the coefficients read off Eqs. 1-6 (single lay-shaft), Eqs. 7-12 (dual
lay-shaft) and Eqs. 16-18 (vehicle grounded), for random, non-trivial parameter
values and gear ratios different from 1. DOF order: t1, t2, t3B, t4, t5B, t6.
"""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.parameters import MODEL_SYMBOLS
from dctvib.presets import powertrain

DOFS = ("engine", "clutch", "gear", "synchronizer", "final_drive", "vehicle")
LABELS = ("1", "2", "3B", "4", "5B", "6")


def random_values(model: str, seed: int) -> dict[str, float]:
    """Random values for every symbol of ``model`` (log-uniform magnitudes, i1 != 1)."""
    rng = np.random.default_rng(seed)
    out = {}
    for sym in MODEL_SYMBOLS[model]:
        if sym.startswith("J"):
            out[sym] = float(10 ** rng.uniform(-3, 2))
        elif sym.startswith("K"):
            out[sym] = float(10 ** rng.uniform(3, 5))
        elif sym.startswith("C"):
            out[sym] = float(rng.uniform(0.5, 30))
        else:  # gear ratios
            out[sym] = float(rng.uniform(0.6, 5.0) * rng.choice([1, 1, -1]))
    assert abs(out["i1"] - 1.0) > 1e-3
    return out


def single_by_hand(p, grounded: bool):
    """Eqs. 1-6 (and Eq. 17 when grounded) as J t'' + C t' + K t = B [TE, -TV]."""
    J1, J2, J3A, J3B, J4, J5A, J5B, J6 = (p[s] for s in
                                         ("J1", "J2", "J3A", "J3B", "J4", "J5A", "J5B", "J6"))
    K1, K2, K3, K4, K5, C1, C5, i1, i2 = (p[s] for s in
                                          ("K1", "K2", "K3", "K4", "K5", "C1", "C5", "i1", "i2"))
    J = np.diag([J1, J2, J3B + i1**2 * J3A, J4, J5B + i2**2 * J5A, J6])
    K = np.array([
        # t1     t2          t3B               t4         t5B                t6
        [K1,     -K1,        0,                0,         0,                 0],    # Eq. 1
        [-K1,    K1 + K2,    -K2 * i1,         0,         0,                 0],    # Eq. 2
        [0,      -i1 * K2,   i1**2 * K2 + K3,  -K3,       0,                 0],    # Eq. 3
        [0,      0,          -K3,              K3 + K4,   -K4 * i2,          0],    # Eq. 4
        [0,      0,          0,                -i2 * K4,  i2**2 * K4 + K5,   -K5],  # Eq. 5
        [0,      0,          0,                0,         -K5,               K5],   # Eq. 6
    ], dtype=float)
    C = np.array([
        [C1,  -C1, 0, 0, 0,   0],
        [-C1, C1,  0, 0, 0,   0],
        [0,   0,   0, 0, 0,   0],
        [0,   0,   0, 0, 0,   0],
        [0,   0,   0, 0, C5,  -C5],
        [0,   0,   0, 0, -C5, C5],
    ], dtype=float)
    B = np.zeros((6, 2))
    B[0, 0] = 1.0  # TE on Eq. 1
    B[5, 1] = 1.0  # -TV on Eq. 6
    if grounded:  # Eq. 16: t6 = 0; Eq. 6 dropped; Eq. 17 keeps K5 t5B + C5 t5B'
        return J[:5, :5], K[:5, :5], C[:5, :5], B[:5, :1]
    return J, K, C, B


def dual_by_hand(p, grounded: bool):
    """Eqs. 7-12 (and Eq. 18 when grounded)."""
    J1, J2, J3A, J3B, J4, J5A, J5B, J5C, J6 = (
        p[s] for s in ("J1", "J2", "J3A", "J3B", "J4", "J5A", "J5B", "J5C", "J6"))
    K1, K2, K3, K4, K5, C1, C5, i1, i2, i3 = (
        p[s] for s in ("K1", "K2", "K3", "K4", "K5", "C1", "C5", "i1", "i2", "i3"))
    J = np.diag([J1, J2, J3B + i1**2 * J3A, J4, J5B + i2**2 * J5A + i3**2 * J5C, J6])
    K55 = i2**2 * K3 + i3**2 * K4 + K5
    K = np.array([
        # t1     t2          t3B               t4         t5B         t6
        [K1,     -K1,        0,                0,         0,          0],    # Eq. 7
        [-K1,    K1 + K2,    -K2 * i1,         0,         0,          0],    # Eq. 8
        [0,      -i1 * K2,   i1**2 * K2 + K3,  0,         -K3 * i2,   0],    # Eq. 9
        [0,      0,          0,                K4,        -K4 * i3,   0],    # Eq. 10
        [0,      0,          -i2 * K3,         -i3 * K4,  K55,        -K5],  # Eq. 11
        [0,      0,          0,                0,         -K5,        K5],   # Eq. 12
    ], dtype=float)
    C = np.zeros((6, 6))
    C[0, 0], C[0, 1], C[1, 0], C[1, 1] = C1, -C1, -C1, C1
    C[4, 4], C[4, 5], C[5, 4], C[5, 5] = C5, -C5, -C5, C5
    B = np.zeros((6, 2))
    B[0, 0] = 1.0
    B[5, 1] = 1.0
    if grounded:  # Eq. 18
        return J[:5, :5], K[:5, :5], C[:5, :5], B[:5, :1]
    return J, K, C, B


BY_HAND = {"single": single_by_hand, "dual": dual_by_hand}


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("grounded", [False, True])
@pytest.mark.parametrize("model", ["single", "dual"])
def test_preset_matrices_equal_the_paper_equations(model, grounded, seed):
    p = random_values(model, seed)
    pt = powertrain(model, gear=2, vehicle="grounded" if grounded else "free", overrides=p)
    sys_ = pt.system
    J, K, C, B = BY_HAND[model](p, grounded)
    n = 5 if grounded else 6
    assert sys_.dofs == DOFS[:n]
    assert sys_.labels == LABELS[:n]
    assert sys_.inputs == (("engine",) if grounded else ("engine", "road_load"))
    np.testing.assert_allclose(sys_.J, J, rtol=1e-13, atol=0)
    np.testing.assert_allclose(sys_.K, K, rtol=1e-13, atol=1e-9)
    np.testing.assert_allclose(sys_.C, C, rtol=1e-13, atol=0)
    np.testing.assert_allclose(sys_.B, B, rtol=0, atol=0)
    assert sys_.n_rigid == (0 if grounded else 1)


@pytest.mark.parametrize("grounded", [False, True])
@pytest.mark.parametrize("model", ["single", "dual"])
def test_preset_with_the_shipped_set_in_each_gear(model, grounded):
    """The shipped set in gear g uses i1 = gear g's ratio (Eq. 3's i1^2 J3A and i1 K2 terms)."""
    for gear in (1, 3, 6):
        pt = powertrain(model, gear=gear, vehicle="grounded" if grounded else "free")
        p = dict(pt.parameters.values)
        assert p["i1"] == p[f"gear{gear}"] != 1.0
        J, K, C, B = BY_HAND[model](p, grounded)
        np.testing.assert_allclose(pt.system.J, J, rtol=1e-13)
        np.testing.assert_allclose(pt.system.K, K, rtol=1e-13, atol=1e-9)
        np.testing.assert_allclose(pt.system.C, C, rtol=1e-13)


@pytest.mark.parametrize("model", ["single", "dual"])
def test_batched_preset_matrices(model):
    """Array-valued parameters give a batch of matrices, each equal to the hand-written one."""
    p = random_values(model, 7)
    i1 = np.array([3.9, 2.4, 1.44, 0.69])
    K1 = np.array([[500.0], [50000.0]])  # broadcasts to (2, 4)
    pt = powertrain(model, overrides={**p, "i1": i1, "K1": K1})
    sys_ = pt.system
    assert sys_.batch_shape == (2, 4)
    assert sys_.J.shape == (2, 4, 6, 6)
    for a in range(2):
        for b in range(4):
            q = {**p, "i1": i1[b], "K1": K1[a, 0]}
            J, K, C, B = BY_HAND[model](q, False)
            np.testing.assert_allclose(sys_.J[a, b], J, rtol=1e-13)
            np.testing.assert_allclose(sys_.K[a, b], K, rtol=1e-13, atol=1e-9)
            np.testing.assert_allclose(sys_.C[a, b], C, rtol=1e-13)
            np.testing.assert_allclose(sys_.B[a, b], B)


@pytest.mark.parametrize("model", ["single", "dual"])
def test_synchronizer_load_path(model):
    """Single: the synchronizer (t4) lies on the load path (K3 and K4 both touch it);
    dual: it hangs off the output only (row 4 couples to t5B alone, Eq. 10)."""
    K = powertrain(model, gear=3).system.K
    coupled = {d for d, v in zip(DOFS, K[3], strict=True) if v != 0} - {"synchronizer"}
    assert coupled == ({"gear", "final_drive"} if model == "single" else {"final_drive"})
