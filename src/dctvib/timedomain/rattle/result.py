"""Result of a rattle simulation: time series, impacts and rattle metrics."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ...errors import InputError
from ...results.figure import returns_figure
from ...results.result_repr import result_repr, result_repr_html

__all__ = ["RattleResult", "check_metrics_window"]


def check_metrics_window(orders, speed: float, duration: float, settle: float,
                         names: tuple[str, str] = ("duration", "settle")) -> None:
    """Refuse a metrics window ``duration - settle`` (s) shorter than one period of the
    engine's lowest order, 2 pi / (q_min Omega) at ``speed`` Omega (rad/s): the
    contact-loss fraction and the impact rate are averages over the excitation's cycle
    and mean nothing over less. ``names``: the two fields as the user wrote them.

    Raises
    ------
    InputError
        Naming ``names[0]`` and the duration.
    """
    orders = np.asarray(orders, float)
    if speed <= 0 or orders.size == 0 or orders.min() <= 0:
        return
    period = 2 * math.pi / (float(orders.min()) * speed)
    if duration - settle < period:
        raise InputError(f"the metrics window {names[0]} - {names[1]} = "
                         f"{duration - settle:.4g} s is shorter than one period of the lowest "
                         f"engine order, {period:.4g} s at {speed:g} rad/s", field=names[0],
                         value=duration)


@dataclass(frozen=True)
class RattleResult:
    """Event-located simulation of backlash contacts (SI units).

    Attributes
    ----------
    time_s, angle_rad, speed_rad_s : ndarray
        Samples, s; DOF angles (rad) and speeds (rad/s), shape (T, n).
    twist_rad, twist_rate_rad_s, contact_state : ndarray
        Per backlash coupling (T, nb): relative displacement (rad), its rate (rad/s) and
        contact (+1, -1 flank, 0 gap).
    event_time_s, event_coupling, event_state, event_twist_rate_rad_s : ndarray
        Every contact change located (s), its coupling index, the new state and the twist
        rate at that instant (rad/s): entries (state != 0) are impacts.
    load_work_j, damping_dissipation_j, contact_work_j : ndarray
        Work of the loads, dissipation of the linear dampers and work into the contacts
        (their elastic energy plus their damping loss), J, cumulative.
    """

    __repr__ = result_repr
    _repr_html_ = result_repr_html

    time_s: np.ndarray
    angle_rad: np.ndarray
    speed_rad_s: np.ndarray
    load_work_j: np.ndarray
    damping_dissipation_j: np.ndarray
    contact_work_j: np.ndarray
    contact_state: np.ndarray
    twist_rad: np.ndarray
    twist_rate_rad_s: np.ndarray
    event_time_s: np.ndarray
    event_coupling: np.ndarray
    event_state: np.ndarray
    event_twist_rate_rad_s: np.ndarray
    couplings: tuple[str, ...]
    clearance_rad: np.ndarray
    reduced_inertia_kg_m2: np.ndarray
    dofs: tuple[str, ...]
    stats: dict = field(default_factory=dict)
    system_J: np.ndarray = field(default=None, repr=False)
    system_K: np.ndarray = field(default=None, repr=False)
    contact_laws: tuple = ()
    D: np.ndarray = field(default=None, repr=False)

    @property
    def duration_s(self) -> float:
        """Simulated time, s."""
        return float(self.time_s[-1] - self.time_s[0])

    def metrics(self, t_from: float = 0.0) -> pd.DataFrame:
        """Per backlash coupling, from ``t_from`` (s) on: ``contact_loss_fraction``
        (time in the gap / time), ``impacts_per_s``, ``mean_impact_speed_rad_s``,
        ``max_impact_speed_rad_s``, ``rattle_index_w`` (impact energy per second,
        ``sum J_red v^2 / 2 / time``).

        Raises
        ------
        InputError
            If ``t_from`` leaves less than two samples of the series (a fraction over
            a window shorter than one sample is no measurement).
        """
        from ...validate import number

        t_from = number(t_from, "t_from", low=float(self.time_s[0]))
        if np.count_nonzero(self.time_s >= t_from) < 2:
            raise InputError(f"leaves less than two samples: the series ends at "
                             f"{self.time_s[-1]:.6g} s", field="t_from", value=t_from)
        T = self.time_s[-1] - t_from
        rows = []
        for j, name in enumerate(self.couplings):
            sel = (self.event_coupling == j) & (self.event_time_s >= t_from)
            ts, st = self.event_time_s[sel], self.event_state[sel]
            v = np.abs(self.event_twist_rate_rad_s[sel])
            imp = st != 0
            # time in the gap from the located switching times
            state0 = self._state_at(j, t_from)
            times = np.concatenate([[t_from], ts, [self.time_s[-1]]])
            states = np.concatenate([[state0], st])
            gap = float(np.sum(np.diff(times)[states == 0]))
            e = 0.5 * self.reduced_inertia_kg_m2[j] * v[imp] ** 2
            rows.append({"coupling": name, "clearance_rad": float(self.clearance_rad[j]),
                         "contact_loss_fraction": gap / T if T > 0 else 0.0,
                         "impacts": int(imp.sum()),
                         "impacts_per_s": float(imp.sum() / T) if T > 0 else 0.0,
                         "mean_impact_speed_rad_s": float(v[imp].mean()) if imp.any()
                         else 0.0,
                         "max_impact_speed_rad_s": float(v[imp].max()) if imp.any() else 0.0,
                         "rattle_index_w": float(e.sum() / T) if T > 0 else 0.0})
        return pd.DataFrame(rows)

    def _state_at(self, j: int, t: float) -> int:
        k = np.searchsorted(self.time_s, t, side="right") - 1
        return int(self.contact_state[max(k, 0), j])

    def energy_residual_j(self) -> np.ndarray:
        """Kinetic + linear elastic energy change minus (load work - damping loss -
        contact work), J, per sample: zero up to the integration error."""
        q, v = self.angle_rad, self.speed_rad_s
        E = 0.5 * np.einsum("ti,ij,tj->t", v, self.system_J, v) + \
            0.5 * np.einsum("ti,ij,tj->t", q, self.system_K, q)
        work = self.load_work_j.sum(axis=1) - self.damping_dissipation_j - self.contact_work_j
        return (E - E[0]) - (work - work[0])

    def to_dataframe(self) -> pd.DataFrame:
        """Time series: DOF speeds, each backlash coupling's twist, rate and contact."""
        d = {"time_s": self.time_s}
        for i, n in enumerate(self.dofs):
            d[f"{n}_speed_rad_s"] = self.speed_rad_s[:, i]
        for j, c in enumerate(self.couplings):
            d[f"{c}_twist_rad"] = self.twist_rad[:, j]
            d[f"{c}_twist_rate_rad_s"] = self.twist_rate_rad_s[:, j]
            d[f"{c}_contact"] = self.contact_state[:, j]
        return pd.DataFrame(d)

    def impacts(self) -> pd.DataFrame:
        """One row per contact change: time, coupling, new state, twist rate."""
        return pd.DataFrame({"time_s": self.event_time_s,
                             "coupling": [self.couplings[j] for j in self.event_coupling],
                             "state": self.event_state,
                             "twist_rate_rad_s": self.event_twist_rate_rad_s})

    @returns_figure
    def plot(self, ax=None, coupling: int = 0):
        """Relative mesh displacement against the clearance, contact shaded."""
        from ...plotting.rattle import plot_rattle

        return plot_rattle(self, ax, coupling)
