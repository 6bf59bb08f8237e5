"""Issue 24 item 13: command-line tables for a reader, and help texts that list every
engine an ``--engine`` option accepts.

Tables printed raw values (``K4 ... -2.32592e-11`` beside values of 1e5,
``cone_torque_nm None``, a sweep table 28 columns wide); ``simulate --help`` listed only
the paper's three engines though ``si-inline4`` works.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from dctvib.cli.table_format import TRANSPOSE_MAX_ROWS, format_cell_column, render_table
from dctvib.excitation import ENGINES
from dctvib.excitation.slider_crank.presets import PHYSICAL_ENGINES


def test_round_off_beside_large_values_is_zero_and_none_is_a_dash():
    assert format_cell_column([-2.32592e-11, 1.5e5, 3.25]) == ["0", "150000", "3.25"]
    # the same small value is a value where the column is small too
    assert format_cell_column([-2.32592e-11, 1e-10]) == ["-2.32592e-11", "1e-10"]
    assert format_cell_column([None, float("nan"), 1.0, 2.0]) == ["-", "-", "1", "2"]
    assert format_cell_column([np.inf, -np.inf, 0.5]) == ["inf", "-inf", "0.5"]
    assert format_cell_column([True, "kg", np.int64(3)]) == ["True", "kg", "3"]


def test_a_fixed_format_the_command_asks_for_is_kept_for_whole_numbers_and_zero():
    """``sweep`` prints rank correlations with ``{:+.3f}``: a perfect correlation is
    +1.000 (not ``1``, which reads as a count), round-off +0.000."""
    assert format_cell_column([1.0, -1.0], "{:+.3f}") == ["+1.000", "-1.000"]
    assert format_cell_column([1e-20, 1.0], "{:+.3f}") == ["+0.000", "+1.000"]
    assert format_cell_column([2.0, 3.0], "{:.2e}") == ["2.00e+00", "3.00e+00"]
    # a significant-digit format still shows a whole-number column in full
    assert format_cell_column([1234567.0, 2.0], "{:.4g}") == ["1234567", "2"]


def test_sweep_prints_a_perfect_rank_correlation_with_its_sign_and_decimals(run_cli):
    r = run_cli("sweep", "--vary", "K1=500:50000:log", "--samples", "8", "--metric",
                "mode1_frequency_hz", "--quiet")
    assert r.code == 0, r.err
    lines = r.out.split("Rank correlation with mode1_frequency_hz:")[1].splitlines()
    assert lines[2].split() == ["K1", "+1.000"], r.out  # mode 1 rises with K1


def _wide(rows):
    cols = {f"quantity_{k:02d}_rad_s": np.linspace(1, 2, rows) * 10.0 ** (k % 7)
            for k in range(28)}
    return pd.DataFrame({"design": np.arange(1, rows + 1), **cols})


def test_a_wide_short_table_is_transposed_to_fit():
    text = render_table(_wide(5), width=100)
    lines = text.splitlines()
    assert max(map(len, lines)) <= 100
    assert lines[0].split() == ["column", "row", "1", "row", "2", "row", "3", "row", "4",
                                "row", "5"]
    assert len(lines) == 1 + 29  # one line per column
    assert 5 <= TRANSPOSE_MAX_ROWS


def test_a_transposed_table_still_too_wide_is_folded_by_rows():
    """Six rows of long names and 12-character values transposed are 117 characters
    wide: the rows are folded into blocks keyed by the column name."""
    df = pd.DataFrame({f"synchronizer_acceleration_p2p_rad_s2_{k}":
                       -np.linspace(1.234567e-6, 9.87654e-6, 6) * (k + 1) for k in range(12)})
    text = render_table(df, width=100)
    assert max(map(len, text.splitlines())) <= 100
    blocks = text.split("\n\n")
    assert len(blocks) == 2
    heads = [b.splitlines()[0].split() for b in blocks]
    assert all(h[0] == "column" and len(b.splitlines()) == 1 + 12
               for h, b in zip(heads, blocks, strict=True))
    # every row shown once, in order
    assert [" ".join(h[1:]) for h in heads] == ["row 1 row 2 row 3 row 4", "row 5 row 6"]
    assert blocks[-1].splitlines()[1].split() == [
        "synchronizer_acceleration_p2p_rad_s2_0", "-8.14815e-06", "-9.87654e-06"]


def test_a_wide_long_table_is_folded_into_blocks_that_fit():
    df = _wide(30)
    text = render_table(df, width=100)
    assert max(map(len, text.splitlines())) <= 100
    blocks = text.split("\n\n")
    assert len(blocks) > 1
    for b in blocks:  # each block keys its rows by the first column
        assert b.splitlines()[0].split()[0] == "design" and len(b.splitlines()) == 31
    for c in df.columns[1:]:  # every column shown once
        assert sum(b.splitlines()[0].split().count(c) for b in blocks) == 1


def test_a_table_that_fits_is_unchanged_in_layout():
    df = pd.DataFrame({"mode": [1, 2], "frequency_hz": [1.96912345, 32.9]})
    assert render_table(df, width=100).splitlines() == ["mode frequency_hz",
                                                        "   1      1.96912",
                                                        "   2         32.9"]


def test_engage_table_shows_a_missing_cone_torque_as_a_dash(run_cli):
    r = run_cli("engage", "--vehicle", "grounded", "--actuator-ramp", "0.01")
    assert r.code == 0, r.err
    line = next(ln for ln in r.out.splitlines() if ln.split()[:1] == ["cone_torque_nm"])
    assert line.split()[1] == "-" and "None" not in r.out


def test_sweep_table_fits_the_terminal(run_cli, monkeypatch):
    monkeypatch.setenv("COLUMNS", "100")
    r = run_cli("sweep", "--vary", "K1=500:50000:log", "--samples", "20", "--quiet")
    assert r.code == 0, r.err
    table = r.out.split("Five designs with the smallest")[1].splitlines()[1:]
    assert table[0].split()[0] == "column" and max(map(len, table)) <= 100


_ENGINE_COMMANDS = ["simulate", "response", "campbell", "sweep", "sweep-speed", "rattle",
                    "engage", "engage-map"]


@pytest.mark.parametrize("command", [c for c in _ENGINE_COMMANDS if c != "engage-map"])
def test_engine_help_lists_every_accepted_engine(run_cli, command):
    r = run_cli(command, "--help")
    assert r.code == 0
    text = " ".join(r.out.split()).replace("- ", "-")  # click wraps at hyphens
    for name in (*ENGINES, *PHYSICAL_ENGINES):
        assert name in text, (command, name)
