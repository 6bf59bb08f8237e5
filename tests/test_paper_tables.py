"""The shipped parameter set against the paper's Table 1, and a regression test of
dctvib's own modal results (ROSS-style: stored full-precision output, tight tolerance)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from dctvib.linear import modal_analysis
from dctvib.linear.modal import OSCILLATORY, RIGID
from dctvib.parameters import DEFAULT_SET, paper_table
from dctvib.presets import powertrain

SET = "walker2014-table1-fit"
REGRESSION = Path(__file__).parent / "data" / "modal_regression.json"


def test_shipped_set_is_the_default():
    assert DEFAULT_SET == SET


@pytest.mark.parametrize("model", ["single", "dual"])
def test_table1_reproduced(model):
    paper = paper_table("table1", model)
    res = modal_analysis(powertrain(model, SET, gear=4, vehicle="free").system)
    f, zeta = res.frequency_hz, res.damping_ratio
    assert len(f) == len(paper.frequency_hz) == 6
    # mode 1: the rigid-body mode, 0 Hz and no damping, as printed
    assert paper.frequency_hz[0] == 0 and f[0] == 0.0 and res.kind[0] == RIGID
    assert zeta[0] == 0.0
    nz = paper.frequency_hz > 0
    assert np.all(res.kind[nz] == OSCILLATORY)
    within_2_percent = np.abs(f[nz] - paper.frequency_hz[nz]) <= 0.02 * paper.frequency_hz[nz]
    rounds_to_paper = np.round(f[nz]) == paper.frequency_hz[nz]
    assert np.all(within_2_percent | rounds_to_paper), (f, paper.frequency_hz)
    # damping ratios within 0.3 percentage points (all are fractions here)
    assert np.all(paper.damping_ratio <= 0.2)  # the table is read as % -> fraction
    np.testing.assert_allclose(zeta, paper.damping_ratio, rtol=0, atol=0.003)


def test_paper_table_values():
    """The stored published values (Tables 1 and 3 as printed, damping as a fraction)."""
    t1 = paper_table("table1", "single")
    np.testing.assert_array_equal(t1.frequency_hz, [0, 2, 33, 77, 266, 561])
    np.testing.assert_allclose(t1.damping_ratio, [0, 0.129, 0.113, 0.030, 0.003, 0.001])
    t1d = paper_table("table1", "dual")
    np.testing.assert_array_equal(t1d.frequency_hz, [0, 2, 33, 84, 383, 524])
    np.testing.assert_allclose(t1d.damping_ratio, [0, 0.119, 0.114, 0.025, 0.002, 0.001])
    t3 = paper_table("table3", "single")
    np.testing.assert_array_equal(t3.frequency_hz, [1, 33, 107, 258, 555])
    np.testing.assert_allclose(t3.damping_ratio, [0.107, 0.113, 0.029, 0.003, 0.001])
    t3d = paper_table("table3", "dual")
    np.testing.assert_array_equal(t3d.frequency_hz, [1, 33, 90, 364, 524])
    np.testing.assert_allclose(t3d.damping_ratio, [0.106, 0.114, 0.025, 0.002, 0.001])


# --------------------------------------------------------------------------------------
# regression against dctvib's own stored output
# --------------------------------------------------------------------------------------
def _stored() -> dict:
    return json.loads(REGRESSION.read_text(encoding="utf-8"))


CASES = [(m, g) for m in ("single", "dual") for g in (False, True)]


@pytest.mark.parametrize(("model", "grounded"), CASES)
def test_modal_regression(model, grounded):
    data = _stored()
    assert data["parameter_set"] == SET and data["gear"] == 4
    ref = data["cases"][f"{model}-{'grounded' if grounded else 'free'}"]
    res = modal_analysis(powertrain(model, SET, gear=4,
                                    vehicle="grounded" if grounded else "free").system)
    assert list(res.dofs) == ref["dofs"]
    assert [int(k) for k in res.kind] == ref["kind"]
    for key in ("frequency_hz", "undamped_frequency_hz", "damping_ratio"):
        np.testing.assert_allclose(getattr(res, key), ref[key], rtol=1e-9, atol=0,
                                   err_msg=key)
    np.testing.assert_allclose(np.abs(res.shape), ref["shape_abs"], rtol=1e-9, atol=1e-13)


def test_regression_file_covers_all_cases():
    cases = _stored()["cases"]
    assert set(cases) == {"single-free", "single-grounded", "dual-free", "dual-grounded"}
    for key, c in cases.items():
        n = 5 if key.endswith("grounded") else 6
        assert len(c["frequency_hz"]) == n
        assert np.shape(c["shape_abs"]) == (n, n)
