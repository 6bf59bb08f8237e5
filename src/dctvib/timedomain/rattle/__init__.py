"""Gear rattle: event-located time integration of powertrains with backlash contacts
(:mod:`.kernel`), impacts and rattle metrics (:class:`.result.RattleResult`)."""

from .result import RattleResult
from .run import backlash_couplings, rattle

__all__ = ["RattleResult", "backlash_couplings", "rattle"]
