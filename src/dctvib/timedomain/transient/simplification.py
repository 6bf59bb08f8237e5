"""Does the simplified (vehicle grounded) model hold? Paper Eqs. 16-19 against Eqs. 1-13, 15.

The paper replaces the full powertrain by the fixed-free model (Eqs. 16-18) driven only by
the oscillating engine torque (Eq. 19), arguing that when the mean engine torque balances
the vehicle's resistance the vehicle inertia acts as ground. This module tests that:

1. Operating point: engine speed Omega (default 100 rad/s) in the chosen gear, the road
   incline solved with :meth:`RoadLoad.balance_incline` so that the mean engine torque
   reflected to the wheel equals T_V (Eq. 13) at the wheel speed.
2. Simulate the full model (Eqs. 1-13, 15, time form) from the steady, pre-wound state long
   enough for the start-up transients to die (the slowest oscillatory mode, about 2 Hz at
   13 % damping, decays as exp(-1.6 t / s)).
3. Remove the mean motion and fit, by least squares over an integer number of fundamental
   periods at the end, the complex amplitude Z_k of every engine order of element 4 (the
   synchronizer), with ``x(t) = c0 + c1 t + c2 t^2 + sum_k Im(Z_k exp(i n_k Omega t))``.
4. Compare with the linear steady state of the grounded model
   (:func:`dctvib.linear.steady_state.steady_state` on the grounded preset), and with
   the full model's own linear steady state (a direct solve of
   ``(K - w^2 J + i w (C + dT_V/dw e6 e6^T)) X = b F`` including the linearised drag),
   which separates the simplification error from the numerical one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...deprecation import renamed
from ...errors import InputError
from ...excitation import RoadLoad
from ...excitation import engine as engine_preset
from ...parameters import DEFAULT_SET
from ...presets import powertrain
from ...results.figure import returns_figure
from .integrate import simulate
from .scenario import operating_point, powertrain_loads

__all__ = ["SimplificationCheck", "simplification_check", "fit_orders", "direct_response",
           "SIMPLIFICATION_TOL", "NUMERICAL_TOL"]

#: Acceptance of |Z_full,simulated - Z_grounded| / |Z_grounded| per order. What separates the
#: models is the vehicle's motion relative to the final drive, |X6 / X5B| =
#: |z5 / (J6 w^2 - z5)| with z5 = K5 + i w C5: about 1e-3 at 2 x 100 rad/s (5e-4 at order 4)
#: for the shipped parameters, of which element 4 feels 5-9 %, i.e. 3e-5 to 7e-5. The
#: tolerance is that bound, 1e-3: a factor of 14 above the observed difference, while an
#: amplitude error of 0.1 % or a phase error of 1 mrad (order, sign or scaling mistakes
#: are far larger) would fail.
SIMPLIFICATION_TOL = 1e-3

#: Acceptance of |Z_simulated - Z_full,linear| / |Z_full,linear|: the integration (rtol 1e-10)
#: and the fit (transients decayed to about 1e-7) are good to about 1e-6.
NUMERICAL_TOL = 1e-5


@dataclass(frozen=True)
class SimplificationCheck:
    """Per-order comparison of the full model's steady oscillation with the grounded model.

    Attributes
    ----------
    model : str
    gear : int
    mean_torque_nm, engine_speed_rad_s, wheel_speed_rad_s, incline_rad : float
        The balanced operating point (incline solved for the balance).
    orders : ndarray, shape (K,)
        Engine orders n_k.
    omega_rad_s : ndarray, shape (K,)
        Excitation frequencies n_k Omega, rad/s.
    simulated, full_linear, grounded : ndarray, shape (K,), complex
        Complex amplitudes (rad) of element 4: fitted from the simulation, the full model's
        linear steady state, the grounded model's linear steady state.
    fit_window_s : tuple of float
        Start and end of the fit window, s.
    fit_residual_rad : float
        RMS residual of the least-squares fit, rad.
    duration_s : float
        Simulated time, s.
    solver : dict
        Integrator statistics.
    vehicle_ratio : ndarray, shape (K,), complex
        X_6 / X_5B of the full model's linear steady state: how far the vehicle follows the
        final drive at each order (0 would make the grounded model exact).
    result : TransientResult or None
        The simulation itself (for plots).
    """

    model: str
    gear: int
    mean_torque_nm: float
    engine_speed_rad_s: float
    wheel_speed_rad_s: float
    incline_rad: float
    orders: np.ndarray
    omega_rad_s: np.ndarray
    simulated: np.ndarray
    full_linear: np.ndarray
    grounded: np.ndarray
    fit_window_s: tuple[float, float]
    fit_residual_rad: float
    duration_s: float
    solver: dict = field(default_factory=dict)
    vehicle_ratio: np.ndarray = field(default_factory=lambda: np.zeros(0, complex))
    result: Any = field(default=None, compare=False, repr=False)

    @property
    def simplification_error(self) -> np.ndarray:
        """|Z_simulated - Z_grounded| / |Z_grounded| per order (-)."""
        return np.abs(self.simulated - self.grounded) / np.abs(self.grounded)

    @property
    def numerical_error(self) -> np.ndarray:
        """|Z_simulated - Z_full,linear| / |Z_full,linear| per order (-)."""
        return np.abs(self.simulated - self.full_linear) / np.abs(self.full_linear)

    @property
    def predicted_simplification_error(self) -> np.ndarray:
        """|Z_full,linear - Z_grounded| / |Z_grounded| per order (-), exact linear theory."""
        return np.abs(self.full_linear - self.grounded) / np.abs(self.grounded)

    def passes(self, tol: float = SIMPLIFICATION_TOL,
               numerical_tol: float = NUMERICAL_TOL) -> bool:
        """True if every order is within ``tol`` of the grounded model and within
        ``numerical_tol`` of the full model's linear steady state."""
        return bool(np.all(self.simplification_error <= tol)
                    and np.all(self.numerical_error <= numerical_tol))

    def to_dataframe(self):
        """One row per order: amplitudes (rad), phases (rad) and relative differences."""
        import pandas as pd

        return pd.DataFrame({
            "model": self.model, "order": self.orders,
            "frequency_rad_s": self.omega_rad_s,
            "frequency_hz": self.omega_rad_s / (2 * np.pi),
            "simulated_amplitude_rad": np.abs(self.simulated),
            "simulated_phase_rad": np.angle(self.simulated),
            "full_linear_amplitude_rad": np.abs(self.full_linear),
            "grounded_amplitude_rad": np.abs(self.grounded),
            "grounded_phase_rad": np.angle(self.grounded),
            "simulated_vs_grounded_rel": self.simplification_error,
            "full_linear_vs_grounded_rel": self.predicted_simplification_error,
            "simulated_vs_full_linear_rel": self.numerical_error,
            "vehicle_to_final_drive_ratio": np.abs(self.vehicle_ratio),
        })

    @returns_figure
    def plot(self, axes=None):
        """Element 4 over the last fundamental periods: simulated vs the grounded model."""
        from ...plotting.transient import plot_simplification

        return plot_simplification(self, axes=axes)


def fit_orders(t, x, omegas) -> tuple[np.ndarray, float]:
    """Least-squares complex amplitudes Z_k (units of x) of ``x(t)`` at ``omegas`` (rad/s).

    Model: ``x = c0 + c1 s + c2 s^2 + sum_k (a_k sin(w_k t) + b_k cos(w_k t))`` with
    ``s = t - mean(t)`` absorbing the mean motion; ``Z_k = a_k + i b_k`` so that the
    order-k part is ``Im(Z_k exp(i w_k t))``. Returns (Z, RMS residual).
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    w = np.asarray(omegas, dtype=float)
    s = t - t.mean()
    span = max(np.ptp(t), 1e-300)
    cols = [np.ones_like(t), s / span, (s / span) ** 2]
    for wk in w:
        cols += [np.sin(wk * t), np.cos(wk * t)]
    A = np.stack(cols, axis=1)
    coef, *_ = np.linalg.lstsq(A, x, rcond=None)
    resid = x - A @ coef
    Z = coef[3::2] + 1j * coef[4::2]
    return Z, float(np.sqrt(np.mean(resid ** 2)))


def direct_response(system, b, F, omegas, extra_damping=None) -> np.ndarray:
    """Linear steady-state phasors X (rad), shape (K, n): one batched solve of
    ``(K - w^2 J + i w C') X_k = b F_k`` (N m, rad/s); ``C' = C + extra_damping``."""
    w = np.asarray(omegas, dtype=float)[:, None, None]
    C = system.C if extra_damping is None else system.C + extra_damping
    Z = system.K - w ** 2 * system.J + 1j * w * C
    rhs = np.asarray(F, dtype=complex)[:, None] * np.asarray(b, dtype=float)[None, :]
    return np.linalg.solve(Z, rhs[..., None])[..., 0]


@renamed(mean_torque="torque")
def simplification_check(model: str = "single", params=DEFAULT_SET, gear: int = 4,
                         engine="inline4", *, speed: float | str = 100.0,
                         torque: float = 100.0, duration: float = 10.0,
                         fit_time: float = 1.0, rtol: float = 1e-10,
                         atol: float = 1e-10) -> SimplificationCheck:
    """Run the check at the balanced operating point (see module docstring).

    ``speed``, ``torque`` and what follows are keyword-only (torque came before speed in
    dctvib 0.1; ``mean_torque=`` is the deprecated spelling).

    Parameters
    ----------
    model : {"single", "dual"}
    params : str or Path
        Parameter set.
    gear : int
        Engaged gear.
    engine : str or EngineModel
        Engine (default the inline 4 of Table 2).
    speed : float or str
        Engine speed Omega, rad/s (or ``"3000rpm"``); the incline is solved so that the
        load balances.
    torque : float
        T_E0, N m.
    duration : float
        Simulated time, s (long enough for the transients to die).
    fit_time : float
        Length of the fit window at the end, s (rounded down to whole fundamental periods).
    rtol, atol : float
        Integrator tolerances.
    """
    eng = engine_preset(engine)
    pt = powertrain(model, params, gear)
    grd = powertrain(model, params, gear, vehicle="grounded")
    road = RoadLoad.from_parameters(pt.parameters)
    op = operating_point(pt, speed=speed, torque=torque, road=road, balance="incline")
    loads = powertrain_loads(pt, eng, speed=speed, torque=torque, incline=op.incline,
                             road=road)
    period = 2 * math.pi / (eng.fundamental_order() * op.engine_speed)
    n_per = int(math.floor(fit_time / period + 1e-9))
    if n_per < 1 or n_per * period >= duration:
        raise InputError("the fit window must hold at least one fundamental period and be "
                         "shorter than the run", field="fit_time", value=fit_time)
    # 32 samples per period of the highest order are plenty for the fit and the plots
    dt = 2 * math.pi / (float(np.max(eng.orders)) * op.engine_speed) / 32
    res = simulate(pt.system, loads, duration, initial="steady", rtol=rtol, atol=atol,
                   sample_interval=dt)
    t_from = duration - n_per * period
    # the samples of the window; one period's end sample would be counted twice
    mask = (res.time_s >= t_from - 1e-12) & (res.time_s < duration - 1e-12 * duration)
    roles = pt.roles
    hub = roles.synchronizer().hub
    i4 = res.dof(hub)
    w = eng.orders * op.engine_speed
    Z, resid = fit_orders(res.time_s[mask], res.angle_rad[mask, i4], w)

    F = eng.complex_amplitudes(torque)
    s = pt.system
    iv = s.dofs.index(roles.vehicle)
    extra = np.zeros((s.n, s.n))
    extra[iv, iv] = road.dtorque_dspeed(op.wheel_speed)
    b = s.B[:, s.input_index(roles.engine_input)]
    X_full = direct_response(s, b, F, w, extra)
    full = X_full[:, s.dofs.index(hub)]
    ratio = X_full[:, iv] / X_full[:, s.dofs.index(_vehicle_neighbour(pt.network,
                                                                        roles.vehicle))]
    grounded = _grounded_reference(grd.system, eng, op.engine_speed, torque, hub)
    return SimplificationCheck(
        model=pt.transmission.value, gear=int(gear), mean_torque_nm=float(torque),
        engine_speed_rad_s=op.engine_speed, wheel_speed_rad_s=op.wheel_speed,
        incline_rad=op.incline, orders=eng.orders.astype(float), omega_rad_s=w,
        simulated=Z, full_linear=full, grounded=grounded,
        fit_window_s=(float(t_from), float(duration)), fit_residual_rad=resid,
        duration_s=float(duration), solver=res.stats.as_dict(), vehicle_ratio=ratio,
        result=res)


def _vehicle_neighbour(network, vehicle: str) -> str:
    """The node the vehicle's shaft connects to (the paper's final drive, element 5B)."""
    for c in network.couplings:
        if vehicle in (c.a, c.b) and c.b is not None:
            return c.b if c.a == vehicle else c.a
    from ...errors import ModelError

    raise ModelError("no shaft connects the vehicle", field="roles.vehicle", value=vehicle)


def _grounded_reference(system, eng, speed, torque, hub: str) -> np.ndarray:
    """The synchronizer hub's phasors (rad; the paper's element 4) of the grounded
    model's linear steady state (Eq. 19)."""
    from ...linear.steady_state import steady_state

    r = steady_state(system, eng, speed, torque)
    return np.asarray(r.angle_rad)[:, system.dofs.index(hub)]
