"""``--driveline FILE`` on rattle, rattle-study, engage-map, sweep and calibrate (issue 25
item 3): each checked against an independent computation (the paper's model through
``--model``, the assembled system recomputed, the targets re-evaluated) and its bad
input one line, exit 2."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from dctvib import modal_analysis, powertrain
from dctvib.driveline import export_driveline, load_driveline
from dctvib.linear.steady_state import steady_state
from dctvib.linear.torque_reversal import torque_reversal
from dctvib.timedomain.rattle.linear_check import backlash_meshes, linear_reversal

DATA = Path(__file__).parent / "data"
#: Three masses, its mesh g flexible with a 1 mrad clearance (a driveline of no paper).
BACKLASH = DATA / "three-mass-backlash.toml"
#: The same rig with g rigid: no mesh to rattle.
RIGID = DATA / "three-mass-driveline.toml"
#: A short rattle run (the window holds periods of inline4's order 2 at 100 rad/s).
SHORT = ("--duration", "0.3", "--settle", "0.1", "--quiet", "--format", "json")


def _one_line(r, *parts):
    assert r.code == 2, (r.out, r.err)
    lines = r.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dctvib: error: "), r.err
    for p in parts:
        assert p in lines[0], lines[0]
    return lines[0]


@pytest.fixture(scope="module")
def paper_backlash_file(tmp_path_factory) -> Path:
    """The paper's single lay-shaft file with its mesh i1 flexible in the file: the ISO
    6336 stiffness and damping that ``--mesh i1:backlash=...`` gives it
    (:mod:`dctvib.driveline.mesh_spec`, written out here) and 1 mrad of backlash."""
    text = export_driveline(load_driveline("walker2014-single"))
    j3a = powertrain("single").parameters.values["J3A"]
    k = 2.0e10 * 0.020 * 0.030 ** 2
    c = 2 * 0.05 * math.sqrt(k * j3a)
    anchor = "base_radius = 0.03  # m, inline\n"
    at = text.index(anchor, text.index('name = "i1"'))
    text = (text[:at] + anchor + f"stiffness = {k!r}\ndamping = {c!r}\nbacklash = 0.001\n"
            + text[at + len(anchor):])
    path = tmp_path_factory.mktemp("dl") / "single-i1-backlash.toml"
    path.write_text(text)
    return path


def _same_rattle(a: dict, b: dict):
    """Rattle metrics and the linear check equal to 1e-12 relative (the same equations
    in the same order: only the network's origin differs)."""
    assert len(a["meshes"]) == len(b["meshes"]) == 1
    for key, v in b["meshes"][0].items():
        got = a["meshes"][0][key]
        assert got == v if isinstance(v, str) else got == pytest.approx(v, rel=1e-12), key
    assert set(a["linear_torque_reversal"]) == set(b["linear_torque_reversal"])
    for name, row in b["linear_torque_reversal"].items():
        for key, v in row.items():
            got = a["linear_torque_reversal"][name][key]
            assert got == v if isinstance(v, str | bool) else \
                got == pytest.approx(v, rel=1e-12, abs=1e-9), (name, key)
    assert a["incline_rad"] == pytest.approx(b["incline_rad"], rel=1e-12)


# -- rattle ---------------------------------------------------------------------------------

def test_rattle_on_a_file_equals_the_paper_model_with_a_mesh(run_cli, paper_backlash_file):
    a = run_cli("rattle", "--driveline", paper_backlash_file, *SHORT)
    b = run_cli("rattle", "--model", "single", "--mesh", "i1:backlash=0.001", *SHORT)
    assert a.code == 0 and b.code == 0, (a.err, b.err)
    _same_rattle(json.loads(a.out), json.loads(b.out))
    # --mesh overrides the file's mesh by name, its stiffness and damping kept
    a = run_cli("rattle", "--driveline", paper_backlash_file, "--mesh", "i1:backlash=0.002",
                *SHORT)
    b = run_cli("rattle", "--model", "single", "--mesh", "i1:backlash=0.002", *SHORT)
    assert a.code == 0 and b.code == 0, (a.err, b.err)
    _same_rattle(json.loads(a.out), json.loads(b.out))
    assert json.loads(a.out)["meshes"][0]["clearance_rad"] == 0.002


def test_linear_check_of_a_driveline_is_the_rigid_grounded_model(paper_backlash_file):
    pt = powertrain(driveline=paper_backlash_file)
    assert backlash_meshes(pt) == ("i1",)
    got = linear_reversal(pt, "inline4", 150.0, 120.0)
    want = torque_reversal(powertrain("single", vehicle="grounded"), "inline4", 150.0, 120.0)
    assert got.names == want.names
    np.testing.assert_allclose(got.min_torque_nm, want.min_torque_nm, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(got.max_torque_nm, want.max_torque_nm, rtol=1e-12, atol=1e-9)


def test_rattle_on_a_driveline_of_no_paper(run_cli):
    r = run_cli("rattle", "--driveline", BACKLASH, *SHORT)
    assert r.code == 0, r.err
    out = json.loads(r.out)
    assert out["model"] == "three-mass" and out["gear"] == 1
    assert [m["coupling"] for m in out["meshes"]] == ["g"]
    assert out["meshes"][0]["clearance_rad"] == 0.001
    assert "g" in out["linear_torque_reversal"]
    table = run_cli("rattle", "--driveline", BACKLASH, "--duration", "0.3", "--settle",
                    "0.1", "--quiet")
    assert table.code == 0 and "linear model (meshes with backlash rigid)" in table.out


def test_rattle_bad_input_is_one_line(run_cli):
    _one_line(run_cli("rattle", "--driveline", BACKLASH, "--mesh", "i1:backlash=0.001",
                      *SHORT), "--mesh = 'i1'", "no such gear mesh", "its meshes: g")
    _one_line(run_cli("rattle", "--driveline", RIGID, *SHORT),
              "--mesh", "no gear mesh of driveline 'three-mass' has backlash", "g")
    _one_line(run_cli("rattle", "--driveline", BACKLASH, "--model", "dual", *SHORT),
              "--model or --driveline")
    # a rigid mesh without base_radius: a stiffness is needed to give it backlash
    _one_line(run_cli("rattle", "--driveline", RIGID, "--mesh", "g:backlash=0.001", *SHORT),
              "g.stiffness", "base_radius")


# -- rattle-study ---------------------------------------------------------------------------

def test_rattle_study_on_a_driveline_equals_single_rattle_runs(run_cli, tmp_path):
    csv = tmp_path / "study.csv"
    r = run_cli("rattle-study", "--driveline", BACKLASH, "--engines", "inline4",
                "--speed-range", "100:160:2", "--duration", "0.3", "--settle", "0.1",
                "--out", csv, "--format", "json", "--quiet")
    assert r.code == 0, r.err
    out = json.loads(r.out)
    # the values are the driveline's own, not the paper's set: its name is recorded
    assert out["params"] == "three-mass"
    assert json.loads(csv.read_text().splitlines()[0][2:])["params"] == "three-mass"
    assert out["grid"]["gears"] == [1, 2] and out["grid"]["dampers"] == ["linear"]
    assert out["grid"]["backlash_rad"] is None
    points = pd.DataFrame(out["points"])
    assert len(points) == 4 and set(points.mesh) == {"g"}
    row = points[(points.gear == 2) & (points.speed_rad_s == 160.0)].iloc[0]
    one = run_cli("rattle", "--driveline", BACKLASH, "--gear", "2", "--speed", "160",
                  *SHORT)
    assert one.code == 0, one.err
    single = json.loads(one.out)
    m = single["meshes"][0]
    for key in ("contact_loss_fraction", "impacts_per_s", "max_impact_speed_rad_s",
                "rattle_index_w"):
        assert row[key] == pytest.approx(m[key], rel=1e-12, abs=1e-12), key
    lin = single["linear_torque_reversal"]["g"]
    assert row["linear_min_torque_nm"] == pytest.approx(lin["min_torque_nm"], rel=1e-12)
    assert bool(row["linear_reversal"]) == lin["torque_reversal"]


def test_rattle_study_bad_input_is_one_line(run_cli):
    base = ("rattle-study", "--driveline", BACKLASH, "--quiet")
    _one_line(run_cli(*base, "--meshes", "i1"), "--meshes = 'i1'", "its meshes: g")
    _one_line(run_cli(*base, "--models", "single"), "--models or --driveline")
    _one_line(run_cli(*base, "--gears", "3"), "--gears", "1-2")
    _one_line(run_cli("rattle-study", "--driveline", RIGID, "--quiet"),
              "no mesh of driveline 'three-mass' has backlash")
    _one_line(run_cli("rattle-study", "--driveline", RIGID, "--meshes", "g", "--quiet"),
              "--meshes = 'g'", "--backlash")


# -- engage-map -----------------------------------------------------------------------------

MAP = ("engage-map", "--vary", "speed=100", "--samples", "3", "--format", "json", "--quiet")


def test_engage_map_on_the_paper_file_equals_the_paper_model(run_cli):
    a = run_cli(*MAP, "--driveline", "walker2014-dual", "--gear", "3")
    b = run_cli(*MAP, "--vary", "model=dual", "--vary", "gear=3")
    assert a.code == 0 and b.code == 0, (a.err, b.err)
    ca, cb = json.loads(a.out)["cells"][0], json.loads(b.out)["cells"][0]
    for key in ("clash_probability", "sync_time_mean_s", "friction_work_mean_j",
                "initial_slip_rad_s", "target_inertia_kg_m2"):
        assert ca[key] == pytest.approx(cb[key], rel=1e-12), key


def test_engage_map_on_a_driveline_of_no_paper(run_cli):
    from dctvib.timedomain.engagement import engagement_map

    r = run_cli(*MAP, "--driveline", RIGID, "--set", "k_d=6000")
    assert r.code == 0, r.err
    cell = json.loads(r.out)["cells"][0]
    pt = powertrain(driveline=RIGID, overrides={"k_d": 6000.0})
    want = engagement_map({"speed": [100.0]}, 3, 0, powertrain=pt).to_dataframe().iloc[0]
    assert cell["sync_time_mean_s"] == pytest.approx(want["sync_time_mean_s"], rel=1e-12)
    assert cell["initial_slip_rad_s"] == pytest.approx(want["initial_slip_rad_s"],
                                                       rel=1e-12)


def test_engage_map_over_a_drivelines_synchronizer_roles(run_cli):
    """--vary synchronizer_role=... with --driveline: one cell per role, each the
    library's map of that role on the driveline's powertrain (1e-12: the same
    arithmetic); with --synchronizer-role too it is refused, naming that option."""
    from dctvib.timedomain.engagement import engagement_map

    twenty = DATA / "twenty-dof-driveline.toml"
    args = ("engage-map", "--driveline", twenty, "--vary", "synchronizer_role=S57,S24",
            "--samples", "2", "--format", "json", "--quiet")
    r = run_cli(*args)
    assert r.code == 0, r.err
    cells = json.loads(r.out)["cells"]
    assert [c["synchronizer_role"] for c in cells] == ["S57", "S24"]
    pt = powertrain(driveline=twenty)
    want = engagement_map({"synchronizer_role": ["S57", "S24"]}, 2, 0, powertrain=pt,
                          open_shaft="dragged").to_dataframe()
    for cell, (_, row) in zip(cells, want.iterrows(), strict=True):
        for key in ("sync_time_mean_s", "initial_slip_rad_s", "target_inertia_kg_m2"):
            assert cell[key] == pytest.approx(row[key], rel=1e-12), key
    _one_line(run_cli(*args, "--synchronizer-role", "S57"), "--synchronizer-role = 'S57'")


@pytest.mark.parametrize("driveline", [(), ("--driveline", "walker2014-single")])
def test_engage_map_refuses_a_value_both_fixed_and_varied(run_cli, driveline):
    """--set K1=... with --vary K1=...: refused (the --set was silently dropped), with
    or without --driveline, as sweep does."""
    r = run_cli("engage-map", *driveline, "--set", "K1=20000", "--vary", "K1=1000",
                "--samples", "2", "--quiet")
    _one_line(r, "--set = 'K1'", "both fixed (--set) and varied (--vary)")


def test_engage_map_bad_input_is_one_line(run_cli):
    _one_line(run_cli(*MAP, "--driveline", RIGID, "--vary", "gear=1,2"),
              "--vary = 'gear'", "--driveline fixes")
    _one_line(run_cli(*MAP, "--gear", "3"), "--gear = 3")
    _one_line(run_cli(*MAP, "--set", "K1=500"), "--set = 'K1'", "synchronizer value")
    _one_line(run_cli(*MAP, "--driveline", RIGID, "--set", "K1=500"), "K1", "k_d")
    _one_line(run_cli(*MAP, "--driveline", RIGID, "--synchronizer-role", "S9"), "S9", "S2")


# -- sweep ----------------------------------------------------------------------------------

def test_sweep_of_a_driveline_value_equals_the_assembled_system(run_cli, tmp_path):
    out = tmp_path / "designs.csv"
    r = run_cli("sweep", "--driveline", BACKLASH, "--gear", "2", "--vary", "k_d=3000:9000",
                "--set", "J_g=0.03", "--samples", "6", "--out", out, "--format", "json",
                "--quiet")
    assert r.code == 0, r.err
    meta = json.loads(r.out)["meta"]
    assert meta["model"] == "three-mass" and meta["dof"] == "gear" and meta["gear"] == 2
    assert meta["params"] == "three-mass"  # its own values, not walker2014-table1-fit
    df = pd.read_csv(out)
    k = df.k_d.to_numpy()
    pt = powertrain(driveline=BACKLASH, gear=2, vehicle="grounded",
                    overrides={"k_d": k, "J_g": 0.03})
    modes = modal_analysis(pt.system)
    for m in range(modes.n_modes):
        np.testing.assert_allclose(df[f"mode{m + 1}_frequency_hz"], modes.frequency_hz[:, m],
                                   rtol=1e-12)
    ss = steady_state(pt.system, "inline4", 100.0, 100.0)
    p2p = ss.peak_to_peak("acceleration", ["gear"])[..., 0]
    np.testing.assert_allclose(df["gear_acceleration_p2p_rad_s2"], p2p, rtol=1e-10)


@pytest.mark.parametrize(("args", "label"), [
    (("--vary", "ratio1=2:4"), "ratio1 varied (gear 1 not used), varying ratio1"),
    (("--vary", "k_d=2000:4000", "--set", "ratio1=3"), "i = 3 (custom), varying k_d"),
    (("--vary", "k_d=2000:4000"), "gear 1, varying k_d"),
])
def test_sweep_header_names_the_drivelines_gear_ratio(run_cli, args, label):
    """The header's gear part from the file's gear table (three-mass: gear 1's ratio is
    the parameter ratio1, the engaged ratio i), not from the paper's gear1, gear2, ..."""
    r = run_cli("sweep", "--driveline", RIGID, *args, "--samples", "2", "--format", "json",
                "--quiet")
    assert r.code == 0, r.err
    assert json.loads(r.out)["meta"]["gear_label"] == label
    table = run_cli("sweep", "--driveline", RIGID, *args, "--samples", "2", "--quiet")
    assert table.code == 0 and f"2 designs, three-mass, {label};" in table.out


def test_sweep_bad_input_is_one_line(run_cli):
    base = ("sweep", "--driveline", BACKLASH, "--samples", "4", "--quiet")
    _one_line(run_cli(*base, "--vary", "K1=1:2"), "--vary = 'K1'", "k_d", "J_e")
    _one_line(run_cli(*base, "--vary", "mV=900:1300"), "--vary = 'mV'", "does not use")
    _one_line(run_cli(*base, "--vary", "ratio2=1:3"), "'ratio2'", "gear 1")
    _one_line(run_cli(*base, "--vary", "k_d=1:2", "--set", "K9=3"), "K9")
    _one_line(run_cli(*base, "--vary", "i=-1:2"), "i = -1", "ratio")
    _one_line(run_cli(*base, "--vary", "k_d=1:2", "--model", "dual"),
              "--model or --driveline")


def test_resumed_sweep_on_an_edited_driveline_is_refused(run_cli, tmp_path):
    f = tmp_path / "rig.toml"
    f.write_text(BACKLASH.read_text())
    store = tmp_path / "store"
    args = ("sweep", "--driveline", f, "--vary", "k_d=3000:9000", "--samples", "8",
            "--chunk", "4", "--store", store, "--quiet", "--format", "json")
    first = run_cli(*args)
    assert first.code == 0, first.err
    again = run_cli(*args, "--resume")
    assert again.code == 0 and json.loads(again.out)["best"] == json.loads(first.out)["best"]
    f.write_text(BACKLASH.read_text().replace("ratio1 = 3.5", "ratio1 = 3.6"))
    _one_line(run_cli(*args, "--resume"), "--resume = 'driveline'", "rig.toml",
              "another sweep")


# -- calibrate ------------------------------------------------------------------------------

def test_calibrate_a_driveline_hits_its_targets(run_cli):
    r = run_cli("calibrate", "--driveline", BACKLASH, "--vehicle", "grounded",
                "--target", "4.0:0.05", "--target", "50:0.01", "--vary", "k_d=2000:20000",
                "--vary", "J_e=0.1:0.3:lin", "--starts", "4", "--format", "json", "--quiet")
    assert r.code == 0, r.err
    out = json.loads(r.out)
    assert out["model"] == "three-mass"
    best = out["sets"][0]["parameters"]
    pt = powertrain(driveline=BACKLASH, vehicle="grounded", overrides=best)
    f = modal_analysis(pt.system).frequency_hz  # the grounded rig has no rigid-body mode
    assert abs(f[0] - 4.0) <= 0.05 and abs(f[1] - 50.0) <= 0.01
    assert 2000 <= best["k_d"] <= 20000 and 0.1 <= best["J_e"] <= 0.3


def test_calibrate_the_paper_file_reproduces_the_preset(run_cli):
    args = ("calibrate", "--vary", "K1=200:20000", "--vary", "C1=0.5:20", "--starts", "3",
            "--format", "json", "--quiet")
    a = run_cli(*args, "--driveline", "walker2014-single")
    b = run_cli(*args, "--model", "single")
    assert a.code == b.code
    if a.code == 0:
        sa, sb = json.loads(a.out)["sets"][0], json.loads(b.out)["sets"][0]
        for k, v in sb["parameters"].items():
            assert sa["parameters"][k] == pytest.approx(v, rel=1e-9), k
    else:
        assert a.err.split(":", 2)[-1] == b.err.split(":", 2)[-1]


def test_calibrate_bad_input_is_one_line(run_cli):
    base = ("calibrate", "--driveline", BACKLASH, "--quiet", "--starts", "2")
    _one_line(run_cli(*base, "--vary", "k_d=2000:20000"), "--targets = 'table1'",
              "--target HZ")
    _one_line(run_cli(*base, "--target", "4", "--vary", "K1=1:2"), "K1", "k_d")
    _one_line(run_cli(*base, "--target", "four", "--vary", "k_d=2000:20000"),
              "--target = 'four'")
    _one_line(run_cli(*base, "--target", "4", "--targets", "table1", "--vary",
                      "k_d=2000:20000"), "--targets or --target")
    _one_line(run_cli(*base, "--ensemble", "3", "--out", "x.toml"), "--ensemble")


# -- the Python path the commands call ------------------------------------------------------

def test_python_analyses_take_a_driveline():
    from dctvib.calibration import calibrate
    from dctvib.calibration.targets import frequency_targets
    from dctvib.errors import InputError
    from dctvib.linear.design_sweep import DesignSpace, Dimension, design_sweep

    d = load_driveline(BACKLASH)
    space = DesignSpace((Dimension.parse("k_d=3000:9000", d),))
    res = design_sweep(d, space, 4)  # the default gear: the driveline's (1 of 2)
    assert res.meta["model"] == "three-mass" and res.meta["gear"] == 1
    assert res.meta["params"] == "three-mass"
    paper = design_sweep("single", DesignSpace((Dimension.parse("K1=500:5000"),)), 2)
    assert paper.meta["gear"] == 4 and paper.meta["params"] == "walker2014-table1-fit"
    k = res.samples["k_d"]
    f = modal_analysis(powertrain(driveline=d, vehicle="grounded",
                                  overrides={"k_d": k}).system).frequency_hz
    np.testing.assert_allclose(res.metrics["mode2_frequency_hz"], f[:, 1], rtol=1e-12)
    with pytest.raises(InputError) as e:
        Dimension.parse("K1=1:2", d)
    assert e.value.field == "--vary" and "k_d" in e.value.message
    cal = calibrate(d, frequency_targets([4.0], [0.01]), ["k_d=2000:20000"],
                    vehicle="grounded", starts=2)  # the default gear: the driveline's
    got = modal_analysis(powertrain(driveline=d, vehicle="grounded",
                                    overrides=cal.best.parameters).system).frequency_hz[0]
    assert abs(got - 4.0) <= 0.01 and cal.model == "three-mass" and cal.gear == 1


# -- the engine input a driveline names ------------------------------------------------------

@pytest.mark.parametrize("args", [
    ("response", "--speed", "100", "--vehicle", "grounded"),
    ("response", "--speed", "100", "--vehicle", "grounded", "--damper", "alt1"),
    ("campbell", "--speed-range", "50:300:6", "--quiet"),
    ("sweep", "--vary", "k_d=1000:2000", "--samples", "3", "--quiet"),
    ("sweep-speed", "--speed-range", "50:300:6", "--quiet"),
], ids=lambda a: " ".join(a[:3]))
def test_an_engine_input_of_another_name_gives_the_same_results(run_cli, tmp_path, args):
    """The engine's torque enters where ``[roles] engine_input`` says: the three-mass rig
    with its engine input renamed 'crank' prints what the rig with 'engine' prints (before,
    these commands looked for an input called 'engine' and refused the file)."""
    text = RIGID.read_text()
    assert 'name = "engine"\nnode = "engine"' in text and "[roles]\n" in text
    crank = tmp_path / "crank.toml"
    crank.write_text(text.replace('name = "engine"\nnode = "engine"',
                                  'name = "crank"\nnode = "engine"')
                     .replace("[roles]\n", '[roles]\nengine_input = "crank"\n'))
    ref = run_cli(args[0], "--driveline", RIGID, *args[1:], "--format", "json")
    got = run_cli(args[0], "--driveline", crank, *args[1:], "--format", "json")
    assert ref.code == 0 and got.code == 0, (ref.err, got.err)
    a, b = json.loads(ref.out), json.loads(got.out)
    a.pop("driveline", None), b.pop("driveline", None)
    assert _numbers(a) == pytest.approx(_numbers(b), rel=1e-12, abs=1e-300)


def _numbers(obj) -> list[float]:
    """Every number in a JSON payload, in order (names and file paths left out)."""
    if isinstance(obj, dict):
        return [x for k in sorted(obj) for x in _numbers(obj[k])]
    if isinstance(obj, list):
        return [x for v in obj for x in _numbers(v)]
    if isinstance(obj, bool) or obj is None or isinstance(obj, str):
        return []
    return [float(obj)]


def test_the_free_vehicles_static_balance_uses_the_road_load_input_the_driveline_names(
        tmp_path):
    """A free vehicle's mean torques balance the engine against the road load on the input
    ``[roles] road_load_input`` names (the three-mass rig's is called 'road'): the same
    mean torques as the rig with that input called 'road_load' (before, a free vehicle
    whose road-load input had another name was balanced by accelerating it)."""
    from dctvib.linear.static_torque import static_torques
    from dctvib.linear.steady_state import steady_state

    text = RIGID.read_text()
    assert 'name = "road"\nnode = "wheel"' in text and 'road_load_input = "road"' in text
    renamed = tmp_path / "renamed.toml"
    renamed.write_text(text.replace('name = "road"\nnode = "wheel"',
                                    'name = "road_load"\nnode = "wheel"')
                       .replace('road_load_input = "road"', 'road_load_input = "road_load"'))
    a, b = (powertrain(driveline=f, vehicle="free") for f in (RIGID, renamed))
    sa, sb = static_torques(a.system), static_torques(b.system)
    assert sa.balance == sb.balance == "road_load"
    assert np.allclose(sa.coupling_torque_nm, sb.coupling_torque_nm, rtol=1e-12, atol=0)
    # the engine's mean torque passes the damper whole: no share of it accelerates the rig
    damper = a.system.couplings.index("damper")
    assert sa.coupling_torque_nm[damper] == pytest.approx(1.0, rel=1e-9)
    ta = steady_state(a.system, "inline4", 100.0, 100.0).transmitted_torque()
    tb = steady_state(b.system, "inline4", 100.0, 100.0).transmitted_torque()
    assert np.allclose(ta.mean_torque_nm, tb.mean_torque_nm, rtol=1e-12, atol=0)
