"""Calibration of model parameters to target modes, identifiability and parameter ensembles.

The paper publishes Table 1 but not the parameters behind it: :func:`calibrate` fits chosen
parameters to target modes, :func:`identifiability` says which parameter combinations the
targets pin and which they leave free, and :mod:`.ensemble` holds many sets that all
reproduce Table 1, on which the report checks whether each of the paper's findings holds
for all of them (robust) or only for some (parameter-dependent).
"""

from .calibrate import LOSSES, CalibratedSet, CalibrationResult, calibrate, fit_starts
from .identifiability import Identifiability, identifiability, sensitivity_matrix
from .problem import ModalProblem, make_problem
from .space import ParameterSpace, Variable, parse_vary
from .targets import ModeTarget, TargetSet, load_targets, targets_from_dict

__all__ = ["LOSSES", "CalibratedSet", "CalibrationResult", "calibrate", "fit_starts",
           "Identifiability", "identifiability", "sensitivity_matrix", "ModalProblem",
           "make_problem", "ParameterSpace", "Variable", "parse_vary", "ModeTarget",
           "TargetSet", "load_targets", "targets_from_dict"]
