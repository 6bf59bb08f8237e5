"""How the HTML report shows tables and verdicts (reporting/format.py, builder._render):
meaningful digits, units in human headers, yes/no, long tables collapsed, wide ones
transposed, a summary of every verdict; the CSV keeps raw names and full precision."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest

from dctvib.reporting.builder import LONG_TABLE_ROWS, build_report
from dctvib.reporting.document import CATEGORIES, Finding, Section, Table
from dctvib.reporting.format import format_column, format_number, human_header


@pytest.mark.parametrize("name, header", [
    ("frequency_hz", "Frequency (Hz)"),
    ("dctvib_frequency_hz", "dctvib frequency (Hz)"),
    ("angle_p2p_rad", "Angle peak-to-peak (rad)"),
    ("velocity_p2p_rad_s", "Velocity peak-to-peak (rad/s)"),
    ("acceleration_p2p_rad_s2", "Acceleration peak-to-peak (rad/s²)"),
    ("K1_n_m_per_rad", "K1 (N m/rad)"),
    ("C1_n_m_s_per_rad", "C1 (N m s/rad)"),
    ("speed_rpm", "Speed (rpm)"),
    ("difference_percent", "Difference (%)"),
    ("mode", "Mode"),
    ("within_bounds", "Within bounds"),
])
def test_human_headers_carry_the_unit(name, header):
    assert human_header(name) == header


@pytest.mark.parametrize("x, text", [
    (-0.0193728, "-0.01937"),      # 4 significant digits
    (33.1789, "33.18"),
    (556.6913, "556.7"),
    (12345.678, "12346"),
    (0.00123456, "0.001235"),
    (3.79607e-17, "3.796e-17"),    # tiny alone: scientific, not 0.000
    (2.5e7, "2.500e+07"),
    (True, "yes"), (False, "no"), (np.bool_(True), "yes"),
    (float("nan"), "–"), (7, "7"), ("single", "single"),
])
def test_numbers_to_four_significant_digits(x, text):
    assert format_number(x) == text


def test_round_off_in_a_column_shows_as_zero():
    # 3.8e-17 beside values of order 1e2 is round-off of the column: shown as 0
    assert format_column([3.79607e-17, 120.5, -2.0e-15]) == ["0", "120.5", "0"]
    # the same tiny value in a column of tiny values is data: scientific form
    assert format_column([3.79607e-17, 1.2e-16]) == ["3.796e-17", "1.200e-16"]
    # whole numbers stored as float stay whole; -0.0 never prints as "-0"
    assert format_column([1.0, 2.0, 33.0]) == ["1", "2", "33"]
    assert format_number(-0.0) == "0"


def _section(n_rows: int, n_cols: int = 3):
    rng = np.random.default_rng(0)
    frame = pd.DataFrame({f"q{j}_frequency_hz": rng.normal(size=n_rows) for j in range(n_cols)})
    frame["ok"] = True
    sec = Section("demo", "Demo section")
    sec.tables.append(Table("demo_table", "Demo", frame))
    sec.findings += [Finding("A holds.", "numbers", True), Finding("B fails.", "n", False),
                     Finding("C shown.", "n", None),
                     Finding("D depends.", "n", None, "parameter-dependent (3 of 5)")]
    return sec, frame


def test_report_table_rendering_and_verdict_summary(tmp_path):
    sec, frame = _section(LONG_TABLE_ROWS + 5)
    out = tmp_path / "rep"
    res = build_report(out, sections=[lambda ctx: sec])
    page = (out / "index.html").read_text(encoding="utf-8")
    assert res.categories == ("borne out", "not borne out", "no verdict",
                              "parameter-dependent")
    # the summary counts every kind and links each verdict to its finding
    text = " ".join(re.sub(r"<[^>]+>", "", page).split())
    assert "4 findings checked: 1 borne out, 1 not borne out, 1 parameter-dependent, " \
           "1 shown with no verdict" in text
    for i in range(1, 5):
        assert f'href="#demo-finding-{i}"' in page and f'id="demo-finding-{i}"' in page
    # a long table is collapsed, its CSV linked; headers human; booleans yes/no
    assert re.search(r"<details><summary>Demo \(30 rows", page)
    assert "Q0 frequency (Hz)" in page and "<td>yes</td>" in page
    assert "True" not in page.split('<section id="demo">')[1]
    # the CSV keeps machine names and full precision (to the last bit or two: older
    # pandas' CSV writer and parser round the 17th digit, 7e-16 relative seen with 2.1)
    csv = pd.read_csv(out / "demo_table.csv")
    assert list(csv.columns) == list(frame.columns)
    np.testing.assert_allclose(csv["q0_frequency_hz"].to_numpy(),
                               frame["q0_frequency_hz"].to_numpy(), rtol=2e-15, atol=0)
    shown = re.findall(r"<td>(-?[0-9.]+)</td>", page)
    assert shown and all(len(s.replace("-", "").replace(".", "").lstrip("0")) <= 4
                         for s in shown)


def test_wide_short_table_is_transposed(tmp_path):
    sec, frame = _section(2, n_cols=12)
    out = tmp_path / "rep"
    build_report(out, sections=[lambda ctx: sec])
    page = (out / "index.html").read_text(encoding="utf-8")
    body = page.split('<section id="demo">')[1]
    assert "shown transposed" in body
    assert "<th>Quantity</th>" in body and "<th>Row 2</th>" in body
    assert body.count("<tr>") >= 13  # one row per original column


def test_categories_are_the_four_kinds():
    assert CATEGORIES == ("borne out", "not borne out", "parameter-dependent", "no verdict")
    assert Finding("s", "e", False, "parameter-dependent").category == "parameter-dependent"
    assert Finding("s", "e", True, "robust: holds in all").category == "borne out"


def test_reproduce_summary_line_counts_every_kind(run_cli, tmp_path, monkeypatch):
    from dctvib.reporting import sections

    sec, _ = _section(3)

    def build(ctx):
        return sec

    build.title = "Demo"
    monkeypatch.setattr(sections, "SECTIONS", [build])
    out = tmp_path / "rep"
    r = run_cli("reproduce", "--out", str(out), "-q")
    assert r.code == 0, r.err
    assert ("4 findings checked: 1 borne out, 1 not borne out, 1 parameter-dependent, "
            "1 no verdict)") in r.out
