"""Synchronizer engagement under engine harmonics (Walker & Zhang 2014, steps 1-6).

The synchronizer of a preset powertrain (element 4) engages the next gear while the
engine drives: the hub rides on element 4, the target side (gear, open input shaft,
clutch disc) is one inertia reflected to the synchronizer with an oil drag torque, and
the cone, blocker ring, sleeve, detent and dog teeth follow an event-driven state
machine (:mod:`.kernel`). ``engagement`` runs one, ``monte_carlo`` many over random
start crank angles and dog-tooth offsets, ``engagement_map`` the statistics over a grid
of designs.
"""

from .design_map import engagement_map
from .inputs import DragReference, EngagementSetup, Hub, Vehicle, prepare
from .phases import STEP_NAMES, Phase
from .result import EngagementMap, EngagementResult, MonteCarloResult
from .run import engagement, monte_carlo, summarize
from .target import OpenShaft

__all__ = ["DragReference", "EngagementSetup", "Hub", "OpenShaft", "Vehicle", "prepare",
           "STEP_NAMES", "Phase", "EngagementMap", "EngagementResult", "MonteCarloResult",
           "engagement", "engagement_map", "monte_carlo", "summarize"]
