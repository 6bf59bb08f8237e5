"""The simplified (vehicle grounded) model against the full transient model (Eqs. 16-19)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dctvib.excitation import engine
from dctvib.presets import powertrain
from dctvib.timedomain.transient.simplification import (
    NUMERICAL_TOL,
    SIMPLIFICATION_TOL,
    direct_response,
    fit_orders,
    simplification_check,
)


def test_fit_orders_recovers_amplitudes_with_trend():
    t = np.linspace(3.0, 3.0 + 20 * 2 * np.pi / 200, 4001)[:-1]
    Z = np.array([0.05 * np.exp(2.1j), 0.0013 * np.exp(0.4j)])
    w = np.array([200.0, 400.0])
    x = 7.0 + 100.0 * t + 0.3 * t**2 + np.imag(np.exp(1j * np.outer(t, w)) @ Z)
    got, resid = fit_orders(t, x, w)
    assert np.allclose(got, Z, rtol=1e-9, atol=1e-12)
    assert resid < 1e-9


def test_grounded_reference_matches_direct_solve():
    """The other engineer's steady_state and a direct solve agree on the grounded model."""
    from dctvib.linear.steady_state import steady_state

    s = powertrain("single", vehicle="grounded").system
    e = engine("inline4")
    X = direct_response(s, s.B[:, 0], e.complex_amplitudes(100.0), e.orders * 100.0)
    r = steady_state(s, e, 100.0, 100.0)
    np.testing.assert_allclose(np.asarray(r.angle_rad), X, rtol=1e-10, atol=0)


@pytest.mark.slow
@pytest.mark.parametrize("model", ["single", "dual"])
def test_simplification_check(model):
    c = simplification_check(model)
    # balanced operating point: the incline is solved, ~5 degrees
    assert 0.05 < c.incline_rad < 0.15
    assert c.engine_speed_rad_s == 100.0
    assert c.passes()
    assert np.all(c.simplification_error <= SIMPLIFICATION_TOL)
    assert np.all(c.numerical_error <= NUMERICAL_TOL)
    # the simulated difference to the grounded model is the one linear theory predicts
    assert np.allclose(c.simplification_error, c.predicted_simplification_error,
                       rtol=0.2, atol=2e-6)
    # and it is not zero: the finite vehicle inertia is visible. The vehicle follows the
    # final drive by X6 / X5B = z5 / (z5 - J6 w^2), z5 = K5 + i w C5; element 4 feels part
    w = c.omega_rad_s
    z5 = 1270.0 + 1j * w * 25.7
    assert np.allclose(c.vehicle_ratio, z5 / (z5 - 135.0 * w**2), rtol=1e-3)
    frac = c.predicted_simplification_error / np.abs(c.vehicle_ratio)
    assert np.all((frac > 0.01) & (frac < 1.0))
    lo, hi = c.fit_window_s
    assert hi == 10.0 and hi - lo <= 1.0
    n_periods = (hi - lo) / (2 * math.pi / 200.0)
    assert n_periods == pytest.approx(round(n_periods), abs=1e-6)
    df = c.to_dataframe()
    assert {"simulated_vs_grounded_rel", "grounded_amplitude_rad"} <= set(df.columns)


@pytest.mark.slow
def test_report_section():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dctvib.parameters import DEFAULT_SET
    from dctvib.reporting.document import ReportContext
    from dctvib.reporting.sections import SECTIONS, transient

    assert transient.build in SECTIONS
    sec = transient.build(ReportContext(params=DEFAULT_SET))
    try:
        assert [f.holds for f in sec.findings] == [True, True]
        assert {t.name for t in sec.tables} == {"transient_operating_points",
                                               "simplification_check"}
        assert len(sec.figures) == 4
        assert "X6 / X5B" in " ".join(sec.paragraphs)
        tab = next(t.frame for t in sec.tables if t.name == "simplification_check")
        assert (tab["simulated_vs_grounded_rel"] <= SIMPLIFICATION_TOL).all()
    finally:
        for f in sec.figures:
            plt.close(f.figure)
