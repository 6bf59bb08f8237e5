"""Pseudo-arc-length continuation of the periodic response over engine speed.

The harmonic balance ``Phi(U, Omega) = 0`` (:mod:`.balance`; base frequency
``w = g Omega / nu``) is followed along its solution curve in the scaled variables
``x = U / u_s`` (rad / rad) and ``p = Omega / Omega_s``:

* tangent ``t`` from ``[dPhi/dU  dPhi/dOmega] t = 0`` (normalised, oriented like the
  previous one), so turning points (folds, ``dOmega/ds = 0``) are passed;
* predictor ``y + ds t``; corrector: Newton on ``Phi = 0`` with the pseudo-arc-length
  condition ``t . (y - y_pred) = 0``, both with the exact Jacobian;
* step ``ds`` adapted to the corrector's iteration count.

Each point's stability comes from its Floquet multipliers (:mod:`.stability`); a
change of stability at a fold marks where a speed sweep jumps to another branch.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from ...deprecation import renamed
from ...errors import ConvergenceError, InputError
from ...excitation import engine as get_engine
from ...results.result_repr import result_repr, result_repr_html
from .balance import evaluate_balance
from .condensation import linear_part, nonlinear_system
from .fourier import basis, peak_to_peak, to_complex
from .mean_torque import resolve_include_mean
from .solver import Solution, converge_harmonics, newton_solve, physical_harmonics, solve_fixed
from .speed_forcing import speed_forcing
from .stability import floquet_multipliers
from .threads import with_single_blas_thread

__all__ = ["SpeedSweepResult", "continue_speed", "linear_speed_curve"]


@dataclass(frozen=True)
class SpeedSweepResult:
    """A response curve over engine speed, possibly folded (several solutions per speed).

    Attributes
    ----------
    dofs, labels : tuple of str
        DOF names and the paper's element numbers.
    speed_rad_s : ndarray, shape (P,)
        Engine speed of each point along the curve, rad/s (not monotonic at folds).
    angle_p2p_rad, velocity_p2p_rad_s, acceleration_p2p_rad_s2 : ndarray, shape (P, n)
        Peak-to-peak values of every DOF.
    stable : ndarray of bool, shape (P,)
        Floquet stability of each point.
    floquet_max_modulus : ndarray, shape (P,)
        Largest Floquet multiplier modulus (< 1: stable).
    turning_points : tuple of int
        Indices of points next to a fold (where dOmega/ds changes sign).
    harmonics : int
        H used along the curve.
    max_residual : float
        Largest relative balance residual along the curve.
    method : str
        ``"hbm-continuation"``.
    linear_speed_rad_s, linear_angle_p2p_rad, linear_acceleration_p2p_rad_s2 : ndarray
        The linear damper's response on an even speed grid (shape (L,) and (L, n)).
    twist_harmonics : ndarray, complex, shape (P, m, H+1)
        Twist harmonics of the nonlinear couplings at each point (rad), as in
        :class:`.result.PeriodicResponse` (starting points for further analysis).
    angle_harmonics : ndarray, complex, shape (P, n, H+1)
        Angle harmonics of every DOF at each point, rad.
    meta : dict
    """

    __repr__ = result_repr
    _repr_html_ = result_repr_html

    dofs: tuple
    labels: tuple
    speed_rad_s: np.ndarray
    angle_p2p_rad: np.ndarray
    velocity_p2p_rad_s: np.ndarray
    acceleration_p2p_rad_s2: np.ndarray
    stable: np.ndarray
    floquet_max_modulus: np.ndarray
    turning_points: tuple
    harmonics: int
    max_residual: float
    method: str = "hbm-continuation"
    linear_speed_rad_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    linear_angle_p2p_rad: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    linear_acceleration_p2p_rad_s2: np.ndarray = field(
        default_factory=lambda: np.zeros((0, 0)))
    twist_harmonics: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 1), complex))
    angle_harmonics: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 1), complex))
    meta: dict = field(default_factory=dict)

    def dof(self, name: str) -> int:
        """Index of DOF ``name`` (or element label such as ``"4"``)."""
        if name in self.dofs:
            return self.dofs.index(name)
        if name in self.labels:
            return self.labels.index(name)
        raise InputError(f"unknown degree of freedom (known: {', '.join(self.dofs)})",
                         field="dof", value=name)

    @property
    def coexisting(self) -> bool:
        """True if the curve folds: several periodic solutions at some speeds."""
        return bool(self.turning_points)

    def to_dataframe(self, dof: str = "synchronizer"):
        """One row per curve point for ``dof``: point, speed_rad_s, angle_p2p_rad,
        velocity_p2p_rad_s, acceleration_p2p_rad_s2, stable, floquet_max_modulus,
        turning_point."""
        import pandas as pd

        k = self.dof(dof)
        tp = np.zeros(len(self.speed_rad_s), bool)
        tp[list(self.turning_points)] = True
        return pd.DataFrame({
            "point": np.arange(len(self.speed_rad_s)), "speed_rad_s": self.speed_rad_s,
            "angle_p2p_rad": self.angle_p2p_rad[:, k],
            "velocity_p2p_rad_s": self.velocity_p2p_rad_s[:, k],
            "acceleration_p2p_rad_s2": self.acceleration_p2p_rad_s2[:, k],
            "stable": self.stable, "floquet_max_modulus": self.floquet_max_modulus,
            "turning_point": tp,
        })

    def plot(self, dof: str = "synchronizer", quantity: str = "angle", ax=None):
        """Response curve of ``dof`` (stable solid, unstable dashed) and the linear one."""
        from ...plotting.nonlinear import plot_speed_sweep

        return plot_speed_sweep(self, dof=dof, quantity=quantity, ax=ax)


def linear_speed_curve(system, engine, mean_torque: float, speeds: np.ndarray,
                       input_name: str = "engine", forcing=None, g: float | None = None):
    """Peak-to-peak angle (rad) and acceleration (rad/s^2) per DOF of the *linear*
    system (laws ignored, K and C as assembled) at each speed (rad/s): shape (L, n).
    ``forcing`` (a :class:`.speed_forcing.SpeedForcing` depending on speed, with its
    base order ``g``) replaces the engine's fixed harmonics."""
    eng = get_engine(engine)
    b = np.asarray(system.B)[:, system.input_index(input_name)]
    speeds = np.asarray(speeds, float)
    if forcing is not None:
        hs = np.array(sorted(h for h in forcing.at(1.0) if h > 0), dtype=int)
        F = np.array([[forcing.at(sp).get(h, 0.0) for h in hs] for sp in speeds])
    else:
        g = eng.fundamental_order()
        hs = np.rint(eng.orders / g).astype(int)
        F = np.broadcast_to(-1j * eng.complex_amplitudes(mean_torque),
                            (len(speeds), len(hs)))
    H = int(hs.max())
    X = np.zeros((len(speeds), system.n, H + 1), complex)
    for k, h in enumerate(hs):
        w = h * g * speeds[:, None, None]
        Z = system.K[None] - w ** 2 * system.J[None] + 1j * w * system.C[None]
        X[:, :, h] += np.linalg.solve(Z, b[None, :, None] * F[:, k, None, None])[..., 0]
    w0 = g * speeds[:, None, None]
    A = -(np.arange(H + 1) * w0) ** 2 * X
    return peak_to_peak(X), peak_to_peak(A)


@with_single_blas_thread
@renamed(mean_torque="torque")
def continue_speed(system, engine, speed_low: float | str, speed_high: float | str, *,
                   torque: float, n_points: int = 200, subharmonic: int = 1,
                   include_mean: bool | None = None, harmonics: int | None = None,
                   htol: float = 1e-4, rtol: float = 1e-10, max_points: int | None = None,
                   stability: bool = True, linear_system=None, input_name: str = "engine",
                   progress=None) -> SpeedSweepResult:
    """Follow the periodic response from ``speed_low`` to ``speed_high`` (rad/s).

    Parameters
    ----------
    system : AssembledSystem
        A single grounded system with coupling laws.
    engine, torque
        As :func:`.periodic.periodic_response` (N m); ``torque`` is keyword-only (it came
        before the speeds in dctvib 0.1; ``mean_torque=`` is deprecated).
    include_mean : bool or None
        Apply T_E0 statically too (Eq. 15); None (default): True for a damper with stages
        (:func:`.mean_torque.resolve_include_mean`).
    speed_low, speed_high : float or str
        Engine speed range, rad/s (0 < low < high), or strings with their unit
        (``"1000rpm"``, :func:`dctvib.units.speed_rad_s`).
    n_points : int
        Nominal number of points: the largest step is ``(high - low) / (n_points - 1)``
        in speed (shorter near folds).
    harmonics : int, optional
        H; default: converged (``htol``) at both ends and at the linear resonance peak,
        then checked by doubling H at the point of largest response (H is doubled and
        the curve recomputed if the peak-to-peak values change by more than ``htol``).
    linear_system : AssembledSystem, optional
        The linear counterpart for the comparison curve (default: ``system``'s K, C).
    progress : callable, optional
        ``progress(done, total, note)``: speed reached above ``speed_low`` and the range
        (rad/s), with a note on the harmonics (when they are converged or raised).

    Raises
    ------
    ConvergenceError
        If the corrector fails even at the smallest step.
    InputError
        For a bad range.
    """
    from ... import validate as va

    system = va.system_of(system)  # a Powertrain gives its .system
    from ...units import speed_rad_s

    lo = va.number(speed_rad_s(speed_low, "speed_low"), "speed_low", unit="rad/s")
    hi = va.number(speed_rad_s(speed_high, "speed_high"), "speed_high", unit="rad/s")
    n_points = va.integer(n_points, "n_points", low=2, high=1_000_000)
    subharmonic = va.integer(subharmonic, "subharmonic", low=1, high=64)
    harmonics = va.integer(harmonics, "harmonics", low=1, high=4096, optional=True)
    max_points = va.integer(max_points, "max_points", low=2, optional=True)
    htol, rtol = va.positive(htol, "htol", high=1.0), va.positive(rtol, "rtol", high=1.0)
    va.flag(stability, "stability")
    va.flag(include_mean, "include_mean", optional=True)
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
        raise InputError("need 0 < LOW < HIGH (rad/s)", field="--speed-range",
                         value=f"{speed_low}:{speed_high}")
    if int(n_points) < 2:
        raise InputError("need at least 2 points", field="n_points", value=n_points)
    eng = get_engine(engine)
    include_mean = resolve_include_mean(system, include_mean)
    ns = nonlinear_system(system, input_name)
    g = eng.fundamental_order() / int(subharmonic)
    # a slider-crank engine's orders change with speed: its forcing is followed too
    sf = speed_forcing(engine, eng, torque, g, include_mean)
    forcing = sf.at(lo)
    from ...limits import check_work, estimate_extremes_work, estimate_hbm_work

    H0 = max(int(harmonics or 0), max(forcing))
    if not ns.m:  # the work, before it starts: the linear curve, speed by speed (~3e5 each)
        check_work("n_points", n_points, n_points * (3e5 + estimate_extremes_work(
            system.n, H0)), f"the linear response at {n_points} speeds: give fewer speeds")
    else:  # the harmonic balance (dctvib.limits; H at least the forcing's)
        big = estimate_hbm_work(2, H0, ns.m) > 10 * estimate_hbm_work(2, 1, ns.m)
        check_work("engine" if big else "n_points", eng.name if big else n_points,
                   estimate_hbm_work(n_points, H0, ns.m),
                   f"the harmonic balance with {H0} or more harmonics over {n_points} "
                   "speeds: give fewer speeds or commensurate engine orders")
    lin_sys = linear_system if linear_system is not None else system
    grid = np.linspace(lo, hi, max(int(n_points), 2))
    lin_q, lin_a = linear_speed_curve(lin_sys, eng, torque, grid, input_name,
                                      forcing=sf if sf.speed_dependent else None, g=g)
    # harmonics: converge at the ends and at the linear peak of the response
    if ns.m == 0:  # no law: the linear curve itself, on the grid
        return _linear_result(ns, eng, torque, grid, g, sf, lin_q, lin_a, system,
                              include_mean, subharmonic)
    peak = grid[int(np.argmax(lin_q.max(axis=1)))]
    u_s = 1e-12

    def report(sp, note):
        if progress is not None:
            progress(min(max(sp - lo, 0.0), hi - lo), hi - lo, note)

    if harmonics is None:
        H = 0
        for sp in sorted({lo, hi, float(peak)}):
            report(lo, f"converging the harmonics at {sp:g} rad/s")
            sol_h, _ = converge_harmonics(ns, sf.at(sp), g * sp, htol=htol, rtol=rtol,
                                          speed=sp)
            H = max(H, sol_h.H)
            u_s = max(u_s, np.abs(sol_h.U).max())
    else:
        H = max(int(harmonics), max(forcing))
        u_s = np.abs(solve_fixed(ns, sf.at(peak), g * peak, H, rtol=rtol,
                                 speed=peak).U).max()
    fb = basis(H)
    report(lo, f"H = {H}")
    sol = solve_fixed(ns, forcing, g * lo, H, rtol=rtol, speed=lo)
    M = sol.U.size
    u_s = max(u_s, np.abs(sol.U).max())
    p_s = hi - lo
    dp_max = 1.0 / (int(n_points) - 1)  # largest speed step (scaled)
    ds_max = 4.0 * dp_max  # largest arc-length step
    ds = dp_max
    ds_min = dp_max * 1e-5
    max_points = max_points or 20 * int(n_points)

    def full(U, speed, need_jac=True):
        # the speed derivatives only where the Jacobian is wanted (a chord step reuses it)
        lp = linear_part(ns, g * speed, H, sf.at(speed), derivative=need_jac,
                         dforcing=sf.rate(speed, g) if need_jac else None)
        Phi, dPhi, dw, R = evaluate_balance(ns, fb, lp, U, jacobian=need_jac,
                                            omega_derivative=need_jac)
        return lp, Phi, dPhi, None if dw is None else dw * g, R

    def tangent(dPhi, dOm, prev, lu=None):
        """Unit tangent; ``lu``: the factors of the bordered matrix ``[A; prev]`` when
        the corrector already has them (its Jacobian and ``prev``)."""
        A = np.concatenate([dPhi * u_s, (dOm * p_s)[:, None]], axis=1)  # scaled columns
        if prev is None:  # null vector with dp = 1
            t = np.append(np.linalg.solve(A[:, :M], -A[:, M]), 1.0)
        elif lu is not None:
            t = _lu_solve(lu, np.append(np.zeros(M), 1.0))
        else:  # bordered system, regular at folds
            t = np.linalg.solve(np.vstack([A, prev]), np.append(np.zeros(M), 1.0))
        t /= np.linalg.norm(t)
        if prev is not None and t @ prev < 0:
            t = -t
        return t

    points = []
    y = np.append(sol.U.ravel() / u_s, lo / p_s)
    lp, Phi, dPhi, dOm, R = full(sol.U, lo)
    t = tangent(dPhi, dOm, None)
    points.append((lo, Solution(sol.U, R, lp, H, sol.residual, 0)))
    while len(points) < max_points:
        accepted = False
        while not accepted:
            if ds < ds_min:
                raise ConvergenceError(
                    f"continuation stalled at engine speed {y[-1] * p_s:g} rad/s (step "
                    f"below {ds_min:.2g})", field="speed", value=float(y[-1] * p_s),
                    residual=float(np.abs(Phi).max() / u_s))
            yp = y + ds * t
            z = yp.copy()
            ok = False
            lu = None
            res_prev = np.inf
            for it in range(_CORRECTOR_ITERATIONS):
                U = z[:-1].reshape(sol.U.shape) * u_s
                sp = z[-1] * p_s
                if sp <= 0:
                    break
                # chord corrector: the Jacobian at the predicted point, factored once
                lp, Phi, dPhi_k, dOm_k, R = full(U, sp, need_jac=lu is None)
                res = np.abs(Phi).max() / max(np.abs(U).max(), 1e-300)
                if res <= rtol and it > 0:
                    ok = True
                    break
                if not np.isfinite(res) or (it >= 2 and res > 2.0 * res_prev):
                    break  # diverging (a chord iteration contracts): a shorter step
                res_prev = res
                if lu is None:
                    dPhi, dOm = dPhi_k, dOm_k
                    A = np.zeros((M + 1, M + 1))
                    A[:M, :M] = dPhi * u_s
                    A[:M, M] = dOm * p_s
                    A[M] = t
                    lu = _factor(A)
                    if lu is None:
                        break
                rhs = -np.append(Phi, t @ (z - yp))
                z = z + _lu_solve(lu, rhs)
            if ok:
                accepted = True
                t_new = tangent(dPhi, dOm, t, lu)
                y, t = z, t_new
                points.append((sp, Solution(U, R, lp, H, float(res), it)))
                report(sp, f"H = {H}")
                amp = np.abs(U).max()
                if amp > 2.0 * u_s:  # rescale the solution variables as the response grows
                    y[:-1] *= u_s / amp
                    t = np.append(t[:-1] * u_s / amp, t[-1])
                    t /= np.linalg.norm(t)
                    u_s = amp
                ds = min(ds * (1.6 if it <= 5 else 1.0 if it <= 9 else 0.6), ds_max,
                         dp_max / max(abs(t[-1]), 1e-12))
            else:
                ds *= 0.5
        if y[-1] * p_s >= hi or y[-1] * p_s < lo - 0.05 * p_s:
            break
    else:
        raise ConvergenceError(
            f"continuation did not reach {hi:g} rad/s within {max_points} points (stopped "
            f"at engine speed {y[-1] * p_s:g} rad/s)", field="speed",
            value=float(y[-1] * p_s), residual=float(np.abs(Phi).max() / u_s))
    # land exactly on the upper end if we stepped past it
    if points[-1][0] > hi:
        last = newton_solve(ns, linear_part(ns, g * hi, H, sf.at(hi)), H,
                            points[-1][1].U, rtol=rtol, speed=hi)
        points[-1] = (hi, last)
    check = 0.0
    if harmonics is None:  # is H still enough where the response is largest?
        jmax = int(np.argmax([np.abs(p[1].U).max() for p in points]))
        sp_c, s_c = points[jmax]
        fine = solve_fixed(ns, sf.at(sp_c), g * sp_c, 2 * H, s_c.U, rtol=rtol, speed=sp_c)
        hh = np.arange(2 * H + 1)
        Xc = physical_harmonics(ns, s_c)
        Xf = physical_harmonics(ns, fine)
        Xc = np.concatenate([Xc, np.zeros((Xc.shape[0], H), complex)], axis=1)
        check = max(
            float(np.max(np.abs(peak_to_peak(w_ * Xc) - peak_to_peak(w_ * Xf)))
                  / max(np.max(peak_to_peak(w_ * Xf)), 1e-300))
            for w_ in (1.0, (hh * g * sp_c) ** 2))
        if check > htol and 2 * H <= 512:
            report(lo, f"raising the harmonics to H = {2 * H}")
            return continue_speed(system, engine, speed_low, speed_high, torque=torque,
                                  n_points=n_points, subharmonic=subharmonic,
                                  include_mean=include_mean, harmonics=2 * H, htol=htol,
                                  rtol=rtol, max_points=max_points, stability=stability,
                                  linear_system=linear_system, input_name=input_name,
                                  progress=progress)
    speeds = np.array([p[0] for p in points])
    n = ns.n
    P = len(points)
    mods = np.zeros(P)
    XS = np.empty((P, n, H + 1), complex)
    SS = np.empty((P, ns.m, H + 1), complex)
    for j, (_, s) in enumerate(points):
        XS[j] = physical_harmonics(ns, s)
        SS[j] = to_complex(s.U)
    if stability:  # independent per point: spread over threads (numpy releases the GIL)
        mods[:] = _max_multipliers(ns, g * speeds, SS)
    wh = np.arange(H + 1) * (g * speeds)[:, None, None]  # (P, 1, H+1) rad/s
    q = peak_to_peak(XS)  # every point at once
    v = peak_to_peak(1j * wh * XS)
    a = peak_to_peak(-(wh ** 2) * XS)
    dsp = np.diff(speeds)
    turning = tuple(int(j + 1) for j in range(len(dsp) - 1) if dsp[j] * dsp[j + 1] < 0)
    return SpeedSweepResult(
        dofs=ns.dofs, labels=ns.labels, speed_rad_s=speeds, angle_p2p_rad=q,
        velocity_p2p_rad_s=v, acceleration_p2p_rad_s2=a,
        stable=mods < 1.0 - 1e-9 if stability else np.ones(P, bool),
        floquet_max_modulus=mods, turning_points=turning, harmonics=H,
        max_residual=float(max(s.residual for _, s in points)),
        linear_speed_rad_s=grid, linear_angle_p2p_rad=lin_q,
        linear_acceleration_p2p_rad_s2=lin_a, twist_harmonics=SS, angle_harmonics=XS,
        meta=dict(system.meta, engine=eng.name, mean_torque_nm=float(torque),
                  include_mean=include_mean, subharmonic=int(subharmonic),
                  harmonic_check_change=check))


def _max_multipliers(ns, omegas: np.ndarray, SS: np.ndarray) -> np.ndarray:
    """Largest Floquet multiplier modulus at every point (base frequencies ``omegas``
    rad/s, twist harmonics ``SS``), the points shared among up to two threads (one when
    ``OMP_NUM_THREADS=1``, as in the report's worker processes)."""
    from concurrent.futures import ThreadPoolExecutor

    def one(j):
        return float(np.abs(floquet_multipliers(ns, float(omegas[j]), SS[j])).max())

    from ...limits import usable_cores

    # one if the user (or the report's worker) asked for one thread
    cores = 1 if os.environ.get("OMP_NUM_THREADS") == "1" else usable_cores()
    workers = min(2, cores, len(omegas))
    if workers <= 1:
        return np.array([one(j) for j in range(len(omegas))])
    with ThreadPoolExecutor(workers) as pool:
        return np.array(list(pool.map(one, range(len(omegas)))))


#: Corrector iterations at most per continuation step (chord: linear convergence).
_CORRECTOR_ITERATIONS = 16


def _factor(A: np.ndarray):
    """LU factors of the bordered corrector matrix, or None if it is singular."""
    import warnings

    import scipy.linalg

    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # LinAlgWarning for a zero pivot: checked below
            lu = scipy.linalg.lu_factor(A, check_finite=False)
    except (ValueError, np.linalg.LinAlgError):
        return None
    # singular as numpy.linalg.solve would say (an exact zero pivot), or not finite
    if not np.all(np.isfinite(lu[0])) or np.any(np.diag(lu[0]) == 0):
        return None
    return lu


def _lu_solve(lu, rhs: np.ndarray) -> np.ndarray:
    import scipy.linalg

    return scipy.linalg.lu_solve(lu, rhs, check_finite=False)


def _linear_result(ns, eng, mean_torque, grid, g, sf, lin_q, lin_a, system,
                   include_mean, subharmonic):
    H = max(sf.at(grid[0]))
    v = np.empty_like(lin_q)
    for j, sp in enumerate(grid):
        lp = linear_part(ns, g * sp, H, sf.at(sp))
        v[j] = peak_to_peak(1j * np.arange(H + 1) * g * sp * lp.X0.T)
    P = len(grid)
    return SpeedSweepResult(
        dofs=ns.dofs, labels=ns.labels, speed_rad_s=grid.copy(), angle_p2p_rad=lin_q,
        velocity_p2p_rad_s=v, acceleration_p2p_rad_s2=lin_a, stable=np.ones(P, bool),
        floquet_max_modulus=np.zeros(P), turning_points=(), harmonics=H, max_residual=0.0,
        method="linear", linear_speed_rad_s=grid, linear_angle_p2p_rad=lin_q,
        linear_acceleration_p2p_rad_s2=lin_a,
        meta=dict(system.meta, engine=eng.name, mean_torque_nm=float(mean_torque),
                  include_mean=include_mean, subharmonic=int(subharmonic)))
