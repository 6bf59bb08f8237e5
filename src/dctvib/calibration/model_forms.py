"""Model-form alternatives: the phases of the engine orders.

The paper's Eq. 15 and Table 2 give each engine order an amplitude but no phase; dctvib,
like the paper, uses zero phases. In the linear steady state each order's response is
exact and independent, so the peak-to-peak of element 4 depends only on the relative
phases. A common time shift ``t -> t + tau`` adds ``n_k * Omega * tau`` to the phase of
order ``n_k``, so the phase of the first order is fixed at 0 without loss of generality and
the others are swept over a full grid, all variants in one batched steady-state call per
model (grounded model, Eqs. 16-19, the paper's operating point).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ..excitation import ENGINES
from ..excitation.engine import EngineModel, Harmonic
from ..linear.steady_state import steady_state
from ..parameters import operating_point

__all__ = ["PhaseRange", "phase_ranges"]


@dataclass(frozen=True)
class PhaseRange:
    """Peak-to-peak angle of element 4 over the engine-order phases, one engine and model.

    Attributes
    ----------
    engine, model : str
    zero_phase_rad : float
        With all phases zero (the paper's reading), rad.
    min_rad, max_rad : float
        Over the phase grid, rad.
    argmin_phases_rad, argmax_phases_rad : tuple of float
        Phases of the orders at the minimum / maximum, rad.
    n_variants : int
        Grid size.
    acceleration_zero_phase_rad_s2, acceleration_min_rad_s2, acceleration_max_rad_s2 : float
        The same for the peak-to-peak angular acceleration, rad/s^2.
    """

    engine: str
    model: str
    zero_phase_rad: float
    min_rad: float
    max_rad: float
    argmin_phases_rad: tuple
    argmax_phases_rad: tuple
    n_variants: int
    acceleration_zero_phase_rad_s2: float = 0.0
    acceleration_min_rad_s2: float = 0.0
    acceleration_max_rad_s2: float = 0.0

    @property
    def relative_spread(self) -> float:
        """(max - min) / zero-phase value of the angle peak-to-peak."""
        return (self.max_rad - self.min_rad) / self.zero_phase_rad


def _phase_grid(k: int, steps: int) -> np.ndarray:
    axis = np.linspace(0.0, 2 * np.pi, steps, endpoint=False)
    rest = np.array(list(itertools.product(axis, repeat=k - 1))) if k > 1 else np.zeros((1, 0))
    return np.concatenate([np.zeros((len(rest), 1)), rest], axis=1)


def phase_ranges(params="walker2014-table1-fit", steps: int = 36,
                 models=("single", "dual")) -> list[PhaseRange]:
    """Range of element 4's peak-to-peak angle over the order phases for the three engines.

    Parameters
    ----------
    params : str
        Parameter set.
    steps : int
        Grid points per free phase (the first order's phase is 0).
    """
    from ..presets import powertrain

    op = operating_point()
    out = []
    for model in models:
        pt = powertrain(model, params, op["gear"], vehicle="grounded")
        j = pt.system.dof_index("synchronizer")
        for name, eng in ENGINES.items():
            grid = _phase_grid(len(eng.harmonics), steps)
            variants = [EngineModel(f"{name}-{i}", tuple(
                Harmonic(h.order, h.amplitude, float(p)) for h, p in zip(eng.harmonics, row,
                                                                         strict=True)))
                for i, row in enumerate(grid)]
            res = steady_state(pt.system, variants, op["engine_speed_rad_s"],
                               op["mean_torque_nm"])
            p2p = res.angle_p2p_rad[..., j].reshape(-1)
            acc = res.acceleration_p2p_rad_s2[..., j].reshape(-1)
            ref = steady_state(pt.system, eng, op["engine_speed_rad_s"], op["mean_torque_nm"])
            zero = ref.angle_p2p_rad[..., j]
            out.append(PhaseRange(name, model, float(zero), float(p2p.min()), float(p2p.max()),
                                  tuple(grid[int(np.argmin(p2p))]),
                                  tuple(grid[int(np.argmax(p2p))]), len(grid),
                                  float(ref.acceleration_p2p_rad_s2[..., j]),
                                  float(acc.min()), float(acc.max())))
    return out


#: Damper alternatives run under each hysteresis reading (those without hysteresis, linear
#: and alt1, do not depend on the reading and are run once).
NONLINEAR_KINDS = ("linear", "alt1", "alt2", "alt3", "alt4")


def _with_reading(d, reading: str):
    from dataclasses import replace

    from ..model.laws import CombinedLaw, Hysteresis
    from .hysteresis import hysteresis_reading

    def swap(law):
        if isinstance(law, Hysteresis):
            return hysteresis_reading(reading, law.H1, law.H2)
        return law

    if d.law is None:
        return d
    law = (CombinedLaw(tuple(swap(p) for p in d.law.parts)) if isinstance(d.law, CombinedLaw)
           else swap(d.law))
    return replace(d, law=law, description=d.description + f" [{reading} reading]")


def hysteresis_readings(params="walker2014-table1-fit", readings=None, kinds=NONLINEAR_KINDS):
    """Element 4's periodic steady state (harmonic balance) for the damper alternatives
    under each reading of Eq. 21, at the paper's operating point (Figs. 12-13).

    Returns a DataFrame: reading, model, damper, angle/velocity/acceleration peak-to-peak
    of element 4, residual, stable. ``linear``, ``alt1`` (no hysteresis) and ``alt2``
    (H1 = H2, where all readings coincide: ``T_H = H/2 tanh(v / v_e)``) do not depend on
    the reading.
    """
    import pandas as pd

    from ..excitation import engine
    from ..nonlinear.harmonic_balance import periodic_response
    from ..presets import powertrain
    from ..presets.dampers import damper, damper_system
    from .hysteresis import READINGS

    op = operating_point()
    eng = engine(op["engine"])
    rows = []
    for model in ("single", "dual"):
        pt = powertrain(model, params, gear=int(op["gear"]), vehicle="grounded")
        K1 = float(pt.parameters.values["K1"])
        for reading in readings or READINGS:
            for kind in kinds:
                d = _with_reading(damper(kind, K1), reading)
                r = periodic_response(damper_system(pt, d), eng, speed=op["engine_speed_rad_s"],
                                      torque=op["mean_torque_nm"])
                k = r.dof("synchronizer")
                rows.append({"reading": reading, "model": model, "damper": kind,
                             "angle_p2p_rad": float(r.angle_p2p_rad[k]),
                             "velocity_p2p_rad_s": float(r.velocity_p2p_rad_s[k]),
                             "acceleration_p2p_rad_s2": float(r.acceleration_p2p_rad_s2[k]),
                             "residual": float(r.residual), "stable": bool(r.stable)})
    return pd.DataFrame(rows)


def nonlinear_findings_by_reading(table, strong_ratio: float = 1.2) -> dict:
    """The nonlinear section's two findings under each reading: ``{reading: {"strong":
    bool, "dual_below": bool, "ratio_single": float, "ratio_dual": float}}``."""
    out = {}
    for reading, t in table.groupby("reading", sort=False):
        ratios = {m: float(g.angle_p2p_rad.max() / g.angle_p2p_rad.min())
                  for m, g in t.groupby("model")}
        s = t[t.model == "single"].set_index("damper").angle_p2p_rad
        d = t[t.model == "dual"].set_index("damper").angle_p2p_rad
        out[reading] = {"strong": all(r >= strong_ratio for r in ratios.values()),
                        "dual_below": bool(np.all(d.loc[s.index] < s)),
                        "ratio_single": ratios["single"], "ratio_dual": ratios["dual"]}
    return out
