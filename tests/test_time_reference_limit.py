"""Issue 24 (the hang): ``dctvib response --damper FILE`` with ``stages = [1e-30, 1e30]``
ran for hours in the time integration (about 1e13 explicit steps a period). It is refused
before the integration starts, in one line naming the stiffness; the shipped dampers are
a thousand times inside the limit."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.nonlinear.harmonic_balance import time_reference as tr
from dctvib.nonlinear.harmonic_balance.condensation import nonlinear_system
from dctvib.presets import powertrain
from dctvib.presets.dampers import damper, damper_system


@pytest.fixture
def no_integration(monkeypatch):
    """Fail at once (instead of hanging) if the time integration starts."""
    def refuse(*args, **kwargs):
        raise AssertionError("the time integration started")

    monkeypatch.setattr(tr, "_integrate", refuse)


def test_a_damper_too_stiff_to_integrate_is_refused_before_it_starts(run_cli, tmp_path,
                                                                     no_integration):
    f = tmp_path / "d.toml"
    f.write_text("stages = [1e-30, 1e30]\nbreakpoints = [0.0]\n")
    r = run_cli("response", "--speed", "100", "--damper", str(f), "--vehicle", "grounded")
    assert r.code == 2
    assert len(r.err_lines) == 1, r.err
    line = r.err_lines[0]
    assert line.startswith("dctvib: error: K1 stiffness = 1e+30: the law's stiffest "
                           "tangent (N m/rad) would make the time integration take about ")
    # |lambda| at least the stage on the lightest inertia it joins: sqrt(1e30 / J) 1/s
    lam = float(line.split("|lambda| = ")[1].split()[0])
    pt = powertrain("single", vehicle="grounded")
    J1, J2 = pt.parameters["J1"], pt.parameters["J2"]
    assert lam >= np.sqrt(1e30 / max(J1, J2))
    assert lam == pytest.approx(np.sqrt(1e30 * (1 / J1 + 1 / J2)), rel=0.05)
    assert r.out == ""


@pytest.mark.parametrize("model", ["single", "dual"])
@pytest.mark.parametrize("kind", ["alt1", "alt2", "alt3", "alt4"])
def test_the_shipped_dampers_are_far_inside_the_limit(model, kind):
    pt = powertrain(model, vehicle="grounded")
    ns = nonlinear_system(damper_system(pt, damper(kind, pt.parameters["K1"])))
    T = 2 * np.pi / 30.0  # the longest period of a plausible engine speed, s
    tr._check_step_count(ns, T * 1000.0 / 2.0, 0.01, 10.0)  # passes with 500x margin
    with pytest.raises(Exception, match="steps a period"):
        tr._check_step_count(ns, T * tr.MAX_STEPS_PER_PERIOD, 0.01, 10.0)
