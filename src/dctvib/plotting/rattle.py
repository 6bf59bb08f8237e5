"""Plot of a :class:`~dctvib.timedomain.rattle.RattleResult`."""

from __future__ import annotations

from .labels import model_label


def plot_rattle(res, ax=None, coupling: int = 0):
    """Twist of one backlash coupling (rad) against time with the flanks ``+-g/2`` and
    the intervals in contact shaded; returns the Axes."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(8, 3.5))
    t = res.time_s
    d = res.twist_rad[:, coupling]
    h = 0.5 * res.clearance_rad[coupling]
    ax.plot(t, d, lw=0.9, label=f"{res.couplings[coupling]} twist")
    ax.axhline(h, color="k", ls="--", lw=0.8)
    ax.axhline(-h, color="k", ls="--", lw=0.8, label="flanks (+-clearance/2)")
    on = res.contact_state[:, coupling] != 0
    ax.fill_between(t, d.min(), d.max(), where=on, color="tab:orange", alpha=0.15,
                    step="mid", label="in contact")
    ax.set_xlabel("time, s")
    ax.set_ylabel("relative mesh displacement, rad")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    ax.set_xlim(t[0], t[-1])
    return ax


def plot_rattle_study(study, model: str = "single", engine: str = "inline4",
                      damper: str = "linear", mesh: str = "i1", axes=None,
                      legend: bool = True):
    """Rattle study over engine speed: contact-loss fraction of ``mesh`` (top) and the
    change of element 4's speed peak-to-peak from closing the meshes (bottom), one line
    per gear; points where the linear model's torque through the mesh reverses are
    filled; ``legend`` puts the gears' legend right of the top axes. Returns the two
    Axes."""
    import matplotlib.pyplot as plt
    import numpy as np

    t = study.table
    sel = t[(t.model == model) & (t.engine == engine) & (t.damper == damper)
            & (t.mesh == mesh)]
    if axes is None:
        _, axes = plt.subplots(2, 1, figsize=(8.5, 6.0), sharex=True)
    a1, a2 = axes
    for gear, g in sel.groupby("gear"):
        g = g.sort_values("speed_rad_s")
        line, = a1.plot(g.speed_rad_s, g.contact_loss_fraction, "-", lw=1.0,
                        label=f"gear {gear}")
        a2.plot(g.speed_rad_s, 100 * g.sync_p2p_change, "-", lw=1.0, color=line.get_color())
        rev = g[g.linear_reversal]
        for ax, y in ((a1, rev.contact_loss_fraction), (a2, 100 * rev.sync_p2p_change)):
            ax.plot(rev.speed_rad_s, y, "o", ms=4, color=line.get_color())
            ax.plot(g.speed_rad_s[~g.linear_reversal],
                    (g.contact_loss_fraction if ax is a1 else 100 * g.sync_p2p_change)
                    [~g.linear_reversal], "o", ms=4, mfc="none", color=line.get_color())
    a1.set_ylabel(f"{mesh} contact-loss fraction, -")
    a2.set_ylabel("element 4 speed p2p change, %")
    a2.set_xlabel("engine speed, rad/s")
    a1.set_title(f"{model_label(model)}, {engine}, damper {damper}\nfilled: the linear "
                 "torque reverses", fontsize=10)
    if legend:
        a1.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    a2.axhline(0.0, color="k", lw=0.6)
    if len(sel):
        a2.set_xlim(float(np.min(sel.speed_rad_s)), float(np.max(sel.speed_rad_s)))
    return axes
