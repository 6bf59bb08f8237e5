"""Typed results of engagements: one engagement, a Monte Carlo, a design map."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from ..figure import returns_figure
from ..result_repr import result_repr, result_repr_html
from .phases import STEP_NAMES

__all__ = ["EngagementResult", "MonteCarloResult", "EngagementMap"]


@dataclass(frozen=True)
class EngagementResult:
    """One synchronizer engagement.

    Attributes
    ----------
    summary : dict
        Scalar results (SI; keys carry units): timings, works, flags, margins, and, when
        the engagement was also run on the mean engine torque alone, ``without_harmonics``
        with the same keys and ``harmonics_effect`` with the differences.
    time_s : ndarray
        Sample times, s.
    series : dict
        Name -> ndarray over ``time_s``: slip (rad/s), hub and target speeds (rad/s),
        sleeve position (m), forces (N), torques (N m), phase code, powertrain DOF speeds.
    events : list of dict
        Kernel phase entries ``{phase, cone_stuck, time_s}`` in time order.
    info : dict
        Description of the engagement (model, gears, engine, switches, inertias).
    parameters : dict
        Every synchronizer value used, SI, by name.
    """

    __repr__ = result_repr
    _repr_html_ = result_repr_html

    summary: dict
    time_s: np.ndarray
    series: dict
    events: list
    info: dict
    parameters: dict
    baseline: EngagementResult | None = None

    @property
    def phases(self) -> list[dict]:
        """The paper's steps 1-6 as ``{name, start_s, end_s}`` in time order."""
        return self.summary["phases"]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (the ``dctvib engage --format json`` contract)."""
        out = {"parameters": dict(self.parameters), **self.info, **self.summary}
        return _plain(out)

    def to_dataframe(self) -> pd.DataFrame:
        """Time series, one row per sample; columns carry their unit."""
        df = pd.DataFrame({"time_s": self.time_s, **self.series})
        names = {int(k): STEP_NAMES[v] for k, v in _STEP_CODE.items()}
        df["step"] = [names.get(int(p), "") for p in df["phase"]]
        return df

    def to_xarray(self):
        """The time series as an ``xarray.Dataset`` over ``time_s``."""
        import xarray as xr

        ds = xr.Dataset({k: ("time_s", np.asarray(v)) for k, v in self.series.items()},
                        coords={"time_s": self.time_s})
        ds.attrs.update({k: str(v) for k, v in self.info.items()})
        return ds

    @returns_figure
    def plot(self, ax=None):
        """Slip, sleeve travel, cone and index torque against time (matplotlib)."""
        from ...plotting.engagement import plot_engagement

        return plot_engagement(self, ax)


_STEP_CODE = {0: 1, 1: 1, 2: 2, 3: 3, 4: 3, 5: 4, 6: 5, 7: 6, 8: 6}


@dataclass(frozen=True)
class MonteCarloResult:
    """Engagements over random start crank angles and dog-tooth offsets.

    Attributes
    ----------
    samples : pandas.DataFrame
        One row per engagement: ``crank_angle_rad``, ``dog_offset_rad``, ``sync_time_s``,
        ``sync_friction_work_j``, ``friction_work_j``, ``premature_unblock``, ``clash``,
        ``dog_contact_slip_rad_s``, ``min_lock_ratio``, ``second_bump_force_n``.
    statistics : dict
        Probabilities, means and 95th percentiles.
    info : dict
    seed : int
    """

    __repr__ = result_repr
    _repr_html_ = result_repr_html

    samples: pd.DataFrame
    statistics: dict
    info: dict
    seed: int | None = None
    baseline: dict | None = field(default=None)
    #: The same samples on the mean engine torque alone (columns as ``samples``), if run.
    baseline_samples: pd.DataFrame | None = field(default=None)

    def to_dataframe(self) -> pd.DataFrame:
        """The samples."""
        return self.samples.copy()

    def to_dict(self) -> dict:
        """JSON-ready statistics (``monte_carlo`` block of ``dctvib engage``)."""
        out = dict(self.statistics)
        if self.baseline is not None:
            out["without_harmonics"] = self.baseline
        return _plain(out)

    @returns_figure
    def plot(self, ax=None):
        """Histograms of synchronization time and friction work."""
        from ...plotting.engagement import plot_monte_carlo

        return plot_monte_carlo(self, ax)


@dataclass(frozen=True)
class EngagementMap:
    """Monte Carlo statistics over a grid of designs and operating points.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per grid cell: its coordinates (``model``, ``gear``, ``engine``,
        ``speed_rad_s``, ``actuator_force_n``, ``damper``, ...) and the statistics.
    """

    table: pd.DataFrame
    info: dict = field(default_factory=dict)

    def to_dataframe(self) -> pd.DataFrame:
        """The grid."""
        return self.table.copy()

    def to_xarray(self):
        """The grid as an ``xarray.Dataset`` indexed by its coordinates."""
        coords = [c for c in self.info.get("coords", []) if c in self.table]
        return self.table.set_index(coords).to_xarray()

    @returns_figure
    def plot(self, ax=None, metric: str = "clash_probability"):
        """``metric`` against engine speed, one line per other coordinate combination."""
        from ...plotting.engagement import plot_map

        return plot_map(self, ax, metric)


def _plain(obj):
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.bool_ | bool):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating | float):
        v = float(obj)
        return v if np.isfinite(v) else None
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist())
    return obj
