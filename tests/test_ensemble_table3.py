"""Table 3 jointly with Table 1: the same-gear reading is impossible (interlacing), the
stored joint-search results are reproduced by the current code."""

from __future__ import annotations

import numpy as np

from dctvib.analysis.calibration.ensemble import ensemble_bounds
from dctvib.analysis.calibration.table3 import I1_RANGE, JointProblem, load_stored
from dctvib.reporting.sections.table3_search import interlacing_margins


def test_same_gear_reading_is_ruled_out_beyond_print_precision():
    for model, mode in (("single", 3), ("dual", 3)):
        m = interlacing_margins(model)
        row = m[m["mode"] == mode].iloc[0]
        assert row.outside_by_hz > 1.0 and row.violated_beyond_precision


def test_stored_search_matches_the_code_and_its_sets_are_what_it_claims():
    stored = load_stored()
    assert {(s["model"], s["frequencies_only"]) for s in stored} == {
        (m, f) for m in ("single", "dual") for f in (False, True)}
    for s in stored:
        assert s["matches_code"], s["model"]
        b = dict(ensemble_bounds(s["model"]), i1=(*I1_RANGE, ""))
        for k, v in s["parameters"].items():
            assert b[k][0] * (1 - 1e-9) <= v <= b[k][1] * (1 + 1e-9), k
        prob = JointProblem(s["model"], s["frequencies_only"])
        x = np.array([s["parameters"][n] for n in prob.space.names])
        r = prob.weight * (prob.predict(x[None])[0] - prob.values) / prob.tolerances
        assert np.max(np.abs(r)) == s["recomputed_error"]
        if s["fit_error"] <= 1.0:
            assert np.all(np.abs(r) <= 1.0)          # both tables reproduced
