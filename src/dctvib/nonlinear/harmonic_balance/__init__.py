"""Periodic steady state of powertrains with nonlinear couplings (paper Eqs. 20-21).

Harmonic balance with AFT evaluation and exact Jacobian (:mod:`.solver`), its reference
by time integration (:mod:`.time_reference`), Floquet stability (:mod:`.stability`)
and pseudo-arc-length continuation over engine speed (:mod:`.continuation`).
"""

from .continuation import SpeedSweepResult, continue_speed
from .periodic import Method, periodic_response
from .result import PeriodicResponse
from .stability import floquet_multipliers, is_stable

__all__ = ["Method", "PeriodicResponse", "SpeedSweepResult", "continue_speed",
           "floquet_multipliers", "is_stable", "periodic_response"]
