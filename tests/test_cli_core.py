"""The core commands of the CLI: ``models``, ``modal``, ``reproduce`` and their bad inputs.

Most calls run in-process (``dctvib.cli.main.main``, see ``conftest.run_cli``); two
end-to-end checks run the installed console script.
"""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
from importlib import resources
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from dctvib.linear import modal_analysis
from dctvib.presets import powertrain

SET = "walker2014-table1-fit"
DOFS = ["engine", "clutch", "gear", "synchronizer", "final_drive", "vehicle"]
CONSOLE = Path(sys.executable).with_name("dctvib")


def shipped_text() -> str:
    return resources.files("dctvib").joinpath("data", "parameters", f"{SET}.toml").read_text(
        encoding="utf-8")


def user_file(tmp_path: Path, old: str | None = None, new: str = "", extra: str = "",
              name: str = "user.toml") -> Path:
    text = shipped_text()
    if old is not None:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    path = tmp_path / name
    path.write_text(text + extra, encoding="utf-8")
    return path


def assert_one_line_error(run, *needles: str):
    """Exit status 2, one line ``dctvib: error: ...`` on stderr naming ``needles``."""
    assert run.code == 2, (run.code, run.out, run.err)
    assert run.out == ""
    assert "Traceback" not in run.err
    lines = run.err.splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith("dctvib: error: ")
    for n in needles:
        assert n in lines[0], (n, lines[0])
    return lines[0]


# --------------------------------------------------------------------------------------
# models
# --------------------------------------------------------------------------------------
def test_models_table(run_cli):
    r = run_cli("models")
    assert r.code == 0 and r.err == ""
    assert "single" in r.out and "dual" in r.out
    assert SET in r.out and "10.1115/1.4028079" in r.out
    line = next(ln for ln in r.out.splitlines() if ln.split()[:1] == ["K3"])
    # symbol, single, dual, unit, provenance
    assert line.split()[1:3] == ["34000", "34440"] and "fitted" in line
    j5c = next(ln for ln in r.out.splitlines() if ln.split()[:1] == ["J5C"])
    assert j5c.split()[1] == "-"  # not in the single model


def test_models_json(run_cli):
    r = run_cli("models", "--format", "json")
    assert r.code == 0 and r.err == ""
    assert len(r.out.strip().splitlines()) == 1
    data = json.loads(r.out)
    assert [p["model"] for p in data["presets"]] == ["single", "dual"]
    (ps,) = [s for s in data["parameter_sets"] if s["name"] == SET]
    k1 = ps["parameters"]["single"]["K1"]
    assert k1 == {"value": 4500.0, "unit": "N m/rad", "provenance": "fitted",
                  "note": "torsional damper stiffness"}
    assert ps["parameters"]["dual"]["i3"]["value"] == 4.303
    assert "i3" not in ps["parameters"]["single"]
    assert ps["parameters"]["single"]["gear1"]["provenance"] == "assumed"


# --------------------------------------------------------------------------------------
# modal
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize(("model", "grounded"), [("single", False), ("dual", True)])
def test_modal_json(run_cli, model, grounded):
    args = ["modal", "--model", model, "--gear", "3", "--format", "json",
            "--set", "K1=6000", "--vehicle", "grounded" if grounded else "free"]
    r = run_cli(*args)
    assert r.code == 0 and r.err == ""
    assert len(r.out.strip().splitlines()) == 1  # exactly one JSON object
    data = json.loads(r.out)
    assert isinstance(data, dict)
    assert {"model", "gear", "grounded", "parameters", "modes"} <= set(data)
    assert data["model"] == model and data["gear"] == 3 and data["grounded"] is grounded
    assert data["parameters"]["K1"] == 6000.0
    assert data["parameters"]["i1"] == data["parameters"]["gear3"] == 1.44
    ref = modal_analysis(powertrain(model, gear=3, vehicle="grounded" if grounded else "free",
                                    overrides={"K1": 6000.0}).system)
    dofs = DOFS[:5] if grounded else DOFS
    assert len(data["modes"]) == len(dofs)
    for m, mode in enumerate(data["modes"]):
        assert {"index", "frequency_hz", "undamped_frequency_hz", "damping_ratio",
                "shape"} <= set(mode)
        assert mode["index"] == m + 1
        assert mode["frequency_hz"] == pytest.approx(ref.frequency_hz[m], rel=1e-12)
        assert mode["undamped_frequency_hz"] == pytest.approx(ref.undamped_frequency_hz[m],
                                                              rel=1e-12)
        # a fraction of critical, not percent
        assert mode["damping_ratio"] == pytest.approx(ref.damping_ratio[m], rel=1e-12,
                                                      abs=1e-15)
        assert 0.0 <= mode["damping_ratio"] < 0.2
        assert list(mode["shape"]) == dofs
        mags = [abs(complex(re, im)) for re, im in mode["shape"].values()]
        assert max(mags) == 1.0  # exactly
        for d, (re, im) in mode["shape"].items():
            z = ref.shape[dofs.index(d), m]
            assert re == pytest.approx(z.real, abs=1e-12) and im == pytest.approx(z.imag,
                                                                                  abs=1e-12)


def test_modal_csv(run_cli):
    r = run_cli("modal", "--model", "dual", "--format", "csv", "--vehicle", "free")
    assert r.code == 0 and r.err == ""
    df = pd.read_csv(io.StringIO(r.out))
    ref = modal_analysis(powertrain("dual").system)
    assert list(df["mode"]) == [1, 2, 3, 4, 5, 6]
    np.testing.assert_allclose(df["frequency_hz"], ref.frequency_hz, rtol=1e-12)
    np.testing.assert_allclose(df["damping_ratio"], ref.damping_ratio, rtol=1e-12, atol=1e-15)
    for i, d in enumerate(DOFS):
        np.testing.assert_allclose(df[f"shape_{d}_abs"], np.abs(ref.shape[i]), rtol=1e-12,
                                   atol=1e-15)
    np.testing.assert_allclose(df[[f"shape_{d}_abs" for d in DOFS]].max(axis=1), 1.0)
    assert list(df["kind"])[:2] == ["rigid", "oscillatory"]


def test_modal_table(run_cli):
    r = run_cli("modal", "--vehicle", "free")
    assert r.code == 0 and r.err == ""
    lines = r.out.splitlines()
    assert "single lay-shaft" in lines[0] and "gear 4" in lines[0] and SET in lines[0]
    header = lines[1].split()
    assert header == ["mode", "frequency_hz", "undamped_frequency_hz", "kind",
                      "damping_ratio_percent"]
    ref = modal_analysis(powertrain("single").system)
    rows = [ln.split() for ln in lines[2:8]]
    for m, row in enumerate(rows):
        assert int(row[0]) == m + 1
        assert float(row[1]) == pytest.approx(ref.frequency_hz[m], rel=1e-3, abs=1e-12)
        # shown in percent in the table
        assert float(row[4]) == pytest.approx(100 * ref.damping_ratio[m], rel=1e-3, abs=1e-12)
    assert "Mode shapes" in r.out


def test_modal_grounded_has_no_vehicle(run_cli):
    r = run_cli("modal", "--vehicle", "grounded", "--format", "json")
    data = json.loads(r.out)
    assert all("vehicle" not in m["shape"] for m in data["modes"])
    assert data["modes"][0]["frequency_hz"] > 0.5  # no rigid-body mode


def test_modal_user_params_file(run_cli, tmp_path):
    path = user_file(tmp_path, "K5 = { value = 1270.0", "K5 = { value = 2540.0")
    r = run_cli("modal", "--params", str(path), "--format", "json", "--vehicle", "free")
    assert r.code == 0
    data = json.loads(r.out)
    assert data["parameters"]["K5"] == 2540.0
    ref = modal_analysis(powertrain("single", path).system)
    assert data["modes"][1]["frequency_hz"] == pytest.approx(ref.frequency_hz[1], rel=1e-12)


# --------------------------------------------------------------------------------------
# reproduce
# --------------------------------------------------------------------------------------
@pytest.fixture
def core_sections(monkeypatch):
    """Restrict the report to the core sections (parameters, free vibration): the
    sections of the other capabilities are tested with them (a full report takes
    tens of seconds)."""
    from dctvib.reporting import sections

    monkeypatch.setattr(sections, "SECTIONS", [sections.parameters.build,
                                               sections.free_vibration.build])


def test_reproduce_writes_the_report(run_cli, tmp_path, core_sections):
    out = tmp_path / "report"
    r = run_cli("reproduce", "--out", str(out))
    assert r.code == 0, r.err
    assert "Traceback" not in r.err
    assert f"report written to {out}/index.html" in r.out
    for name in ("index.html", "parameters.csv", "table1_comparison.csv",
                 "table3_comparison.csv", "interlacing_check.csv",
                 "fig8_frequencies_vs_gear.csv", "fig8_frequencies_vs_gear.png"):
        assert (out / name).is_file(), name
        assert (out / name).stat().st_size > 0
    t1 = pd.read_csv(out / "table1_comparison.csv")
    assert {"model", "mode", "paper_frequency_hz", "dctvib_frequency_hz",
            "paper_damping_percent", "dctvib_damping_percent"} <= set(t1.columns)
    assert len(t1) == 12
    assert list(t1.loc[t1.model == "single", "paper_frequency_hz"]) == [0, 2, 33, 77, 266, 561]
    assert list(t1.loc[t1.model == "dual", "paper_damping_percent"]) == pytest.approx(
        [0, 11.9, 11.4, 2.5, 0.2, 0.1])
    ref = modal_analysis(powertrain("dual").system)
    np.testing.assert_allclose(t1.loc[t1.model == "dual", "dctvib_frequency_hz"],
                               ref.frequency_hz, rtol=1e-12)
    assert t1.frequency_within_tolerance.all() and t1.damping_within_tolerance.all()
    html = (out / "index.html").read_text(encoding="utf-8")
    assert "table1_comparison.csv" in html
    # the interlacing finding: the paper's Table 3 breaks the bound of Table 1's model
    assert "interlacing" in html.lower()
    assert "breaks the interlacing bound" in html
    inter = pd.read_csv(out / "interlacing_check.csv")
    assert inter.loc[inter.source == "dctvib", "within_bounds"].all()
    assert not inter.loc[inter.source != "dctvib", "within_bounds"].all()
    # nothing left behind beside the report
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]


def test_failing_reproduce_leaves_no_half_written_folder(run_cli, tmp_path, core_sections):
    """A set that loads but fails half-way (no gear1, needed for Fig. 8)."""
    bad = user_file(tmp_path, 'gear1 = { value = 3.9, provenance = "assumed" }\n', "")
    out = tmp_path / "report"
    r = run_cli("reproduce", "--out", str(out), "--params", str(bad))
    assert r.code == 2
    assert "Traceback" not in r.err
    errors = [ln for ln in r.err.splitlines() if ln.startswith("dctvib: error:")]
    assert len(errors) == 1 and "gear1" in errors[0]
    assert r.err.splitlines()[-1] == errors[0]
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["user.toml"]


def test_failing_reproduce_keeps_the_previous_report(run_cli, tmp_path, core_sections):
    from dctvib.reporting.builder import MARKER

    out = tmp_path / "report"
    out.mkdir()
    (out / "index.html").write_text("previous", encoding="utf-8")
    (out / MARKER).write_text("dctvib report\n", encoding="utf-8")  # a previous report
    bad = user_file(tmp_path, 'gear4 = { value = 1.0, provenance = "fitted", note = '
                    '"Table 1 is for fourth gear, i1 = 1" }', "")
    r = run_cli("reproduce", "--out", str(out), "--params", str(bad))
    assert r.code == 2 and "Traceback" not in r.err
    assert r.err.splitlines()[-1].startswith("dctvib: error: gear4")
    assert (out / "index.html").read_text(encoding="utf-8") == "previous"
    assert sorted(p.name for p in out.iterdir()) == [MARKER, "index.html"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report", "user.toml"]


def test_reproduce_out_in_a_nonexistent_directory(run_cli, tmp_path):
    target = tmp_path / "no" / "such" / "report"
    r = run_cli("reproduce", "--out", str(target))
    assert_one_line_error(r, "--out", str(target))
    assert not (tmp_path / "no").exists()


def test_reproduce_out_is_a_file(run_cli, tmp_path):
    target = tmp_path / "report"
    target.write_text("not a folder", encoding="utf-8")
    r = run_cli("reproduce", "--out", str(target))
    assert_one_line_error(r, "--out")
    assert target.read_text(encoding="utf-8") == "not a folder"


@pytest.mark.parametrize("params", ["no-such-set", "missing.toml"])
def test_reproduce_bad_params_fails_fast(run_cli, tmp_path, params):
    r = run_cli("reproduce", "--out", str(tmp_path / "report"), "--params", params)
    assert_one_line_error(r, "params", params)
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------------------
# bad input through the CLI: exit 2, one line, no traceback
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize(("args", "needles"), [
    (["--set", "J1=-1"], ["J1", "-1.0", "> 0"]),          # negative inertia
    (["--set", "J4=0"], ["J4", "0.0", "> 0"]),             # zero inertia
    (["--set", "K2=-5"], ["K2", "-5.0", ">= 0"]),          # negative stiffness
    (["--set", "C1=-0.5"], ["C1", "-0.5"]),                # negative damping
    (["--set", "i1=0"], ["i1", "0.0", "!= 0"]),            # gear ratio zero
    (["--set", "gear4=0"], ["gear4", "0.0"]),
    (["--set", "i2=0"], ["i2", "0.0"]),
    (["--set", "K9=1"], ["parameter", "K9", "unknown"]),   # unknown parameter
    (["--set", "i3=1"], ["parameter", "i3"]),              # dual-only symbol on single
    (["--set", "phi=2"], ["phi", "2.0"]),                  # incline out of range
    (["--set", "J1=abc"], ["J1", "abc"]),
    (["--set", "J1=nan"], ["J1", "nan"]),
    (["--set", "J1=inf"], ["J1", "inf"]),
    (["--set", "J1"], ["--set", "J1", "KEY=VALUE"]),
    (["--gear", "0"], ["gear", "0"]),                      # gear outside 1-6
    (["--gear", "7"], ["gear", "7"]),
    (["--gear", "2.5"], ["--gear", "2.5"]),
    (["--gear", "-1"], ["gear", "-1"]),
    (["--model", "triple"], ["--model", "triple"]),
    (["--format", "xml"], ["--format", "xml"]),
    (["--params", "no-such-set"], ["params", "no-such-set"]),
    (["--bogus"], ["--bogus"]),
])
@pytest.mark.parametrize("grounded", [False, True])
def test_modal_bad_input(run_cli, args, needles, grounded):
    r = run_cli("modal", *args, *(["--vehicle", "grounded"] if grounded else []))
    assert_one_line_error(r, *needles)


@pytest.mark.parametrize(("old", "new", "extra", "needles"), [
    ('K3 = { value = 34000.0, provenance = "fitted", note = "lay-shaft, gear to synchronizer" }',
     "", "", ["K3", "missing"]),                                          # missing parameter
    ("J1 = { value = 0.17", "J1 = { value = -0.17", "", ["J1", "-0.17"]),  # negative inertia
    ("J1 = { value = 0.17", "J1 = { value = 0.0", "", ["J1", "0.0"]),      # zero inertia
    ("K2 = { value = 12800.0", "K2 = { value = -1.0", "", ["K2", "-1.0"]),
    ("gear4 = { value = 1.0", "gear4 = { value = 0.0", "", ["gear4", "0.0"]),
    ("[common]", "[common]\nK9 = 1.0", "", ["common.K9", "unknown"]),
    (None, "", "\n[[[not toml\n", ["params", "malformed TOML"]),             # malformed TOML
])
def test_modal_bad_params_file(run_cli, tmp_path, old, new, extra, needles):
    path = user_file(tmp_path, old, new, extra)
    r = run_cli("modal", "--params", str(path))
    line = assert_one_line_error(r, *needles)
    if "params" in needles:
        assert str(path) in line


def test_modal_params_file_path_does_not_exist(run_cli, tmp_path):
    path = tmp_path / "nope" / "params.toml"
    r = run_cli("modal", "--params", str(path))
    assert_one_line_error(r, "params", str(path), "no such parameter set or file")


def test_modal_params_is_a_directory(run_cli, tmp_path):
    r = run_cli("modal", "--params", str(tmp_path))
    assert_one_line_error(r, "params")


def test_models_bad_format(run_cli):
    assert_one_line_error(run_cli("models", "--format", "csv"), "--format", "csv")


# --------------------------------------------------------------------------------------
# end to end: the installed console script
# --------------------------------------------------------------------------------------
def _console(*args: str) -> subprocess.CompletedProcess:
    exe = [str(CONSOLE)] if CONSOLE.exists() else [sys.executable, "-m", "dctvib.cli.main"]
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    return subprocess.run([*exe, *args], capture_output=True, text=True, timeout=120, env=env)


def test_console_script_modal_json():
    p = _console("modal", "--model", "dual", "--format", "json", "--vehicle", "free")
    assert p.returncode == 0, p.stderr
    data = json.loads(p.stdout)
    assert data["model"] == "dual" and len(data["modes"]) == 6
    assert data["modes"][0]["frequency_hz"] == 0.0


def test_console_script_bad_input():
    p = _console("modal", "--set", "J1=-1")
    assert p.returncode == 2
    assert p.stdout == ""
    assert "Traceback" not in p.stderr
    lines = p.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("dctvib: error: ") and "J1" in lines[0]

