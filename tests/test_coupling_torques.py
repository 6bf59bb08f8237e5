"""Torques carried by the couplings: equilibrium of the synchronizer, time histories,
peak-to-peak, and the same numbers from the linear and the harmonic-balance paths."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dctvib.cli.main import main
from dctvib.linear.steady_state import steady_state
from dctvib.presets import powertrain


@pytest.mark.parametrize("model", ["single", "dual"])
def test_synchronizer_equilibrium_through_k3_k4(model):
    """Eq. 4 (single): J4 t4'' = -T_K3 + T_K4; Eq. 10 (dual): J4 t4'' = T_K4, with the
    coupling torque T = k (theta_b - theta_a) + c (rate_b - rate_a)."""
    system = powertrain(model, vehicle="grounded").system
    r = steady_state(system, "inline6", 130.0, 90.0)
    j = system.dof_index("synchronizer")
    k3, k4 = system.coupling_index("K3"), system.coupling_index("K4")
    inertia = r.synchronizer_inertia_torque_nm
    T = r.coupling_torque_nm
    expected = T[:, k4] - (T[:, k3] if model == "single" else 0.0)
    np.testing.assert_allclose(inertia, expected, rtol=1e-9, atol=1e-9 * np.abs(T).max())
    assert np.isclose(system.J[j, j], powertrain(model).parameters["J4"])


def test_history_and_peak_to_peak_of_coupling_torques():
    r = steady_state(powertrain("dual", vehicle="grounded").system, "inline4", 100.0, 100.0)
    h = r.time_history(revolutions=2.0, points=40_001)  # two fundamental periods
    brute = h.coupling_torque_nm.max(axis=0) - h.coupling_torque_nm.min(axis=0)
    np.testing.assert_allclose(r.coupling_torque_p2p_nm, brute, rtol=1e-6)
    series = h.series()
    np.testing.assert_array_equal(series["K4_torque_nm"], h.coupling_torque_nm[:, 3])
    df = r.coupling_dataframe()
    assert set(df.coupling) == {"K1", "K2", "K3", "K4", "K5"} and set(df.order) == {2.0, 4.0}
    row = df[(df.coupling == "K1") & (df.order == 2.0)].iloc[0]
    assert np.isclose(row.torque_amplitude_nm, abs(r.coupling_torque_nm[0, 0]))


def _json(args, capsys):
    assert main(args) == 0
    return json.loads(capsys.readouterr().out)


def test_linear_and_harmonic_balance_report_the_same_coupling_torques(capsys):
    base = ["response", "--vehicle", "grounded", "--model", "single", "--speed", "100", "--format",
            "json"]
    lin = _json(base, capsys)["couplings"]
    hbm = _json(base + ["--damper", "linear", "--method", "hbm"], capsys)["couplings"]
    assert set(lin) == set(hbm) == {"K1", "K2", "K3", "K4", "K5"}
    for name in lin:
        assert np.isclose(lin[name]["torque_p2p_nm"], hbm[name]["torque_p2p_nm"], rtol=1e-4)
        for a, b in zip(lin[name]["orders"], hbm[name]["orders"], strict=True):
            assert a["order"] == b["order"]
            assert np.isclose(a["torque_amplitude_nm"], b["torque_amplitude_nm"], rtol=1e-6)
            assert np.isclose(np.exp(1j * a["torque_phase_rad"]),
                              np.exp(1j * b["torque_phase_rad"]), atol=1e-6)


def test_nonlinear_damper_changes_the_damper_torque(capsys):
    base = ["response", "--vehicle", "grounded", "--model", "single", "--speed", "100", "--format",
            "json"]
    lin = _json(base, capsys)["couplings"]["K1"]["torque_p2p_nm"]
    alt1 = _json(base + ["--damper", "alt1", "--method", "hbm"], capsys)["couplings"]
    assert alt1["K1"]["torque_p2p_nm"] < 0.8 * lin  # the softer branch carries less
