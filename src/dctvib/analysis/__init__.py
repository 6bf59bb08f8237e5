"""Deprecated: the analyses moved into layers (docs/architecture.md).

``dctvib.analysis`` and its old module paths keep working for one release, each with a
``DeprecationWarning`` naming the new place: ``from dctvib.analysis import modal_analysis``
and ``from dctvib.analysis.steady_state import steady_state`` give the objects of
``dctvib.linear`` and ``dctvib.linear.steady_state`` (the same module objects, not
copies). Written by tools/relayout.py.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import warnings

#: old module -> new module
MOVED = {
    "dctvib.analysis.calibration": "dctvib.calibration",
    "dctvib.analysis.calibration.all_verdicts": "dctvib.findings.all_verdicts",
    "dctvib.analysis.calibration.calibrate": "dctvib.calibration.calibrate",
    "dctvib.analysis.calibration.distributed": "dctvib.calibration.distributed",
    "dctvib.analysis.calibration.ensemble": "dctvib.calibration.ensemble",
    "dctvib.analysis.calibration.ensemble_findings": "dctvib.findings.ensemble_findings",
    "dctvib.analysis.calibration.hysteresis": "dctvib.calibration.hysteresis",
    "dctvib.analysis.calibration.identifiability": "dctvib.calibration.identifiability",
    "dctvib.analysis.calibration.model_forms": "dctvib.calibration.model_forms",
    "dctvib.analysis.calibration.nonlinear_ensemble": "dctvib.findings.nonlinear_ensemble",
    "dctvib.analysis.calibration.paired_problem": "dctvib.calibration.paired_problem",
    "dctvib.analysis.calibration.problem": "dctvib.calibration.problem",
    "dctvib.analysis.calibration.solver": "dctvib.calibration.solver",
    "dctvib.analysis.calibration.space": "dctvib.calibration.space",
    "dctvib.analysis.calibration.table3": "dctvib.calibration.table3",
    "dctvib.analysis.calibration.targets": "dctvib.calibration.targets",
    "dctvib.analysis.calibration.verdict_store": "dctvib.findings.verdict_store",
    "dctvib.analysis.calibration.verdicts": "dctvib.findings.verdicts",
    "dctvib.analysis.campbell": "dctvib.linear.campbell",
    "dctvib.analysis.design_sweep": "dctvib.linear.design_sweep",
    "dctvib.analysis.design_sweep.evaluate": "dctvib.linear.design_sweep.evaluate",
    "dctvib.analysis.design_sweep.result": "dctvib.linear.design_sweep.result",
    "dctvib.analysis.design_sweep.run": "dctvib.linear.design_sweep.run",
    "dctvib.analysis.design_sweep.sampling": "dctvib.linear.design_sweep.sampling",
    "dctvib.analysis.design_sweep.space": "dctvib.linear.design_sweep.space",
    "dctvib.analysis.design_sweep.store": "dctvib.linear.design_sweep.store",
    "dctvib.analysis.dynamic_stiffness": "dctvib.linear.dynamic_stiffness",
    "dctvib.analysis.engagement": "dctvib.timedomain.engagement",
    "dctvib.analysis.engagement.design_map": "dctvib.timedomain.engagement.design_map",
    "dctvib.analysis.engagement.dynamics": "dctvib.timedomain.engagement.dynamics",
    "dctvib.analysis.engagement.exact": "dctvib.timedomain.engagement.exact",
    "dctvib.analysis.engagement.inputs": "dctvib.timedomain.engagement.inputs",
    "dctvib.analysis.engagement.integrate": "dctvib.timedomain.engagement.integrate",
    "dctvib.analysis.engagement.kernel": "dctvib.timedomain.engagement.kernel",
    "dctvib.analysis.engagement.layout": "dctvib.timedomain.engagement.layout",
    "dctvib.analysis.engagement.phases": "dctvib.timedomain.engagement.phases",
    "dctvib.analysis.engagement.propagate": "dctvib.timedomain.engagement.propagate",
    "dctvib.analysis.engagement.result": "dctvib.timedomain.engagement.result",
    "dctvib.analysis.engagement.run": "dctvib.timedomain.engagement.run",
    "dctvib.analysis.engagement.sensitivity": "dctvib.findings.sensitivity",
    "dctvib.analysis.engagement.study": "dctvib.timedomain.engagement.study",
    "dctvib.analysis.engagement.sync_ensemble": "dctvib.findings.sync_ensemble",
    "dctvib.analysis.engagement.target": "dctvib.timedomain.engagement.target",
    "dctvib.analysis.engagement.transitions": "dctvib.timedomain.engagement.transitions",
    "dctvib.analysis.engagement.warmup": "dctvib.timedomain.engagement.warmup",
    "dctvib.analysis.engine_batch": "dctvib.excitation.engine_batch",
    "dctvib.analysis.engine_speeds": "dctvib.excitation.engine_speeds",
    "dctvib.analysis.figure": "dctvib.results.figure",
    "dctvib.analysis.harmonic_balance": "dctvib.nonlinear.harmonic_balance",
    "dctvib.analysis.harmonic_balance.balance": "dctvib.nonlinear.harmonic_balance.balance",
    "dctvib.analysis.harmonic_balance.condensation":
        "dctvib.nonlinear.harmonic_balance.condensation",
    "dctvib.analysis.harmonic_balance.continuation":
        "dctvib.nonlinear.harmonic_balance.continuation",
    "dctvib.analysis.harmonic_balance.fourier": "dctvib.nonlinear.harmonic_balance.fourier",
    "dctvib.analysis.harmonic_balance.mean_torque": "dctvib.nonlinear.harmonic_balance.mean_torque",
    "dctvib.analysis.harmonic_balance.periodic": "dctvib.nonlinear.harmonic_balance.periodic",
    "dctvib.analysis.harmonic_balance.result": "dctvib.nonlinear.harmonic_balance.result",
    "dctvib.analysis.harmonic_balance.solver": "dctvib.nonlinear.harmonic_balance.solver",
    "dctvib.analysis.harmonic_balance.speed_forcing":
        "dctvib.nonlinear.harmonic_balance.speed_forcing",
    "dctvib.analysis.harmonic_balance.stability": "dctvib.nonlinear.harmonic_balance.stability",
    "dctvib.analysis.harmonic_balance.threads": "dctvib.nonlinear.harmonic_balance.threads",
    "dctvib.analysis.harmonic_balance.time_reference":
        "dctvib.nonlinear.harmonic_balance.time_reference",
    "dctvib.analysis.hubs": "dctvib.linear.hubs",
    "dctvib.analysis.intervals": "dctvib.results.intervals",
    "dctvib.analysis.law_kernel": "dctvib.timedomain.law_kernel",
    "dctvib.analysis.linsolve": "dctvib.linear.linsolve",
    "dctvib.analysis.modal": "dctvib.linear.modal",
    "dctvib.analysis.modal_result": "dctvib.linear.modal_result",
    "dctvib.analysis.periodic": "dctvib.linear.periodic",
    "dctvib.analysis.ranks": "dctvib.results.ranks",
    "dctvib.analysis.rattle": "dctvib.timedomain.rattle",
    "dctvib.analysis.rattle.kernel": "dctvib.timedomain.rattle.kernel",
    "dctvib.analysis.rattle.linear_check": "dctvib.timedomain.rattle.linear_check",
    "dctvib.analysis.rattle.result": "dctvib.timedomain.rattle.result",
    "dctvib.analysis.rattle.run": "dctvib.timedomain.rattle.run",
    "dctvib.analysis.rattle.study": "dctvib.timedomain.rattle.study",
    "dctvib.analysis.result_repr": "dctvib.results.result_repr",
    "dctvib.analysis.static_torque": "dctvib.linear.static_torque",
    "dctvib.analysis.steady_history": "dctvib.linear.steady_history",
    "dctvib.analysis.steady_result": "dctvib.linear.steady_result",
    "dctvib.analysis.steady_state": "dctvib.linear.steady_state",
    "dctvib.analysis.stepper": "dctvib.timedomain.stepper",
    "dctvib.analysis.stepper.dop853": "dctvib.timedomain.stepper.dop853",
    "dctvib.analysis.stepper.events": "dctvib.timedomain.stepper.events",
    "dctvib.analysis.stepper.tableau": "dctvib.timedomain.stepper.tableau",
    "dctvib.analysis.torque_reversal": "dctvib.linear.torque_reversal",
    "dctvib.analysis.torque_reversal_result": "dctvib.linear.torque_reversal_result",
    "dctvib.analysis.transient": "dctvib.timedomain.transient",
    "dctvib.analysis.transient.dynamics": "dctvib.timedomain.transient.dynamics",
    "dctvib.analysis.transient.initial": "dctvib.timedomain.transient.initial",
    "dctvib.analysis.transient.inputs": "dctvib.timedomain.transient.inputs",
    "dctvib.analysis.transient.integrate": "dctvib.timedomain.transient.integrate",
    "dctvib.analysis.transient.kernel": "dctvib.timedomain.transient.kernel",
    "dctvib.analysis.transient.result": "dctvib.timedomain.transient.result",
    "dctvib.analysis.transient.scenario": "dctvib.timedomain.transient.scenario",
    "dctvib.analysis.transient.simplification": "dctvib.timedomain.transient.simplification",
    "dctvib.analysis.transmitted_torque": "dctvib.linear.transmitted_torque",
    "dctvib.analysis.waveform": "dctvib.linear.waveform",
}
#: names ``dctvib.analysis`` exported -> the module that holds them now
_NAMES = {
    "ModalResult": "dctvib.linear",
    "UndampedModalResult": "dctvib.linear",
    "modal_analysis": "dctvib.linear",
    "undamped_modes": "dctvib.linear",
}


def _warn(old: str, new: str) -> None:
    warnings.warn(f"{old} moved to {new}; the old name goes in the next release",
                  DeprecationWarning, stacklevel=3)


class _Alias(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Imports an old module path as the module at its new place."""

    def find_spec(self, fullname, path=None, target=None):
        if fullname in MOVED:
            return importlib.util.spec_from_loader(fullname, self)
        return None

    def create_module(self, spec):
        _warn(spec.name, MOVED[spec.name])
        module = importlib.import_module(MOVED[spec.name])
        spec.loader_state = module.__spec__  # the import machinery overwrites __spec__
        return module

    def exec_module(self, module):
        # the module keeps its own spec (its new name): importlib.reload of it then
        # reloads the new module, not the alias
        module.__spec__ = module.__spec__.loader_state


if not any(isinstance(f, _Alias) for f in sys.meta_path):
    sys.meta_path.insert(0, _Alias())


def __getattr__(name: str):
    if name in _NAMES:
        _warn(f"dctvib.analysis.{name}", f"{_NAMES[name]}.{name}")
        value = globals()[name] = getattr(importlib.import_module(_NAMES[name]), name)
        return value
    if f"{__name__}.{name}" in MOVED:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
