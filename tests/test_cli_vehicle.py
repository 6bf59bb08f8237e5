"""One way to choose the vehicle model on every command (``--vehicle grounded|free``,
one default), the deprecated ``modal --grounded`` alias, and honest gear labels."""

from __future__ import annotations

import json
import re

import pytest

from dctvib.cli.vehicle_option import DEFAULT_VEHICLE
from dctvib.linear import modal_analysis
from dctvib.presets import powertrain

COMMANDS = ("modal", "response", "campbell", "engage")
GROUNDED_ONLY = ("sweep", "sweep-speed")


@pytest.mark.parametrize("cmd", COMMANDS + GROUNDED_ONLY)
def test_every_command_has_the_same_vehicle_option_and_default(run_cli, cmd):
    r = run_cli(cmd, "--help")
    assert r.code == 0
    text = " ".join(r.out.split())
    if cmd in GROUNDED_ONLY:  # its one choice, not a default of its own
        assert re.search(r"--vehicle \[grounded\] .*?\[default: grounded\]", text), text
    else:
        m = re.search(r"--vehicle \[free\|grounded\].*?\[default: (\w+)\]", text)
        assert m, text
        assert m.group(1) == DEFAULT_VEHICLE == "free"  # Python's vehicle= default too
    # the old flag is hidden (deprecated alias): no option line of its own
    assert not any(ln.lstrip().startswith("--grounded") for ln in r.out.splitlines())


def _modes(run_cli, *args):
    r = run_cli("modal", "--format", "json", *args)
    assert r.code == 0, r.err
    return json.loads(r.out)


def test_modal_vehicle_choices_are_the_two_models(run_cli):
    default = _modes(run_cli)
    grounded = _modes(run_cli, "--vehicle", "grounded")
    alias = _modes(run_cli, "--grounded")
    free = _modes(run_cli, "--vehicle", "free")
    assert default == free
    assert grounded == alias
    assert grounded["grounded"] is True and free["grounded"] is False
    # independent reference: the presets' two models (grounded has one DOF fewer)
    for data, g in ((grounded, True), (free, False)):
        ref = modal_analysis(powertrain("single", vehicle="grounded" if g else
                                        "free").system)
        got = [m["frequency_hz"] for m in data["modes"]]
        assert got == pytest.approx(list(ref.frequency_hz), rel=1e-12, abs=1e-12)
    assert len(free["modes"]) == len(grounded["modes"]) + 1


def test_grounded_alias_conflicting_with_free_is_one_line(run_cli):
    r = run_cli("modal", "--grounded", "--vehicle", "free")
    assert r.code == 2
    assert r.err.strip().splitlines() == [
        "dctvib: error: --vehicle = 'free': conflicts with --grounded (deprecated alias "
        "of --vehicle grounded)"]


@pytest.mark.parametrize("args", [("sweep", "--vary", "K1=500:5000", "--samples", "4"),
                                  ("sweep-speed",)])
def test_grounded_only_commands_refuse_free(run_cli, args):
    r = run_cli(*args, "--vehicle", "free")
    assert r.code == 2
    lines = r.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dctvib: error: --vehicle = 'free'")
    assert "grounded model only" in lines[0]


def test_modal_labels_a_custom_i1_honestly(run_cli):
    r = run_cli("modal", "--set", "i1=2", "--gear", "3")
    assert r.code == 0, r.err
    head = r.out.splitlines()[0]
    assert "i1 = 2 (custom)" in head and "gear 3" not in head
    data = _modes(run_cli, "--set", "i1=2", "--gear", "3")
    assert data["gear_label"] == "i1 = 2 (custom)" and data["i1"] == 2.0
    # the gear's own ratio stays labelled by the gear
    assert _modes(run_cli, "--gear", "3")["gear_label"] == "gear 3 (i1 = 1.44)"
    # overriding the selected gear's ratio changes i1 too: custom as well
    assert _modes(run_cli, "--gear", "3", "--set", "gear3=1.5")["gear_label"] == \
        "i1 = 1.5 (custom)"


def test_response_header_labels_custom_i1(run_cli):
    r = run_cli("response", "--vehicle", "grounded", "--set", "i1=2", "--speed", "100")
    assert r.code == 0, r.err
    assert "i1 = 2 (custom)" in r.out.splitlines()[0]
    assert "(955 rpm)" in r.out.splitlines()[0]  # 100 rad/s in rpm


def test_sweep_header_says_what_varies(run_cli):
    r = run_cli("sweep", "--vary", "i1=1:3", "--vary", "K1=500:5000", "--samples", "8", "-q")
    assert r.code == 0, r.err
    head = r.out.splitlines()[0]
    assert "i1 varied" in head and "varying i1, K1" in head
    assert "gear 4," not in head and "gear 4;" not in head
    r = run_cli("sweep", "--vary", "K1=500:5000", "--set", "i1=2", "--samples", "8", "-q")
    assert "i1 = 2 (custom), varying K1" in r.out.splitlines()[0]
    r = run_cli("sweep", "--vary", "K1=500:5000", "--samples", "8", "-q", "--format", "json")
    meta = json.loads(r.out)["meta"]
    assert meta["gear_label"] == "gear 4, varying K1" and meta["varied"] == ["K1"]


def test_powertrain_repr_labels_a_custom_i1():
    text = repr(powertrain("single", gear=3, overrides={"i1": 2.0}))
    assert "i1 = 2 (custom)" in text and "gear 3" not in text
    assert "gear 3 (i1 = 1.44)" in repr(powertrain("single", gear=3))


def test_calibrate_takes_the_targets_model_unless_told(run_cli, tmp_path):
    # Table 1 is the full model: its target file says so, and calibrate follows it
    r = run_cli("calibrate", "--help")
    assert "--vehicle [free|grounded]" in " ".join(r.out.split())
    from dctvib.calibration.targets import load_targets

    assert load_targets("table1", "single").vehicle == "free"
    assert load_targets("table1", "dual").vehicle == "free"
    # a file without [meta] vehicle: the default of every command; a bad value: one line
    f = tmp_path / "t.toml"
    f.write_text('[meta]\nvehicle = "floating"\n[[mode]]\nfrequency_hz = 30.0\n'
                 'frequency_tolerance_hz = 1.0\n', encoding="utf-8")
    r = run_cli("calibrate", "--targets", f, "--vary", "K1=500:50000")
    assert r.code == 2 and r.err.startswith("dctvib: error: meta.vehicle = 'floating'")
    r = run_cli("calibrate", "--targets", "table1", "--vary", "K1=500:50000", "--grounded",
                "--vehicle", "free")
    assert r.code == 2 and "--vehicle" in r.err
