"""Table 3 jointly with Table 1: the same-gear reading is impossible (interlacing), the
stored joint-search results are reproduced by the current code."""

from __future__ import annotations

import numpy as np

from dctvib.calibration.ensemble import ensemble_bounds
from dctvib.calibration.table3 import I1_RANGE, JointProblem, load_stored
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


def test_frequency_only_findings_say_how_far_the_unfitted_damping_ratios_are():
    """A frequency-only search leaves the damping ratios free: the report's finding (and
    table) must say how far the set found is from the printed damping ratios, recomputed
    here from the set's own modes against the paper's tables (not the stored numbers), so
    "possible" is not read as "reproduces Table 1 as printed"."""
    from dctvib.parameters import paper_table
    from dctvib.reporting.document import ReportContext
    from dctvib.reporting.sections import table3_search

    sec = table3_search.build(ReportContext("walker2014-table1-fit"))
    reading2 = [f for f in sec.findings if "reading 2" in f.statement]
    assert len(reading2) == 4
    for s in load_stored():
        prob = JointProblem(s["model"], False)
        x = np.array([s["parameters"][n] for n in prob.space.names])
        _, z1 = prob.full.modes(x[None, :-1])
        _, z3 = prob.grounded.modes(x[None])
        e1 = np.max(np.abs(z1[0] - paper_table("table1", s["model"]).damping_ratio[1:])) / 5e-4
        e3 = np.max(np.abs(z3[0] - paper_table("table3", s["model"]).damping_ratio)) / 5e-4
        np.testing.assert_allclose([s["damping_table1_error"], s["damping_table3_error"]],
                                   [e1, e3], rtol=1e-9)
        what = "frequencies only" if s["frequencies_only"] else "frequencies and damping"
        f = next(f for f in reading2 if f.statement.startswith(f"{s['model']} lay-shaft")
                 and what in f.statement)
        if not s["frequencies_only"]:
            assert "left free" not in f.evidence
            continue
        assert "damping ratios not fitted" in f.statement
        if max(e1, e3) > 1.0:
            assert (f"miss Table 1's by up to {e1:.3g} tolerances and Table 3's by up to "
                    f"{e3:.3g}") in f.evidence
            assert "does not reproduce Table 1 as printed" in f.evidence
        else:
            assert "within the printed precision as well" in f.evidence


def test_gear_scan_sentence_follows_the_scan(monkeypatch):
    """The free-vibration gear scan's conclusion is computed, not fixed text: on the
    shipped set no i1 gives Table 3's frequencies; with Table 3 replaced by the grounded
    model's own frequencies at i1 = 1.5 (one scan point), the same finding names that i1."""
    from types import SimpleNamespace

    from dctvib.linear import modal_analysis
    from dctvib.presets import powertrain
    from dctvib.reporting.sections import free_vibration as fv

    f = fv._gear_scan_finding("walker2014-table1-fit")
    assert "With the shipped set no gear ratio in the scan reproduces" in f.evidence
    own = {m: modal_analysis(powertrain(m, "walker2014-table1-fit", vehicle="grounded",
                                        overrides={"i1": np.array([1.5])}).system
                             ).frequency_hz[0] for m in ("single", "dual")}
    monkeypatch.setattr(fv, "paper_table",
                        lambda table, model: SimpleNamespace(frequency_hz=own[model]))
    f = fv._gear_scan_finding("walker2014-table1-fit")
    assert "no gear ratio" not in f.evidence
    assert "reproduced by single: i1 = 1.50, dual: i1 = 1.50" in f.evidence
