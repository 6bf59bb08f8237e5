"""A compiled form of the paper's damper laws (Eqs. 20-21) for the numba kernels: a
multi-stage spring (:class:`dctvib.model.laws.MultiStageStiffness`) plus the hysteresis
reading of Eq. 21 (:class:`dctvib.model.laws.Hysteresis`), packed into a float array."""

from __future__ import annotations

import math

import numpy as np

from ..compiled import njit
from ..errors import InputError

__all__ = ["LAW_SIZE", "law_torque", "pack_law"]

#: Length of a packed law: [active, m, e, H1, H2, phi1, phi2, v_e, x_e, spring?,
#: k_0..k_7, b_1..b_7].
LAW_SIZE = 25


@njit(cache=True)
def law_torque(s, v, lw):
    """Torque (N m) of a damper law at twist ``s`` (rad) and twist rate ``v`` (rad/s):
    a multi-stage spring (:class:`dctvib.model.laws.MultiStageStiffness`) plus the
    hysteresis reading of Eq. 21 (:class:`dctvib.model.laws.Hysteresis`).

    ``lw = [active, m, e, H1, H2, phi1, phi2, v_e, x_e, spring?, k_0..k_7, b_1..b_7]``.
    """
    T = 0.0
    if lw[9] != 0.0:
        m = int(lw[1])
        e = lw[2]
        T = lw[10] * s
        for j in range(1, m + 1):
            b = lw[17 + j]
            dk = lw[10 + j] - lw[9 + j]
            T += dk * (_ramp(s - b, e) - _ramp(-b, e))
    if lw[3] != 0.0 or lw[4] != 0.0:
        x = -s
        xe = lw[8]
        level = 0.25 * lw[3] * (1.0 + math.tanh((x - lw[5]) / xe)) + \
            0.25 * lw[4] * (1.0 - math.tanh((x + lw[6]) / xe))
        T += math.tanh(v / lw[7]) * level
    return T


@njit(cache=True)
def _ramp(u, e):
    if e == 0.0:
        return u if u > 0.0 else 0.0
    z = u / e
    return e * (math.log1p(math.exp(-abs(z))) + (z if z > 0.0 else 0.0))



def pack_law(law) -> np.ndarray:
    """The kernels' numeric form of a damper law (multi-stage spring + hysteresis).

    Raises
    ------
    InputError
        For a law the kernel does not know (e.g. a cubic spring).
    """
    from ..model.laws import CombinedLaw, Hysteresis, LinearStiffness, MultiStageStiffness

    lw = np.zeros(LAW_SIZE)
    lw[0] = 1.0
    lw[7], lw[8] = 1.0, 1.0
    parts = law.parts if isinstance(law, CombinedLaw) else (law,)
    for p in parts:
        if isinstance(p, LinearStiffness):
            p = MultiStageStiffness((p.k,))
        if isinstance(p, MultiStageStiffness):
            if lw[9] or len(p.breakpoints) > 7:
                raise InputError("one multi-stage spring of up to 8 stages", field="damper",
                                 value=p)
            lw[9] = 1.0
            lw[1] = len(p.breakpoints)
            lw[2] = p.smoothing
            lw[10:10 + len(p.stiffnesses)] = p.stiffnesses
            lw[18:18 + len(p.breakpoints)] = p.breakpoints
        elif isinstance(p, Hysteresis):
            if lw[3] or lw[4]:
                raise InputError("one hysteresis per damper", field="damper", value=p)
            lw[3:9] = (p.H1, p.H2, p.phi1, p.phi2, p.velocity_smoothing,
                       p.displacement_smoothing)
        else:
            raise InputError("the engagement supports multi-stage springs and hysteresis "
                             "only", field="damper", value=type(p).__name__)
    return lw


