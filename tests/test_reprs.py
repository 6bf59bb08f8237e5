"""Every result class has a concise repr (python-control-like: class, sizes, main
numbers) and a small HTML repr for notebooks."""

from __future__ import annotations

import inspect
import re

import numpy as np
import pytest

from dctvib import powertrain
from dctvib.linear import modal_analysis, undamped_modes
from dctvib.linear.campbell import campbell
from dctvib.linear.steady_state import steady_state
from dctvib.linear.waveform import waveform_shape
from dctvib.model import Backlash, TorsionalNetwork, assemble
from dctvib.results.result_repr import MAX_LINES, result_repr
from package_modules import numerics_modules


def _result_classes():
    """Every ``class ...Result`` defined in dctvib's numerics (every layer below plotting)."""
    found = {}
    for mod in numerics_modules():
        for name, obj in vars(mod).items():
            if (inspect.isclass(obj) and name.endswith("Result")
                    and obj.__module__ == mod.__name__):
                found[name] = obj
    return found


# classes with a repr of their own, as concise (statistics with intervals; asserted in
# tests/test_engagement_statistics.py), still at most MAX_LINES lines
OWN_REPR = {"MonteCarloResult"}


def test_every_result_class_uses_the_concise_repr():
    classes = _result_classes()
    assert len(classes) >= 12  # the classes the issue lists, and the waveform one
    plain = [n for n, c in classes.items()
             if (c.__repr__ is not result_repr and n not in OWN_REPR)
             or not hasattr(c, "_repr_html_")]
    assert not plain, f"result classes without the concise repr: {plain}"


@pytest.fixture(scope="module")
def results():
    pt = powertrain("single", vehicle="grounded", overrides={"K1": np.array([500.0, 4500.0])})
    ss = steady_state(pt.system, "inline4", 100.0, 100.0)
    out = {
        "ModalResult": modal_analysis(pt.system),
        "UndampedModalResult": undamped_modes(powertrain("dual").system),
        "SteadyStateResult": ss,
        "CampbellResult": campbell(powertrain("single", vehicle="grounded").system, "inline4",
                                   np.linspace(20.0, 400.0, 50), 100.0),
        "WaveformShapeResult": waveform_shape(ss, labels=["soft", "stiff"]),
    }
    from dctvib.timedomain.rattle import rattle
    from dctvib.timedomain.transient import given, simulate

    net = (TorsionalNetwork(name="gap").add_inertia("x", 0.02)
           .couple("gap", "x", None, stiffness=5e3, law=Backlash(0.02, 5e3))
           .add_input("u", "x"))
    s = assemble(net)
    out["TransientResult"] = simulate(s, [], 0.05, initial=given(s, [0.0], [3.0]))
    out["RattleResult"] = rattle(s, [], 0.05, initial=given(s, [0.0], [3.0]))
    return out


def test_reprs_are_short_and_name_class_and_size(results):
    for name, res in results.items():
        text = repr(res)
        lines = text.splitlines()
        assert type(res).__name__ == name
        assert lines[0].startswith(f"<{name}: "), text
        assert len(lines) <= MAX_LINES < 15, text
        assert all(len(ln) <= 120 for ln in lines), text
        assert "array(" not in text  # no numpy dump
        html = res._repr_html_()
        assert html.startswith("<div>") and f"<b>{name}</b>" in html and "<table>" in html


def test_repr_shows_sizes_and_main_numbers(results):
    m = results["ModalResult"]
    text = repr(m)
    assert "batch (2,)" in text and "5 dofs" in text and "modes 5" in text
    # a (2, 5) array is summarised by its shape and range, not dumped
    f = m.frequency_hz
    assert f"frequency_hz: shape (2, 5), {f.min():.4g} .. {f.max():.4g}" in text
    u = results["UndampedModalResult"]
    # six modes of the dual full model, each shown to 4 significant digits
    assert "frequency_hz: [" + ", ".join(f"{x:.4g}" for x in u.frequency_hz) + "]" in repr(u)
    w = results["WaveformShapeResult"]
    assert re.search(r"rise_fraction: \[[0-9.]+, [0-9.]+\]", repr(w))
    assert "2 labels" in repr(w)
    c = repr(results["CampbellResult"])
    assert "speed_rad_s: shape (50,), 20 .. 400" in c
