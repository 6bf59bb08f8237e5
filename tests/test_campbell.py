"""Engine speed sweep and Campbell chart: crossings, amplitudes, validation."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib import modal_analysis, powertrain
from dctvib.errors import ExcitationError, ModelError
from dctvib.excitation import ENGINES, EngineModel, Harmonic
from dctvib.linear.campbell import RAD_S_TO_RPM, campbell
from dctvib.linear.steady_state import steady_state
from dctvib.model import TorsionalNetwork, assemble


@pytest.mark.parametrize("model", ["single", "dual"])
def test_crossings_are_2pi_f_over_n(model):
    sys = powertrain(model, vehicle="grounded").system
    speeds = np.linspace(10.0, 600.0, 50)
    r = campbell(sys, "inline6", speeds)
    modes = modal_analysis(sys)
    expect = [(n, m + 1, 2 * np.pi * f / n) for n in (3, 6, 9)
              for m, f in enumerate(modes.frequency_hz) if 10.0 <= 2 * np.pi * f / n <= 600.0]
    df = r.resonances()
    assert len(df) == len(expect) > 0
    got = sorted(zip(df.order, df["mode"], df.speed_rad_s, strict=True))
    for (n, m, s), (gn, gm, gs) in zip(sorted(expect), got, strict=True):
        assert (gn, gm) == (n, m)
        assert gs == pytest.approx(s, rel=1e-12)
    np.testing.assert_allclose(df.speed_rpm, df.speed_rad_s * 60 / (2 * np.pi))
    assert RAD_S_TO_RPM == pytest.approx(9.549296585513721)
    row = df.iloc[0]
    k = int(row["mode"]) - 1
    assert row.damping_ratio == pytest.approx(modes.damping_ratio[k])
    assert row.natural_frequency_hz == pytest.approx(modes.frequency_hz[k])


def test_amplitudes_equal_steady_state_and_peak_at_crossing():
    J, k, c = 0.1, 4000.0, 0.2  # zeta = 0.005
    net = (TorsionalNetwork().add_inertia("m", J).ground("k", "m", k, c)
           .add_input("engine", "m"))
    sys = assemble(net)
    eng = EngineModel("e", (Harmonic(2.0, 1.0), Harmonic(3.0, 0.5)))
    speeds = np.linspace(5.0, 150.0, 3000)
    r = campbell(sys, eng, speeds, 10.0, dof="m")
    one = steady_state(sys, eng, speeds[1234], 10.0)
    np.testing.assert_allclose(r.angle_amplitude_rad[1234], np.abs(one.angle_rad[:, 0]))
    np.testing.assert_allclose(r.angle_p2p_rad[1234], one.angle_p2p_rad[0])
    wn = np.sqrt(k / J)
    for kk, n in enumerate(eng.orders):
        peak = speeds[np.argmax(r.angle_amplitude_rad[:, kk])]
        assert peak == pytest.approx(wn / n, rel=2e-3)
    np.testing.assert_allclose(r.order_lines_hz()[:, 0], 2 * speeds / (2 * np.pi))
    df = r.to_dataframe()
    assert len(df) == 2 * len(speeds)
    assert {"speed_rad_s", "speed_rpm", "order", "frequency_hz", "angle_amplitude_rad",
            "velocity_amplitude_rad_s", "acceleration_amplitude_rad_s2",
            "angle_p2p_rad"} <= set(df.columns)


def test_zero_speed_is_rejected():
    """At 0 rad/s the orders have no frequency: an amplitude there would be a static
    deflection with zero peak-to-peak, so the sweep refuses it."""
    sys = powertrain("single", vehicle="grounded").system
    with pytest.raises(ExcitationError, match="> 0"):
        campbell(sys, "inline4", np.array([0.0, 50.0, 100.0]))


def test_campbell_validation():
    sys = powertrain("single", vehicle="grounded").system
    with pytest.raises(ExcitationError):
        campbell(sys, "inline4", np.array([100.0, 50.0]))
    with pytest.raises(ExcitationError):
        campbell(sys, "inline4", np.array([100.0]))
    with pytest.raises(ExcitationError):
        campbell(sys, "inline4", np.array([-1.0, 50.0]))
    with pytest.raises(ModelError):
        campbell(sys, "inline4", np.array([10.0, 50.0]), dof="wheel")
    batch = powertrain("single", vehicle="grounded", overrides={"K1": [1e3, 2e3]}).system
    with pytest.raises(ExcitationError):
        campbell(batch, "inline4", np.array([10.0, 50.0]))


def test_plot_smoke():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sys = powertrain("dual", vehicle="grounded").system
    r = campbell(sys, ENGINES["v8"], np.linspace(10, 300, 30))
    axes = r.plot().axes
    assert len(axes[0].lines) >= 3
    plt.close(axes[0].figure)
