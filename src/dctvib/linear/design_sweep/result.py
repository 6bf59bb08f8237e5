"""The result of a design sweep: sampled parameters, metrics, sensitivities."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...errors import InputError
from ...results.figure import returns_figure
from ...results.result_repr import result_repr, result_repr_html

__all__ = ["SweepResult"]


@dataclass(frozen=True)
class SweepResult:
    """Designs and their metrics.

    Attributes
    ----------
    samples : dict
        Varied symbol -> values (SI units), one per design.
    metrics : dict
        Metric name (unit-suffixed) -> values, one per design.
    meta : dict
        Model, gear, engine, operating point, sampling plan, chunks, scheduler.
    """

    __repr__ = result_repr
    _repr_html_ = result_repr_html

    samples: dict
    metrics: dict
    meta: dict = field(default_factory=dict)

    @property
    def n_designs(self) -> int:
        """Number of designs."""
        return len(next(iter(self.samples.values())))

    def to_dataframe(self):
        """One row per design: the varied parameters, then the metrics."""
        import pandas as pd

        return pd.DataFrame({**self.samples, **self.metrics})

    def to_xarray(self):
        """An xarray Dataset along dimension ``design``."""
        import xarray as xr

        ds = xr.Dataset({k: ("design", v) for k, v in self.metrics.items()},
                        coords={k: ("design", v) for k, v in self.samples.items()})
        ds.attrs.update({k: str(v) for k, v in self.meta.items()})  # netCDF: flat attrs
        return ds

    def _metric(self, metric: str) -> np.ndarray:
        if metric not in self.metrics:
            raise InputError(f"unknown metric (known: {', '.join(self.metrics)})",
                             field="metric", value=metric)
        return self.metrics[metric]

    def sensitivity(self, metric: str):
        """Spearman rank correlation of each varied parameter with ``metric``.

        Rank correlation is monotone-invariant (log or linear ranges give the same
        value) and, for independent samples, ranks how strongly each parameter drives
        the metric. Returns a DataFrame sorted by ``|spearman_rho|``.
        """
        import pandas as pd

        from ...results.ranks import spearman_rho

        y = self._metric(metric)
        rows = []
        for sym, x in self.samples.items():
            rho = spearman_rho(x, y) if np.ptp(x) > 0 and np.ptp(y) > 0 else 0.0
            rows.append({"parameter": sym, "spearman_rho": float(rho),
                         "abs_spearman_rho": abs(float(rho))})
        df = pd.DataFrame(rows).sort_values("abs_spearman_rho", ascending=False)
        return df.reset_index(drop=True)

    def best(self, metric: str, n: int = 5):
        """The ``n`` designs with the smallest ``metric``."""
        y = self._metric(metric)
        idx = np.argsort(y)[:n]
        return self.to_dataframe().iloc[idx].reset_index(drop=True)

    @returns_figure
    def plot(self, metric: str, axes=None):
        """Scatter of ``metric`` against each varied parameter."""
        from ...plotting.design_sweep import plot_sweep

        self._metric(metric)
        return plot_sweep(self, metric, axes=axes)
