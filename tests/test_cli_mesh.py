"""``--mesh`` on ``modal`` and the ``rattle`` command."""

from __future__ import annotations

import json

import pytest


def test_modal_with_flexible_meshes(run_cli):
    rigid = json.loads(run_cli("modal", "--format", "json", "--vehicle", "free").out)
    r = run_cli("modal", "--vehicle", "free", "--mesh", "i1", "--mesh",
                "i2:stiffness=2.5e5,damping=1.5", "--format", "json")
    assert r.code == 0, r.err
    flex = json.loads(r.out)
    assert len(flex["modes"]) == len(rigid["modes"]) + 2
    # the paper's low modes hardly move; the mesh modes are above 1.5 kHz
    assert flex["modes"][2]["frequency_hz"] == pytest.approx(
        rigid["modes"][2]["frequency_hz"], rel=2e-3)
    assert flex["modes"][-1]["frequency_hz"] > 1500


@pytest.mark.parametrize("arg,field", [
    ("i1:stiffness=-5", "i1.stiffness"),
    ("i1:stifness=5", "--mesh i1"),
    ("i7", "mesh"),
    ("i1:stiffness=abc", "i1.stiffness"),
])
def test_bad_mesh_option(run_cli, arg, field):
    r = run_cli("modal", "--mesh", arg)
    assert r.code == 2 and r.out == ""
    lines = r.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"dctvib: error: {field} = ")


def test_rattle_json(run_cli, tmp_path):
    out = tmp_path / "r.csv"
    r = run_cli("rattle", "--mesh", "i1:backlash=0.001", "--duration", "0.6", "--settle",
                "0.3", "--format", "json", "--out", str(out))
    assert r.code == 0, r.err
    d = json.loads(r.out)
    m = d["meshes"][0]
    assert m["coupling"] == "i1" and m["clearance_rad"] == 0.001
    assert 0 < m["contact_loss_fraction"] < 1 and m["impacts_per_s"] > 0
    assert d["linear_torque_reversal"]["i1"]["torque_reversal"] is True
    assert "i1_contact" in out.read_text().splitlines()[0]


def test_rattle_needs_backlash(run_cli):
    r = run_cli("rattle", "--mesh", "i1")
    assert r.code == 2 and "--mesh = " in r.err


def test_response_json_torque_reversal_contract(run_cli):
    d = json.loads(run_cli("response", "--vehicle", "grounded", "--speed", "100", "--format",
                           "json").out)
    for name, c in d["couplings"].items():
        for k in ("mean_torque_nm", "min_torque_nm", "max_torque_nm", "torque_reversal"):
            assert k in c, (name, k)
        assert c["min_torque_nm"] <= c["mean_torque_nm"] <= c["max_torque_nm"]
    assert set(d["meshes"]) == {"i1", "i2"}
    assert d["meshes"]["i1"]["torque_reversal"] is True
    assert d["meshes"]["i2"]["torque_reversal"] is False
    assert "i1" in d["torque_reversal_warning"]
    # a flexible i1 is a coupling and a mesh at once; its numbers follow the rigid one
    f = json.loads(run_cli("response", "--vehicle", "grounded", "--speed", "100", "--mesh", "i1",
                           "--format",
                           "json").out)
    assert f["couplings"]["i1"]["min_torque_nm"] == pytest.approx(
        d["meshes"]["i1"]["min_torque_nm"], abs=2.0)
    assert f["meshes"]["i1"]["kind"] == "flexible mesh"


@pytest.mark.parametrize("cmd", [
    ("response", "--vehicle", "grounded", "--speed", "100", "--format", "json"),
    ("campbell", "--vehicle", "grounded", "--speed-range", "50:300:20", "--format", "json"),
    ("simulate", "--speed", "100", "--duration", "0.05", "--format", "json"),
    ("sweep-speed", "--damper", "alt4", "--speed-range", "90:110:4", "--format", "json"),
])
def test_mesh_option_on_every_analysis(run_cli, cmd):
    r = run_cli(*cmd, "--mesh", "i1")
    assert r.code == 0, r.err
    assert json.loads(r.out)


@pytest.mark.parametrize("cmd,rpm,rad", [
    (("response", "--vehicle", "grounded", "--format", "json", "--speed"), "1500rpm",
     str(1500 * 3.141592653589793 / 30)),
    (("simulate", "--duration", "0.02", "--format", "json", "--speed"), "955rpm",
     str(955 * 3.141592653589793 / 30)),
])
def test_rpm_equals_rad_s(run_cli, cmd, rpm, rad):
    a = json.loads(run_cli(*cmd, rpm).out)
    b = json.loads(run_cli(*cmd, rad).out)
    strip = {k: v for k, v in a.items() if k not in ("solver",)}
    assert strip == {k: v for k, v in b.items() if k not in ("solver",)}


def test_rpm_in_speed_ranges_and_bad_units(run_cli):
    a = json.loads(run_cli("campbell", "--vehicle", "grounded", "--speed-range",
                           "1000rpm:3000rpm:11", "--format",
                           "json").out)
    import math

    assert a["speed_rad_s"][0] == pytest.approx(1000 * math.pi / 30, rel=1e-12)
    assert a["speed_rad_s"][-1] == pytest.approx(3000 * math.pi / 30, rel=1e-12)
    r = run_cli("response", "--vehicle", "grounded", "--speed", "1500rmp")
    assert r.code == 2 and "--speed = '1500rmp': unknown unit" in r.err
    r = run_cli("campbell", "--vehicle", "grounded", "--speed-range", "1000rpm:30x0rpm")
    assert r.code == 2 and r.err.startswith("dctvib: error: --speed-range")
