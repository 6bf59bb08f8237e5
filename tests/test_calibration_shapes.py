"""Mode-shape targets in calibration: parsing, the prediction against an independent
eigen-solution, and synthetic recovery of a combination frequencies alone leave free."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from dctvib.calibration import (
    ModeTarget,
    TargetSet,
    calibrate,
    make_problem,
    targets_from_dict,
)
from dctvib.calibration.space import ParameterSpace
from dctvib.errors import InputError
from dctvib.model import TorsionalNetwork

TRUE = {"k0": 1000.0, "k1": 3000.0, "Jb": 0.5}
BOUNDS = {"k0": (200.0, 5000.0), "k1": (500.0, 15000.0), "Jb": (0.1, 2.5)}
BASE = {"Ja": 1.0, "Jc": 2.0}


def chain(v):
    """Free-free chain a -(k0)- b -(k1)- c, undamped (real mode shapes)."""
    return (TorsionalNetwork(name="chain")
            .add_inertia("a", v["Ja"]).add_inertia("b", v["Jb"]).add_inertia("c", v["Jc"])
            .couple("k0", "a", "b", v["k0"], 0.0).couple("k1", "b", "c", v["k1"], 0.0))


def exact_modes(v):
    """Elastic frequencies (Hz) and shapes by scipy.linalg.eigh(K, J): the reference."""
    J = np.diag([v["Ja"], v["Jb"], v["Jc"]])
    K = np.array([[v["k0"], -v["k0"], 0], [-v["k0"], v["k0"] + v["k1"], -v["k1"]],
                  [0, -v["k1"], v["k1"]]], float)
    w2, phi = scipy.linalg.eigh(K, J)
    return np.sqrt(w2[1:]) / (2 * np.pi), phi[:, 1:]


def _targets(shape_mode=None, tol=1e-4, mac=None):
    f, phi = exact_modes({**BASE, **TRUE})
    modes = []
    for k in range(2):
        shape = st = None
        if k == shape_mode:
            shape = tuple(zip("abc", (phi[:, k] / phi[0, k]).tolist(), strict=True))
            st = tol if mac is None else None
        modes.append(ModeTarget(float(f[k]), 1e-4, shape=shape, shape_tolerance=st,
                                shape_mac_min=mac if shape else None))
    return TargetSet("chain", tuple(modes))


def test_shape_prediction_matches_an_independent_eigen_solution():
    v = {**BASE, "k0": 1500.0, "k1": 2500.0, "Jb": 0.7}
    prob = make_problem(chain, ParameterSpace.of(BOUNDS), _targets(shape_mode=0), base=BASE)
    pred = prob.predict(np.array([[v["k0"], v["k1"], v["Jb"]]]))[0]
    f, phi = exact_modes(v)
    # frequencies, then b and c of mode 1 in the target's scale (a = 1, the reference)
    # 1e-9: two eigen-solvers on a 3x3 problem
    np.testing.assert_allclose(pred[:2], f, rtol=1e-9)
    np.testing.assert_allclose(pred[2:], phi[1:, 0] / phi[0, 0], rtol=1e-9)
    assert prob.targets.labels[2:] == ("mode1_shape_b", "mode1_shape_c")


def test_frequencies_alone_leave_a_combination_free_a_shape_target_pins_it():
    # 3 unknowns, 2 frequencies: one free combination
    res0 = calibrate(chain, _targets(), BOUNDS, base=BASE, starts=3, seed=0)
    assert res0.identifiability.free.sum() == 1
    # + the shape of mode 1 (2 amplitudes): every parameter recovered
    res = calibrate(chain, _targets(shape_mode=0), BOUNDS, base=BASE, starts=4, seed=0)
    ident = res.identifiability
    assert not ident.free.any() and ident.identifiable.all()
    for name, v in TRUE.items():
        assert res.best.parameters[name] == pytest.approx(v, rel=1e-6)


def test_mac_target_is_met_and_rejects_a_wrong_shape():
    t = _targets(shape_mode=1, mac=0.99)
    prob = make_problem(chain, ParameterSpace.of(BOUNDS), t, base=BASE)
    assert prob.targets.labels[-1] == "mode2_shape_mac"
    x_true = np.array([[TRUE["k0"], TRUE["k1"], TRUE["Jb"]]])
    assert prob.predict(x_true)[0, -1] == pytest.approx(1.0, abs=1e-12)
    # the hand formula on another set: |phi . t|^2 / (|phi|^2 |t|^2)
    other = {**BASE, "k0": 4000.0, "k1": 600.0, "Jb": 2.0}
    _, phi = exact_modes(other)
    tv = np.array([v for _, v in t.modes[1].shape])
    mac = (phi[:, 1] @ tv) ** 2 / ((phi[:, 1] @ phi[:, 1]) * (tv @ tv))
    got = prob.predict(np.array([[other["k0"], other["k1"], other["Jb"]]]))[0, -1]
    assert got == pytest.approx(mac, rel=1e-9)
    assert abs((got - 1.0) / prob.tolerances[-1]) > 1  # outside: MAC below 0.99
    res = calibrate(chain, t, BOUNDS, base=BASE, starts=3, seed=0)
    best = np.array([[res.best.parameters[n] for n in ("k0", "k1", "Jb")]])
    assert prob.predict(best)[0, -1] >= 0.99


@pytest.mark.parametrize("mode,field", [
    ({"shape": {"a": 1.0}, "shape_tolerance": 0.1}, "mode[1].shape"),
    ({"shape": {"a": 1.0, "b": 0.5}}, "mode[1].shape_tolerance"),
    ({"shape": {"a": 1.0, "b": 0.5}, "shape_tolerance": 0.1, "shape_mac_min": 0.9},
     "mode[1].shape_tolerance"),
    ({"shape": {"a": 1.0, "b": 0.5}, "shape_tolerance": 0.0}, "mode[1].shape_tolerance"),
    ({"shape": {"a": 1.0, "b": 0.5}, "shape_mac_min": 1.0}, "mode[1].shape_mac_min"),
    ({"shape": {"a": 0.0, "b": 0.0}, "shape_tolerance": 0.1}, "mode[1].shape"),
    ({"shape_tolerance": 0.1}, "mode[1].shape_tolerance"),
])
def test_bad_shape_targets(mode, field):
    with pytest.raises(InputError) as exc:
        targets_from_dict({"mode": [{"frequency_hz": 5.0, "frequency_tolerance_hz": 0.1,
                                     **mode}]})
    assert exc.value.field == field


def test_unknown_dof_in_a_shape_is_refused():
    t = targets_from_dict({"mode": [{"frequency_hz": 5.0, "frequency_tolerance_hz": 0.1,
                                     "shape": {"a": 1.0, "zz": 0.5},
                                     "shape_tolerance": 0.1}]})
    with pytest.raises(InputError) as exc:
        make_problem(chain, ParameterSpace.of(BOUNDS), t, base=BASE)
    assert exc.value.field == "mode[1].shape.zz"
