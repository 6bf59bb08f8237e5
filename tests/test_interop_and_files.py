"""State-space export (python-control interop), readable reprs, parameter files that
extend another set, signed mode shapes (issue 12)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dctvib import modal_analysis, powertrain
from dctvib.errors import DctvibError
from dctvib.linear.steady_state import steady_state
from dctvib.parameters import load_parameter_set


@pytest.mark.parametrize("model,grounded", [("single", False), ("dual", True)])
def test_statespace_eigenvalues_and_frequency_response(model, grounded):
    s = powertrain(model, vehicle="grounded" if grounded else "free").system
    ss = s.to_statespace()
    assert ss.A.shape == (2 * s.n, 2 * s.n) and ss.B.shape == (2 * s.n, len(s.inputs))
    ev = np.sort_complex(np.linalg.eigvals(ss.A))
    modal = modal_analysis(s).eigenvalue
    lam = np.concatenate([modal, np.conj(modal)])
    # every modal eigenvalue (and its conjugate) is an eigenvalue of A; a rigid-body
    # mode is a defective double zero of A (a Jordan block), which eig resolves only to
    # ~sqrt(eps ||A||) (2.5e-6 rad/s seen, ||A|| ~ 1e8): checked to 10 times that bound
    rigid_tol = 10 * np.sqrt(np.finfo(float).eps * np.linalg.norm(ss.A, 2))
    for x in lam:
        tol = rigid_tol if x == 0 else 1e-10 * abs(x)
        assert np.min(np.abs(ev - x)) <= tol
    assert np.sum(np.abs(ev) < rigid_tol) == 2 * s.n_rigid
    # the frequency response at an engine order equals the per-order steady state
    w = 2 * 100.0
    H = ss.frequency_response(w)[0][:, list(s.inputs).index("engine")]
    res = steady_state(s, "inline4", 100.0, 100.0)
    X = res.angle_rad[0] / res.torque_nm[0]
    np.testing.assert_allclose(H, X, rtol=1e-10, atol=1e-16)


def test_statespace_outputs_and_python_control():
    pytest.importorskip("control")
    s = powertrain("single", vehicle="grounded").system
    ss = s.to_statespace(["synchronizer"], speeds=True)
    assert ss.outputs == ("synchronizer_angle_rad", "synchronizer_speed_rad_s")
    sys = ss.to_control()
    w = np.array([50.0, 200.0, 700.0])
    resp = sys.frequency_response(w)
    H = ss.frequency_response(w)
    # python-control >= 0.10.2 names the data frdata, 0.10.1 fresp
    data = resp.frdata if hasattr(resp, "frdata") else resp.fresp
    np.testing.assert_allclose(np.asarray(data)[:, 0, :].T, H[:, :, 0], rtol=1e-10)
    with pytest.raises(DctvibError):
        s.to_statespace(["nope"])


def test_reprs_are_short_and_say_what_matters():
    pt = powertrain("dual", gear=3, overrides={"K1": np.array([1e3, 2e3, 3e3])})
    text = repr(pt)
    assert "dual" in text and "gear 3" in text and "batch (3,)" in text and len(text) < 200
    st = repr(pt.system)
    assert "6 DOFs" in st and "synchronizer" in st and len(st) < 300
    assert "i1 = 2" in repr(powertrain("single", gear=3, overrides={"i1": 2.0}))


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_extends_equals_the_full_file(tmp_path):
    p = _write(tmp_path, "mine.toml", 'extends = "walker2014-table1-fit"\n'
               '[common]\nJ1 = { value = 0.2, provenance = "measured", unit = "kg m^2" }\n'
               '[dual]\nK4 = 60000.0\n')
    mine = powertrain("dual", str(p))
    ref = powertrain("dual", overrides={"J1": 0.2, "K4": 60000.0})
    np.testing.assert_array_equal(mine.system.J, ref.system.J)
    np.testing.assert_array_equal(mine.system.K, ref.system.K)
    assert mine.parameters.provenance["J1"] == "measured"
    # a second level of extension, relative to the file
    q = _write(tmp_path, "more.toml", 'extends = "mine.toml"\n[common]\nK1 = 3000.0\n')
    more = powertrain("dual", str(q))
    assert more.parameters["J1"] == 0.2 and more.parameters["K1"] == 3000.0


@pytest.mark.parametrize("files,field", [
    ({"a.toml": 'extends = "b.toml"\n', "b.toml": 'extends = "a.toml"\n'}, "extends"),
    ({"a.toml": 'extends = "missing.toml"\n'}, "a.toml: extends"),
    ({"a.toml": 'extends = "walker2014-table1-fit"\n[common]\nK1 = { value = 1.0, unit = '
      '"lbf ft/deg" }\n'}, "common.K1.unit"),
    ({"a.toml": 'extends = "walker2014-table1-fit"\n[common]\nK1 = { value = true }\n'},
     "common.K1.value"),
    ({"a.toml": '[common]\nJ1 = 0.2\n'}, "meta"),
])
def test_bad_parameter_files(tmp_path, files, field):
    for name, text in files.items():
        _write(tmp_path, name, text)
    with pytest.raises(DctvibError) as e:
        load_parameter_set(str(tmp_path / "a.toml"))
    assert e.value.field.endswith(field)


def test_modal_signed_shapes_and_plot(run_cli, tmp_path):
    res = modal_analysis(powertrain("single", vehicle="grounded").system)
    sh = res.signed_shapes()
    assert np.allclose(np.max(sh, axis=0), 1.0)
    # the 33 Hz mode: engine against the rest of the driveline
    assert sh[0, 1] > 0 and sh[1, 1] < 0
    r = run_cli("modal", "--vehicle", "grounded", "--plot", str(tmp_path / "m.png"))
    assert r.code == 0 and "-0.6433" in r.out
    assert (tmp_path / "m.png").read_bytes()[:4] == b"\x89PNG"
    d = json.loads(run_cli("modal", "--gear", "3", "--set", "i1=2", "--format", "json").out)
    assert d["gear"] == 3 and d["i1"] == 2.0
