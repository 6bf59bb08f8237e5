"""Typed result of a periodic steady state (harmonic balance or time integration)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .fourier import samples

__all__ = ["PeriodicResponse"]


@dataclass(frozen=True)
class PeriodicResponse:
    """The periodic steady state of a powertrain with nonlinear couplings at one speed.

    Attributes
    ----------
    dofs, labels : tuple of str
        DOF names and the paper's element numbers.
    speed_rad_s : float
        Engine speed Omega, rad/s.
    base_frequency_rad_s : float
        Base frequency w of the periodic solution, rad/s (engine fundamental order x
        Omega / subharmonic); the period is ``2 pi / w`` s.
    subharmonic : int
        The period as a multiple of the excitation's fundamental period.
    method : str
        ``"hbm"`` (harmonic balance) or ``"time"`` (time integration).
    harmonics : int
        Number of harmonics H of the base frequency held (HBM: the converged value).
    residual : float
        HBM: max-norm of the balance residual relative to the twist amplitude; time:
        relative mismatch of the state after one period.
    stable : bool
        Asymptotic stability (all Floquet multipliers inside the unit circle).
    floquet_multipliers : ndarray, complex
        The multipliers, sorted by decreasing modulus.
    angle_harmonics : ndarray, complex, shape (n, H+1)
        ``q_k(t) = Re sum_h X_kh e^{i h w t}``, rad.
    velocity_harmonics, acceleration_harmonics : ndarray, complex, shape (n, H+1)
        The same for the velocity (rad/s) and acceleration (rad/s^2).
    angle_p2p_rad, velocity_p2p_rad_s, acceleration_p2p_rad_s2 : ndarray, shape (n,)
        Peak-to-peak values over a period per DOF.
    couplings : tuple of str
        Names of the nonlinear couplings.
    twist_harmonics : ndarray, complex, shape (m, H+1)
        Their twists (rad), same convention.
    laws : tuple
        Their laws (for torque histories and loops).
    harmonic_change : float
        Relative change of the result on the last increase of H (HBM), else 0.
    meta : dict
        Description (model, gear, damper, torque ...).
    """

    dofs: tuple
    labels: tuple
    speed_rad_s: float
    base_frequency_rad_s: float
    subharmonic: int
    method: str
    harmonics: int
    residual: float
    stable: bool
    floquet_multipliers: np.ndarray
    angle_harmonics: np.ndarray
    velocity_harmonics: np.ndarray
    acceleration_harmonics: np.ndarray
    angle_p2p_rad: np.ndarray
    velocity_p2p_rad_s: np.ndarray
    acceleration_p2p_rad_s2: np.ndarray
    couplings: tuple = ()
    twist_harmonics: np.ndarray = field(default_factory=lambda: np.zeros((0, 1), complex))
    laws: tuple = ()
    harmonic_change: float = 0.0
    meta: dict = field(default_factory=dict)

    @property
    def period_s(self) -> float:
        """Period of the solution, s."""
        return 2.0 * np.pi / self.base_frequency_rad_s

    def dof(self, name: str) -> int:
        """Index of DOF ``name`` (also accepts an element label such as ``"4"``)."""
        if name in self.dofs:
            return self.dofs.index(name)
        if name in self.labels:
            return self.labels.index(name)
        from ...errors import InputError

        raise InputError(f"unknown degree of freedom (known: {', '.join(self.dofs)})",
                         field="dof", value=name)

    def time_history(self, n_points: int = 512):
        """One period sampled at ``n_points``: (time_s, angle_rad, velocity_rad_s,
        acceleration_rad_s2), the last three of shape (n, n_points)."""
        t = self.period_s * np.arange(n_points) / n_points
        return (t, samples(self.angle_harmonics, n_points),
                samples(self.velocity_harmonics, n_points),
                samples(self.acceleration_harmonics, n_points))

    def coupling_history(self, name: str | None = None, n_points: int = 512):
        """Twist (rad), twist rate (rad/s) and law torque (N m) of a nonlinear coupling
        over one period (default: the first one)."""
        i = 0 if name is None else self.couplings.index(name)
        H = self.twist_harmonics.shape[-1] - 1
        s = samples(self.twist_harmonics[i], n_points)
        v = samples(1j * np.arange(H + 1) * self.base_frequency_rad_s
                    * self.twist_harmonics[i], n_points)
        return s, v, self.laws[i].torque(s, v)

    def to_dataframe(self):
        """One row per DOF: dof, element, angle_p2p_rad, velocity_p2p_rad_s,
        acceleration_p2p_rad_s2, and speed_rad_s, method, harmonics, residual, stable."""
        import pandas as pd

        return pd.DataFrame({
            "dof": list(self.dofs), "element": list(self.labels),
            "angle_p2p_rad": self.angle_p2p_rad, "velocity_p2p_rad_s": self.velocity_p2p_rad_s,
            "acceleration_p2p_rad_s2": self.acceleration_p2p_rad_s2,
            "speed_rad_s": self.speed_rad_s, "method": self.method,
            "harmonics": self.harmonics, "residual": self.residual, "stable": self.stable,
        })

    def time_dataframe(self, n_points: int = 512):
        """One period as columns time_s, <dof>_angle_rad, <dof>_velocity_rad_s,
        <dof>_acceleration_rad_s2."""
        import pandas as pd

        t, q, v, a = self.time_history(n_points)
        data = {"time_s": t}
        for k, d in enumerate(self.dofs):
            data[f"{d}_angle_rad"] = q[k]
            data[f"{d}_velocity_rad_s"] = v[k]
            data[f"{d}_acceleration_rad_s2"] = a[k]
        return pd.DataFrame(data)

    def plot(self, dof: str = "synchronizer", axes=None):
        """Angle, velocity and acceleration of ``dof`` over one period."""
        from ...plotting.nonlinear import plot_periodic_response

        return plot_periodic_response(self, dof=dof, axes=axes)
