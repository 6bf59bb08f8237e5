"""``--mesh`` on ``modal`` and the ``rattle`` command."""

from __future__ import annotations

import json

import pytest


def test_modal_with_flexible_meshes(run_cli):
    rigid = json.loads(run_cli("modal", "--format", "json").out)
    r = run_cli("modal", "--mesh", "i1", "--mesh", "i2:stiffness=2.5e5,damping=1.5",
                "--format", "json")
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
