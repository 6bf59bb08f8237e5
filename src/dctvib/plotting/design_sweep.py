"""Scatter plots of a design sweep."""

from __future__ import annotations

import numpy as np


def plot_sweep(result, metric: str, axes=None):
    """One panel per varied parameter: ``metric`` against the parameter (a log x axis for
    parameters sampled on a log scale, a log y axis where the metric spans a decade)."""
    import matplotlib.pyplot as plt

    syms = list(result.samples)
    if axes is None:
        _, axes = plt.subplots(1, len(syms), figsize=(3.6 * len(syms), 3.4), squeeze=False)
        axes = axes[0]
    y = result.metrics[metric]
    for ax, sym in zip(axes, syms, strict=True):
        x = result.samples[sym]
        # markers (one cached marker image), not a scatter collection: same dots, faster
        ax.plot(x, y, linestyle="none", marker="o", markersize=1.6, markeredgewidth=0,
                alpha=0.35)
        if result.meta.get("scales", {}).get(sym) == "log":
            ax.set_xscale("log")
        if np.min(y) > 0 and np.max(y) / np.min(y) > 10:
            ax.set_yscale("log")
        ax.set_xlabel(sym)
        ax.set_ylabel(metric)
    return axes
