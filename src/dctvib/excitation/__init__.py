"""Layer 3: excitation: vehicle road load (Eq. 13) and engine torque (Eqs. 15, 19)."""

from .engine import (
    ENGINES,
    EngineKind,
    EngineModel,
    Harmonic,
    check_speed,
    check_torque,
)
from .engine_lookup import engine
from .road_load import RoadLoad, check_incline

__all__ = ["ENGINES", "EngineKind", "EngineModel", "Harmonic", "check_speed", "check_torque",
           "engine", "RoadLoad", "check_incline"]
