"""Reference periodic steady state by time integration (method ``"time"``).

The equation of motion of the (grounded) system with its coupling laws,

    J q'' + C q' + K_lin q + D_nl^T T_law(D_nl q, D_nl q') = b T_E(t),

(K_lin: K without the laws' springs; T_E: Eq. 19, or Eq. 15 with the mean torque) is
integrated with scipy's ``solve_ivp`` (DOP853, tight tolerances, numpy right-hand
side). Two ways to reach the steady state:

* ``shooting=True`` (default): after a few periods from the linear steady state,
  Newton's method on the initial state, ``y0 <- y0 - (M - I)^-1 (y(T) - y0)``, with
  the monodromy matrix M from the variational equations integrated alongside;
* ``shooting=False``: plain integration, period after period, until successive
  periods agree (the estimated remaining error ``d_k rho / (1 - rho)``, with
  ``rho = d_k / d_(k-1)`` the contraction of the period-to-period differences
  ``d_k``, estimated over windows of 10 periods, is below tolerance).

Either way the last two periods are compared, and the final period is sampled and
Fourier-transformed so that its peak-to-peak values are computed exactly as for the
harmonic balance.
"""

from __future__ import annotations

import numpy as np

from ...errors import ConvergenceError, SolverError
from .condensation import NonlinearSystem, linear_part
from .fourier import peak_to_peak
from .result import PeriodicResponse
from .stability import floquet_multipliers, is_stable

__all__ = ["periodic_by_time_integration", "equation_of_motion", "MAX_STEPS_PER_PERIOD"]

#: The most steps a period the explicit integrator is allowed: beyond it a run takes
#: hours (``stages = [1e-30, 1e30]`` needed about 1e13) and is refused before it starts.
MAX_STEPS_PER_PERIOD = 200_000
#: DOP853's stability limit, |h lambda| (its region reaches about 6 on the real axis).
_STABILITY_LIMIT = 6.0


def equation_of_motion(ns: NonlinearSystem, forcing: dict[int, complex], omega: float):
    """The first-order right-hand side ``f(t, y)`` (y = [q, q'], rad and rad/s), vectorised
    over columns of ``y``, and its Jacobian ``A(t, y)`` (2n x 2n)."""
    n = ns.n
    Jinv = np.linalg.inv(ns.J)
    JB = Jinv @ ns.b
    JKl = Jinv @ ns.K_linear
    JC = Jinv @ ns.C
    JD = Jinv @ ns.D_nl.T
    hs = np.array(sorted(forcing), float)
    Fs = np.array([forcing[h] for h in sorted(forcing)], complex)

    def torque_e(t):
        return np.real(np.exp(1j * omega * np.multiply.outer(t, hs)) @ Fs)

    def rhs(t, y):
        q, v = y[:n], y[n:]
        s = ns.D_nl @ q
        sd = ns.D_nl @ v
        law = ns.law_torque(s, sd)
        a = JB[:, None] * torque_e(t) - JKl @ q - JC @ v - JD @ law if y.ndim == 2 else (
            JB * torque_e(t) - JKl @ q - JC @ v - JD @ law)
        return np.concatenate([v, a], axis=0)

    def jac(t, y):
        q, v = y[:n], y[n:]
        k, c = ns.law_derivatives(ns.D_nl @ q, ns.D_nl @ v)
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -JKl - JD @ (k[:, None] * ns.D_nl)
        A[n:, n:] = -JC - JD @ (c[:, None] * ns.D_nl)
        return A

    return rhs, jac


def _integrate(fun, y0, t0, T, rtol, atol, t_eval=None):
    from scipy.integrate import solve_ivp  # on first use: a second of imports

    sol = solve_ivp(fun, (t0, t0 + T), y0, method="DOP853", rtol=rtol, atol=atol,
                    t_eval=t_eval)
    if not sol.success:
        raise SolverError(f"time integration failed: {sol.message}", field="time",
                          value=t0)
    return sol


def _stiffest_tangent(ns: NonlinearSystem, twist_scale, rate_scale):
    """The largest tangent stiffness (N m/rad) and damping (N m s/rad) of each law over
    twists from 1e-6 to 1 rad and up to 4 times the linear response (``twist_scale``,
    rad), either sign, at rates up to 4 times ``rate_scale`` (rad/s)."""
    grid = np.concatenate([[0.0], np.geomspace(1e-6, 1.0, 25), [0.5, 1.0, 2.0, 4.0]])
    k_max, c_max = np.zeros(ns.m), np.zeros(ns.m)
    for sign in (-1.0, 1.0):
        s = sign * np.concatenate([grid[:26], grid[26:] * twist_scale])
        for rate in (0.0, rate_scale, -rate_scale, 4.0 * rate_scale, -4.0 * rate_scale):
            k, c = ns.law_derivatives(np.tile(s, (ns.m, 1)), np.full((ns.m, s.size), rate))
            k_max = np.maximum(k_max, np.nanmax(np.abs(k), axis=1))
            c_max = np.maximum(c_max, np.nanmax(np.abs(c), axis=1))
    return k_max, c_max


def _check_step_count(ns: NonlinearSystem, T: float, twist_scale, rate_scale) -> None:
    """Refuse a system whose stiffest mode would make the explicit integration take more
    than :data:`MAX_STEPS_PER_PERIOD` steps a period (period ``T``, s): the number of
    steps is at least ``|lambda|_max T / 6``, lambda the eigenvalues of the first-order
    system with each law at its stiffest tangent (:func:`_stiffest_tangent`)."""
    if not ns.m:
        return
    k_max, c_max = _stiffest_tangent(ns, twist_scale, rate_scale)
    n = ns.n
    K = ns.K_linear + ns.D_nl.T @ (k_max[:, None] * ns.D_nl)
    C = ns.C + ns.D_nl.T @ (c_max[:, None] * ns.D_nl)
    with np.errstate(all="ignore"):
        Jinv = np.linalg.inv(ns.J)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Jinv @ K, -Jinv @ C]])
        lam = np.abs(np.linalg.eigvals(A)).max() if np.all(np.isfinite(A)) else np.inf
    steps = lam * T / _STABILITY_LIMIT
    if not steps <= MAX_STEPS_PER_PERIOD:
        i = int(np.argmax(k_max))
        raise SolverError(
            f"the law's stiffest tangent (N m/rad) would make the time integration take "
            f"about {steps:.3g} steps a period (stiffest mode |lambda| = {lam:.3g} 1/s; at "
            f"most {MAX_STEPS_PER_PERIOD:g} are allowed, hours beyond): give stiffnesses "
            "closer to the powertrain's", field=f"{ns.couplings[i]} stiffness",
            value=float(k_max[i]))


def _norm(y, n, scale):
    return float(max(np.abs(y[:n]).max() / scale[0], np.abs(y[n:]).max() / scale[1]))


def periodic_by_time_integration(ns: NonlinearSystem, forcing: dict[int, complex],
                                 omega: float, speed: float, *, subharmonic: int = 1,
                                 shooting: bool = True, rtol: float = 1e-11,
                                 tol: float = 1e-9, transient_periods: int = 5,
                                 max_periods: int = 5000, n_samples: int = 2048,
                                 meta: dict | None = None, progress=None
                                 ) -> PeriodicResponse:
    """Periodic steady state by time integration (module docstring).

    Parameters
    ----------
    ns : NonlinearSystem
    forcing : dict
        Harmonic number -> complex torque amplitude, N m (``T_E = Re sum F_h e^{ihwt}``).
    omega : float
        Base frequency, rad/s (period ``2 pi / omega`` s).
    speed : float
        Engine speed, rad/s (for the result and messages).
    shooting : bool
        Newton shooting (True) or plain integration until periods agree (False).
    rtol : float
        Integrator relative tolerance (absolute tolerance scaled from the linear
        response).
    tol : float
        Acceptance of periodicity: relative state mismatch over one period.
    n_samples : int
        Samples of the final period (its harmonics up to ``n_samples/2 - 1``).
    progress : callable, optional
        ``progress(done, None, note)`` after each period integrated (``done`` periods; a
        shooting period with its variational equations counts as one): no total, since
        the number of Newton iterations or periods is not known beforehand; ``note``
        says the stage and the last period mismatch.

    Raises
    ------
    ConvergenceError
        If no periodic state is reached within ``max_periods`` periods (plain) or 30
        Newton iterations (shooting).
    """
    n = ns.n
    T = 2.0 * np.pi / omega
    lp = linear_part(ns, omega, max(forcing), forcing)
    h = np.arange(lp.X0.shape[0])
    q0 = np.real(lp.X0.sum(axis=0))
    v0 = np.real((1j * h[:, None] * omega * lp.X0).sum(axis=0))
    scale = (max(np.abs(lp.X0).sum(axis=0).max(), 1e-12),
             max(np.abs(1j * h[:, None] * omega * lp.X0).sum(axis=0).max(), 1e-12))
    atol = np.concatenate([np.full(n, scale[0]), np.full(n, scale[1])]) * rtol
    _check_step_count(ns, T, scale[0], scale[1])
    rhs, jac = equation_of_motion(ns, forcing, omega)
    y = np.concatenate([q0, v0])
    periods = 0
    done = [0]  # periods integrated, shooting's included (``periods`` counts plain ones)

    def report(note: str) -> None:
        done[0] += 1
        if progress is not None:
            progress(done[0], None, note)

    for _ in range(transient_periods):
        y = _integrate(rhs, y, 0.0, T, rtol, atol).y[:, -1]
        periods += 1
        report(f"transient, {transient_periods} periods")
    monod = None
    if shooting:
        def var_rhs(t, z):
            yy = z[:2 * n]
            Phi = z[2 * n:].reshape(2 * n, 2 * n)
            return np.concatenate([rhs(t, yy), (jac(t, yy) @ Phi).ravel()])

        atol_v = np.concatenate([atol, np.full(4 * n * n, rtol)])
        for it in range(31):
            z = _integrate(var_rhs, np.concatenate([y, np.eye(2 * n).ravel()]), 0.0, T,
                           rtol, atol_v).y[:, -1]
            yT, monod = z[:2 * n], z[2 * n:].reshape(2 * n, 2 * n)
            mismatch = _norm(yT - y, n, scale)
            report(f"Newton iteration {it + 1}, period mismatch {mismatch:.2g}, "
                   f"tolerance {tol:.2g}")
            if mismatch <= tol:
                y = yT
                break
            if it == 30:
                raise ConvergenceError(
                    f"shooting did not converge at engine speed {speed:g} rad/s: relative "
                    f"period mismatch {mismatch:.3g}", field="speed", value=speed,
                    residual=mismatch)
            y = y - np.linalg.solve(monod - np.eye(2 * n), yT - y)
    else:
        hist: list[float] = []
        while True:
            yT = _integrate(rhs, y, 0.0, T, rtol, atol).y[:, -1]
            periods += 1
            hist.append(_norm(yT - y, n, scale))
            report(f"period mismatch {hist[-1]:.2g}, tolerance {tol:.2g}")
            y = yT
            if len(hist) >= 20:
                # contraction per period over a window (robust to complex multipliers)
                recent, older = max(hist[-10:]), max(hist[-20:-10])
                rho = (recent / older) ** 0.1 if older > 0 else 0.0
                if recent <= 1e-3 * tol or (rho < 1 and recent * rho / (1 - rho) <= tol):
                    break
            if periods >= max_periods:
                raise ConvergenceError(
                    f"time integration did not reach a periodic state at engine speed "
                    f"{speed:g} rad/s within {max_periods} periods (period-to-period "
                    f"mismatch {hist[-1]:.3g})", field="speed", value=speed,
                    residual=hist[-1])
    # final period, sampled; then one more period to confirm periodicity
    t_eval = T * np.arange(n_samples) / n_samples
    sol = _integrate(rhs, y, 0.0, T, rtol, atol, t_eval=np.append(t_eval, T))
    Y = sol.y[:, :-1]
    residual = _norm(sol.y[:, -1] - y, n, scale)
    if residual > 10 * tol:
        raise ConvergenceError(f"time integration: successive periods differ by "
                               f"{residual:.3g} at engine speed {speed:g} rad/s",
                               field="speed", value=speed, residual=residual)
    acc = rhs(t_eval, Y)[n:]
    Hs = n_samples // 2 - 1

    def harm(x):
        c = np.fft.rfft(x, axis=-1) / n_samples
        c[..., 1:] *= 2.0
        return c[..., :Hs + 1]

    Xq, Xv, Xa = harm(Y[:n]), harm(Y[n:]), harm(acc)
    S = harm(ns.D_nl @ Y[:n]) if ns.m else np.zeros((0, Hs + 1), complex)
    if monod is not None:
        mu = np.linalg.eigvals(monod)
        mu = mu[np.argsort(-np.abs(mu))]
    else:
        mu = floquet_multipliers(ns, omega, S)
    return PeriodicResponse(
        dofs=ns.dofs, labels=ns.labels, speed_rad_s=float(speed),
        base_frequency_rad_s=float(omega), subharmonic=int(subharmonic), method="time",
        harmonics=Hs, residual=float(residual), stable=is_stable(mu),
        floquet_multipliers=mu, angle_harmonics=Xq, velocity_harmonics=Xv,
        acceleration_harmonics=Xa, angle_p2p_rad=peak_to_peak(Xq),
        velocity_p2p_rad_s=peak_to_peak(Xv), acceleration_p2p_rad_s2=peak_to_peak(Xa),
        couplings=ns.couplings, twist_harmonics=S, laws=ns.laws, harmonic_change=0.0,
        meta=dict(meta or {}, periods_integrated=periods))
