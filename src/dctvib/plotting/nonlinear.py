"""Plots of nonlinear results: periodic responses, response curves, damper laws (Fig. 12)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_periodic_response", "plot_speed_sweep", "plot_damper_law"]


def _axes(ax, n=1, figsize=(7, 4)):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(n, 1, figsize=figsize, sharex=True)
    return ax


def plot_periodic_response(result, dof: str = "synchronizer", axes=None, n_points=512):
    """Angle (rad), velocity (rad/s) and acceleration (rad/s^2) of ``dof`` over one period;
    returns the Figure (what every result's ``plot()`` returns, :mod:`dctvib.results.figure`)."""
    axes = _axes(axes, 3, (7, 6))
    k = result.dof(dof)
    t, q, v, a = result.time_history(n_points)
    for ax, y, lab in zip(axes, (q[k], v[k], a[k]),
                          ("angle (rad)", "velocity (rad/s)", "acceleration (rad/s^2)"),
                          strict=True):
        ax.plot(1e3 * t, y)
        ax.set_ylabel(lab)
    axes[0].set_title(f"element {result.labels[k]} ({result.dofs[k]}), "
                      f"{result.speed_rad_s:g} rad/s, {result.method}, H = {result.harmonics}")
    axes[-1].set_xlabel("time (ms)")
    return axes[0].figure


def plot_speed_sweep(result, dof: str = "synchronizer", quantity: str = "angle", ax=None):
    """Peak-to-peak ``quantity`` (angle rad / velocity rad/s / acceleration rad/s^2) of
    ``dof`` against engine speed: stable solid, unstable dashed, linear dotted; returns the
    Figure."""
    ax = _axes(ax)
    k = result.dof(dof)
    field, unit = {"angle": ("angle_p2p_rad", "rad"),
                   "velocity": ("velocity_p2p_rad_s", "rad/s"),
                   "acceleration": ("acceleration_p2p_rad_s2", "rad/s^2")}[quantity]
    y = getattr(result, field)[:, k]
    x = result.speed_rad_s
    st = result.stable
    ax.plot(x, np.where(st, y, np.nan), "-", color="C0", label="nonlinear, stable")
    if (~st).any():
        ax.plot(x, np.where(~st, y, np.nan), "--", color="C3", label="nonlinear, unstable")
    lin = {"angle": result.linear_angle_p2p_rad,
           "acceleration": result.linear_acceleration_p2p_rad_s2}.get(quantity)
    if lin is not None and lin.size:
        ax.plot(result.linear_speed_rad_s, lin[:, k], ":", color="0.4", label="linear damper")
    for j in result.turning_points:
        ax.plot(x[j], y[j], "kv", ms=5)
    ax.set_xlabel("engine speed (rad/s)")
    ax.set_ylabel(f"element {result.labels[k]} p2p {quantity} ({unit})")
    ax.legend(fontsize=7)
    return ax.figure


def plot_damper_law(law, twist_amplitude: float, ax=None, rate_amplitude: float | None = None,
                    label: str | None = None, n_points: int = 721):
    """Damper torque (N m) against the paper's relative displacement theta_1 - theta_2 =
    -twist (rad), over a representative sinusoidal cycle of the twist (amplitude in rad,
    rate amplitude in rad/s), showing the hysteresis loop (paper Fig. 12)."""
    ax = _axes(ax)
    tau = np.linspace(0.0, 2 * np.pi, n_points)
    rate = rate_amplitude if rate_amplitude is not None else 200.0 * twist_amplitude
    s = twist_amplitude * np.sin(tau)
    v = rate * np.cos(tau)
    ax.plot(-s, law.torque(s, v), label=label)
    ax.set_xlabel("relative displacement theta_1 - theta_2 (rad)")
    ax.set_ylabel("damper torque (N m)")
    if label:
        ax.legend(fontsize=7)
    return ax
