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
steady oscillation at the engine orders (Eq. 19). Where the minimum over the cycle is
below zero the mesh would separate: a linear result is then outside its validity
(backlash, rattle).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

__all__ = ["TorqueReversal", "torque_reversal", "signal_extremes"]

_TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class TorqueReversal:
    """Transmitted torque of every coupling and gear mesh over one engine cycle.

    Attributes
    ----------
    names : tuple of str
    kinds : tuple of str
        ``coupling``, ``flexible mesh`` or ``rigid mesh``.
    mean_torque_nm, min_torque_nm, max_torque_nm : ndarray
        Mean, minimum and maximum over the cycle, N m (positive in drive).
    torque_reversal : ndarray of bool
        ``min_torque_nm < 0``: the torque changes sign (a mesh would separate).
    info : dict
    """

    names: tuple[str, ...]
    kinds: tuple[str, ...]
    mean_torque_nm: np.ndarray
    min_torque_nm: np.ndarray
    max_torque_nm: np.ndarray
    torque_reversal: np.ndarray
    info: dict = field(default_factory=dict)

    def as_dict(self) -> dict[str, dict]:
        """``name -> {mean_torque_nm, min_torque_nm, max_torque_nm, torque_reversal}``."""
        return {n: {"kind": k, "mean_torque_nm": float(a), "min_torque_nm": float(lo),
                    "max_torque_nm": float(hi), "torque_reversal": bool(r)}
                for n, k, a, lo, hi, r in zip(self.names, self.kinds, self.mean_torque_nm,
                                             self.min_torque_nm, self.max_torque_nm,
                                             self.torque_reversal, strict=True)}

    @property
    def reversing(self) -> list[str]:
        """Names of the elements whose torque reverses."""
        return [n for n, r in zip(self.names, self.torque_reversal, strict=True) if r]

    def warning(self) -> str | None:
        """The user-facing warning, or None."""
        if not self.reversing:
            return None
        return ("torque reverses in " + ", ".join(self.reversing) + ": a gear mesh (or "
                "spline) there would separate; the linear result is outside its validity")

    def to_dataframe(self) -> pd.DataFrame:
        """One row per coupling and mesh."""
        return pd.DataFrame({"name": self.names, "kind": self.kinds,
                             "mean_torque_nm": self.mean_torque_nm,
                             "min_torque_nm": self.min_torque_nm,
                             "max_torque_nm": self.max_torque_nm,
                             "torque_reversal": self.torque_reversal})

    def plot(self, ax=None):
        """Range of each element's torque over the cycle, reversals marked."""
        from ..plotting.torque_reversal import plot_torque_reversal

        return plot_torque_reversal(self, ax)


def signal_extremes(Y: np.ndarray, harmonics: np.ndarray, grid_per_harmonic: int = 32,
                    newton: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """Minimum and maximum of ``y(theta) = Im(sum_k Y_k exp(i m_k theta))`` over a period.

    A grid of ``grid_per_harmonic * max(m)`` points, then Newton steps on ``y' = 0``
    from the best grid points (quadratic convergence: round-off after a few steps).

    Parameters
    ----------
    Y : ndarray, shape (S, K)
        Complex amplitudes of S signals.
    harmonics : ndarray, shape (K,)
        Whole harmonic numbers ``m_k`` of the fundamental.
    """
    Y = np.atleast_2d(np.asarray(Y, complex))
    m = np.asarray(harmonics, float)
    M = int(max(1, np.max(m))) if m.size else 1
    th = np.linspace(0.0, _TWO_PI, grid_per_harmonic * M, endpoint=False)
    E = np.exp(1j * np.outer(m, th))                      # (K, G)
    y = np.imag(Y @ E)                                     # (S, G)
    out = []
    for sign in (1.0, -1.0):
        idx = np.argmax(sign * y, axis=1)
        t = th[idx]
        for _ in range(newton):
            e = np.exp(1j * np.outer(t, m))                # (S, K)
            d1 = np.imag(Y * (1j * m) * e).sum(axis=1)
            d2 = np.imag(Y * (-(m**2)) * e).sum(axis=1)
            ok = np.abs(d2) > 1e-300
            t = np.where(ok, t - np.where(ok, d1 / np.where(ok, d2, 1.0), 0.0), t)
        val = np.imag(Y * np.exp(1j * np.outer(t, m))).sum(axis=1)
        grid = (sign * y).max(axis=1) * sign
        # Newton never makes it worse than the grid
        out.append(np.where(sign * val >= sign * grid, val, grid))
    return out[1], out[0]


def torque_reversal(pt, engine="inline4", speed: float = 100.0, mean_torque: float = 100.0,
                    *, system=None) -> TorqueReversal:
    """Torque reversal of every coupling and gear mesh of preset ``pt`` at one point.

    Parameters
    ----------
    pt : Powertrain
        Free or grounded preset (one variant); its meshes may be flexible.
    engine : str or EngineModel
    speed : float
        Engine speed Omega, rad/s (> 0).
    mean_torque : float
        T_E0, N m.
    system : AssembledSystem, optional
        The system whose oscillation is used (default ``pt.system``).
    """
    from ..errors import InputError
    from ..excitation import engine as engine_preset
    from .steady_state import steady_state
    from .transient.initial import steady
    from .transient.inputs import compile_loads
    from .transient.scenario import operating_point, powertrain_loads

    if not speed > 0:
        raise InputError("must be > 0 rad/s", field="speed", value=speed)
    if pt.system.batch_shape:
        raise InputError("one parameter variant at a time", field="batch",
                         value=pt.system.batch_shape)
    eng = engine_preset(engine)
    sys_osc = system if system is not None else pt.system
    # the mean: static torques of the free powertrain at the balancing incline
    free = _free_twin(pt)
    op = operating_point(free, mean_torque, speed, balance="incline")
    plan = compile_loads(free.system, powertrain_loads(free, eng, mean_torque, speed,
                                                       incline=op.incline))
    init = steady(free.system, plan, speed)
    ss = steady_state(sys_osc, eng, speed, mean_torque)
    period = 2 * np.pi / (eng.fundamental_order() * speed)
    harm = np.rint(ss.omega_rad_s * period / _TWO_PI)
    names, kinds, means, Ys = [], [], [], []
    fs, os_ = free.system, sys_osc
    tw_mean = fs.D @ init.angles
    rate_mean = fs.D @ init.speeds
    T_mean = -(fs.k * tw_mean + fs.c * rate_mean)
    T_osc = -ss.coupling_torque_nm                         # (K, nc) phasors
    for j, c in enumerate(os_.couplings):
        names.append(c)
        gear = next((g for g in pt.network.gears if g.name == c), None)
        kinds.append("flexible mesh" if gear is not None else "coupling")
        # a flexible mesh passes k delta + c delta' from its first-named gear onward
        sgn = -1.0 if gear is not None else 1.0
        means.append(sgn * float(T_mean[fs.couplings.index(c)]))
        Ys.append(sgn * T_osc[:, j])
    # rigid meshes: the torque the mesh hands to the node it drives
    net = pt.network
    acc = -(ss.omega_rad_s[:, None] ** 2) * ss.angle_rad     # (K, n)
    for g in net.gears:
        if g.flexible:
            continue
        node = g.node
        r = os_.nodes.index(node)
        Jn = next(i.inertia for i in net.inertias if i.name == node)
        Y = -Jn * (acc @ os_.T[r])
        mean = -Jn * float(init.acceleration * (fs.T[fs.nodes.index(node)] @
                                                 _rigid(fs, init)))
        for c in net.couplings:
            sgn = 1.0 if c.b == node else (-1.0 if c.a == node else 0.0)
            if sgn:
                Y = Y + sgn * T_osc[:, os_.couplings.index(c.name)]
                mean += sgn * float(T_mean[fs.couplings.index(c.name)])
        # what the couplings deliver to the node and it does not keep is passed on
        names.append(g.name)
        kinds.append("rigid mesh")
        means.append(mean)
        Ys.append(Y)
    Ys = np.array(Ys)
    lo, hi = signal_extremes(Ys, harm)
    means = np.array(means)
    mn, mx = means + lo, means + hi
    return TorqueReversal(tuple(names), tuple(kinds), means, mn, mx, mn < 0.0,
                          {"engine": eng.name, "speed_rad_s": float(speed),
                           "mean_torque_nm": float(mean_torque),
                           "incline_rad": float(op.incline)})


def _rigid(fs, init):
    from .transient.initial import rigid_mode

    r = rigid_mode(fs, fs.B[:, fs.inputs.index("engine")])
    return r if r is not None else np.zeros(fs.n)


def _free_twin(pt):
    """The free (vehicle not grounded) powertrain of the same parameters and meshes."""
    from dataclasses import replace

    return replace(pt, grounded=False) if pt.grounded else pt
