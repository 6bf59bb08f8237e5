"""Plot of a :class:`~dctvib.analysis.rattle.RattleResult`."""

from __future__ import annotations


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
