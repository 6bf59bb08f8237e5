"""Whether the harmonic balance applies the mean engine torque (Eq. 15) or Eq. 19 alone.

The paper's simplified model (Eq. 19) drives the grounded model with the oscillating engine
torque only, so every nonlinearity acts about the neutral displacement. For a damper with
stages (a piecewise stiffness, Eq. 20) that is not the physical operating point: the mean
torque T_E0 winds the damper up to the static twist ``T_E0 / k_stage`` of the grounded
model (``K`` is non-singular there, so the static solution exists and is unique for a
monotone spring), and the stage it lands in sets the stiffness the oscillation sees.

``include_mean=None`` (the default of :func:`.periodic.periodic_response` and
:func:`.continuation.continue_speed`) therefore means: include the mean torque when a
coupling law has stages (:class:`~dctvib.model.laws.MultiStageStiffness` with more than one
stiffness, alone or inside a :class:`~dctvib.model.laws.CombinedLaw`), and keep the paper's
Eq. 19 otherwise (linear dampers: the mean changes nothing in the oscillation;
hysteresis-only dampers: the paper's reading about the neutral position).
"""

from __future__ import annotations

import numpy as np

from ...errors import InputError
from ...model.laws import CombinedLaw, MultiStageStiffness

__all__ = ["has_stages", "resolve_include_mean"]


def _law_has_stages(law) -> bool:
    if isinstance(law, MultiStageStiffness):
        return len(set(law.stiffnesses)) > 1
    if isinstance(law, CombinedLaw):
        return any(_law_has_stages(p) for p in law.parts)
    return False


def has_stages(system) -> bool:
    """True if a coupling law of ``system`` (AssembledSystem) is a piecewise stiffness
    with at least two different stage stiffnesses (N m/rad)."""
    laws = getattr(system, "laws", None) or ()
    return any(law is not None and _law_has_stages(law) for law in laws)


def resolve_include_mean(system, include_mean: bool | None) -> bool:
    """``include_mean`` as given, or (None) :func:`has_stages` of ``system``.

    Raises
    ------
    InputError
        If ``include_mean`` is neither None nor a bool.
    """
    if include_mean is None:
        return has_stages(system)
    if not isinstance(include_mean, (bool, np.bool_)):
        raise InputError("must be True, False or None (auto: True for a damper with "
                         "stages)", field="include_mean", value=include_mean)
    return bool(include_mean)
