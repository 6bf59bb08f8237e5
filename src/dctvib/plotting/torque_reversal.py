"""Plot of the torque ranges of a :class:`~dctvib.linear.torque_reversal.TorqueReversal`."""

from __future__ import annotations

import numpy as np


def plot_torque_reversal(res, ax=None):
    """Horizontal bars from the minimum to the maximum torque (N m) of each element, the
    mean marked, reversing elements in red; returns the Axes."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 0.45 * len(res.names) + 1.2))
    y = np.arange(len(res.names))
    colors = ["tab:red" if r else "tab:blue" for r in res.torque_reversal]
    ax.barh(y, res.max_torque_nm - res.min_torque_nm, left=res.min_torque_nm,
            color=colors, alpha=0.5)
    ax.plot(res.mean_torque_nm, y, "k|", markersize=14, label="mean")
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_yticks(y, [f"{n} ({k})" for n, k in zip(res.names, res.kinds, strict=True)])
    ax.set_xlabel("transmitted torque over the cycle, N m (red: reverses)")
    ax.invert_yaxis()
    ax.legend(loc="lower right", frameon=False)
    return ax
