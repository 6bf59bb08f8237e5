"""Plots of transient (time-domain) results: speeds and the synchronizer's oscillation."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_transient", "plot_simplification"]


def plot_transient(result, axes=None, dofs=("engine", "synchronizer", "vehicle"),
                   oscillation="synchronizer"):
    """Two panels: speeds of ``dofs`` (rad/s) against time (s), and the angle of
    ``oscillation`` with its mean motion removed (rad). Returns the axes."""
    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax_v, ax_o = axes
    t = result.time_s
    for d in dofs:
        if d in result.dofs:
            i = result.dofs.index(d)
            ax_v.plot(t, result.speed_rad_s[:, i], lw=0.8,
                      label=f"{d} (element {result.labels[i]})")
    ax_v.set_ylabel("speed (rad/s)")
    ax_v.legend(fontsize=7, loc="best")
    ax_v.set_title(str(result.meta.get("network", "transient")))
    if oscillation in result.dofs:
        tt, x = result.oscillation(oscillation)
        ax_o.plot(tt, x, lw=0.6, color="C3")
        ax_o.set_ylabel(f"{oscillation} angle - mean motion (rad)")
    ax_o.set_xlabel("time (s)")
    return axes


def plot_simplification(check, axes=None, periods: int = 3):
    """Left: element 4's oscillation (rad, mean motion removed) over the last ``periods``
    fundamental periods, simulated full model against the grounded model's linear steady
    state. Right: per-order amplitudes (rad) of the three. Returns the axes."""
    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(1, 2, figsize=(10, 3.6), gridspec_kw={"width_ratios": [2, 1]})
    ax_t, ax_b = axes
    res = check.result
    w = check.omega_rad_s
    if res is not None:
        period = 2 * np.pi / np.min(w) if w.size else 0.0
        t0 = res.time_s[-1] - periods * period
        tt, x = res.oscillation("synchronizer", t_from=t0, omegas=w)
        ax_t.plot(tt, x, lw=1.6, label="full model, simulated (Eqs. 1-13, 15)")
        xg = np.imag(np.exp(1j * tt[:, None] * w) @ check.grounded)
        ax_t.plot(tt, xg, "--", lw=1.0, color="k",
                  label="grounded model, linear steady state (Eqs. 16-19)")
        ax_t.set_xlabel("time (s)")
        ax_t.set_ylabel("element 4 angle - mean motion (rad)")
        ax_t.legend(fontsize=7, loc="lower left")
    x = np.arange(check.orders.size)
    for j, (name, z) in enumerate((("simulated", check.simulated),
                                   ("full, linear", check.full_linear),
                                   ("grounded, linear", check.grounded))):
        ax_b.bar(x + (j - 1) * 0.27, np.abs(z), width=0.27, label=name)
    ax_b.set_xticks(x, [f"order {o:g}" for o in check.orders])
    ax_b.set_yscale("log")
    ax_b.set_ylabel("element 4 amplitude (rad)")
    ax_b.legend(fontsize=7)
    ax_t.set_title(f"{check.model} lay-shaft, {check.engine_speed_rad_s:g} rad/s, "
                   f"incline {check.incline_rad:.4f} rad (balanced)", fontsize=9)
    return axes
