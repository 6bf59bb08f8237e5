"""The report's waveform verdicts for Figs. 9 and 10 follow from their stated criteria,
recomputed here from the steady-state time histories (another code path)."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.linear.waveform import SAWTOOTH_ASYMMETRY
from dctvib.reporting.sections import forced_response as fr


@pytest.fixture(scope="module")
def studies():
    return {s.key: s for s in fr.studies("walker2014-table1-fit")}


def _angle_period(res, points=720):
    """Element 4's angle over one fundamental period (half a revolution for the inline
    four), mean removed, from SteadyStateResult.time_history."""
    h = res.time_history(revolutions=1.0 / float(np.ravel(res.fundamental_order)[0]),
                         points=points + 1)
    y = h.angle_rad[..., :-1, res.dof_index("synchronizer")]
    return y - y.mean(axis=-1, keepdims=True)


def _asym(y):
    p = y.shape[-1]
    r = ((np.argmax(y, axis=-1) - np.argmin(y, axis=-1)) % p) / p
    return np.abs(2 * r - 1)


def _corr(a, b):
    return float(np.dot(a, b) / np.sqrt(np.dot(a, a) * np.dot(b, b)))


def test_waveform_findings_follow_their_criteria(studies):
    table, findings = fr._waveform_findings(studies)
    saw, inv, k1 = findings
    y9 = {m: _angle_period(studies["fig9"].results[m]) for m in fr.MODELS}
    y10 = {m: _angle_period(studies["fig10"].results[m]) for m in fr.MODELS}
    # Fig. 9(a)-(c): saw-tooth in gears 1-3 in both models
    expect_saw = all(bool(np.all(_asym(y9[m][:3]) >= SAWTOOTH_ASYMMETRY)) for m in fr.MODELS)
    assert saw.holds is expect_saw
    # Fig. 9(e)-(f): gears 5 and 6 correlate negatively with each of gears 1-3
    expect_inv = all(_corr(y9[m][g], y9[m][r]) < 0 for m in fr.MODELS for g in (4, 5)
                     for r in range(3))
    assert inv.holds is expect_inv
    # Fig. 10: asymmetry rises strictly with K1
    expect_k1 = all(bool(np.all(np.diff(_asym(y10[m])) > 0)) for m in fr.MODELS)
    assert k1.holds is expect_k1
    for f in findings:
        assert f.evidence.startswith("Criterion:") or "Criterion:" in f.evidence
    # the table holds one row per model and variant of both studies, in raw units
    assert len(table) == 2 * (6 + 4)
    assert {"rise_fraction", "asymmetry", "harmonic_ratio", "main_phase_deg",
            "sawtooth"} <= set(table.columns)
    np.testing.assert_allclose(
        table.loc[(table.figure == "fig10") & (table.model == "single"), "asymmetry"],
        _asym(y10["single"]), atol=2.0 / 720)  # one sample of the 720 either side
