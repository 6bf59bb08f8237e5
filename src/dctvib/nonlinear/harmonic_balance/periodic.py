"""Public entry point: the periodic steady state of a system with coupling laws.

    periodic_response(system, engine, speed=speed, torque=torque, method="auto")

``method="hbm"``: harmonic balance (:mod:`.solver`), the number of harmonics raised
until converged; ``"time"``: time integration (:mod:`.time_reference`); ``"auto"``:
harmonic balance, falling back on time integration if it does not converge. The
engine torque is the oscillating part of Eq. 19 (the paper's simplified model,
nonlinearities around the neutral displacement); with ``include_mean=True`` the mean
torque T_E0 is applied as well (Eq. 15), winding the damper up to its operating region.
The default ``include_mean=None`` includes it for dampers with stages (piecewise
stiffness, Eq. 20: the static wind-up selects the stage), :mod:`.mean_torque`.
"""

from __future__ import annotations

from enum import StrEnum

from ...deprecation import renamed
from ...errors import ConvergenceError, InputError
from ...excitation import engine as get_engine
from .condensation import nonlinear_system
from .mean_torque import resolve_include_mean
from .solver import assemble_result, converge_harmonics, forcing_for
from .threads import with_single_blas_thread
from .time_reference import periodic_by_time_integration

__all__ = ["Method", "periodic_response"]


class Method(StrEnum):
    """How the periodic steady state is computed."""

    AUTO = "auto"
    HBM = "hbm"
    TIME = "time"


def _check_int(name, value, low):
    try:
        v = int(value)
    except (TypeError, ValueError):
        raise InputError("must be an integer", field=name, value=value) from None
    if v != value or v < low:
        raise InputError(f"must be an integer >= {low}", field=name, value=value)
    return v


@with_single_blas_thread
@renamed(mean_torque="torque")
def periodic_response(system, engine, *, speed: float | str, torque: float,
                      method: str | Method = Method.AUTO, subharmonic: int = 1,
                      include_mean: bool | None = None, harmonics: int | None = None,
                      htol: float = 1e-5, rtol: float = 1e-10, max_harmonics: int = 512,
                      stability: bool = True, input_name: str = "engine", **time_options):
    """Periodic steady state at engine speed ``speed``.

    ``speed`` and ``torque`` are keyword-only: torque came first in dctvib 0.1, and a
    positional swap of the two would go unnoticed (``mean_torque=`` is deprecated).

    Parameters
    ----------
    system : AssembledSystem
        A single grounded system; couplings with a ``law`` are nonlinear
        (e.g. :func:`dctvib.presets.dampers.damper_system`).
    engine : EngineModel or str
        Engine (orders, amplitudes; Eq. 19).
    speed : float or str
        Engine speed Omega, rad/s (> 0), or with its unit (``"3000rpm"``).
    torque : float
        T_E0, N m (scales the harmonic amplitudes ``A_k T_E0``).
    method : {"auto", "hbm", "time"}
    subharmonic : int
        Period as a multiple of the fundamental excitation period (1: no sub-harmonics).
    include_mean : bool or None
        Apply T_E0 as a static torque too (Eq. 15) instead of Eq. 19 alone. None (default):
        True if a coupling law has stages (piecewise stiffness), else False
        (:func:`.mean_torque.resolve_include_mean`).
    harmonics : int, optional
        Fix H instead of converging it (HBM).
    htol : float
        Relative change of the peak-to-peak values accepted between H and 2H.
    rtol : float
        Newton tolerance on the balance residual (relative to the twist amplitude).
    max_harmonics : int
        Largest H tried.
    stability : bool
        Compute Floquet multipliers (HBM).
    **time_options
        Passed to :func:`.time_reference.periodic_by_time_integration` (method "time").

    Returns
    -------
    PeriodicResponse

    Raises
    ------
    ConvergenceError
        If no converged periodic solution is found (never returns an unconverged one).
    InputError
        For bad options.
    """
    try:
        method = Method(str(method))
    except ValueError:
        raise InputError("unknown method (auto, hbm, time)", field="method",
                         value=method) from None
    from ... import validate as va
    from ...excitation.engine import check_speed, check_torque

    system = va.system_of(system)  # a Powertrain gives its .system
    harmonics = va.integer(harmonics, "harmonics", low=1, high=4096, optional=True)
    max_harmonics = va.integer(max_harmonics, "max_harmonics", low=1, high=4096)
    htol, rtol = va.positive(htol, "htol", high=1.0), va.positive(rtol, "rtol", high=1.0)
    subharmonic = va.integer(subharmonic, "subharmonic", low=1, high=64)
    va.flag(stability, "stability")
    va.flag(include_mean, "include_mean", optional=True)
    speed = check_speed(speed)
    if speed <= 0:
        raise InputError("engine speed must be > 0 rad/s", field="speed", value=speed)
    torque = check_torque(torque, "torque")
    subharmonic = _check_int("subharmonic", subharmonic, 1)
    # a slider-crank engine's spectrum at this operating point (Table 2: fixed ratios)
    eng = get_engine(engine, speed=speed, torque=torque)
    include_mean = resolve_include_mean(system, include_mean)
    ns = nonlinear_system(system, input_name)
    omega, forcing = forcing_for(eng, torque, speed, subharmonic, include_mean)
    if ns.m and method is not Method.TIME:  # the work, before it starts (dctvib.limits)
        from ...limits import check_work, estimate_hbm_work

        check_work("engine", eng.name, estimate_hbm_work(1, max(int(harmonics or 0),
                                                                max(forcing, default=1)),
                                                         ns.m),
                   "the harmonic balance needs at least the engine's highest harmonic: "
                   "give fewer or commensurate orders (or method='time')")
    meta = dict(system.meta, engine=eng.name, mean_torque_nm=torque,
                include_mean=include_mean)
    if method is Method.TIME:
        return periodic_by_time_integration(ns, forcing, omega, speed,
                                            subharmonic=subharmonic, meta=meta,
                                            **time_options)
    try:
        sol, change = converge_harmonics(ns, forcing, omega, H=harmonics, htol=htol,
                                         rtol=rtol, H_max=max_harmonics, speed=speed)
    except ConvergenceError:
        if method is Method.HBM:
            raise
        # auto: fall back on time integration; if that fails too, report the HBM failure
        try:
            return periodic_by_time_integration(ns, forcing, omega, speed,
                                                subharmonic=subharmonic, meta=meta,
                                                **time_options)
        except ConvergenceError:
            pass
        raise
    return assemble_result(ns, sol, speed, subharmonic, change, meta, stability=stability)
