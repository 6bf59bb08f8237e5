"""Bounded resources, declared up front: a memory limit and the estimates checked against it.

Every analysis that can be asked for an arbitrarily large piece of work (many engine
orders, speeds, designs, harmonics, time samples) estimates the memory it will hold at
once from its inputs *before* it starts, and refuses with one line naming the input that
makes it large when the estimate is above the limit::

    --speed-range = '50:400:100000': needs about 37 GiB, above the 8 GiB memory limit
    (DCTVIB_MEMORY_LIMIT_GIB): give fewer speeds or raise the limit

The limit, in GiB (2**30 bytes), is taken from (first found):

1. :func:`set_memory_limit` (Python API; ``None`` restores the default);
2. the environment variable ``DCTVIB_MEMORY_LIMIT_GIB`` (a number > 0);
3. half of the machine's physical memory, or of the process's address-space limit
   (``ulimit -v``, ``resource.RLIMIT_AS``) if that is smaller (at least 0.25 GiB; 8 GiB
   if neither can be read).

Estimates are deliberately simple upper bounds (the largest arrays held at once, in
bytes), not measurements; work that is naturally batched is chunked instead and needs
no estimate.

Work is bounded the same way (:func:`check_work`): every analysis whose run time grows
with its inputs (orders x speeds x DOFs^3 for the linear solve, series x harmonics x grid
points for the exact peak-to-peak, designs x speeds for sweeps, harmonics x time samples
x continuation points for the harmonic balance, the number of synchronizer engagements
of a Monte Carlo study) estimates a count of elementary
operations (about one floating-point operation each; this code runs roughly 1e8 of them
a second on one core of a 2020s machine) and refuses, before it starts, above the work
limit::

    speed = '1000 operating points (5000 orders, 5 DOFs)': needs about 3.9e+10 operations
    (about 7 minutes), above the work limit of 1e+10 operations (DCTVIB_MAX_WORK): give
    fewer speeds or designs or raise the limit

The work limit is taken from :func:`set_work_limit` (Python API; ``None`` restores the
default), else the environment variable ``DCTVIB_MAX_WORK`` (a number > 0), else
:data:`MAX_WORK` (1e10 operations, about 100 s here; the default commands need below 1e8
and every analysis of ``dctvib reproduce`` below 1e9: it runs with ``DCTVIB_MAX_WORK=1e9``;
a ``sweep-speed`` harmonic balance over 200 speeds about 1e9). Time integrations are
bounded by their number of integrator steps (``DCTVIB_MAX_STEPS``, :func:`check_steps`).
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import os

from .errors import InputError

__all__ = ["memory_limit_bytes", "set_memory_limit", "check_memory", "format_bytes",
           "ENV_VAR", "GIB", "WORK_ENV_VAR", "MAX_WORK", "work_limit", "set_work_limit",
           "check_work", "estimate_steady_state_work", "estimate_extremes_work",
           "estimate_hbm_work", "estimate_engagements_work", "estimate_calibration_work",
           "estimate_design_sweep_work"]

#: Environment variable holding the memory limit in GiB.
ENV_VAR = "DCTVIB_MEMORY_LIMIT_GIB"
#: One gibibyte, bytes.
GIB = 2**30

_override: float | None = None


def _physical_bytes() -> float | None:
    try:
        return float(os.sysconf("SC_PAGE_SIZE")) * float(os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return None


def _positive(value, field: str, what: str = "number of GiB") -> float:
    try:
        if isinstance(value, bool):
            raise TypeError
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"must be a {what} > 0", field=field, value=value) from None
    if not (math.isfinite(v) and v > 0):
        raise InputError(f"must be a finite {what} > 0", field=field, value=value)
    return v


def set_memory_limit(gib: float | None) -> None:
    """Set the memory limit to ``gib`` GiB for this process (``None``: back to the
    environment variable or the default).

    Raises
    ------
    InputError
        If ``gib`` is not a finite number > 0.
    """
    global _override
    _override = None if gib is None else _positive(gib, "memory_limit_gib")


def memory_limit_bytes() -> float:
    """The memory limit in bytes (see the module docstring for where it comes from).

    Raises
    ------
    InputError
        If ``DCTVIB_MEMORY_LIMIT_GIB`` is set but not a number > 0.
    """
    if _override is not None:
        return _override * GIB
    env = os.environ.get(ENV_VAR)
    if env is not None and env.strip():
        return _positive(env.strip(), ENV_VAR) * GIB
    phys = _physical_bytes()
    avail = [b for b in (phys, _address_space_bytes()) if b is not None]
    if not avail:
        return 8.0 * GIB
    return max(0.25 * GIB, 0.5 * min(avail))


def _address_space_bytes() -> float | None:
    """The process's soft address-space limit (``ulimit -v``), bytes, if one is set."""
    try:
        import resource

        soft = resource.getrlimit(resource.RLIMIT_AS)[0]
    except (ImportError, OSError, ValueError, AttributeError):
        return None
    return None if soft == resource.RLIM_INFINITY or soft <= 0 else float(soft)


def format_bytes(n: float) -> str:
    """``n`` bytes as a short text: ``37 GiB``, ``512 MiB``, ``3.2 GiB``."""
    if n >= GIB:
        v, unit = n / GIB, "GiB"
    else:
        v, unit = n / 2**20, "MiB"
    return f"{v:.2g} {unit}" if v < 10 or v >= 1e6 else f"{v:.0f} {unit}"


def check_memory(field: str, value, nbytes: float, hint: str = "give a smaller value") -> None:
    """Refuse a piece of work whose estimated memory ``nbytes`` is above the limit.

    Parameters
    ----------
    field : str
        The input that makes the work large (an option ``--speed-range``, an argument
        ``n_samples``, a file key ``orders``).
    value : Any
        Its value as the user gave it.
    nbytes : float
        Estimated memory, bytes (may be inf or nan for an overflowing estimate: refused).
    hint : str
        What the user can do about it.

    Raises
    ------
    InputError
        ``FIELD = VALUE: needs about N GiB, above the L GiB memory limit ...``.
    """
    limit = memory_limit_bytes()
    nb = float(nbytes)
    if math.isfinite(nb) and nb <= limit:
        return
    need = f"about {format_bytes(nb)}" if math.isfinite(nb) else "more memory than that"
    raise InputError(f"needs {need}, above the {format_bytes(limit)} memory limit "
                     f"({ENV_VAR}): {hint} or raise the limit", field=field, value=value)


def usable_cores() -> int:
    """The cores this process may run on (its CPU affinity; ``os.cpu_count()`` where that
    is not available), at least 1; 1 within :func:`one_core`."""
    if _ONE_CORE.get():
        return 1
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


#: Set within :func:`one_core` (a context variable: per thread and task).
_ONE_CORE = contextvars.ContextVar("dctvib_one_core", default=False)


@contextlib.contextmanager
def one_core():
    """Within the block, :func:`usable_cores` is 1: this process's work shares the machine
    with processes started for it (the report's workers), so it starts no threads or
    processes of its own beside them (the Floquet multipliers of a speed sweep, for one)."""
    token = _ONE_CORE.set(True)
    try:
        yield
    finally:
        _ONE_CORE.reset(token)


def estimate_steady_state(n_variants: int, n_orders: int, n_dofs: int,
                          n_harmonics: int) -> float:
    """Bytes held by a linear steady state (:func:`dctvib.linear.steady_state`) of
    ``n_variants`` operating points (speeds x designs), ``n_orders`` engine orders and
    ``n_dofs`` degrees of freedom, and by its exact peak-to-peak values over a period of
    ``n_harmonics`` harmonics of the fundamental order (a grid of 8 points a harmonic:
    :func:`dctvib.linear.periodic.trig_extremes`).

    Complex amplitudes (16 bytes) per variant, order and DOF, about four arrays of them;
    the trigonometric coefficients per variant, DOF and harmonic; the grid of ``8 M`` points
    per signal (variant and DOF), in chunks of 2 million floats (or one signal if more),
    and its FFT's temporaries (about four times that).
    """
    N, K, n, M = (float(x) for x in (n_variants, n_orders, n_dofs, n_harmonics))
    solve = 4.0 * N * K * (16.0 * n + 24.0)
    coeff = 16.0 * N * n * (M + 1.0) if M > 0 else 0.0
    grid = estimate_extremes_grid(N * n, int(M))
    return solve + coeff + grid


def estimate_extremes_grid(n_signals: float, n_harmonics: int) -> float:
    """Bytes of the grid of the exact peak-to-peak
    (:func:`dctvib.linear.periodic.trig_extremes`): ``8 M`` points per signal (at least
    16) for ``n_signals`` signals, in chunks of 2 million points (or one signal if more),
    about four arrays of a chunk's size (the samples, the FFT's input and temporaries);
    0 without harmonics. Pass ``float("inf")`` signals for the largest chunk."""
    M = int(n_harmonics)
    if M <= 0:
        return 0.0
    P = max(16.0, 8.0 * M)
    return 32.0 * min(float(n_signals) * P, max(2.0e6, P))


def estimate_monodromy(n_steps: int, n_state: int) -> float:
    """Bytes of a monodromy matrix by sub-steps (:func:`dctvib.nonlinear.harmonic_balance.
    stability.monodromy`): about six stacks of ``n_steps`` state matrices
    ``n_state x n_state`` (floats) held at once (A, its exponential and the Taylor terms,
    the time-varying stiffness and damping)."""
    return 6.0 * 8.0 * float(n_steps) * float(n_state) ** 2


def estimate_designs(n_designs: float, n_columns: int) -> float:
    """Bytes of a table of ``n_designs`` designs with ``n_columns`` values each (floats),
    about three copies (the samples, the metrics, the data frame)."""
    return 3.0 * 8.0 * float(n_designs) * float(n_columns)


#: Most integrator steps a transient simulation may need (about 15 minutes of the
#: compiled DOP853 integrator on the paper's powertrains); environment variable
#: ``DCTVIB_MAX_STEPS`` overrides it.
MAX_STEPS = 1e9


def check_steps(field: str, value, steps: float, hint: str = "give a shorter duration"
                ) -> None:
    """Refuse a time integration that needs more than ``DCTVIB_MAX_STEPS`` (default
    :data:`MAX_STEPS`) steps, estimated from its inputs (``steps``).

    Raises
    ------
    InputError
        ``FIELD = VALUE: needs about N integrator steps, above the limit ...``.
    """
    env = os.environ.get("DCTVIB_MAX_STEPS")
    limit = (_positive(env.strip(), "DCTVIB_MAX_STEPS", "number of steps")
             if env and env.strip() else MAX_STEPS)
    s = float(steps)
    if math.isfinite(s) and s <= limit:
        return
    need = f"about {s:.2g}" if math.isfinite(s) else "more"
    raise InputError(f"needs {need} integrator steps, above the limit of {limit:.2g} "
                     f"(DCTVIB_MAX_STEPS): {hint}", field=field, value=value)


#: Environment variable holding the work limit (operations).
WORK_ENV_VAR = "DCTVIB_MAX_WORK"
#: Default work limit, operations (about 100 s of this code on one core; see the module
#: docstring).
MAX_WORK = 1e10
#: Operations a second this code runs, roughly (for the time quoted in a refusal).
OPS_PER_SECOND = 1e8

_work_override: float | None = None


def set_work_limit(operations: float | None) -> None:
    """Set the work limit to ``operations`` for this process (``None``: back to
    ``DCTVIB_MAX_WORK`` or :data:`MAX_WORK`).

    Raises
    ------
    InputError
        If ``operations`` is not a finite number > 0.
    """
    global _work_override
    _work_override = (None if operations is None
                      else _positive(operations, "work_limit", "number of operations"))


def work_limit() -> float:
    """The work limit, operations (:func:`set_work_limit`, ``DCTVIB_MAX_WORK`` or
    :data:`MAX_WORK`).

    Raises
    ------
    InputError
        If ``DCTVIB_MAX_WORK`` is set but not a number > 0.
    """
    if _work_override is not None:
        return _work_override
    env = os.environ.get(WORK_ENV_VAR)
    if env is not None and env.strip():
        return _positive(env.strip(), WORK_ENV_VAR, "number of operations")
    return MAX_WORK


def _duration(seconds: float) -> str:
    if seconds < 90:
        return f"about {seconds:.0f} s"
    if seconds < 3 * 3600:
        return f"about {seconds / 60:.0f} minutes"
    if seconds < 3 * 86400:
        return f"about {seconds / 3600:.0f} hours"
    return f"about {seconds / 86400:.2g} days"


def check_work(field: str, value, operations: float, hint: str = "give a smaller value"
               ) -> None:
    """Refuse a piece of work whose estimated count of ``operations`` is above the work
    limit (:func:`work_limit`).

    Parameters
    ----------
    field, value : str, Any
        The input that makes the work large and its value as the user gave it.
    operations : float
        Estimated operations (inf or nan for an overflowing estimate: refused).
    hint : str
        What the user can do about it.

    Raises
    ------
    InputError
        ``FIELD = VALUE: needs about N operations (about T), above the work limit ...``.
    """
    limit = work_limit()
    ops = float(operations)
    if math.isfinite(ops) and ops <= limit:
        return
    need = (f"about {ops:.2g} operations ({_duration(ops / OPS_PER_SECOND)})"
            if math.isfinite(ops) else "more operations than that")
    raise InputError(f"needs {need}, above the work limit of {limit:.2g} operations "
                     f"({WORK_ENV_VAR}): {hint} or raise the limit", field=field,
                     value=value)


def estimate_extremes_work(n_series: float, n_harmonics: int) -> float:
    """Operations of the exact extremes of ``n_series`` periodic signals of
    ``M = n_harmonics`` harmonics (:func:`dctvib.linear.periodic.trig_extremes`: each
    signal on a grid of ``8 M`` points by one FFT, then safeguarded Newton steps, each an
    evaluation of the ``M`` harmonics): about ``300 (M + 1)`` operations a signal and
    5e4 a call (measured: 300 signals of 5000 harmonics take about 4.6 s, of 500
    harmonics 0.46 s)."""
    M = float(n_harmonics)
    if M <= 0:
        return 0.0
    return 5e4 + float(n_series) * 300.0 * (M + 1.0)


def estimate_steady_state_work(n_variants: float, n_orders: int, n_dofs: int,
                               n_harmonics: int) -> float:
    """Operations of a linear steady state (:func:`dctvib.linear.steady_state`) of
    ``n_variants`` operating points and ``n_orders`` orders with ``n_dofs`` DOFs: one
    complex elimination (about ``n^3 + 10 n^2``) per variant and order, plus the exact
    peak-to-peak of angles, speeds, accelerations and torques (5 calls of ``N n``
    signals, :func:`estimate_extremes_work`)."""
    N, K, n = float(n_variants), float(n_orders), float(n_dofs)
    solve = N * K * (n**3 + 10.0 * n**2)
    p2p = 5.0 * estimate_extremes_work(N * n, n_harmonics)
    return solve + p2p


def estimate_hbm_work(n_points: float, n_harmonics: int, n_dofs: int,
                      iterations: float = 10.0) -> float:
    """Operations of a harmonic-balance continuation
    (:func:`dctvib.nonlinear.harmonic_balance.continue_speed`) of ``n_points`` speeds with
    ``H = n_harmonics`` harmonics and ``m = n_dofs`` nonlinear DOFs, about
    ``iterations`` Newton steps a point. Each step: a dense solve of the
    ``u = m (2H + 1)`` unknowns (``u^3`` flops) and the alternating frequency-time
    Jacobian (``2 m^2 P (2H + 1)^2`` flops over ``P`` time samples, the power of two
    >= 8H of :func:`dctvib.nonlinear.harmonic_balance.fourier.basis`), both at BLAS speed
    (about 0.01 operation a flop), plus about 5e6 operations a point of overhead
    (Python, the stability by Floquet multipliers; measured: 200 points of the paper's
    damper with H = 2 take about 16 s)."""
    H, m = float(n_harmonics), float(n_dofs)
    P = max(64.0, 2.0 ** math.ceil(math.log2(8.0 * H + 2.0)))
    u = m * (2.0 * H + 1.0)
    step = 0.01 * (u**3 + 2.0 * m**2 * P * (2.0 * H + 1.0) ** 2)
    return float(n_points) * (5e6 + float(iterations) * step)


def estimate_engagements_work(n_engagements: float) -> float:
    """Operations of ``n_engagements`` synchronizer engagements
    (:func:`dctvib.timedomain.engagement.monte_carlo`, ``engagement_map``): about 5e5 each
    (measured: a batch of 100 of the paper's engagements takes about 0.4 s)."""
    return 5e5 * float(n_engagements)


def estimate_calibration_work(n_starts: float, n_parameters: int) -> float:
    """Operations of a calibration (:func:`dctvib.calibration.calibrate`) from
    ``n_starts`` starts fitting ``n_parameters`` parameters: about ``3e6 (1 + d)`` a start
    (least squares on modal targets; measured: 1000 starts of one parameter take about
    60 s)."""
    return 3e6 * (1.0 + float(n_parameters)) * float(n_starts)


def estimate_design_sweep_work(n_designs: float, n_speeds: int, n_orders: int,
                               n_dofs: int, n_harmonics: int) -> float:
    """Operations of a design sweep (:func:`dctvib.linear.design_sweep.design_sweep`)
    of ``n_designs`` designs, each solved at ``n_speeds`` speeds (the operating speed and
    the speed range) for ``n_orders`` orders and ``n_dofs`` DOFs, with the exact
    peak-to-peak of its metrics (about two signals a speed,
    :func:`estimate_extremes_work` without the per-call part) and about 1e4 operations of
    overhead a design (measured: 4096 designs over 21 speeds take about 1-3 s)."""
    S, K, n = float(n_speeds), float(n_orders), float(n_dofs)
    per = 1e4 + S * K * (n**3 + 10.0 * n**2) + S * 2.0 * 300.0 * (float(n_harmonics) + 1.0)
    return float(n_designs) * per
