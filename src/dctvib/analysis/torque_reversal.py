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

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..deprecation import renamed
from .figure import returns_figure

__all__ = ["TorqueReversal", "torque_reversal", "signal_extremes"]

_TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class TorqueReversal:
    """Transmitted torque of every coupling and gear mesh over one engine cycle.

    Attributes
    ----------
    names : tuple of str
        Couplings (flexible meshes among them), then the rigid meshes.
    kinds : tuple of str
        ``coupling``, ``flexible mesh`` or ``rigid mesh``.
    mean_torque_nm, min_torque_nm, max_torque_nm : ndarray, shape (..., E)
        Mean, minimum and maximum over the cycle, N m (positive in drive); the leading
        axes are the result's batch (speeds, parameter variants, ...).
    torque_reversal : ndarray of bool, shape (..., E)
        ``min_torque_nm < 0 < max_torque_nm``: the torque changes sign over the cycle
        (a mesh would separate).
    info : dict
    """

    names: tuple[str, ...]
    kinds: tuple[str, ...]
    mean_torque_nm: np.ndarray
    min_torque_nm: np.ndarray
    max_torque_nm: np.ndarray
    torque_reversal: np.ndarray
    info: dict = field(default_factory=dict)

    def __repr__(self) -> str:
        batch = self.batch_shape
        where = f" over a batch {batch}" if batch else ""
        rev = ", ".join(self.reversing) or "none"
        return (f"TorqueReversal({len(self.names)} couplings and meshes{where}; "
                f"reversing: {rev})")

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Shape of the batch (``()`` for one operating point)."""
        return tuple(np.shape(self.min_torque_nm)[:-1])

    def as_dict(self) -> dict[str, dict]:
        """``name -> {kind, mean_torque_nm, min_torque_nm, max_torque_nm,
        torque_reversal}`` (one operating point; for a batch the mean, minimum and
        maximum over the whole batch, and whether the torque reverses anywhere in it)."""
        axes = tuple(range(len(self.batch_shape)))
        mean = np.mean(self.mean_torque_nm, axis=axes) if axes else self.mean_torque_nm
        lo = np.min(self.min_torque_nm, axis=axes) if axes else self.min_torque_nm
        hi = np.max(self.max_torque_nm, axis=axes) if axes else self.max_torque_nm
        rev = np.any(self.torque_reversal, axis=axes) if axes else self.torque_reversal
        return {n: {"kind": k, "mean_torque_nm": float(a), "min_torque_nm": float(x),
                    "max_torque_nm": float(y), "torque_reversal": bool(r)}
                for n, k, a, x, y, r in zip(self.names, self.kinds, mean, lo, hi, rev,
                                            strict=True)}

    @property
    def reversing(self) -> list[str]:
        """Names of the elements whose torque reverses (anywhere in the batch)."""
        flags = np.asarray(self.torque_reversal).reshape(-1, len(self.names)).any(axis=0)
        return [n for n, r in zip(self.names, flags, strict=True) if r]

    def warning(self) -> str | None:
        """The user-facing warning, or None."""
        if not self.reversing:
            return None
        return ("torque reverses in " + ", ".join(self.reversing) + ": the mesh would "
                "separate (a gear mesh or spline there); the linear result is outside its "
                "validity")

    def to_dataframe(self) -> pd.DataFrame:
        """One row per (batch position, coupling or mesh): ``variant``, ``name``,
        ``kind``, ``mean_torque_nm``, ``min_torque_nm``, ``max_torque_nm``,
        ``torque_reversal`` (and ``speed_rad_s`` when known)."""
        E = len(self.names)
        nb = int(np.prod(self.batch_shape)) if self.batch_shape else 1
        data = {"variant": np.repeat(np.arange(nb), E)}
        spd = self.info.get("speed_rad_s")
        if spd is not None and np.size(spd) in (1, nb):
            data["speed_rad_s"] = np.repeat(np.broadcast_to(spd, self.batch_shape)
                                            .reshape(-1), E)
        data.update({
            "name": np.tile(np.array(self.names, dtype=object), nb),
            "kind": np.tile(np.array(self.kinds, dtype=object), nb),
            "mean_torque_nm": np.reshape(self.mean_torque_nm, -1),
            "min_torque_nm": np.reshape(self.min_torque_nm, -1),
            "max_torque_nm": np.reshape(self.max_torque_nm, -1),
            "torque_reversal": np.reshape(self.torque_reversal, -1)})
        df = pd.DataFrame(data)
        return df if self.batch_shape else df.drop(columns="variant")

    @returns_figure
    def plot(self, ax=None):
        """Range of each element's torque over the cycle, reversals marked."""
        from ..plotting.torque_reversal import plot_torque_reversal

        return plot_torque_reversal(self, ax)


def signal_extremes(Y: np.ndarray, harmonics: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Minimum and maximum of ``y(theta) = Im(sum_k Y_k exp(i m_k theta))`` over a period.

    Exact to round-off (:func:`dctvib.analysis.periodic.trig_extremes`: a grid sized by the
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
    from ..model import AssembledSystem
    from .engine_speeds import engine_for_speeds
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
    if se.speed_dependent:
        ss = steady_state(sys_osc, list(se.engine), spd, torque,
                          engine_index=se.engine_index)
    else:
        ss = steady_state(sys_osc, se.engine, spd, torque)
    res = ss.transmitted_torque()
    return TorqueReversal(res.names, res.kinds, res.mean_torque_nm, res.min_torque_nm,
                          res.max_torque_nm, res.torque_reversal,
                          {"engine": se.name, "speed_rad_s": spd if spd.ndim else float(spd),
                           "mean_torque_nm": float(torque)})
