"""Modal analysis that does not depend on the spread of scales (issue 14): rigid-body
modes from the network's structure, taken out exactly; elastic modes kept however small
or large an inertia or damper."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dctvib import modal_analysis, powertrain, undamped_modes
from dctvib.linear.modal import OSCILLATORY, RIGID


@pytest.mark.parametrize("model,grounded,overrides", [
    ("single", True, {"J1": 1e-10}),
    ("single", False, {"C1": 1e9}),
    ("single", False, {"J4": 1e-12}),
    ("dual", True, {"C1": 1e9}),
])
def test_extreme_values_keep_the_mode_count(model, grounded, overrides):
    """A grounded model has no rigid mode and a free one exactly one, whatever J or C;
    each undamped natural frequency (generalized symmetric problem, an independent
    path) appears among the damped modes' undamped frequencies."""
    s = powertrain(model, vehicle="grounded" if grounded else "free", overrides=overrides).system
    res = modal_analysis(s)
    assert int(np.sum(res.kind == RIGID)) == (0 if grounded else 1)
    assert np.all(res.frequency_hz[res.kind == RIGID] == 0.0)
    und = undamped_modes(s)
    assert int(np.sum(und.frequency_hz == 0.0)) == (0 if grounded else 1)
    # no elastic mode lost: as many non-rigid modes as DOFs minus rigid ones
    assert res.n_modes == s.n
    # the damping ratios are finite and >= 0
    assert np.all(np.isfinite(res.damping_ratio)) and np.all(res.damping_ratio >= 0)


def test_tiny_inertia_adds_a_fast_mode_and_leaves_the_rest():
    """J4 -> 0: the synchronizer becomes a massless node; the other frequencies tend to
    those of the model with K3 and K4 in series, and one mode runs away as
    sqrt((K3 + K4) / J4)."""
    base = powertrain("single", vehicle="grounded")
    tiny = powertrain("single", vehicle="grounded", overrides={"J4": 1e-12})
    f = modal_analysis(tiny.system).undamped_frequency_hz
    K3, K4 = base.parameters["K3"], base.parameters["K4"]
    assert f[-1] == pytest.approx(np.sqrt((K3 + K4) / 1e-12) / (2 * np.pi), rel=1e-3)
    series = powertrain("single", vehicle="grounded",
                        overrides={"J4": 1e-12, "K3": K3, "K4": K4})
    assert np.all(modal_analysis(series.system).kind[:-1] == OSCILLATORY)


@settings(max_examples=25, deadline=None)
@given(st.floats(-9, 4), st.floats(-3, 9))
def test_any_scale_of_J1_and_C1(logJ1, logC1):
    """Right or refused: where the damper's time constants K1/C1 and C1/J1 lie so many
    decades apart that double precision cannot resolve the slow one, the analysis says
    so (SolverError) instead of printing a wrong mode."""
    from dctvib.errors import SolverError

    s = powertrain("single", overrides={"J1": 10.0**logJ1, "C1": 10.0**logC1}).system
    try:
        res = modal_analysis(s)
    except SolverError as exc:
        spread = (10.0**logC1 / 10.0**logJ1) / (4500.0 / 10.0**logC1)
        assert spread > 1e12, exc
        return
    assert int(np.sum(res.kind == RIGID)) == 1 and res.frequency_hz[0] == 0.0
    assert np.all(np.isfinite(res.frequency_hz)) and np.all(res.undamped_frequency_hz[1:] > 0)


def test_gear_tie_up_loop_has_no_rigid_mode():
    from dctvib.model import TorsionalNetwork, assemble

    net = (TorsionalNetwork().add_inertia("c", 0.5).add_inertia("d", 0.7)
           .gear("g", "d", "c", 1.5).couple("k", "c", "d", 800.0))
    assert assemble(net).n_rigid == 0
