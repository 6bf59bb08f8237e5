"""The paper's drivelines built from their shipped files against the Python builders
(presets/single_layshaft.py, dual_layshaft.py), kept as the independent reference.

Tolerance 1e-12 relative (the brief's): both sides assemble the same floats in the same
order, so the matrices agree exactly in practice; the analyses on top are deterministic
functions of them."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib import modal_analysis, powertrain
from dctvib.driveline import load_driveline
from dctvib.linear.steady_state import steady_state
from dctvib.model import assemble
from dctvib.parameters import load_parameter_set
from dctvib.presets import PAPER_ROLES, PRESETS, Transmission
from dctvib.presets.meshes import apply_meshes, parse_mesh_specs
from dctvib.presets.names import VEHICLE

RTOL = 1e-12
MESHES = [None, {"i1": "default"}, {"i2": {"stiffness": 2e5, "damping": 1.5}},
          {"i1": {"stiffness": 3e5, "backlash": 1e-3, "contact_damping": 2.0}}]


def reference_system(model, gear, grounded, overrides=None, meshes=None):
    """The system as the presets built it before the driveline files."""
    kind = Transmission(model)
    params = load_parameter_set("walker2014-table1-fit").resolve(model, gear, overrides)
    build, _ = PRESETS[kind]
    net = build(params.values)
    specs = tuple(sorted(parse_mesh_specs(meshes).items()))
    if specs:
        net = apply_meshes(net, dict(specs), params.values)
    if grounded:
        net = net.grounded(VEHICLE)
    meta = {"model": model, "gear": gear, "grounded": grounded,
            "parameter_set": params.set_name, "flexible_meshes": [m for m, _ in specs],
            "synchronizer_hubs": ["synchronizer"],
            "road_load_input": None if grounded else "road_load"}
    return assemble(net, coords=params.varying(), meta=meta)


def close(a, b):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    scale = max(float(np.max(np.abs(b))), 1e-300) if b.size else 1.0
    np.testing.assert_allclose(a, b, rtol=RTOL, atol=RTOL * scale)


def same_system(s, r):
    for name in ("dofs", "labels", "inputs", "couplings", "nodes", "n_rigid", "batch_shape",
                 "meta", "laws"):
        assert getattr(s, name) == getattr(r, name), name
    for name in ("J", "C", "K", "B", "D", "k", "c", "T"):
        close(getattr(s, name), getattr(r, name))


@pytest.mark.parametrize("model", ["single", "dual"])
@pytest.mark.parametrize("grounded", [False, True])
@pytest.mark.parametrize("gear", [1, 2, 3, 4, 5, 6])
def test_file_built_system_equals_builder(model, gear, grounded):
    for meshes in MESHES:
        pt = powertrain(model, gear=gear, vehicle="grounded" if grounded else "free", meshes=meshes)
        ref = reference_system(model, gear, grounded, meshes=meshes)
        same_system(pt.system, ref)
        a, b = modal_analysis(pt.system), modal_analysis(ref)
        close(a.frequency_hz, b.frequency_hz)
        close(a.damping_ratio, b.damping_ratio)
        close(a.undamped_frequency_hz, b.undamped_frequency_hz)
        if meshes is None or "backlash" not in str(meshes):
            x, y = (steady_state(s, "inline4", 120.0, 100.0) for s in (pt.system, ref))
            close(x.angle_rad, y.angle_rad)


def test_batched_overrides_equal_builder():
    k1 = np.linspace(500.0, 20000.0, 7)
    pt = powertrain("dual", gear=3, overrides={"K1": k1, "gear3": 1.5})
    same_system(pt.system, reference_system("dual", 3, False, {"K1": k1, "gear3": 1.5}))


@pytest.mark.parametrize("model", ["single", "dual"])
def test_transient_equals_builder(model):
    from dctvib.timedomain.transient import powertrain_loads, simulate

    pt = powertrain(model, gear=2, meshes={"i1": "default"})
    ref = reference_system(model, 2, False, meshes={"i1": "default"})
    loads = powertrain_loads(pt, "inline4", speed=100.0, torque=100.0, incline=0.02)
    a = simulate(pt.system, loads, 0.05, sample_interval=1e-3)
    b = simulate(ref, loads, 0.05, sample_interval=1e-3)
    close(a.time_s, b.time_s)
    close(a.speed_rad_s, b.speed_rad_s)
    close(a.coupling_torque_nm, b.coupling_torque_nm)


@pytest.mark.parametrize("model", ["single", "dual"])
def test_roles_from_the_file_are_the_papers(model):
    pt = powertrain(model)
    assert pt.roles == PAPER_ROLES[Transmission(model)]
    assert powertrain(model, vehicle="grounded").roles == PAPER_ROLES[model].without_vehicle()
    assert pt.transmission is Transmission(model) and pt.model == model


def test_params_still_override_the_file(tmp_path):
    f = tmp_path / "set.toml"
    f.write_text('extends = "walker2014-table1-fit"\n[common]\nK1 = { value = 9000.0 }\n')
    pt = powertrain("single", params=f)
    assert pt.parameters["K1"] == 9000.0
    assert pt.network.coupling("K1").stiffness == 9000.0


def test_repr_and_description_as_before():
    assert repr(powertrain("single", vehicle="grounded")) == (
        "Powertrain(single lay-shaft, gear 4 (i1 = 1), vehicle grounded, set "
        "'walker2014-table1-fit')")
    assert powertrain("dual", vehicle="grounded").description == (
        "dual lay-shaft DCT (Walker & Zhang 2014, Fig. 5, Eqs. 7-12), vehicle grounded "
        "(Eqs. 16-18)")


def test_shipped_files_load_with_the_sets_values():
    d = load_driveline("walker2014-dual")
    assert d.parameters["J5C"].value == 0.00233 and d.parameters["J5C"].provenance == "fitted"
    assert d.parameters["J5C"].unit == "kg m^2"
    assert [m.name for m in d.meshes] == ["i1", "i2", "i3"] and d.n_gears == 6
