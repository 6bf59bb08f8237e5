"""Gear-mesh and damper-file tests added after the mutation run of 2026-12-17
(tools/mutation.sh, CONTRIBUTING.md "Mutation testing"); the expectations are the module
docstring's formulas written out by hand (k = c_gamma b r_b^2, c = 2 zeta sqrt(k J))."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dctvib.errors import InputError, ParameterError
from dctvib.model import Backlash
from dctvib.presets import powertrain
from dctvib.presets.dampers import load_damper
from dctvib.presets.meshes import MeshSpec, apply_meshes

J3A = 0.0024  # kg m^2, Table 1 (the i1 mesh's first-named gear)
VALUES = {"J3A": J3A, "J5A": 0.0024, "J5C": 0.003}


def test_default_mesh_by_hand():
    """i1: k = 2e10 N/m^2 * 0.020 m * (0.030 m)^2 = 3.6e5 N m/rad (docstring) and
    c = 2 * 0.05 * sqrt(k J3A); i2: r_b = 25 mm, 2.5e5 N m/rad."""
    k, c, law = MeshSpec().resolve("i1", VALUES)
    assert k == pytest.approx(3.6e5, rel=1e-12)
    assert c == pytest.approx(0.1 * math.sqrt(3.6e5 * J3A), rel=1e-12)
    assert law is None
    assert MeshSpec().resolve("i2", VALUES)[0] == pytest.approx(2.5e5, rel=1e-12)


def test_backlash_mesh_moves_the_damping_into_the_contact_law():
    """With a clearance the linear damping is 0 and the Backlash law carries k, the contact
    damping (the mesh damping unless given) and the smoothing."""
    k, c, law = MeshSpec(stiffness=1e5, damping=3.0, backlash=1e-3, smoothing=1e-5).resolve(
        "i1", VALUES)
    assert (k, c) == (1e5, 0.0)
    assert law == Backlash(1e-3, 1e5, 3.0, 1e-5)
    k, c, law = MeshSpec(stiffness=1e5, damping=3.0, backlash=0.5e-3,
                         contact_damping=7.0).resolve("i1", VALUES)
    assert law == Backlash(0.5e-3, 1e5, 7.0, 0.0) and c == 0.0
    # a clearance below 1 rad is a clearance; none (0) gives the linear mesh
    assert MeshSpec(stiffness=1e5, damping=3.0).resolve("i1", VALUES) == (1e5, 3.0, None)


@pytest.mark.parametrize("spec, field, value, words", [
    (MeshSpec(stiffness=0.0), "i1.stiffness", 0.0, "must be finite and > 0"),
    (MeshSpec(stiffness=1.0, damping=-1.0), "i1.damping", -1.0, "must be finite and >= 0"),
    (MeshSpec(stiffness="x"), "i1.stiffness", "x", "must be a number"),
    (MeshSpec(stiffness=1e5, backlash=1e-3, contact_damping=-2.0), "i1.contact_damping",
     -2.0, ">= 0"),
])
def test_bad_mesh_values_name_field_and_value(spec, field, value, words):
    with pytest.raises(ParameterError) as exc:
        spec.resolve("i1", VALUES)
    assert (exc.value.field, exc.value.value) == (field, value)
    assert words in exc.value.message


def test_unit_stiffness_and_damping_are_accepted():
    """1 N m/rad is a (soft) stiffness, not a forbidden value."""
    assert MeshSpec(stiffness=1.0, damping=1.0).resolve("i1", VALUES) == (1.0, 1.0, None)


def test_apply_meshes_puts_k_c_and_law_on_the_gear():
    pt = powertrain("single", vehicle="grounded")
    spec = MeshSpec(stiffness=2e5, damping=1.5, backlash=1e-3)
    net = apply_meshes(pt.network, {"i1": spec}, pt.parameters.values)
    g = {m.name: m for m in net.gears}["i1"]
    assert (g.stiffness, g.damping) == (2e5, 0.0)
    assert g.law == Backlash(1e-3, 2e5, 1.5, 0.0)
    net = apply_meshes(pt.network, {"i1": MeshSpec(stiffness=2e5, damping=1.5)},
                       pt.parameters.values)
    g = {m.name: m for m in net.gears}["i1"]
    assert (g.stiffness, g.damping, g.law) == (2e5, 1.5, None)
    with pytest.raises(ParameterError) as exc:
        apply_meshes(pt.network, {"i3": MeshSpec()}, pt.parameters.values)
    assert (exc.value.field, exc.value.value) == ("mesh", "i3")
    assert "no such gear mesh (i1, i2)" in exc.value.message


def test_damper_file_errors(tmp_path):
    """A missing file names --damper and the path; two stages need one breakpoint, and one
    stage with a breakpoint is not a linear damper either."""
    missing = tmp_path / "none.toml"
    with pytest.raises(InputError) as exc:
        load_damper(missing, 4500.0)
    assert (exc.value.field, exc.value.value) == ("--damper", str(missing))
    assert "no such damper alternative or file" in exc.value.message
    for text in ("stages = [100.0, 200.0]\n", "stages = [100.0]\nbreakpoints = [0.1]\n"):
        f = tmp_path / "d.toml"
        f.write_text(text)
        with pytest.raises(ParameterError) as exc:
            load_damper(f, 4500.0)
        assert exc.value.field == "stiffnesses"


@pytest.mark.parametrize("kwargs, text", [
    ({"model": "single", "vehicle": "grounded"},
     "Powertrain(single lay-shaft, gear 4 (i1 = 1), vehicle grounded, "
     "set 'walker2014-table1-fit')"),
    ({"model": "dual", "gear": 2, "overrides": {"K1": [1000.0, 2000.0]},
      "meshes": {"i1": "default"}},
     "Powertrain(dual lay-shaft, gear 2 (i1 = 2.4), vehicle free, set "
     "'walker2014-table1-fit', flexible meshes ['i1'], batch (2,))"),
    ({"model": "single", "overrides": {"i1": 2.0}},
     "Powertrain(single lay-shaft, i1 = 2 (custom), vehicle free, set "
     "'walker2014-table1-fit')"),
    ({"model": "single", "overrides": {"i1": [2.0, 3.0]}},
     "Powertrain(single lay-shaft, i1 varied, vehicle free, set "
     "'walker2014-table1-fit', batch (2,))"),
])
def test_powertrain_repr(kwargs, text):
    """The one-line summary says the layout, the gear (Table 1's gear 2 is i1 = 2.4), a
    custom or varied i1, the vehicle, the set, flexible meshes and the batch."""
    assert repr(powertrain(**kwargs)) == text


K1 = 4500.0  # N m/rad, Table 1


def test_damper_alternatives_with_every_override():
    """Eq. 20 (k1a for twist <= 0, k1b beyond the breakpoint 0) plus Eq. 21 hysteresis, each
    value taken from the override of the same name."""
    from dctvib.model.laws import CombinedLaw, Hysteresis, MultiStageStiffness
    from dctvib.presets.dampers import damper

    d = damper("alt4", K1, k1a=5000.0, k1b=2000.0, H1=3.0, H2=4.0, phi1=0.1, phi2=0.2,
               smoothing=1e-3, velocity_smoothing=0.5, displacement_smoothing=1e-4)
    assert d.name == "alt4"
    assert d.law == CombinedLaw((MultiStageStiffness((5000.0, 2000.0), (0.0,), 1e-3),
                                 Hysteresis(3.0, 4.0, 0.1, 0.2, 0.5, 1e-4)))
    assert d.description == ("Eq. 20 k1a = 5000, k1b = 2000 N m/rad + Eq. 21 (reading) "
                             "hysteresis H1 = 3, H2 = 4 N m")


def test_damper_alternative_defaults():
    """alt1: Eq. 20 alone with k1b = K1 / 2 and 2 mrad smoothing; alt2: K1 with H1 = H2 =
    10 N m (1 rad/s and 2 mrad smoothing); linear: no law."""
    from dctvib.model.laws import CombinedLaw, Hysteresis, LinearStiffness, MultiStageStiffness
    from dctvib.presets.dampers import damper

    assert damper("alt1", K1).law == MultiStageStiffness((K1, K1 / 2), (0.0,), 0.002)
    d = damper("alt2", K1, k1a=4000.0)
    assert d.law == CombinedLaw((LinearStiffness(4000.0),
                                 Hysteresis(10.0, 10.0, 0.0, 0.0, 1.0, 0.002)))
    assert d.description == ("linear K1 = 4000 N m/rad + Eq. 21 (reading) hysteresis "
                             "H1 = 10, H2 = 10 N m")
    lin = damper("linear", K1)
    assert (lin.name, lin.law, lin.description) == ("linear", None, "linear K1 = 4500 N m/rad")


def test_damper_errors_name_field_and_value(tmp_path):
    from dctvib.presets.dampers import damper

    with pytest.raises(ParameterError) as exc:
        damper("alt2", K1, H3=1.0)
    assert (exc.value.field, exc.value.value, exc.value.message) == (
        "H3", 1.0, "unknown damper override")
    with pytest.raises(InputError) as exc:
        damper("alt9", K1)
    assert (exc.value.field, exc.value.value) == ("--damper", "alt9")
    assert exc.value.message.startswith("unknown damper: expected linear")
    # a .toml name that is not there is a missing file, not an unknown alternative
    with pytest.raises(InputError) as exc:
        damper(str(tmp_path / "no.toml"), K1)
    assert "no such damper alternative or file" in exc.value.message


def test_damper_file_by_name_and_alternative_names_first(tmp_path, monkeypatch):
    """An existing file is read whatever its suffix (the stiffness defaults to K1); an
    alternative's name is the alternative even if a file of that name exists."""
    from dctvib.model.laws import CombinedLaw, Hysteresis, LinearStiffness
    from dctvib.presets.dampers import damper

    f = tmp_path / "mine.dmp"
    f.write_text("H1 = 5.0\nH2 = 6.0\n")
    d = damper(str(f), K1)
    assert d.name == "mine"
    assert d.law == CombinedLaw((LinearStiffness(K1), Hysteresis(5.0, 6.0, 0.0, 0.0, 1.0,
                                                                 0.002)))
    monkeypatch.chdir(tmp_path)
    (tmp_path / "linear").write_text("not = 'a damper'\n")
    assert damper("linear", K1).law is None


def test_damper_system_keeps_coords_and_names_the_damper():
    from dctvib.presets.dampers import damper, damper_system

    pt = powertrain("single", vehicle="grounded", overrides={"K2": [1e4, 2e4]})
    s = damper_system(pt, damper("alt2", K1))
    assert s.meta == {**pt.system.meta, "damper": "alt2"}
    assert list(s.coords) == ["K2"]
    np.testing.assert_array_equal(s.coords["K2"], [1e4, 2e4])
    assert s.laws[s.couplings.index("K1")] is not None


@pytest.mark.parametrize("model, meshes, labels", [
    ("dual", ("i1", "i2", "i3"), ("1", "2", "3A", "3B", "4", "5A", "5B", "5C", "6")),
    ("single", ("i1", "i2"), ("1", "2", "3A", "3B", "4", "5A", "5B", "6")),
])
def test_flexible_mesh_gears_carry_the_papers_inertia_labels(model, meshes, labels):
    """With every mesh flexible all the paper's inertias (Fig. 3/4: J1 ... J6, the gears 3A,
    5A, 5C) are DOFs, labelled as in the paper; the network is named after the layout."""
    pt = powertrain(model, meshes={m: "default" for m in meshes})
    assert pt.system.labels == labels
    assert pt.network.name == f"{model} lay-shaft DCT"


def test_damper_file_keys_are_read(tmp_path):
    """Every optional key of a damper file reaches the damper: coupling, description and
    both hysteresis smoothings."""
    from dctvib.model.laws import CombinedLaw, Hysteresis, LinearStiffness

    f = tmp_path / "d.toml"
    f.write_text('coupling = "K2"\ndescription = "mine"\nH1 = 5.0\n'
                 "velocity_smoothing = 0.25\ndisplacement_smoothing = 0.001\n")
    d = load_damper(f, K1)
    assert (d.coupling, d.description) == ("K2", "mine")
    assert d.law == CombinedLaw((LinearStiffness(K1), Hysteresis(5.0, 5.0, 0.0, 0.0, 0.25,
                                                                 0.001)))
