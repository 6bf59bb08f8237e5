"""Tests added after the mutation run (tools/mutation.sh, see CONTRIBUTING.md) to kill the
non-equivalent mutants that survived it; each expectation is written out here."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dctvib.errors import ExcitationError
from dctvib.excitation import ENGINES, EngineModel, Harmonic, RoadLoad
from dctvib.model import TorsionalNetwork, assemble

ROAD = {"mV": 1500.0, "rT": 0.3, "CR": 0.015, "CD": 0.3, "AV": 2.2}


def test_crank_angle_form_with_phases_any_shape():
    """T0 (1 + sum A_k sin(n_k theta + p_k)) with phases, for a scalar, a 1-D and a 2-D
    theta (the sum runs over the orders, never over theta's axes)."""
    rows = ((1.0, 0.3, 0.7), (2.5, 0.2, -1.2))
    e = EngineModel("p", tuple(Harmonic(n, A, p) for n, A, p in rows))

    def by_hand(theta, T0):
        return T0 * (1 + sum(A * np.sin(n * theta + p) for n, A, p in rows))

    theta2 = np.linspace(0.0, 7.0, 12).reshape(3, 4)
    # a few roundings of O(1) numbers times T0 = 60: 1e-12 N m absolute
    np.testing.assert_allclose(e.torque_at_angle(theta2, 60.0), by_hand(theta2, 60.0),
                               rtol=0, atol=1e-12)
    assert e.torque_at_angle(0.4, 60.0) == pytest.approx(by_hand(0.4, 60.0), rel=1e-14)
    assert np.shape(e.torque_at_angle(theta2[0], 60.0)) == (4,)


def test_cycle_torque_percent_grid():
    """Paper Fig. 6: ``n_points`` crank angles over one cycle (721 by default), from 0 to
    2 pi x revolutions per cycle."""
    e = ENGINES["inline4"]
    theta, pct = e.cycle_torque_percent()
    assert theta.shape == pct.shape == (721,)
    theta, pct = e.cycle_torque_percent(33)
    assert theta.shape == (33,) and theta[-1] == pytest.approx(4 * np.pi, rel=1e-15)
    np.testing.assert_allclose(pct, 100 * (1 + 1.8 * np.sin(2 * theta) + 0.7 * np.sin(4 * theta)),
                               rtol=0, atol=1e-11)


@pytest.mark.parametrize("call", [
    lambda e: e.torque(0.1, math.nan, 100.0),
    lambda e: e.torque_at_angle(0.1, math.inf),
    lambda e: e.oscillating_torque(0.1, math.nan, 100.0),
])
def test_bad_mean_torque_names_the_field(call):
    with pytest.raises(ExcitationError) as exc:
        call(ENGINES["v8"])
    assert exc.value.field == "mean_torque"


def test_road_load_derivative_is_the_slope_of_the_torque():
    """d T_V / d w = 2 a |w| (T_V = T0 + a w |w|), against a central difference of
    ``torque``; a float for a scalar, an array for an array."""
    rl = RoadLoad(**ROAD)
    w = np.array([-30.0, -1.0, 0.5, 12.0, 80.0])
    h = 1e-4
    fd = (rl.torque(w + h) - rl.torque(w - h)) / (2 * h)  # exact for a quadratic piece
    d = rl.dtorque_dspeed(w)
    assert isinstance(d, np.ndarray) and d.shape == w.shape
    # a difference quotient of O(1e3) N m values: ~1e-9 round-off over 2e-4
    np.testing.assert_allclose(d, fd, rtol=1e-6)
    a = 0.5 * 0.3 * 1.2 * 2.2 * 0.3 ** 3  # 0.5 C_D rho A_V r_T^3, default rho = 1.2
    assert rl.rho == 1.2
    np.testing.assert_allclose(d, 2 * a * np.abs(w), rtol=1e-14)
    s = rl.dtorque_dspeed(12.0)
    assert isinstance(s, float) and s == pytest.approx(2 * a * 12.0, rel=1e-14)


def test_ground_defaults_to_no_spring_and_no_damper():
    """``ground(name, node)`` without values adds a zero coupling: K and C stay those of
    the other couplings."""
    base = TorsionalNetwork().add_inertia("a", 1.0).ground("k", "a", stiffness=50.0,
                                                            damping=2.0)
    s = assemble(base.ground("free", "a"))
    np.testing.assert_array_equal(s.K, [[50.0]])  # 50 + 0: exact
    np.testing.assert_array_equal(s.C, [[2.0]])


# -- modal results as tables and datasets ----------------------------------------------
def _batch():
    from dctvib import powertrain

    ratios = np.array([0.8, 1.3, 2.4])
    return ratios, powertrain("single", vehicle="grounded", overrides={"i1": ratios}).system


def test_modal_dataframe_of_a_batch_is_the_arrays_row_by_row():
    from dctvib import modal_analysis

    ratios, system = _batch()
    res = modal_analysis(system)
    df = res.to_dataframe()
    nb, nm = 3, res.n_modes
    assert len(df) == nb * nm
    # variant-major rows: variant v, mode m is row v * nm + (m - 1)
    np.testing.assert_array_equal(df["variant"], np.repeat(np.arange(nb), nm))
    np.testing.assert_array_equal(df["mode"], np.tile(np.arange(1, nm + 1), nb))
    np.testing.assert_array_equal(df["i1"], np.repeat(ratios, nm))
    for col in ("frequency_hz", "undamped_frequency_hz", "damping_ratio"):
        np.testing.assert_array_equal(df[col], getattr(res, col).reshape(-1))
    assert set(df["kind"]) <= {"rigid", "oscillatory", "overdamped"}
    one = modal_analysis(system.variant(1)).to_dataframe()
    assert "variant" not in one and list(one["mode"]) == list(range(1, nm + 1))


def test_modal_xarray_holds_every_array():
    from dctvib import modal_analysis, powertrain

    res = modal_analysis(powertrain("dual").system)
    ds = res.to_xarray()
    np.testing.assert_array_equal(ds["mode"], np.arange(1, 7))
    assert list(ds["dof"].values) == list(res.dofs)
    for name in ("frequency_hz", "undamped_frequency_hz", "damping_ratio"):
        np.testing.assert_array_equal(ds[name].values, getattr(res, name))
    np.testing.assert_array_equal(ds["shape_real"].values, res.shape.real)
    np.testing.assert_array_equal(ds["shape_imag"].values, res.shape.imag)
    assert ds.attrs and all(ds.attrs[k] == str(v) for k, v in res.meta.items())
    shapes = res.shapes_dataframe()
    assert shapes["mode"].min() == 1 and shapes["mode"].max() == 6
    row = shapes[(shapes["mode"] == 2) & (shapes["dof"] == res.dofs[3])].iloc[0]
    assert complex(row.shape_real, row.shape_imag) == res.shape[3, 1]


def test_undamped_table_and_dataset_of_a_batch():
    from dctvib import undamped_modes

    ratios, system = _batch()
    und = undamped_modes(system)
    nm = und.frequency_hz.shape[-1]
    df = und.to_dataframe()
    np.testing.assert_array_equal(df["variant"], np.repeat(np.arange(3), nm))
    np.testing.assert_array_equal(df["mode"], np.tile(np.arange(1, nm + 1), 3))
    np.testing.assert_array_equal(df["frequency_hz"], und.frequency_hz.reshape(-1))
    ds = und.to_xarray()
    assert ds["frequency_hz"].dims == ("variant_0", "mode")
    np.testing.assert_array_equal(ds["mode"], np.arange(1, nm + 1))
    assert list(ds["dof"].values) == list(system.dofs)
    assert ds.attrs and all(ds.attrs[k] == str(v) for k, v in und.meta.items())


# -- damper and engine files: defaults and error details --------------------------------
def _file(tmp_path, text, name="d.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_damper_file_hysteresis_defaults(tmp_path):
    from dctvib.model.laws import CombinedLaw, Hysteresis, LinearStiffness
    from dctvib.presets.dampers import load_damper

    d = load_damper(_file(tmp_path, "H1 = 7.0\n", "only_h1.toml"), 4500.0)
    assert d.name == "only_h1" and d.coupling == "K1"
    assert isinstance(d.law, CombinedLaw)
    spring, hyst = d.law.parts
    assert isinstance(spring, LinearStiffness) and spring.k == 4500.0
    assert isinstance(hyst, Hysteresis)
    # H2 defaults to H1 (and H1 to H2), phases to 0, smoothing to the documented values
    assert (hyst.H1, hyst.H2, hyst.phi1, hyst.phi2) == (7.0, 7.0, 0.0, 0.0)
    assert (hyst.velocity_smoothing, hyst.displacement_smoothing) == (1.0, 2e-3)
    h2 = load_damper(_file(tmp_path, "H2 = 9.0\nphi2 = 0.01\n"), 4500.0).law.parts[1]
    assert (h2.H1, h2.H2, h2.phi1, h2.phi2) == (9.0, 9.0, 0.0, 0.01)
    # no hysteresis keys: the spring alone, described by its summary
    plain = load_damper(_file(tmp_path, "stages = [3000.0]\n"), 4500.0)
    assert isinstance(plain.law, LinearStiffness) and plain.law.k == 3000.0
    assert plain.description == "linear spring 3000 N m/rad"


def test_damper_file_stage_defaults_and_limits(tmp_path):
    from dctvib.errors import ParameterError
    from dctvib.model.laws import MultiStageStiffness, law_summary
    from dctvib.presets.dampers import load_damper

    d = load_damper(_file(tmp_path, "stages = [4500.0, 0.0]\nbreakpoints = [0.01]\n"), 4500.0)
    assert isinstance(d.law, MultiStageStiffness)
    assert d.law.stiffnesses == (4500.0, 0.0)  # a zero stage is allowed (>= 0)
    assert d.law.smoothing == 2e-3  # default smoothing of a stage corner, rad
    sharp = load_damper(_file(tmp_path, "stages = [4500.0, 10.0]\nbreakpoints = [0.01]\n"
                                        "smoothing = 0.0\n"), 4500.0)
    assert sharp.law.smoothing == 0.0
    for text, field, value in (("stages = [4500.0, -1.0]\nbreakpoints = [0.0]\n",
                                "stages[1]", -1.0),
                               ("stages = [true, 1.0]\nbreakpoints = [0.0]\n", "stages",
                                [True, 1.0]),
                               ("H1 = -2.0\n", "H1", -2.0),
                               ("phi1 = \"x\"\n", "phi1", "x")):
        with pytest.raises(ParameterError) as exc:
            load_damper(_file(tmp_path, text), 4500.0)
        assert (exc.value.field, exc.value.value) == (field, value)
        assert exc.value.message
    assert law_summary(None) == "linear"
    assert law_summary(d.law).startswith("multi-stage spring k = [4500.0, 0.0] N m/rad")


def test_damper_file_unknown_key_and_unreadable(tmp_path):
    from dctvib.errors import InputError
    from dctvib.presets.dampers import load_damper

    with pytest.raises(InputError) as exc:
        load_damper(_file(tmp_path, "H7 = 1.0\n"), 4500.0)
    assert (exc.value.field, exc.value.value) == ("H7", 1.0) and "allowed" in exc.value.message
    bad = _file(tmp_path, "H1 = = 1\n")
    with pytest.raises(InputError) as exc:
        load_damper(bad, 4500.0)
    assert (exc.value.field, exc.value.value) == ("--damper", str(bad))
    assert exc.value.message.startswith("cannot read damper file")


def test_engine_file_defaults_and_error_details(tmp_path):
    e = EngineModel.from_toml(_file(tmp_path, "orders = [2.0, 4.0]\namplitudes = [0.5, 0.1]\n",
                                    "my_engine.toml"))
    assert e.name == "my_engine" and list(e.phases) == [0.0, 0.0]
    assert e.description == f"user file {tmp_path / 'my_engine.toml'}"
    for text, field, value in (("orders = [2.0]\namplitudes = [0.5]\nfoo = 1\n", "foo", 1),
                               ("orders = 2.0\namplitudes = [0.5]\n", "orders", 2.0),
                               ("orders = [2.0]\namplitudes = [-0.5]\n", "amplitudes[0]", -0.5)):
        with pytest.raises(ExcitationError) as exc:
            EngineModel.from_toml(_file(tmp_path, text))
        assert (exc.value.field, exc.value.value) == (field, value)
        assert exc.value.message
    missing = tmp_path / "nope.toml"
    with pytest.raises(ExcitationError) as exc:
        EngineModel.from_toml(missing)
    assert (exc.value.field, exc.value.value) == ("engine", str(missing))
    assert exc.value.message


# -- a variant of a batch, low frequencies, the road-load balance, law validation --------
def test_variant_of_a_batch_is_the_single_system():
    from dctvib import modal_analysis, powertrain

    ratios = np.array([[0.8, 1.3], [2.4, 3.1]])
    batch = powertrain("dual", overrides={"i1": ratios}).system
    one = powertrain("dual", overrides={"i1": 2.4}).system
    for index in (2, (1, 0)):  # flat index (row-major) and tuple index
        v = batch.variant(index)
        assert v.batch_shape == () and v.n_rigid == one.n_rigid == 1
        assert (v.dofs, v.labels, v.inputs, v.couplings, v.nodes) == (
            one.dofs, one.labels, one.inputs, one.couplings, one.nodes)
        assert v.laws == one.laws and v.meta == batch.meta
        for name in ("J", "C", "K", "B", "D", "k", "c", "T"):
            # the same arithmetic on the same inputs, batched or not: to round-off
            np.testing.assert_allclose(getattr(v, name), getattr(one, name), rtol=1e-13,
                                       atol=1e-12)
        assert float(v.coords["i1"]) == 2.4
    r = modal_analysis(batch).variant((1, 0))
    np.testing.assert_allclose(r.frequency_hz, modal_analysis(one).frequency_hz, rtol=1e-9)
    assert r.dofs == one.dofs and r.batch_shape == ()


def test_undamped_mode_below_one_rad_per_second():
    """w^2 = k / J = 0.25 (rad/s)^2: f = 0.5 / (2 pi) Hz (no floor at 1 rad/s)."""
    from dctvib import undamped_modes

    s = assemble(TorsionalNetwork().add_inertia("a", 4.0).ground("k", "a", stiffness=1.0))
    und = undamped_modes(s)
    assert und.frequency_hz[0] == pytest.approx(0.5 / (2 * np.pi), rel=1e-12)
    assert und.labels == s.labels and und.dofs == s.dofs


def test_road_load_balance_speed_just_above_the_static_load():
    """T_V(w) = T0 + a w^2 = T: w = sqrt((T - T0) / a), also for T - T0 = 0.5 N m."""
    rl = RoadLoad(**ROAD)
    T0 = 0.015 * 1500 * 9.81 * 0.3
    a = 0.5 * 0.3 * 1.2 * 2.2 * 0.3 ** 3
    assert rl.balance_speed(T0 + 0.5) == pytest.approx(math.sqrt(0.5 / a), rel=1e-9)
    with pytest.raises(ExcitationError) as exc:
        rl.balance_speed(T0 - 0.5)
    assert exc.value.field == "wheel_torque" and exc.value.value == T0 - 0.5
    assert f"{T0:.1f} N m" in exc.value.message


def test_cubic_stiffness_validation_names_the_field():
    from dctvib.errors import ParameterError
    from dctvib.model.laws import CubicStiffness

    for kwargs, field in (({"k": -1.0, "k3": 1e5}, "k"), ({"k": 1.0, "k3": math.nan}, "k3")):
        with pytest.raises(ParameterError) as exc:
            CubicStiffness(**kwargs)
        assert exc.value.field == field
