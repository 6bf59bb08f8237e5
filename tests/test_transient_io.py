"""Transient simulation: bad input, solver failures, result export (atomic files)."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from dctvib.errors import DctvibError, ExcitationError, InputError, SolverError
from dctvib.excitation import RoadLoad, engine
from dctvib.presets import powertrain
from dctvib.timedomain.transient import (
    EngineTorque,
    RoadLoadTorque,
    TorqueFunction,
    TransientResult,
    given,
    powertrain_loads,
    simulate,
)


@pytest.fixture(scope="module")
def pt():
    return powertrain("single")


@pytest.fixture(scope="module")
def short(pt):
    loads = powertrain_loads(pt, "inline4", speed=100.0, torque=100.0, incline=0.05)
    return simulate(pt.system, loads, 0.05)


@pytest.mark.parametrize("duration", [0.0, -1.0, math.nan, math.inf, "abc"])
def test_bad_duration(pt, duration):
    with pytest.raises(InputError) as exc:
        simulate(pt.system, [], duration)
    assert exc.value.field == "duration"


def test_non_finite_initial_state(pt):
    s = pt.system
    q = np.zeros(s.n)
    v = np.zeros(s.n)
    v[3] = math.nan
    with pytest.raises(InputError, match=r"initial speeds\[3\]"):
        given(s, q, v)
    with pytest.raises(InputError, match="shape"):
        given(s, np.zeros(3), v)


@pytest.mark.parametrize("phi", [math.pi / 2, -2.0, math.nan])
def test_incline_outside_range(phi):
    road = RoadLoad(1500.0, 0.3, 0.015, 0.3, 2.2)
    with pytest.raises(ExcitationError) as exc:
        RoadLoadTorque(road, phi)
    assert exc.value.field == "incline"


def test_torque_function_nan_names_function_and_time(pt):
    def bad(t, q, v):
        return np.where(t > 0.01, np.nan, 5.0)

    loads = [TorqueFunction(bad, "engine", "spiky", vectorized=True)]
    with pytest.raises(ExcitationError) as exc:
        simulate(pt.system, loads, 0.05, initial="rest")
    text = str(exc.value)
    assert "spiky" in text and "non-finite" in text and "t = 0.01" in text
    assert "\n" not in text


def test_integration_failure_is_raised_with_time(pt):
    loads = powertrain_loads(pt, "inline4", speed=100.0, torque=100.0)
    for method in ("numba-dop853", "scipy-dop853"):
        with pytest.raises(SolverError, match=r"integration failed at t = [0-9.e-]+ s: "
                                              "the maximum number of steps") as exc:
            simulate(pt.system, loads, 1.0, max_steps=20, method=method)
        assert 0 < exc.value.value < 1.0


def test_blow_up_is_raised_not_returned():
    """Negative damping through a user torque: the state overflows; SolverError."""
    s = powertrain("single", vehicle="grounded").system

    def anti_damper(t, q, v):
        return 1e6 * v[..., 0] * (1 + v[..., 0] ** 2)

    with pytest.raises(DctvibError) as exc:
        simulate(s, [TorqueFunction(anti_damper, "engine", "anti")], 10.0,
                 initial=given(s, np.zeros(s.n), np.full(s.n, 1e-3)))
    assert isinstance(exc.value, SolverError | ExcitationError)
    assert "t = " in str(exc.value)


def test_loads_validation(pt):
    e = EngineTorque(engine("inline4"), mean_torque=100.0, speed=100.0)
    with pytest.raises(InputError, match="at most one engine"):
        simulate(pt.system, [e, EngineTorque(engine("v8"), mean_torque=1.0, speed=1.0,
                                             target="vehicle")], 0.1)
    with pytest.raises(InputError, match="unknown load target"):
        simulate(pt.system, [EngineTorque(engine("inline4"), mean_torque=1.0, speed=1.0,
                                          target="nowhere")],
                 0.1)
    with pytest.raises(InputError, match="numba-dop853 needs"):
        simulate(pt.system, [TorqueFunction(lambda t, q, v: 0 * t, "engine")], 0.1,
                 method="numba-dop853")
    with pytest.raises(InputError, match="unknown method"):
        simulate(pt.system, [e], 0.1, method="euler")
    with pytest.raises(InputError, match="batch"):
        simulate(powertrain("single", overrides={"K1": [1e3, 2e3]}).system, [e], 0.1)


def test_result_frames(short: TransientResult, pt):
    assert short.time_s[0] == 0.0 and short.time_s[-1] == pytest.approx(0.05)
    n, nt = pt.system.n, short.time_s.size
    for arr in (short.angle_rad, short.speed_rad_s, short.acceleration_rad_s2):
        assert arr.shape == (nt, n) and np.all(np.isfinite(arr))
    assert short.coupling_torque_nm.shape == (nt, 5)
    df = short.to_dataframe()
    for col in ("time_s", "engine_angle_rad", "synchronizer_speed_rad_s",
                "vehicle_acceleration_rad_s2", "K4_torque_nm", "engine_torque_nm",
                "road_load_nm"):
        assert col in df.columns
    ds = short.to_xarray()
    assert ds["angle_rad"].dims == ("time_s", "dof")
    assert ds.attrs["solver_method"] == "numba-dop853" and ds.attrs["solver_rtol"] == 1e-10
    # accelerations agree with the derivative of the speeds
    dv = np.gradient(short.speed_rad_s[:, 0], short.time_s)
    assert np.allclose(dv[5:-5], short.acceleration_rad_s2[5:-5, 0], rtol=0.05, atol=50)
    # road load is T_V of Eq. 13 at the vehicle speed
    road = RoadLoad.from_parameters(pt.parameters)
    assert np.allclose(short.road_load_nm, road.torque(short.speed_rad_s[:, -1], 0.05))


def test_csv_and_netcdf_round_trip(short, tmp_path):
    import pandas as pd
    import xarray as xr

    p = short.to_csv(tmp_path / "run.csv")
    back = pd.read_csv(p)
    assert np.allclose(back["synchronizer_angle_rad"], short.angle_rad[:, 3], rtol=1e-9)
    p2 = short.to_netcdf(tmp_path / "run.nc")
    with xr.open_dataset(p2, engine="scipy") as ds:
        assert np.allclose(ds["speed_rad_s"].values, short.speed_rad_s)
        assert list(ds["dof"].values) == list(short.dofs)
    assert sorted(os.listdir(tmp_path)) == ["run.csv", "run.nc"]


def test_failed_write_leaves_nothing(short, tmp_path, monkeypatch):
    import xarray as xr

    target = tmp_path / "run.nc"
    target.write_bytes(b"old")

    def broken(self, path, *a, **k):
        with open(path, "wb") as fh:
            fh.write(b"half")
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    with pytest.raises(OSError):
        short.to_netcdf(target)
    assert target.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["run.nc"]
    with pytest.raises(InputError, match="directory does not exist"):
        short.to_csv(tmp_path / "missing" / "run.csv")
