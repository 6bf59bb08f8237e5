"""Torque reversal: does a coupling or gear mesh of a linear steady state ever carry a
negative torque over the engine cycle?

The torque a coupling delivers to its downstream node (its ``b`` side) is
``T(t) = -(k tw + c tw')`` with the twist ``tw = D q``. A gear mesh passes torque from
its first-named gear ``n`` to the other, referred to ``n``: a flexible mesh
``k delta + c delta'`` (``delta = theta_n - ratio theta_ref``), a rigid one what the
couplings deliver to ``n`` and its inertia does not keep,

    T_mesh = sum_{c into n} T_c - sum_{c out of n} T_c - J_n theta_n'',

positive in drive. Each is its mean (the static torque distribution of the free
powertrain under the mean engine torque at the balancing incline, Eqs. 13-15) plus the
steady oscillation at the engine orders (Eq. 19). Where the torque changes sign over the
cycle the mesh would separate: a linear result is then outside its validity
(backlash, rattle).
"""

from __future__ import annotations

import numpy as np

from ..deprecation import renamed
from .torque_reversal_result import TorqueReversal

__all__ = ["TorqueReversal", "torque_reversal", "signal_extremes"]

_TWO_PI = 2.0 * np.pi


def signal_extremes(Y: np.ndarray, harmonics: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Minimum and maximum of ``y(theta) = Im(sum_k Y_k exp(i m_k theta))`` over a period.

    Exact to round-off (:func:`dctvib.linear.periodic.trig_extremes`: a grid sized by the
    highest harmonic, then safeguarded Newton steps from every grid extreme the grid's
    error bound cannot rule out).

    Parameters
    ----------
    Y : ndarray, shape (S, K)
        Complex amplitudes of S signals.
    harmonics : ndarray, shape (K,)
        Whole harmonic numbers ``m_k`` of the fundamental.

    Returns
    -------
    (ndarray, ndarray), each of shape (S,)
    """
    from .periodic import extremes

    Y = np.atleast_2d(np.asarray(Y, complex))
    m = np.asarray(harmonics, float)
    lo, hi = extremes(Y[..., None], m, _TWO_PI)
    return lo[..., 0], hi[..., 0]


@renamed(mean_torque="torque")
def torque_reversal(pt, engine="inline4", speed=100.0, torque: float = 100.0,
                    *, system=None) -> TorqueReversal:
    """Torque reversal of every coupling and gear mesh of preset ``pt``.

    The mean is the statics of the powertrain under the mean engine torque (the road
    load balancing it at the operating point), the oscillation the linear steady state
    (Eq. 19) of ``system``; see :meth:`.SteadyStateResult.transmitted_torque`.

    Parameters
    ----------
    pt : Powertrain
        Free or grounded preset; its meshes may be flexible, its parameters a batch.
    engine : str or EngineModel
        A slider-crank engine has its spectrum taken at each speed.
    speed : float, str or array_like
        Engine speed Omega, rad/s (> 0); an array adds batch axes (batched, one call);
        strings carry their unit (``"3000rpm"``).
    torque : float
        T_E0, N m.
    system : AssembledSystem, optional
        The system whose oscillation is used (default ``pt.system``).
    """
    from .. import validate as va
    from ..errors import InputError
    from ..excitation import check_torque
    from ..excitation.engine_speeds import engine_for_speeds
    from ..model import AssembledSystem
    from .steady_state import steady_state

    if not isinstance(getattr(pt, "system", None), AssembledSystem):
        raise InputError("must be a Powertrain (dctvib.presets.powertrain(...))", field="pt",
                         value=type(pt).__name__)
    system = None if system is None else va.system_of(system, "system")
    torque = check_torque(torque, "torque")
    from ..units import speeds_rad_s

    speed = speeds_rad_s(speed, "speed")  # "3000rpm" -> rad/s
    try:
        if np.asarray(speed).dtype.kind not in "iuf":
            raise TypeError  # a boolean or a text is not a speed
        spd = np.asarray(speed, dtype=float)
    except (TypeError, ValueError):
        raise InputError("must be a number or an array of numbers (rad/s)", field="speed",
                         value=speed) from None
    if not np.all(spd > 0):
        raise InputError("must be > 0 rad/s", field="speed",
                         value=float(np.min(spd)) if spd.size else speed)
    sys_osc = system if system is not None else pt.system
    se = engine_for_speeds(engine, spd, torque)  # slider-crank: a spectrum per speed
    # the driveline's engine input (its roles), "engine" on the paper's models
    inp = getattr(getattr(pt, "roles", None), "engine_input", None) or "engine"
    if se.speed_dependent:
        ss = steady_state(sys_osc, list(se.engine), spd, torque,
                          engine_index=se.engine_index, input=inp)
    else:
        ss = steady_state(sys_osc, se.engine, spd, torque, input=inp)
    res = ss.transmitted_torque()
    return TorqueReversal(res.names, res.kinds, res.mean_torque_nm, res.min_torque_nm,
                          res.max_torque_nm, res.torque_reversal,
                          {"engine": se.name, "speed_rad_s": spd if spd.ndim else float(spd),
                           "mean_torque_nm": float(torque)})
