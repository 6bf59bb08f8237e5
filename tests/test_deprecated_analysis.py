"""``dctvib.analysis``, the old home of the analyses, for one release: every old module
path and name still imports, gives the object at its new place and warns naming it; the
new places import without a warning (run in a fresh interpreter: imports are global)."""

from __future__ import annotations

import subprocess
import sys
import textwrap

CODE = textwrap.dedent("""
    import importlib, warnings
    warnings.simplefilter("error")
    import dctvib
    import dctvib.linear.steady_state as new
    from dctvib import modal_analysis, powertrain  # no warning from the new places
    import dctvib.cli.main
    warnings.simplefilter("always")
    with warnings.catch_warnings(record=True) as seen:
        from dctvib.analysis import modal_analysis as old_modal
        from dctvib.analysis.steady_state import steady_state
        from dctvib.analysis.engagement import engagement
        from dctvib.analysis.engagement.run import monte_carlo
        import dctvib.analysis.calibration.verdicts as old_verdicts
        import dctvib.analysis.stepper.dop853 as old_stepper
    import dctvib.findings.verdicts, dctvib.timedomain.engagement as eng
    import dctvib.timedomain.stepper.dop853 as stepper
    assert old_modal is modal_analysis and steady_state is new.steady_state
    assert engagement is eng.engagement and monte_carlo is eng.monte_carlo
    assert old_verdicts is dctvib.findings.verdicts and old_stepper is stepper
    msgs = [str(w.message) for w in seen if w.category is DeprecationWarning]
    for old, moved in [("dctvib.analysis.steady_state", "dctvib.linear.steady_state"),
                       ("dctvib.analysis.modal_analysis", "dctvib.linear.modal_analysis"),
                       ("dctvib.analysis.engagement", "dctvib.timedomain.engagement"),
                       ("dctvib.analysis.calibration.verdicts", "dctvib.findings.verdicts")]:
        assert any(f"{old} moved to {moved}" in m for m in msgs), (old, msgs)
    # the moved module keeps its own name and spec: reload() reloads it, not the alias
    assert eng.__spec__.name == "dctvib.timedomain.engagement", eng.__spec__.name
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        importlib.reload(eng)
    print("ok")
""")


def test_old_module_paths_work_with_a_warning_and_return_the_moved_objects():
    run = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True,
                         timeout=300, check=False)
    assert run.returncode == 0 and run.stdout.strip() == "ok", run.stderr[-3000:]
