"""Plots of slider-crank engines: torque against crank angle and order spectra."""

from __future__ import annotations

import numpy as np


def plot_crank_torque(result, axes=None, parts: bool = True):
    """Total (and gas, inertia) torque in N m against crank angle in deg from cylinder
    1's firing TDC. Returns the Axes."""
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(figsize=(7, 3.8))
    deg = np.degrees(result.crank_angle_rad)
    axes.plot(deg, result.torque_nm, color="k", lw=1.4, label="total")
    if parts:
        axes.plot(deg, result.gas_torque_nm, lw=0.9, label="gas")
        axes.plot(deg, result.inertia_torque_nm, lw=0.9, label="reciprocating inertia")
    axes.axhline(result.mean_torque_nm, color="0.5", ls="--", lw=0.8,
                 label=f"mean {result.mean_torque_nm:.4g} N m")
    axes.set_xlabel("crank angle from cylinder 1 firing TDC (deg)")
    axes.set_ylabel("torque (N m)")
    axes.set_title(f"{result.engine}, {result.speed_rad_s:g} rad/s")
    axes.legend(fontsize=8)
    axes.grid(alpha=0.3)
    return axes


def plot_spectrum(spectrum, axes=None, reference=None, max_order: float | None = None):
    """Bars of a_q / T_E0 against order (half orders included); ``reference`` an
    EngineModel (e.g. Table 2) drawn as markers. Returns the Axes."""
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(figsize=(7, 3.5))
    q = spectrum.orders
    keep = q <= (max_order if max_order is not None else q.max()) + 1e-12
    axes.bar(q[keep], spectrum.amplitude_ratio[keep], width=0.35, label=spectrum.engine)
    if reference is not None:
        axes.plot(reference.orders, reference.amplitudes, "rD", ms=5,
                  label=f"{reference.name} (Table 2)")
    axes.set_xlabel("order (per crankshaft revolution)")
    axes.set_ylabel("amplitude / mean torque (-)")
    axes.set_title(f"{spectrum.engine}: {spectrum.speed_rad_s:g} rad/s, "
                   f"{spectrum.mean_torque_nm:.4g} N m")
    axes.legend(fontsize=8)
    axes.grid(alpha=0.3)
    return axes


def plot_engine_summary(crank, spectrum, reference=None):
    """Torque against crank angle above the order spectrum. Returns the two Axes."""
    import matplotlib.pyplot as plt

    _, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6.5))
    plot_crank_torque(crank, axes=a1)
    plot_spectrum(spectrum, axes=a2, reference=reference)
    a1.figure.tight_layout()
    return a1, a2
