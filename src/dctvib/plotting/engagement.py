"""Plots of synchronizer engagements (Walker & Zhang 2014, steps 1-6): one engagement
against time, Monte Carlo histograms, and design maps."""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from .labels import model_label

__all__ = ["plot_engagement", "plot_monte_carlo", "plot_ecdf", "plot_map",
           "plot_sobol"]

_STEP_SHORT = {"initial_displacement": "initial displacement",
               "speed_synchronization": "speed synchronization",
               "ring_unblocking": "ring unblocking",
               "second_displacement": "second displacement",
               "hub_indexing": "hub indexing", "engaged": "engaged"}
#: column-name suffix -> unit shown in axis labels (longest suffix first)
_UNITS = (("_j_mm2", "J/mm^2"), ("_w_mm2", "W/mm^2"), ("_rad_s2", "rad/s^2"),
          ("_rad_s", "rad/s"), ("_kg_m2", "kg m^2"), ("_m_s", "m/s"),
          ("_rad", "rad"), ("_nm", "N m"), ("_n_s", "N s"), ("_s", "s"), ("_j", "J"),
          ("_n", "N"), ("_m", "m"), ("_hz", "Hz"))

#: axis labels of the map coordinates (SI)
_COORD_LABELS = {"gear": "engaged gear", "speed": "engine speed (rad/s)",
                 "torque": "mean engine torque (N m)", "actuator_force": "actuator force (N)",
                 "K1": "K1 (N m/rad)", "C1": "C1 (N m s/rad)", "target_gear": "target gear"}


def _label(name: str) -> str:
    """``friction_work_p95_j`` -> ``friction work p95 (J)``."""
    if name.endswith(("_probability", "_ratio")):
        return f"{name.replace('_', ' ')} (-)"
    for suffix, unit in _UNITS:
        if name.endswith(suffix):
            return f"{name[:-len(suffix)].replace('_', ' ')} ({unit})"
    return name.replace("_", " ")


def _outside_legend(ax, **kw):
    """Legend to the right of ``ax``, clear of the curves."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                  borderaxespad=0.0, **kw)


def _mark_steps(axes, phases):
    """Shade the paper's steps 1-6 alternately on every panel and number them above the
    top panel (outside the plotting area)."""
    top = axes[0]
    for k, ph in enumerate(phases):
        a, b = float(ph["start_s"]), float(ph["end_s"])
        if not (np.isfinite(a) and np.isfinite(b)) or b <= a:
            continue
        for ax in axes:
            if k % 2:
                ax.axvspan(a, b, color="0.92", lw=0, zorder=0)
            ax.axvline(a, color="0.6", lw=0.5, ls=":", zorder=1)
        top.text(0.5 * (a + b), 1.01, str(k + 1), transform=top.get_xaxis_transform(),
                 ha="center", va="bottom", fontsize=7, color="0.3")


def plot_engagement(result, ax=None):
    """Three panels against time (s), with the paper's steps 1-6 shaded and numbered:
    slip target - hub (rad/s) with and without engine harmonics, sleeve position (m),
    and cone and index torque (N m). ``ax``: three axes, or None for a new figure.
    Returns the axes."""
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    axes = list(np.ravel(ax))
    if len(axes) != 3:
        raise InputError("plot_engagement needs three axes", field="ax", value=len(axes))
    ax_s, ax_x, ax_t = axes
    base = result.baseline
    t, s = result.time_s, result.series
    with_h = "with harmonics" if result.info.get("harmonics", True) else "mean torque only"
    ax_s.plot(t, s["slip_rad_s"], lw=1.0, color="C0", label=f"slip, {with_h}")
    ax_x.plot(t, s["sleeve_position_m"], lw=1.0, color="C0", label=with_h)
    ax_t.plot(t, s["cone_torque_nm"], lw=1.0, color="C1", label=f"cone torque, {with_h}")
    ax_t.plot(t, s["index_torque_nm"], lw=1.0, color="C2", label=f"index torque, {with_h}")
    if base is not None:
        tb, sb = base.time_s, base.series
        ax_s.plot(tb, sb["slip_rad_s"], "--", lw=0.9, color="k",
                  label="slip, without harmonics")
        ax_x.plot(tb, sb["sleeve_position_m"], "--", lw=0.9, color="k",
                  label="without harmonics")
        ax_t.plot(tb, sb["cone_torque_nm"], "--", lw=0.8, color="C1", alpha=0.7,
                  label="cone torque, without harmonics")
        ax_t.plot(tb, sb["index_torque_nm"], "--", lw=0.8, color="C2", alpha=0.7,
                  label="index torque, without harmonics")
    for a in axes:
        a.axhline(0.0, color="0.75", lw=0.5, zorder=1)
    _mark_steps(axes, result.phases)
    ax_s.set_ylabel("slip target - hub (rad/s)")
    ax_x.set_ylabel("sleeve position (m)")
    ax_t.set_ylabel("torque (N m)")
    ax_t.set_xlabel("time (s)")
    info = result.info
    steps = "; ".join(f"{k + 1} {_STEP_SHORT.get(p['name'], p['name'])}"
                      for k, p in enumerate(result.phases))
    ax_s.set_title(f"{model_label(info.get('model'))}, {info.get('engine', '')}, gear "
                   f"{info.get('gear', '')} -> {info.get('target_gear', '')}, crank angle "
                   f"{info.get('crank_angle_rad', 0.0):.3g} rad\nsteps: {steps}",
                   fontsize=8, pad=14)
    for a in axes:
        _outside_legend(a)
    return axes


def _hist(ax, x, base_value, name, unit, color):
    from matplotlib.ticker import MaxNLocator

    x = np.asarray(x, dtype=float)
    counts, _, _ = ax.hist(x, bins=min(40, max(5, x.size // 10)), color=color, alpha=0.75,
                           histtype="stepfilled",
                           label="with harmonics")
    top = float(counts.max()) if counts.size else 1.0
    mean, p95 = float(np.mean(x)), float(np.percentile(x, 95))
    ax.vlines(mean, 0, top, colors="k", lw=1.2, label=f"mean {mean:.4g} {unit}")
    ax.vlines(p95, 0, top, colors="k", lw=1.0, linestyles=":", label=f"p95 {p95:.4g} {unit}")
    if base_value is not None:
        ax.vlines(base_value, 0, top, colors="C3", lw=1.6, linestyles="--",
                  label=f"without harmonics {base_value:.4g} {unit}")
    # headroom above the bars and lines holds the legend, so it covers nothing
    ax.set_ylim(0, 1.7 * top)
    ax.legend(fontsize=7, loc="upper center", ncol=2, frameon=False, columnspacing=1.0,
              handlelength=1.8)
    ax.xaxis.set_major_locator(MaxNLocator(6))
    ax.set_xlabel(f"{name} ({unit})")
    ax.set_ylabel("engagements")


def plot_monte_carlo(result, ax=None):
    """Histograms of synchronization time (s) and cone friction work (J) over the
    samples, with their mean and 95th percentile and the value without harmonics
    (``result.baseline``, if any) marked. ``ax``: two axes or None. Returns the axes."""
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    axes = list(np.ravel(ax))
    if len(axes) != 2:
        raise InputError("plot_monte_carlo needs two axes", field="ax", value=len(axes))
    b = result.baseline
    df = result.samples
    _hist(axes[0], df["sync_time_s"], None if b is None else b["sync_time_s"]["mean"],
          "synchronization time", "s", "C0")
    _hist(axes[1], df["friction_work_j"], None if b is None else b["friction_work_j"]["mean"],
          "cone friction work", "J", "C1")
    st, info = result.statistics, result.info
    axes[0].set_title(f"{model_label(info.get('model'))}, {info.get('engine', '')}, gear "
                      f"{info.get('gear', '')} -> {info.get('target_gear', '')}, "
                      f"{len(df)} engagements", fontsize=8)
    axes[1].set_title(f"P(premature unblock) = {st['premature_unblock_probability']:.3g}, "
                      f"P(clash) = {st['clash_probability']:.3g}", fontsize=8)
    return axes


def plot_ecdf(result, ax=None, metrics=("sync_time_s", "friction_work_j")):
    """Empirical distribution functions of ``metrics`` with harmonics (solid) and, on
    the same random inputs, without (dashed), one axis per metric; each side's p95
    marked. Returns the axes."""
    from matplotlib.ticker import MaxNLocator

    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(1, len(metrics), figsize=(5 * len(metrics), 3.6))
    axes = list(np.ravel(ax))
    if len(axes) != len(metrics):
        raise InputError(f"plot_ecdf needs {len(metrics)} axes", field="ax",
                         value=len(axes))
    sides = [("with harmonics", result.samples, "-")]
    if result.baseline_samples is not None:
        sides.append(("without harmonics", result.baseline_samples, "--"))
    for a, m in zip(axes, metrics, strict=True):
        if m not in result.samples.columns:
            raise InputError("not a sample column", field="metrics", value=m)
        for k, (label, tab, ls) in enumerate(sides):
            x = np.sort(np.abs(tab[m].to_numpy(float)) if m == "dog_contact_slip_rad_s"
                        else tab[m].to_numpy(float))
            y = np.arange(1, x.size + 1) / x.size
            a.step(x, y, where="post", ls=ls, color=f"C{k}", label=label)
            a.axvline(np.percentile(x, 95), color=f"C{k}", ls=":", lw=0.8)
        a.axhline(0.95, color="0.6", lw=0.6)
        a.xaxis.set_major_locator(MaxNLocator(5))
        a.set_xlabel(_label(m))
        a.set_ylabel("fraction of engagements")
        a.set_ylim(0, 1.02)
    axes[0].legend(fontsize=8, loc="lower right")
    return axes


def plot_sobol(table, ax=None, outputs=None, labels=None):
    """Sobol' first-order (S1) and total (ST) indices as grouped bars with their
    confidence intervals, one axis per output. ``table``: rows ``output``,
    ``parameter``, ``S1``, ``S1_conf``, ``ST``, ``ST_conf`` (see
    :class:`dctvib.findings.sync_ensemble.SyncEnsemble`); ``labels``: output ->
    panel title (default the output's name). Returns the axes."""
    outputs = list(outputs or dict.fromkeys(table["output"]))
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(len(outputs), 1, figsize=(9, 2.2 * len(outputs)),
                             sharex=True)
    axes = list(np.ravel(ax))
    if len(axes) != len(outputs):
        raise InputError(f"plot_sobol needs {len(outputs)} axes", field="ax",
                         value=len(axes))
    for a, out in zip(axes, outputs, strict=True):
        t = table[table["output"] == out]
        x = np.arange(len(t))
        a.bar(x - 0.2, t["S1"], 0.4, yerr=t["S1_conf"], label="first order S1",
              color="C0", capsize=2)
        a.bar(x + 0.2, t["ST"], 0.4, yerr=t["ST_conf"], label="total ST", color="C1",
              capsize=2)
        a.set_ylabel("Sobol' index", fontsize=8)
        a.set_title((labels or {}).get(out, _label(out)), fontsize=8, loc="left")
        a.set_xticks(x, list(t["parameter"]), rotation=60, ha="right", fontsize=7)
        a.axhline(0, color="0.5", lw=0.6)
    axes[0].legend(fontsize=8, ncol=2)
    return axes


def plot_map(result, ax=None, metric: str = "clash_probability"):
    """``metric`` of an engagement map against its first numeric coordinate, one line
    per combination of the other coordinates. Returns the axes."""
    table = result.table
    if metric not in table.columns:
        raise InputError("not a column of the map (" + ", ".join(map(str, table.columns))
                         + ")", field="metric", value=metric)
    coords = [c for c in result.info.get("coords", []) if c in table.columns]
    if not coords:
        raise InputError("the map names no coordinates", field="coords", value=coords)
    numeric = [c for c in coords if table[c].dtype.kind in "iuf"]
    x = numeric[0] if numeric else coords[0]
    others = [c for c in coords if c != x]
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7, 4))
    cats = list(table[x].unique())
    groups = table.groupby(others, sort=False) if others else [((), table)]
    for j, (key, g) in enumerate(groups):
        key = key if isinstance(key, tuple) else (key,)
        g = g.sort_values(x)
        xs = g[x].to_numpy() if x in numeric else np.array([cats.index(v) for v in g[x]])
        label = ", ".join(f"{c} = {v}" for c, v in zip(others, key, strict=True)) or metric
        ls = "--" if any(str(v) == "False" for v in key) else "-"
        ax.plot(xs, g[metric].to_numpy(), ls, marker="o", ms=3, color=f"C{j % 10}",
                label=label)
    if x not in numeric:
        ax.set_xticks(np.arange(len(cats)), [str(v) for v in cats])
    elif x == "gear":
        ax.set_xticks(sorted(table[x].unique()))
    ax.set_xlabel(_COORD_LABELS.get(x, x.replace("_", " ")))
    ax.set_ylabel(_label(metric))
    _outside_legend(ax)
    return ax
