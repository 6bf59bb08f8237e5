"""The batched Campbell sweep (issue 11) gives the per-speed loop's numbers to 1e-12:
order amplitudes, peak-to-peak, order lines and the resonances crossed."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib import modal_analysis, powertrain
from dctvib.linear.campbell import campbell
from dctvib.linear.modal import OSCILLATORY
from dctvib.linear.periodic import peak_to_peak_grid
from dctvib.linear.steady_state import steady_state


@pytest.mark.parametrize("model,engine,dof", [("single", "inline4", "synchronizer"),
                                              ("dual", "v8", "clutch"),
                                              ("single", "inline6", "gear")])
def test_campbell_equals_per_speed_loop(model, engine, dof):
    system = powertrain(model, vehicle="grounded").system
    speeds = np.linspace(50.0, 600.0, 200)
    res = campbell(system, engine, speeds, 80.0, dof=dof)
    j = system.dof_index(dof)
    for i, s in enumerate(speeds):
        one = steady_state(system, engine, s, 80.0)
        np.testing.assert_allclose(res.angle_amplitude_rad[i], np.abs(one.angle_rad[:, j]),
                                   rtol=1e-12)
        np.testing.assert_allclose(res.acceleration_amplitude_rad_s2[i],
                                   np.abs(one.acceleration_rad_s2[:, j]), rtol=1e-12)
        assert res.angle_p2p_rad[i] == pytest.approx(one.angle_p2p_rad[j], rel=1e-12)
        # the previous grid search agrees (or was lower: it could miss the global extreme)
        old = peak_to_peak_grid(one.angle_rad[:, j:j + 1], one.omega_rad_s,
                                one.period_s)[0]
        assert res.angle_p2p_rad[i] >= old * (1 - 1e-12)
    np.testing.assert_allclose(res.order_lines_hz(),
                               speeds[:, None] * res.orders[None, :] / (2 * np.pi),
                               rtol=1e-15)
    modes = modal_analysis(system)
    f = modes.frequency_hz[modes.kind == OSCILLATORY]
    cross = 2 * np.pi * f[None, :] / res.orders[:, None]
    expect = np.sort(cross[(cross >= speeds[0]) & (cross <= speeds[-1])])
    np.testing.assert_allclose(res.resonances()["speed_rad_s"].to_numpy(), expect,
                               rtol=1e-13)
