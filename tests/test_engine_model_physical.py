"""Slider-crank engines as EngineModels: the resolver, the presets' provenance and their
use in the analyses (steady state with the phases the engine implies)."""

from __future__ import annotations

import tomllib
from importlib import resources

import numpy as np
import pytest

from dctvib.errors import ExcitationError
from dctvib.excitation import ENGINES, EngineModel, engine
from dctvib.excitation.engine import REFERENCE_SPEED_RAD_S, REFERENCE_TORQUE_NM
from dctvib.excitation.slider_crank.presets import (
    PHYSICAL_ENGINES,
    PROVENANCES,
    physical_engine,
)
from dctvib.linear.steady_state import steady_state
from dctvib.presets import powertrain


def test_table2_names_unchanged():
    for name, e in ENGINES.items():
        assert engine(name) is e
        assert engine(name, speed=300.0, torque=50.0) is e


@pytest.mark.parametrize("name", PHYSICAL_ENGINES)
def test_preset_resolves_to_engine_model_at_the_operating_point(name):
    e = engine(name, speed=250.0, torque=120.0)
    assert isinstance(e, EngineModel) and e.name == name
    s = physical_engine(name).spectrum(250.0, 120.0)
    keep = s.amplitude_nm > 1e-9 * s.amplitude_nm.max()
    np.testing.assert_allclose(e.orders, s.orders[keep])
    np.testing.assert_allclose(e.amplitudes * 120.0, s.amplitude_nm[keep], rtol=1e-12)
    np.testing.assert_allclose(e.phases, s.phase_rad[keep], rtol=0, atol=1e-12)
    # default: the paper's operating point
    d = engine(name)
    r = engine(name, speed=REFERENCE_SPEED_RAD_S, torque=REFERENCE_TORQUE_NM)
    np.testing.assert_array_equal(d.amplitudes, r.amplitudes)


def test_speed_changes_the_inline4_orders():
    """The inertia order 2 opposes the gas order 2: the ratio falls, then rises past the
    cancellation (notes: minimum near 376 rad/s at full load)."""
    T = 185.0
    a = [engine("si-inline4", speed=w, torque=T).amplitudes[0] for w in (100, 370, 600)]
    assert a[1] < a[0] and a[1] < a[2] and a[1] < 0.2


@pytest.mark.parametrize("name", PHYSICAL_ENGINES)
def test_preset_files_give_provenance_for_every_value(name):
    """Every value in the shipped file is a {value, provenance, note} table; the file is
    package data (found through importlib.resources, covered by data/**/*.toml)."""
    text = resources.files("dctvib").joinpath("data", "engines", f"{name}.toml").read_text(
        encoding="utf-8")
    raw = tomllib.loads(text)
    assert raw["meta"]["name"] == name
    for sec in ("geometry", "firing", "pressure"):
        for key, val in raw[sec].items():
            assert isinstance(val, dict), (sec, key)
            assert val["provenance"] in PROVENANCES, (sec, key)
            assert val["note"], (sec, key)


def test_user_slider_crank_file(tmp_path):
    """A TOML file with [geometry] is a slider-crank engine wherever an engine is taken;
    bad values name their field."""
    src = resources.files("dctvib").joinpath("data", "engines", "si-inline4.toml").read_text(
        encoding="utf-8")
    f = tmp_path / "mine.toml"
    f.write_text(src.replace('name = "si-inline4"', 'name = "mine"'), encoding="utf-8")
    e = engine(f, speed=100.0, torque=100.0)
    assert e.name == "mine"
    np.testing.assert_allclose(e.amplitudes, engine("si-inline4").amplitudes, rtol=1e-12)
    for old, new, field in (("bore_m = { value = 0.086", "bore_m = { value = -0.086", "bore_m"),
                            ("conrod_m = { value = 0.143", "conrod_m = { value = 0.03",
                             "conrod_m"),
                            ("[1, 3, 4, 2]", "[1, 3, 3, 2]", "firing_order"),
                            ("gamma =", "gamma_typo =", "gamma_typo")):
        f.write_text(src.replace(old, new, 1), encoding="utf-8")
        with pytest.raises(ExcitationError) as exc:
            engine(f)
        assert exc.value.field == field


def test_steady_state_with_physical_engine_uses_its_phases():
    """The response to a physical engine is the superposition of its orders with their
    phases: zero phases (Table 2 style) keep every order's amplitude but change the
    peak-to-peak."""
    pt = powertrain("single", vehicle="grounded")
    e = engine("si-inline4", speed=100.0, torque=100.0)
    ss = steady_state(pt.system, e, 100.0, 100.0)
    j = pt.system.dof_index("engine")
    zero = EngineModel("zero-phase", tuple(type(h)(h.order, h.amplitude, 0.0)
                                           for h in e.harmonics))
    sz = steady_state(pt.system, zero, 100.0, 100.0)
    np.testing.assert_allclose(np.abs(ss.angle_rad[:, j]), np.abs(sz.angle_rad[:, j]),
                               rtol=1e-12)
    # the phases set the peak-to-peak (5 % on the engine's acceleration here)
    assert abs(ss.acceleration_p2p_rad_s2[j] / sz.acceleration_p2p_rad_s2[j] - 1) > 0.02
    np.testing.assert_allclose(ss.torque_amplitude_nm, e.amplitudes * 100.0, rtol=1e-12)


def test_misfire_engine_model_has_half_orders():
    e = physical_engine("si-inline6").with_misfire(4).engine_model(150.0, 100.0)
    assert e.fundamental_order() == 0.5
    assert 0.5 in e.orders and 1.0 in e.orders


def test_report_section_states_table2_inconsistency():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dctvib.reporting.document import ReportContext
    from dctvib.reporting.sections import SECTIONS
    from dctvib.reporting.sections import physical_engine as section

    assert section.build in SECTIONS
    sec = section.build(ReportContext("walker2014-table1-fit"))
    plt.close("all")
    names = {t.name for t in sec.tables}
    assert {"physical_engine_orders", "physical_engine_speed_load",
            "fig7_physical_engines"} <= names
    first = sec.findings[0]
    assert first.holds is True and "0.7" in first.evidence and "0.9" in first.evidence
    fig7 = next(t.frame for t in sec.tables if t.name == "fig7_physical_engines")
    assert set(fig7.engine) == {"inline4", "inline6", "v8", *PHYSICAL_ENGINES,
                                section.MISFIRE}
    assert np.all(np.isfinite(fig7.select_dtypes("number").to_numpy()))


def test_engine_name_modifiers():
    """``NAME:misfire=C``, ``:scale=...``, ``:shift_rad=...`` reach every analysis
    through the engine name."""
    e = engine("si-inline4:misfire=3", speed=120.0, torque=80.0)
    ref = physical_engine("si-inline4").with_misfire(3).engine_model(120.0, 80.0)
    assert e.name == "si-inline4:misfire=3"
    np.testing.assert_allclose(e.amplitudes, ref.amplitudes, rtol=1e-12)
    v = physical_engine("si-v8:misfire=2+7:shift_rad=0+0+0.02+0+0+0+0+0")
    assert v.cylinder_scale == (1, 0, 1, 1, 1, 1, 0, 1)
    assert v.cylinder_shift_rad[2] == 0.02
    s = physical_engine("si-inline6:scale=1+1+0.9+1+1+1")
    assert s.cylinder_scale[2] == 0.9
    for bad, field in (("si-inline4:misfire=0", "misfire"), ("si-inline4:foo=1", "engine"),
                       ("si-inline4:scale=1+1", "cylinder_scale"),
                       ("si-inline4:misfire=x", "misfire")):
        with pytest.raises(ExcitationError) as exc:
            engine(bad)
        assert exc.value.field == field
