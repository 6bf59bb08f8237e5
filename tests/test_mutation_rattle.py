"""What a user of the rattle analysis reads beyond the headline metrics (issue 24 item 14,
the mutation run of the newer code): each refusal of ``rattle()``, ``backlash_couplings``,
``check_metrics_window``, ``RattleResult.metrics``, ``RattleStudyGrid`` and
``rattle_study`` names its field and value and says why, with the thresholds tested at and
beside their value; the study's classification and summary against tables written out
here; a study row against an independent computation with ``rattle()``; the study file
round trip."""

from __future__ import annotations

import math
import zipfile
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from dctvib.errors import DctvibError, InputError, SolverError
from dctvib.linear.torque_reversal import torque_reversal
from dctvib.model import Backlash, TorsionalNetwork, assemble
from dctvib.presets import powertrain
from dctvib.presets.dampers import damper, damper_stiffness, damper_system
from dctvib.timedomain.rattle import rattle
from dctvib.timedomain.rattle import study as study_mod
from dctvib.timedomain.rattle.result import check_metrics_window
from dctvib.timedomain.rattle.run import backlash_couplings
from dctvib.timedomain.rattle.study import (
    RattleStudyGrid,
    RattleStudyResult,
    floats,
    rattle_study,
    rattles,
    read_study,
    write_study,
)
from dctvib.timedomain.transient import given, operating_point, powertrain_loads

PARAMS = "walker2014-table1-fit"


def _error(exc, field, value, words):
    """The error names ``field`` and ``value`` and says ``words``."""
    assert exc.value.field == field, exc.value
    if isinstance(value, float) and math.isnan(value):
        assert math.isnan(exc.value.value)
    else:
        assert exc.value.value == value, exc.value
    assert words in exc.value.message, exc.value.message


def _pair(laws=None):
    """Two free inertias joined by a clearance of 0.02 rad (contact stiffness 5e3)."""
    net = (TorsionalNetwork(name="pair").add_inertia("a", 0.02).add_inertia("b", 0.06)
           .couple("gap", "a", "b", stiffness=5e3,
                   law=Backlash(0.02, 5e3, 0.0, 0.0) if laws is None else laws))
    return assemble(net)


def _start(s):
    return given(s, [0.0, 0.0], [3.0 * 0.75, -3.0 * 0.25])


# --- rattle(): every argument's refusal -------------------------------------------------

@pytest.mark.parametrize("kw,field,value,words", [
    (dict(duration=0.0), "duration", 0.0, "must be > 0 s"),
    (dict(duration=-1.0), "duration", -1.0, "must be > 0 s"),
    (dict(rtol=0.0), "rtol", 0.0, "must be > 0"),
    (dict(rtol=-1e-3), "rtol", -1e-3, "must be > 0"),
    (dict(rtol=0.6), "rtol", 0.6, "must be <= 0.5"),
    (dict(atol=0.0), "atol", 0.0, "must be > 0"),
    (dict(atol=-1e-3), "atol", -1e-3, "must be > 0"),
    (dict(atol=0.6), "atol", 0.6, "must be <= 0.5"),
    (dict(speed=-5.0), "speed", -5.0, "must be a finite speed >= 0 rad/s"),
    (dict(sample_interval=0.0), "sample_interval", 0.0, "must be > 0 s"),
    (dict(max_steps=0), "max_steps", 0, "must be a whole number >= 1"),
    (dict(max_impacts=0), "max_impacts", 0, "must be a whole number >= 1"),
    (dict(max_impacts=100_000_001), "max_impacts", 100_000_001,
     "must be a whole number <= 100000000"),
    (dict(initial="moving"), "initial", "moving", "must be periodic, steady, rest"),
])
def test_rattle_refuses_each_argument_naming_it(kw, field, value, words):
    s = _pair()
    args = dict(duration=0.05, initial=_start(s))
    args.update(kw)
    with pytest.raises(DctvibError) as exc:
        rattle(s, [], args.pop("duration"), **args)
    _error(exc, field, value, words)


@pytest.mark.parametrize("loads,value", [("engine", "str"), (5, "int"), (b"x", "bytes")])
def test_rattle_refuses_loads_that_are_not_a_sequence(loads, value):
    with pytest.raises(InputError) as exc:
        rattle(_pair(), loads, 0.05)
    _error(exc, "loads", value, "must be a sequence of loads (engine, road load, torques)")


def test_rattle_refuses_a_batch_naming_its_shape():
    pt = powertrain("single", PARAMS, 4, "free", {"K1": np.array([500.0, 1000.0])},
                    {"i1": {"backlash": 1e-3}})
    with pytest.raises(InputError) as exc:
        rattle(pt.system, [], 0.05, initial="rest")
    _error(exc, "batch", (2,), "one parameter variant at a time")


def test_rattle_step_budget_is_checked_against_the_limit(monkeypatch):
    monkeypatch.setenv("DCTVIB_MAX_STEPS", "1000")
    s = _pair()
    with pytest.raises(InputError) as exc:
        rattle(s, [], 0.05, initial=_start(s), max_steps=1001)
    _error(exc, "max_steps", 1001, "give fewer steps")
    assert "above the limit of 1e+03" in exc.value.message
    # the documented default (5 000 000 steps) is inside a limit of exactly that
    monkeypatch.setenv("DCTVIB_MAX_STEPS", "5000000")
    rattle(s, [], 0.01, initial=_start(s))


def test_one_step_and_one_impact_are_accepted_budgets():
    """max_steps = 1 and max_impacts = 1 are valid inputs (>= 1): the first runs out of
    steps (a solver error naming the time), the second records the first impact only."""
    s = _pair()
    with pytest.raises(SolverError) as exc:
        rattle(s, [], 0.05, initial=_start(s), max_steps=1)
    assert exc.value.field == "time_s" and "step limit reached" in exc.value.message
    # from the gap centre at 3 rad/s the first impact is at g / 2 / v0 = 1/300 s
    try:
        r = rattle(s, [], 0.005, initial=_start(s), max_impacts=1)
    except SolverError as e:  # the event budget spent: refused by the solver, not input
        assert "event limit" in e.message
    else:
        assert r.event_time_s.size == 1
        assert r.event_time_s[0] == pytest.approx(0.02 / 2 / 3.0, rel=1e-9)


def test_rattle_speed_in_rpm_is_the_speed_in_rad_s():
    """``speed`` sets the steady start (the pre-wind at that engine speed): "1800rpm"
    gives the run of 60 pi rad/s, another speed another start."""
    pt = powertrain("single", PARAMS, 4, "free", {}, {"i1": {"backlash": 1e-3}})
    w = 1800 * math.pi / 30
    op = operating_point(pt, speed=w, torque=100.0, balance="incline")
    loads = powertrain_loads(pt, "inline4", speed=w, torque=100.0, incline=op.incline)
    a = rattle(pt.system, loads, 0.004, speed="1800rpm", sample_interval=1e-3)
    b = rattle(pt.system, loads, 0.004, speed=w, sample_interval=1e-3)
    c = rattle(pt.system, loads, 0.004, speed=100.0, sample_interval=1e-3)
    np.testing.assert_allclose(a.speed_rad_s, b.speed_rad_s, rtol=1e-12, atol=0.0)
    # the steady start spins every element at the engine speed over its gear ratio
    assert np.max(np.abs(a.speed_rad_s[0] - c.speed_rad_s[0])) > 1.0


# --- backlash_couplings -----------------------------------------------------------------

def _laws_net(n_dampers, smoothing=0.0, backlash=True):
    from dctvib.model.laws import LinearStiffness

    net = (TorsionalNetwork(name="laws").add_inertia("a", 0.02).add_inertia("b", 0.06)
           .add_inertia("c", 0.04).add_inertia("d", 0.05))
    law = Backlash(0.02, 5e3, 0.0, smoothing) if backlash else None
    net = net.couple("gap", "a", "b", stiffness=5e3, law=law)
    spring = LinearStiffness(1e3)
    net = net.couple("d1", "b", "c", stiffness=1e3, law=spring if n_dampers >= 1 else None)
    net = net.couple("d2", "c", "d", stiffness=1e3, law=spring if n_dampers >= 2 else None)
    return assemble(net)


def test_backlash_couplings_index_and_refusals():
    assert backlash_couplings(_laws_net(1)) == [0]  # one damper law beside it is allowed
    with pytest.raises(InputError) as exc:  # two are not: the second is named
        backlash_couplings(_laws_net(2))
    _error(exc, "d2", "law", "one damper law at most besides backlash")
    with pytest.raises(InputError) as exc:
        backlash_couplings(_laws_net(0, smoothing=1e-4))
    _error(exc, "gap.smoothing", 1e-4, "the event-located integrator uses the exact law")
    with pytest.raises(InputError) as exc:
        backlash_couplings(_laws_net(0, backlash=False))
    _error(exc, "backlash", None, "no coupling or mesh has backlash")


# --- check_metrics_window ---------------------------------------------------------------

def test_metrics_window_of_exactly_one_period_is_accepted():
    # order 2 at pi rad/s: the period is 2 pi / (2 pi) = 1 s
    check_metrics_window([2.0, 4.0], math.pi, 1.5, 0.5)
    with pytest.raises(InputError) as exc:
        check_metrics_window([4.0, 2.0], math.pi, 1.49, 0.5, ("--duration", "--settle"))
    _error(exc, "--duration", 1.49, "the metrics window --duration - --settle = 0.99 s is "
           "shorter than one period of the lowest engine order, 1 s at 3.14159 rad/s")
    with pytest.raises(InputError) as exc:  # the default names
        check_metrics_window((2,), math.pi, 0.9, 0.0)
    _error(exc, "duration", 0.9, "the metrics window duration - settle = 0.9 s")


@pytest.mark.parametrize("orders,speed,refused", [
    ([2.0], 0.5, True),       # period 2 pi s at 0.5 rad/s: a window of 1 s is short
    ([1.0], 2.0, True),       # order 1 at 2 rad/s: pi s
    ([0.5, 2.0], 4.0, True),  # the lowest order counts: 2 pi / 2 = pi s
    ([2.0], 0.0, False),      # no speed, no period: nothing to check
    ([], 100.0, False),       # no orders
    ([0.0, 2.0], 100.0, False),  # an order 0 (a mean) has no period
    ([-1.0], 100.0, False),
])
def test_metrics_window_periods(orders, speed, refused):
    if refused:
        with pytest.raises(InputError):
            check_metrics_window(orders, speed, 1.0, 0.0)
    else:
        assert check_metrics_window(orders, speed, 1.0, 0.0) is None


def test_cli_rattle_refuses_a_window_shorter_than_a_period(run_cli):
    # inline4 (orders 2, 4) at 100 rad/s: pi / 100 = 0.0314 s; a window of 0.03 s is short
    r = run_cli("rattle", "--mesh", "i1:backlash=0.001", "--speed", "100", "--duration",
                "0.05", "--settle", "0.02")
    assert r.code == 2
    assert r.err.strip() == ("dctvib: error: --duration = 0.05: the metrics window "
                             "--duration - --settle = 0.03 s is shorter than one period "
                             "of the lowest engine order, 0.03142 s at 100 rad/s")


# --- RattleResult.metrics refusals ------------------------------------------------------

def test_metrics_t_from_refusals_name_the_series():
    from test_rattle_outputs import _result

    r = _result()
    with pytest.raises(InputError) as exc:
        r.metrics(t_from=-1.0)
    _error(exc, "t_from", -1.0, "must be >= 0")
    with pytest.raises(InputError) as exc:
        r.metrics(t_from=10.0)
    _error(exc, "t_from", 10.0, "leaves less than two samples: the series ends at 10 s")
    assert len(r.metrics(t_from=9.0)) == 2  # two samples (9 s, 10 s) are a window


# --- RattleStudyGrid --------------------------------------------------------------------

SMALL = dict(models=("single",), engines=("inline4",), gears=(4,), dampers=("linear",))


@pytest.mark.parametrize("name", ["backlash_rad", "mean_torque_nm", "duration_s"])
@pytest.mark.parametrize("bad", [0.0, -1.0, float("inf"), True])
def test_grid_positive_fields(name, bad):
    with pytest.raises(InputError) as exc:
        RattleStudyGrid(**SMALL, **{name: bad})
    _error(exc, name, bad, "must be a finite number > 0")


def test_grid_settle_range():
    assert RattleStudyGrid(**SMALL, settle_s=0.0).settle_s == 0.0  # 0 is the start
    for bad in (0.5, 0.6, -0.1):  # duration_s = 0.5
        with pytest.raises(InputError) as exc:
            RattleStudyGrid(**SMALL, settle_s=bad)
        _error(exc, "settle_s", bad, "must be in [0, duration_s)")


@pytest.mark.parametrize("speeds,words", [
    ("100", "must be a non-empty sequence of speeds"),
    ((), "must be a non-empty sequence of speeds"),
    (5.0, "must be a non-empty sequence of speeds"),
    ((100.0, 0.0), "speeds must be > 0 rad/s"),
])
def test_grid_speeds_refused(speeds, words):
    with pytest.raises(InputError) as exc:
        RattleStudyGrid(**SMALL, speeds_rad_s=speeds)
    _error(exc, "speeds_rad_s", speeds, words)


def test_grid_speeds_in_rpm_and_below_one_rad_s():
    with pytest.raises(DctvibError) as exc:
        RattleStudyGrid(**SMALL, speeds_rad_s=(100.0, -3.0))
    _error(exc, "speeds_rad_s", -3.0, "must be a finite speed >= 0 rad/s")
    g = RattleStudyGrid(**SMALL, speeds_rad_s=("600rpm", 100.0))
    assert g.speeds_rad_s == pytest.approx((20 * math.pi, 100.0), rel=1e-15)
    # 0.5 rad/s is a speed (> 0); order 2 has a period of 2 pi s there
    g = RattleStudyGrid(**SMALL, speeds_rad_s=(0.5,), duration_s=7.0, settle_s=0.0)
    assert g.speeds_rad_s == (0.5,)


def test_grid_window_is_checked_at_the_lowest_speed():
    # inline4 at 60 rad/s: pi / 60 = 0.0524 s; a window of 0.05 s is short
    with pytest.raises(InputError) as exc:
        RattleStudyGrid(**SMALL, speeds_rad_s=(300.0, 60.0), duration_s=0.1, settle_s=0.05)
    _error(exc, "duration_s", 0.1, "the metrics window duration_s - settle_s = 0.05 s")
    assert "0.05236 s at 60 rad/s" in exc.value.message
    RattleStudyGrid(**SMALL, speeds_rad_s=(300.0, 60.0), duration_s=0.1, settle_s=0.04)


# --- rattles, floats, summary (tables written out here) ----------------------------------

def _table():
    """Two groups: ("z", mesh i1) first, then ("a", mesh i1); values at the thresholds."""
    return pd.DataFrame({
        "model": ["z", "z", "z", "z", "a", "a"],
        "engine": ["inline4"] * 6, "damper": ["linear"] * 6, "mesh": ["i1"] * 6,
        "contact_loss_fraction": [0.01, 0.02, 0.02, 0.5, 0.0, 0.3],
        "impacts_per_s": [5.0, 0.5, 0.0, 1.0, 0.0, 0.0],
        "sync_p2p_change": [0.1, -0.4, 0.2, 0.3, 0.05, -0.02],
        "linear_reversal": [True, True, False, False, False, False]})


def test_rattles_and_floats_at_their_thresholds():
    t = _table()
    # loss must exceed 1 % (0.01 is not), with impacts (> 0, 0.5 per second counts)
    assert rattles(t).tolist() == [False, True, False, True, False, False]
    # loss above 1 % without any impact
    assert floats(t).tolist() == [False, False, True, False, False, True]


def test_summary_by_hand():
    res = RattleStudyResult(_table(), RattleStudyGrid(**SMALL), PARAMS)
    s = res.summary()
    assert s.model.tolist() == ["z", "a"]  # in the order of the table
    z, a = s.iloc[0], s.iloc[1]
    assert z.points == 4 and a.points == 2
    assert z.rattle_share == 0.5 and z.floating_share == 0.25
    assert z.linear_reversal_share == 0.5
    # reversing rows |0.1|, |-0.4|: median 0.25, max 0.4; not reversing |0.2|, |0.3|
    assert z.median_sync_change_reversing == pytest.approx(0.25, rel=1e-15)
    assert z.max_sync_change_reversing == 0.4
    assert z.median_sync_change_not_reversing == pytest.approx(0.25, rel=1e-15)
    assert a.rattle_share == 0.0 and a.floating_share == 0.5
    assert a.linear_reversal_share == 0.0
    assert math.isnan(a.median_sync_change_reversing)
    assert math.isnan(a.max_sync_change_reversing)
    assert a.median_sync_change_not_reversing == pytest.approx(0.035, rel=1e-14)
    assert list(s.columns) == ["model", "engine", "damper", "mesh", "points", "rattle_share",
                               "floating_share", "linear_reversal_share",
                               "median_sync_change_reversing", "max_sync_change_reversing",
                               "median_sync_change_not_reversing"]


# --- the study: a row against rattle() itself, workers, progress, the file ---------------

TINY = RattleStudyGrid(**{**SMALL, "gears": (5,)}, speeds_rad_s=(100.0, 300.0),
                       mean_torque_nm=60.0, duration_s=0.08, settle_s=0.03)


def _other_params(folder):
    """The shipped set with the single lay-shaft's K3 at 36 000 instead of 34 000 N m/rad
    (neither the default set nor the default gear, so that both are read)."""
    from importlib import resources

    text = resources.files("dctvib").joinpath(
        "data", "parameters", "walker2014-table1-fit.toml").read_text(encoding="utf-8")
    old = 'K3 = { value = 34000.0, provenance = "fitted", note = "lay-shaft, gear to'
    assert text.count(old) == 1
    f = folder / "k3.toml"
    f.write_text(text.replace(old, old.replace("34000.0", "36000.0")), encoding="utf-8")
    return str(f)


def _row_by_definition(params, w):
    """One study row recomputed from its documented definition: the free powertrain at
    the incline balancing the mean torque, the periodic start, 2e-4 s sampling, metrics
    and element 4's speed peak-to-peak from settle_s on, the same meshes closed (zero
    clearance), the linear grounded model's torque reversal."""
    T0, gear = TINY.mean_torque_nm, TINY.gears[0]
    pt = powertrain("single", params, gear, "free", None, {"i1": {"backlash": 1e-3}})
    op = operating_point(pt, speed=w, torque=T0, balance="incline")
    loads = powertrain_loads(pt, "inline4", speed=w, torque=T0, incline=op.incline)
    s0 = damper_system(pt, damper("linear", damper_stiffness(pt)))
    c = s0.couplings.index("i1")
    laws = list(s0.laws)
    laws[c] = Backlash(0.0, laws[c].contact_stiffness, laws[c].contact_damping)
    hub = pt.roles.synchronizer().hub
    p2p = []
    for s in (s0, replace(s0, laws=tuple(laws))):
        r = rattle(s, loads, TINY.duration_s, initial="periodic", sample_interval=2e-4)
        keep = r.time_s >= TINY.settle_s
        p2p.append(np.ptp(r.speed_rad_s[keep, r.dofs.index(hub)]))
        if len(p2p) == 1:
            m = r.metrics(t_from=TINY.settle_s).iloc[0]
    lin = torque_reversal(powertrain("single", params, gear, vehicle="grounded"), "inline4",
                          w, T0).as_dict()["i1"]
    return m, p2p, lin


def test_study_rows_progress_workers_and_file(tmp_path):
    """In one test (one study computed, so that every test covering the study's code
    checks its rows): each row against :func:`_row_by_definition`, the progress, the
    same rows from two worker processes, the file round trip."""
    params = _other_params(tmp_path)
    calls = []
    res = rattle_study(params, TINY, progress=lambda k, n: calls.append((k, n)))
    assert calls == [(1, 2), (2, 2)]
    assert res.params == params and res.grid == TINY
    assert res.info["fingerprint"] == study_mod.study_fingerprint(params, TINY)
    assert res.info["fingerprint"] != study_mod.study_fingerprint(PARAMS, TINY)
    assert len(res.table) == 2
    for w in TINY.speeds_rad_s:
        m, p2p, lin = _row_by_definition(params, w)
        row = res.table[res.table.speed_rad_s == w].iloc[0]
        assert (row.model, row.engine, row.gear, row.damper, row.mesh) == (
            "single", "inline4", 5, "linear", "i1")
        for k in ("contact_loss_fraction", "impacts_per_s", "max_impact_speed_rad_s",
                  "rattle_index_w"):
            assert row[k] == pytest.approx(m[k], rel=1e-12, abs=0.0), (w, k)
        assert row.sync_speed_p2p_rad_s == pytest.approx(p2p[0], rel=1e-12)
        assert row.closed_sync_speed_p2p_rad_s == pytest.approx(p2p[1], rel=1e-12)
        assert row.sync_p2p_change == pytest.approx(p2p[0] / p2p[1] - 1.0, rel=1e-12,
                                                    abs=1e-15)
        # the documented ratio minus one, to the last bit
        assert row.sync_p2p_change == (row.sync_speed_p2p_rad_s /
                                       row.closed_sync_speed_p2p_rad_s - 1.0)
        assert row.linear_min_torque_nm == pytest.approx(lin["min_torque_nm"], rel=1e-12)
        assert row.linear_reversal == lin["torque_reversal"]
    # gear 5 rattles at 100 rad/s (the inline 4 reverses the mean of 60 N m there)
    slow = res.table.iloc[0]
    assert slow.impacts_per_s > 0 and slow.linear_reversal and slow.sync_p2p_change != 0
    # two worker processes: the same rows in the same order, the same progress
    calls.clear()
    two = rattle_study(params, TINY, workers=2, progress=lambda k, n: calls.append((k, n)))
    assert calls == [(1, 2), (2, 2)]
    pd.testing.assert_frame_equal(two.table, res.table, check_exact=False, rtol=1e-12)
    assert two.info == res.info and two.params == params
    # the file: a JSON header line, no index column, 12 significant digits
    f = tmp_path / "study.csv"
    write_study(res, f)
    text = f.read_text(encoding="utf-8")
    header, columns = text.splitlines()[:2]
    assert header.startswith("# {") and f'"params": "{params}"' in header
    assert columns.split(",")[0] == "model"
    x = float(res.table.rattle_index_w.iloc[0])
    assert f"{x:.12g}" in text and f"{x:.17g}" not in text
    for path in (f, str(f)):
        back = read_study(path)
        assert back.params == params and back.grid == TINY
        assert back.info == {"fingerprint": res.info["fingerprint"], "source": str(f)}
        assert back.table.linear_reversal.dtype == bool
        assert list(back.table.columns) == list(res.table.columns)
        np.testing.assert_allclose(back.table.rattle_index_w, res.table.rattle_index_w,
                                   rtol=1e-11)
    # a file inside an archive (an object with read_text, not a path): read as it is
    z = tmp_path / "study.zip"
    with zipfile.ZipFile(z, "w") as zf:
        zf.writestr("study.csv", text)
    back = read_study(zipfile.Path(z, "study.csv"))
    assert back.grid == TINY and len(back.table) == len(res.table)


def test_study_runs_in_this_process_by_default(monkeypatch):
    class NoPool:
        def __init__(self, *a, **k):
            raise AssertionError("a worker pool with workers=1")

    monkeypatch.setattr(study_mod, "ProcessPoolExecutor", NoPool)
    grid = replace(TINY, speeds_rad_s=(300.0,))
    assert len(rattle_study(PARAMS, grid).table) == 1
    assert len(rattle_study(PARAMS, grid, workers=1).table) == 1


def test_study_default_grid_is_the_documented_one(monkeypatch):
    """Without a grid: both transmissions, three engines, gears 1-6, five dampers, ten
    speeds (the cases are counted, not run: each case is replaced by an empty one)."""
    monkeypatch.setattr(study_mod, "_case", lambda c: [])
    seen = []
    res = rattle_study(PARAMS, progress=lambda k, n: seen.append(n))
    assert res.grid == RattleStudyGrid() and seen[-1] == 2 * 3 * 6 * 5 * 10


@pytest.mark.parametrize("bad", [0, -1, True, 1.5, "2"])
def test_study_workers_refused(bad):
    with pytest.raises(InputError) as exc:
        rattle_study(PARAMS, TINY, workers=bad)
    _error(exc, "workers", bad, "must be an integer >= 1")


def test_study_file_refusals(tmp_path):
    f = tmp_path / "plain.csv"
    f.write_text("a,b\n1,2\n", encoding="utf-8")
    with pytest.raises(InputError) as exc:
        read_study(f)
    _error(exc, "path", str(f), "not a rattle study file (no header line)")
    res = RattleStudyResult(_table(), RattleStudyGrid(**SMALL), PARAMS)
    with pytest.raises(DctvibError) as exc:
        write_study(res, tmp_path / "no-such-dir" / "x.csv")
    assert exc.value.field == "--out"


# --- the steady and periodic starts (closed forms) --------------------------------------

def _driven(mesh_gap=0.02, idler=False):
    """Inertia a (0.02 kg m^2), driven at input u, meets b (0.06) across a clearance
    (contact stiffness 5e3 N m/rad, damping 2 N m s/rad); b is held by a spring of
    2e4 N m/rad and a damper of 5 N m s/rad to the ground. With ``idler``: an idler c
    (1e-3) hangs on b across a second clearance and carries no torque."""
    net = (TorsionalNetwork(name="driven").add_inertia("a", 0.02).add_inertia("b", 0.06)
           .couple("gap", "a", "b", stiffness=5e3, law=Backlash(mesh_gap, 5e3, 2.0, 0.0))
           .couple("hold", "b", None, stiffness=2e4, damping=5.0).add_input("u", "a"))
    if idler:
        net = (net.add_inertia("c", 1e-3)
               .couple("idle", "b", "c", stiffness=1e3, law=Backlash(0.01, 1e3, 0.1, 0.0)))
    return assemble(net)


def test_steady_start_closes_the_loaded_clearance_on_its_flank():
    """20 N m through the clearance: the contact twist is 20 / 5e3 = 4 mrad beyond the
    flank at half the gap, 10 mrad, so the twist is 14 mrad (sign of the load); the
    spring twists 20 / 2e4 = 1 mrad. Started there the system stays at rest (no impact,
    no motion); the unloaded idler clearance starts at its centre."""
    from dctvib.timedomain.transient import ConstantTorque

    s = _driven(idler=True)
    r = rattle(s, [ConstantTorque(20.0, "u")], 0.05, initial="steady")
    tw = r.twist_rad[0]
    assert abs(tw[0]) == pytest.approx(0.014, rel=1e-9)
    assert tw[1] == pytest.approx(0.0, abs=1e-12)
    b = r.dofs.index("b")
    assert abs(r.angle_rad[0, b]) == pytest.approx(0.001, rel=1e-9)
    assert r.event_time_s.size == 0
    assert np.ptp(r.twist_rad[:, 0]) <= 1e-9 * 0.014
    assert np.max(np.abs(r.speed_rad_s)) <= 1e-9
    # the other sign of the load: the other flank
    r2 = rattle(s, [ConstantTorque(-20.0, "u")], 0.01, initial="steady")
    assert r2.twist_rad[0, 0] == pytest.approx(-tw[0], rel=1e-9)


def test_periodic_start_is_periodic_from_the_first_sample():
    """The closed-contact linear system under two engine orders with phases: started on
    its periodic response (``initial="periodic"``) the state after one period of the
    lowest order equals the start (mean 200 N m keeps the contact closed: a twist of
    40 mrad beyond the flank against an oscillation of a few mrad); the steady start
    without the oscillation is not periodic."""
    from dctvib.excitation import EngineModel, Harmonic
    from dctvib.timedomain.transient import EngineTorque

    s = _driven(mesh_gap=0.002)
    eng = EngineModel("shaker", (Harmonic(1.0, 0.05, 0.3), Harmonic(2.0, 0.03, -1.1)))
    w = 150.0
    T = 2 * math.pi / w
    loads = [EngineTorque(eng, mean_torque=200.0, speed=w, target="u")]
    r = rattle(s, loads, 2 * T, initial="periodic", sample_interval=T / 40)
    assert r.event_time_s.size == 0  # never opens
    i = int(round(T / (T / 40)))
    scale_v = np.max(np.abs(r.speed_rad_s))
    assert scale_v > 0.1  # it oscillates
    np.testing.assert_allclose(r.speed_rad_s[i], r.speed_rad_s[0], rtol=0, atol=1e-7 * scale_v)
    np.testing.assert_allclose(r.speed_rad_s[2 * i], r.speed_rad_s[0], rtol=0,
                               atol=1e-7 * scale_v)
    np.testing.assert_allclose(r.angle_rad[i], r.angle_rad[0], rtol=0,
                               atol=1e-7 * np.max(np.abs(r.angle_rad)))
    st = rattle(s, loads, 2 * T, initial="steady", sample_interval=T / 40)
    assert np.max(np.abs(st.speed_rad_s[i] - st.speed_rad_s[0])) > 1e-3 * scale_v


def test_floats_at_the_contact_loss_threshold():
    t = pd.DataFrame({"contact_loss_fraction": [0.01, 0.0100001, 0.5],
                      "impacts_per_s": [0.0, 0.0, 0.0]})
    assert floats(t).tolist() == [False, True, True]  # more than 1 %, not 1 % itself
    assert not rattles(t).any()


def test_shipped_study_answers_only_its_own_parameter_values(tmp_path):
    """The shipped study is returned for its parameter values under any name (a copy of
    the set) and not for other values (K2 changed in one file)."""
    from importlib import resources

    from dctvib.timedomain.rattle.study import shipped_study

    text = resources.files("dctvib").joinpath(
        "data", "parameters", "walker2014-table1-fit.toml").read_text(encoding="utf-8")
    same, other = tmp_path / "same.toml", tmp_path / "other.toml"
    same.write_text(text, encoding="utf-8")
    assert "K2 = { value = 12800.0," in text
    other.write_text(text.replace("K2 = { value = 12800.0,", "K2 = { value = 13000.0,"),
                     encoding="utf-8")
    assert shipped_study(str(same)) is not None
    assert shipped_study(str(other)) is None


def _chain(first_idle=True):
    """a -gap1- b -gap2- c -hold- ground, input at a; with ``first_idle`` an unloaded
    idler clearance (b -idle- d) is the first coupling of all."""
    net = (TorsionalNetwork(name="chain").add_inertia("a", 0.02).add_inertia("b", 0.06)
           .add_inertia("c", 0.05).add_inertia("d", 1e-3))
    if first_idle:
        net = net.couple("idle", "b", "d", stiffness=1e3, law=Backlash(0.01, 1e3, 0.1, 0.0))
    net = (net.couple("gap1", "a", "b", stiffness=5e3, law=Backlash(0.02, 5e3, 2.0, 0.0))
           .couple("gap2", "b", "c", stiffness=8e3, law=Backlash(0.006, 8e3, 2.0, 0.0))
           .couple("hold", "c", None, stiffness=2e4, damping=5.0).add_input("u", "a"))
    if not first_idle:
        net = net.couple("idle", "b", "d", stiffness=1e3, law=Backlash(0.01, 1e3, 0.1, 0.0))
    return assemble(net)


@pytest.mark.parametrize("first_idle", [True, False])
def test_steady_start_closes_every_loaded_clearance(first_idle):
    """Two loaded clearances in series, the unloaded one listed before or after them:
    each loaded one sits T/k beyond its flank (20/5e3 + 0.01, 20/8e3 + 0.003 rad)."""
    from dctvib.timedomain.transient import ConstantTorque

    s = _chain(first_idle)
    r = rattle(s, [ConstantTorque(20.0, "u")], 0.01, initial="steady")
    tw = dict(zip(r.couplings, np.abs(r.twist_rad[0]), strict=True))
    assert tw["gap1"] == pytest.approx(0.004 + 0.01, rel=1e-9)
    assert tw["gap2"] == pytest.approx(0.0025 + 0.003, rel=1e-9)
    assert tw["idle"] == pytest.approx(0.0, abs=1e-12)
    assert r.event_time_s.size == 0


@pytest.mark.parametrize("twist", [1e-8, 1e-10])
def test_any_static_torque_closes_the_flank(twist):
    """A clearance carrying any static torque is closed on its flank: even a twist of
    1e-8 or 1e-10 rad of the closed contact (far above the 1e-9 half-gap round-off
    limit, 1e-11 rad here) puts it at the flank, half the gap (10 mrad) on."""
    from dctvib.timedomain.transient import ConstantTorque

    s = _driven()
    r = rattle(s, [ConstantTorque(5e3 * twist, "u")], 0.002, initial="steady")
    assert abs(r.twist_rad[0, 0]) == pytest.approx(0.01 + twist, rel=1e-12)


def test_periodic_start_with_a_constant_load_listed_first():
    """The oscillation of each engine load is added whatever comes before it in the
    loads: a constant torque first, then the engine (the same 200 N m mean split 50 +
    150): periodic from the first sample."""
    from dctvib.excitation import EngineModel, Harmonic
    from dctvib.timedomain.transient import ConstantTorque, EngineTorque

    s = _driven(mesh_gap=0.002)
    eng = EngineModel("shaker", (Harmonic(1.0, 0.05, 0.3),))
    w = 150.0
    T = 2 * math.pi / w
    loads = [ConstantTorque(50.0, "u"), EngineTorque(eng, mean_torque=150.0, speed=w,
                                                     target="u")]
    r = rattle(s, loads, T, initial="periodic", sample_interval=T / 40)
    scale_v = np.max(np.abs(r.speed_rad_s))
    assert scale_v > 0.1
    np.testing.assert_allclose(r.speed_rad_s[-1], r.speed_rad_s[0], rtol=0,
                               atol=1e-7 * scale_v)


def test_rattle_refuses_user_torque_functions():
    from dctvib.timedomain.transient.inputs import TorqueFunction

    s = _driven()
    with pytest.raises(InputError) as exc:
        rattle(s, [TorqueFunction(lambda t, q, v: 1.0, "u")], 0.01, initial="rest")
    _error(exc, "loads", "python", "user torque functions are not supported here")


def _with_damper_law(law):
    """a -gap- b -d1- c -hold- ground, input at a; d1 declared 1e3 N m/rad, with ``law``
    (or none) carrying its torque."""
    net = (TorsionalNetwork(name="law").add_inertia("a", 0.02).add_inertia("b", 0.06)
           .add_inertia("c", 0.05)
           .couple("gap", "a", "b", stiffness=5e3, law=Backlash(0.02, 5e3, 2.0, 0.0))
           .couple("d1", "b", "c", stiffness=1e3 if law is not None else 2e3, damping=1.0,
                   law=law)
           .couple("hold", "c", None, stiffness=2e4, damping=5.0).add_input("u", "a"))
    return assemble(net)


def test_a_linear_damper_law_is_the_linear_spring():
    """A damper law LinearStiffness(2e3) on a coupling declared 1e3 N m/rad carries
    2e3 N m/rad: the steady start under 20 N m is at rest with that coupling twisted
    20 / 2e3 = 10 mrad, and a run from a kick equals the run of the plain 2e3 N m/rad
    spring (same equations: 1e-7 of the largest twist rate)."""
    from dctvib.model.laws import LinearStiffness
    from dctvib.timedomain.transient import ConstantTorque

    s = _with_damper_law(LinearStiffness(2e3))
    r = rattle(s, [ConstantTorque(20.0, "u")], 0.01, initial="steady")
    d = s.couplings.index("d1")
    tw = np.asarray(s.D, float)[d] @ r.angle_rad[0]
    assert abs(tw) == pytest.approx(0.01, rel=1e-9)
    assert np.max(np.abs(r.speed_rad_s)) <= 1e-9 and r.event_time_s.size == 0
    plain = _with_damper_law(None)
    kick = [given(x, [0.0, 0.0, 0.0], [3.0, -1.0, 0.5]) for x in (s, plain)]
    a = rattle(s, [], 0.05, initial=kick[0], sample_interval=1e-3)
    b = rattle(plain, [], 0.05, initial=kick[1], sample_interval=1e-3)
    assert a.event_time_s.size >= 2  # it rattles
    scale = np.max(np.abs(b.twist_rate_rad_s))
    np.testing.assert_allclose(a.twist_rate_rad_s, b.twist_rate_rad_s, rtol=0,
                               atol=1e-7 * scale)
    np.testing.assert_allclose(a.event_time_s, b.event_time_s, rtol=1e-7)


def test_sampling_default_and_its_limit():
    """Default sampling: 2000 intervals over the duration (2001 samples, the last at
    the duration); more than 5 000 000 samples are refused before they are allocated."""
    s = _pair()
    r = rattle(s, [], 0.02, initial=_start(s))
    assert r.time_s.size == 2001
    assert r.time_s[1] == pytest.approx(1e-5, rel=1e-12)
    assert r.time_s[-1] == pytest.approx(0.02, rel=1e-12)
    with pytest.raises(InputError) as exc:
        rattle(s, [], 1.0, initial=_start(s), sample_interval=1e-7)
    _error(exc, "sample_interval", 1e-7, "more than 5 000 000 samples; raise sample_interval")
