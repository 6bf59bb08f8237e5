"""``engine(name_or_path)``: an engine torque model (Eqs. 15, 19) by name, file or object.

A Table 2 engine (:data:`dctvib.excitation.engine.ENGINES`), a slider-crank preset or file
(:mod:`dctvib.excitation.slider_crank`, resolved at an operating point), or an order-list
TOML file. It sits above both: the slider-crank engines build on
:class:`~dctvib.excitation.engine.EngineModel`.
"""

from __future__ import annotations

from ..deprecation import renamed
from .engine import ENGINES, REFERENCE_SPEED_RAD_S, REFERENCE_TORQUE_NM, EngineModel
from .slider_crank import PhysicalEngine
from .slider_crank.presets import is_physical, physical_engine

__all__ = ["engine"]


@renamed(mean_torque="torque")
def engine(name_or_path, speed: float | None = None,
           torque: float | None = None) -> EngineModel:
    """An engine as an :class:`EngineModel`.

    Parameters
    ----------
    name_or_path : str, Path, EngineModel or PhysicalEngine
        A Table 2 preset (``inline4``, ``inline6``, ``v8``), a slider-crank preset
        (``si-inline4``, ``si-inline6``, ``si-v8``, ``diesel-inline6``), a TOML file
        (orders and amplitudes, or a slider-crank engine with a ``[geometry]`` table),
        an :class:`EngineModel` (returned as is) or a
        :class:`~dctvib.excitation.slider_crank.PhysicalEngine`.
    speed : float, optional
        Crank speed Omega, rad/s, at which a slider-crank engine's spectrum is taken
        (its inertia orders grow as Omega^2); default :data:`REFERENCE_SPEED_RAD_S`.
        Ignored for Table 2 and order-list engines.
    torque : float, optional
        Mean torque T_E0, N m (> 0), that sets a slider-crank engine's load (its order
        ratios A_k = a_k / T_E0 depend on it); default :data:`REFERENCE_TORQUE_NM`.
        Ignored for Table 2 and order-list engines.

    Returns
    -------
    EngineModel
        For a slider-crank engine: orders 0.5 .. 16 in half-order steps (those not
        cancelled), amplitudes as fractions of ``torque``, phases referred to
        cylinder 1's firing TDC.
    """
    if isinstance(name_or_path, EngineModel):
        return name_or_path
    if isinstance(name_or_path, PhysicalEngine) or is_physical(name_or_path):
        phys = (name_or_path if isinstance(name_or_path, PhysicalEngine)
                else physical_engine(name_or_path))
        return phys.engine_model(REFERENCE_SPEED_RAD_S if speed is None else speed,
                                 REFERENCE_TORQUE_NM if torque is None else torque)
    key = str(name_or_path)
    if key in ENGINES:
        return ENGINES[key]
    return EngineModel.from_toml(key)
