"""Plots of modal results."""

from __future__ import annotations

import numpy as np


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7, 4))
    return ax


def plot_mode_shapes(result, ax=None, modes=None):
    """Mode shapes of a single system: signed magnitude per DOF, one line per mode."""
    if result.batch_shape:
        raise ValueError("plot needs a single system: use result.variant(i).plot()")
    ax = _axes(ax)
    modes = range(result.n_modes) if modes is None else [m - 1 for m in modes]
    x = np.arange(len(result.dofs))
    shapes = result.signed_shapes()
    for m in modes:
        signed = shapes[:, m]
        ax.plot(x, signed, marker="o",
                label=f"mode {m + 1}: {result.frequency_hz[m]:.1f} Hz, "
                      f"zeta {100 * result.damping_ratio[m]:.1f} %")
    ax.set_xticks(x, [f"{d}\n({lab})" for d, lab in zip(result.dofs, result.labels,
                                                         strict=True)], fontsize=8)
    ax.axhline(0, color="0.7", lw=0.8)
    ax.set_ylabel("signed amplitude, largest = +1 (-)")
    ax.set_title(str(result.meta.get("network", "mode shapes")))
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    return ax


def plot_undamped_frequencies(result, ax=None):
    """Undamped natural frequencies of a single system as a bar chart."""
    ax = _axes(ax)
    f = np.asarray(result.frequency_hz)
    ax.bar(np.arange(1, f.size + 1), f)
    ax.set_xlabel("mode")
    ax.set_ylabel("undamped natural frequency (Hz)")
    return ax
