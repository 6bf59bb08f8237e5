"""Engines whose order spectrum depends on the operating point, over a batch of speeds.

A Table 2 engine has fixed order ratios ``A_k``; a slider-crank engine
(:mod:`dctvib.excitation.slider_crank`) has gas orders set by the load and inertia
orders growing as ``Omega^2``, so its ratios and phases change with speed and torque.
:func:`engine_for_speeds` turns either into the ``engine`` / ``engine_index`` arguments
of :func:`dctvib.linear.steady_state.steady_state` for a whole speed array: for a
slider-crank engine one spectrum per speed (computed in one batched call,
``C(Omega) = G0 + u(T_E0) G1 + Omega^2 H``), on the orders that any speed of the batch
excites.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..deprecation import renamed
from ..errors import ExcitationError
from . import EngineModel, Harmonic, check_torque
from . import engine as get_engine

__all__ = ["SpeedEngines", "engine_for_speeds", "is_speed_dependent"]

#: Orders below this fraction of the largest amplitude over the speeds are dropped
#: (round-off of orders an even firing cancels).
CANCELLED = 1e-9


@dataclass(frozen=True)
class SpeedEngines:
    """The ``engine`` and ``engine_index`` arguments of ``steady_state`` for speeds.

    Attributes
    ----------
    engine : EngineModel or tuple of EngineModel
        One engine (order ratios independent of speed), or one per speed.
    engine_index : ndarray of int or None
        Engine of each speed (shape of the speeds), or None for one engine.
    name : str
        The engine's name.
    speed_dependent : bool
        True for a slider-crank engine.
    """

    engine: object
    engine_index: np.ndarray | None
    name: str
    speed_dependent: bool

    def at(self, k: int) -> EngineModel:
        """The engine model of flat speed index ``k``."""
        if self.engine_index is None:
            return self.engine
        return self.engine[int(np.reshape(self.engine_index, -1)[k])]


def _physical(spec):
    from .slider_crank import PhysicalEngine
    from .slider_crank.presets import is_physical, physical_engine

    if isinstance(spec, PhysicalEngine):
        return spec
    if isinstance(spec, str) or hasattr(spec, "__fspath__"):
        if is_physical(spec):
            return physical_engine(spec)
    return None


def is_speed_dependent(spec) -> bool:
    """True if ``spec`` names a slider-crank engine (orders depend on speed and load)."""
    return _physical(spec) is not None


@renamed(mean_torque="torque")
def engine_for_speeds(spec, speeds, torque: float,
                      max_order: float = 16.0) -> SpeedEngines:
    """Engine arguments for a steady state over ``speeds`` (rad/s, > 0) at ``torque``
    (N m): one engine for a Table 2 / order-list engine, one per speed for a
    slider-crank engine (module docstring).

    Raises
    ------
    ExcitationError
        For an unknown engine or bad speeds / torque.
    """
    phys = _physical(spec)
    if phys is None:
        eng = get_engine(spec)
        return SpeedEngines(eng, None, eng.name, False)
    spd = np.asarray(speeds, dtype=float)
    flat = spd.reshape(-1)
    T0 = check_torque(torque, "torque")
    if flat.size == 0 or not np.all(np.isfinite(flat)) or np.any(flat <= 0):
        raise ExcitationError("speeds must be finite and > 0 rad/s", field="speed",
                              value=flat[:4].tolist())
    batch = phys.spectra(flat, [T0], max_order)
    amp, ph = batch.amplitude_nm[:, 0, :], batch.phase_rad[:, 0, :]   # a_q (N m), p_q (rad)
    keep = amp.max(axis=0) > CANCELLED * amp.max()
    orders = np.asarray(batch.orders)[keep]
    desc = f"{phys.name}: slider-crank model at {T0:g} N m"
    engines = tuple(
        EngineModel(phys.name,
                    tuple(Harmonic(float(q), float(a / T0), float(p))
                          for q, a, p in zip(orders, amp[s, keep], ph[s, keep], strict=True)),
                    f"{desc}, {flat[s]:g} rad/s")
        for s in range(flat.size))
    return SpeedEngines(engines, np.arange(flat.size).reshape(spd.shape), phys.name, True)
