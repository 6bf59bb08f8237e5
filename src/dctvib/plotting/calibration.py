"""Plots of calibration results: identifiability, calibrated sets, ensembles and verdicts."""

from __future__ import annotations

import textwrap

import numpy as np


def _fig(n=1, figsize=(8, 4)):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, n, figsize=figsize)
    return fig, np.atleast_1d(axes)


def plot_identifiability(ident, axes=None):
    """Left: relative singular values (log scale, free ones in red). Right: the directions
    (rows) over the log-parameters (columns) as a heat map."""
    if axes is None:
        _, axes = _fig(2, (11, 4.2))
    ax0, ax1 = axes[0], axes[1]
    rel = np.maximum(ident.relative_singular_values, 1e-17)
    k = np.arange(1, rel.size + 1)
    ax0.semilogy(k, rel, "o-", color="0.3")
    ax0.semilogy(k[ident.free], rel[ident.free], "o", color="tab:red", label="free")
    ax0.axhline(ident.rank_tol, color="tab:red", lw=0.8, ls="--")
    ax0.set_xlabel("direction")
    ax0.set_ylabel("singular value / largest")
    ax0.set_title("Sensitivity of the targets to log-parameters")
    ax0.legend(fontsize=8)
    im = ax1.imshow(ident.directions, cmap="RdBu_r", vmin=-1, vmax=1, aspect="auto")
    ax1.set_xticks(range(len(ident.parameters)), ident.parameters, rotation=90, fontsize=8)
    ax1.set_yticks(range(rel.size), [str(i) for i in k], fontsize=7)
    ax1.set_ylabel("direction")
    ax1.set_title("Combinations of log-parameters")
    ax1.figure.colorbar(im, ax=ax1, fraction=0.04)
    return axes


def _unit(values, lows, highs):
    return (np.log(values) - np.log(lows)) / (np.log(highs) - np.log(lows))


def plot_ensemble_ranges(ens, ax=None):
    """Each member's parameters as a position within its bounds (log scale, 0 = low,
    1 = high): one grey line per member over the parameters."""
    if ax is None:
        _, axs = _fig(1, (9, 4))
        ax = axs[0]
    b = ens.meta["bounds"]
    lo = np.array([b[n][0] for n in ens.names])
    hi = np.array([b[n][1] for n in ens.names])
    u = _unit(ens.values, lo, hi)
    x = np.arange(len(ens.names))
    from matplotlib.collections import LineCollection

    # one collection for all members: drawn as fast as one line, looks like many
    ax.add_collection(LineCollection([np.column_stack([x, row]) for row in u],
                                     colors="0.5", alpha=0.08, linewidths=0.8))
    ax.plot(x, np.median(u, axis=0), "o-", color="tab:blue", label="median")
    ax.set_xticks(x, ens.names, rotation=90)
    ax.set_ylim(-0.02, 1.02)
    ax.set_ylabel("position in bounds (log)")
    ax.set_title(f"{ens.model} lay-shaft ensemble: {ens.size} sets reproducing Table 1")
    ax.legend(fontsize=8)
    return ax


def plot_calibration(result, axes=None):
    """Calibrated sets within their bounds (left) and the singular values (right)."""
    if axes is None:
        _, axes = _fig(2, (11, 4))
    names = [v.name for v in result.variables]
    lo = np.array([v.low for v in result.variables])
    hi = np.array([v.high for v in result.variables])
    logs = np.array([v.log for v in result.variables])
    x = np.arange(len(names))
    for s in result.sets:
        val = np.array([s.parameters[n] for n in names])
        u = np.where(logs, _unit(np.abs(val) + 1e-300, np.where(logs, lo, 1), np.where(
            logs, hi, 2)), (val - lo) / (hi - lo))
        axes[0].plot(x, u, "o-", alpha=0.5)
    axes[0].set_xticks(x, names, rotation=90)
    axes[0].set_ylabel("position in bounds")
    axes[0].set_title(f"{len(result.sets)} set(s) within tolerance")
    rel = np.maximum(result.identifiability.relative_singular_values, 1e-17)
    axes[1].semilogy(np.arange(1, rel.size + 1), rel, "o-")
    axes[1].set_xlabel("direction")
    axes[1].set_ylabel("singular value / largest")
    return axes


def plot_verdict_metrics(verdicts, shipped=None, axes=None):
    """One histogram per finding's metric over the ensemble; the shipped set as a line."""
    n = len(verdicts.findings)
    if axes is None:
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(2, (n + 1) // 2, figsize=(13, 6))
        axes = np.ravel(axes)
    for i, f in enumerate(verdicts.findings):
        ax = axes[i]
        m = f.metric
        if np.unique(m).size <= 6:
            u = np.unique(m)
            ax.bar([f"{v:g}" for v in u], [np.sum(m == v) for v in u], color="0.6")
        else:
            ax.hist(m, bins=30, color="0.6", histtype="stepfilled")  # one patch, not 30
            if shipped is not None:
                ax.axvline(shipped[f.key].metric[0], color="tab:red", label="shipped set")
                ax.legend(fontsize=7)
        ax.set_title(f"{f.key}\n{f.count}/{f.holds.size} hold: {f.label}", fontsize=8)
        # wrapped to a panel of 3.25 in (the report's 4 columns in 13 in) at 7 pt
        ax.set_xlabel(textwrap.fill(f.metric_name, 55), fontsize=7)
        ax.tick_params(labelsize=7)
    for ax in axes[n:]:
        ax.set_visible(False)
    return axes
