"""Compiled (numba) DOP853 step with error control, dense output and initial step.

The explicit Runge-Kutta method of Dormand and Prince of order 8 with error estimators of
orders 5 and 3 and a 7th-order dense output (Hairer, Norsett & Wanner, *Solving ODEs I*,
2nd ed., Springer 1993, Sec. II.10, the code DOP853), with the step-size control of
Sec. II.4 (safety 0.9, factors in [0.2, 10], exponent -1/8, no increase right after a
rejection) and the combined error norm of DOP853 as in SciPy's ``DOP853``.

Written once, for any right-hand side ``rhs(t, y, out, *args)`` (an ``@njit`` function
writing dy/dt of ``y`` at time ``t``, s, into ``out``; ``args`` whatever it needs, passed
to the step as one tuple): :func:`make_stepper` generates and compiles the step for
that ``rhs`` (numba calls it directly, as if written inline; a function passed as an
argument would make the calling kernel uncacheable). Callers keep the loop over steps,
their events and their outputs.

Step status codes: 0 accepted, 1 step size below round-off, 2 non-finite state or error
estimate (:data:`STATUS_TEXT`).
"""

from __future__ import annotations

import inspect
import math
import textwrap
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from ...compiled import njit
from . import tableau as tab

__all__ = ["make_stepper", "Stepper", "dense_eval", "rms", "TABLEAU", "STATUS_TEXT",
           "N_STAGES", "N_STAGES_EXTENDED", "EPS"]

#: ``(A, B, C, E3, E5, D)``: the Butcher matrix (16 x 16), the weights (12), the nodes
#: (16), the 3rd- and 5th-order error weights (13) and the dense-output matrix (4 x 16).
TABLEAU = (np.ascontiguousarray(tab.A), np.ascontiguousarray(tab.B),
           np.ascontiguousarray(tab.C), np.ascontiguousarray(tab.E3),
           np.ascontiguousarray(tab.E5), np.ascontiguousarray(tab.D))
_A, _B, _C, _E3, _E5, _D = TABLEAU
N_STAGES = tab.N_STAGES                     # 12, the 13th is the FSAL evaluation
N_STAGES_EXTENDED = tab.N_STAGES_EXTENDED   # 16 with the three dense-output stages

STATUS_TEXT = {
    1: "step size fell below the round-off limit (stiff or singular dynamics)",
    2: "the state or its error estimate became non-finite (NaN or inf)",
    3: "the maximum number of steps was reached",
}

_SAFETY, _MIN_FACTOR, _MAX_FACTOR, _EXPONENT = 0.9, 0.2, 10.0, -1.0 / 8.0
EPS = 2.220446049250313e-16  # float64 machine epsilon


class Stepper(NamedTuple):
    """The compiled functions of :func:`make_stepper` for one right-hand side."""

    initial_step: Callable[..., float]
    step: Callable[..., tuple]
    dense: Callable[..., None]


@njit(cache=True)
def rms(x, scale):
    """Root mean square of ``x / scale``."""
    s = 0.0
    for i in range(x.shape[0]):
        r = x[i] / scale[i]
        s += r * r
    return math.sqrt(s / x.shape[0])


@njit(cache=True)
def dense_eval(F, y, x, out):
    """The 7th-order dense output at ``x = (t - t_n) / h`` in [0, 1] into ``out``, from
    the coefficients ``F`` (7 x N) of :func:`Stepper.dense` and the step's start ``y``
    (Hairer et al. Sec. II.6, Eq. 6.7, in SciPy's nested form)."""
    for i in range(F.shape[1]):
        v = 0.0
        for k in range(7):
            v += F[6 - k, i]
            if k % 2 == 0:
                v *= x
            else:
                v *= 1.0 - x
        out[i] = v + y[i]


def make_stepper(rhs: Any) -> Stepper:
    """Compile DOP853's initial step, error-controlled step and dense output for ``rhs``.

    Parameters
    ----------
    rhs
        An ``@njit`` function ``rhs(t, y, out, *args)`` of fixed arguments writing dy/dt
        at time ``t`` (s) and state ``y`` into ``out``. The functions below take ``args``
        as one tuple, unpack it once a call and call ``rhs`` directly with its items
        (:data:`_SOURCE`, with the argument list filled in). The stages are the loops
        over the tableau's arrays of the hand-written steps they replace (the same
        arithmetic in the same order, so results are bit-identical); ``step`` and
        ``dense`` are compiled without numba's reference counting (``_nrt=False``: they
        allocate nothing and keep no array, the caller holds every one), which saves the
        two atomic counter updates per array argument per call (about 50 a step in the
        engagement kernel, 6 % of its time). Unrolling the stages with the coefficients
        as constants was measured 1.4x slower (benchmarks/bench_stepper.py).

    Returns
    -------
    Stepper
        ``initial_step(t, y, f, rtol, atol, span, args)`` -> first step (s), by Hairer
        et al. Sec. II.4 from the derivative ``f`` at ``(t, y)``, at most ``span`` (s).

        ``step(t, t_end, y, f, h_abs, n_err, rtol, atol, args, K, ytmp, ynew)`` -> ``(status,
        t_new, h, h_abs, h_next, rejected)``: one accepted step from ``t`` (not past
        ``t_end``) trying ``h_abs`` first (s) and shrinking it until the error norm over the
        first ``n_err`` states (scale ``atol + rtol max(|y|, |y_new|)``) is below 1. On
        status 0 ``ynew`` holds the new state at ``t_new = t + h``, ``K`` (16 x N) the
        stages with ``K[12]`` the derivative at ``(t_new, ynew)``; ``h_next`` is the next
        step to try and ``rejected`` the number of rejected tries (12 rhs calls each, as
        is the accepted one). On status 1 or 2 (:data:`STATUS_TEXT`) ``h_abs`` is the
        step tried last. ``y`` and ``f`` are not changed.

        ``dense(t, h, y, ynew, K, ytmp, F, args)``: after an accepted step, the three
        extra stages (3 rhs calls, into ``K[13:16]``) and the dense-output coefficients
        ``F`` (7 x N) for :func:`dense_eval`.
    """

    names = [f"arg{k}" for k in range(n_args(rhs))]  # no clash with the locals
    unpack = f"    {', '.join(names)}, = args\n" if names else ""
    call = "".join(", " + a for a in names)

    def stages(lo, hi, pad):
        return textwrap.indent(_STAGES.format(lo=lo, hi=hi, call=call), pad)

    namespace = {"rhs": rhs, "math": math, "np": np, "rms": rms, "_A": _A, "_B": _B,
                 "_C": _C, "_E3": _E3, "_E5": _E5, "_D": _D}
    exec(_SOURCE.format(unpack=unpack, call=call, eps=repr(EPS),
                        stages_step=stages(1, N_STAGES, " " * 8),
                        stages_dense=stages(N_STAGES + 1, N_STAGES_EXTENDED, " " * 4),
                        safety=_SAFETY, min_factor=_MIN_FACTOR, max_factor=_MAX_FACTOR,
                        exponent=repr(_EXPONENT), ns=N_STAGES, ne=N_STAGES_EXTENDED),
         namespace)  # noqa: S102 - the functions below, with the argument list filled in
    return Stepper(njit(namespace["initial_step"]), njit(_nrt=False)(namespace["step"]),
                   njit(_nrt=False)(namespace["dense"]))


def n_args(fn: Any) -> int:
    """The number of arguments of the ``@njit`` function ``fn`` after ``(t, y, out)``."""
    return len(inspect.signature(getattr(fn, "py_func", fn)).parameters) - 3


#: Stages ``lo`` to ``hi - 1``: their states into ``ytmp``, derivatives into ``K[s]``.
_STAGES = """for s in range({lo}, {hi}):
    for i in range(N):
        acc = 0.0
        for j in range(s):
            acc += _A[s, j] * K[j, i]
        ytmp[i] = y[i] + h * acc
    rhs(t + _C[s] * h, ytmp, K[s]{call})"""

#: Source of ``initial_step``, ``step`` and ``dense`` (documented in :func:`make_stepper`);
#: ``{unpack}`` unpacks ``args`` into ``arg0, arg1, ...``, ``{call}`` passes them on and
#: ``{stages_step}``, ``{stages_dense}`` are :data:`_STAGES` of the step and the dense output.
_SOURCE = """def initial_step(t, y, f, rtol, atol, span, args):
{unpack}    N = y.shape[0]
    scale = np.empty(N)
    for i in range(N):
        scale[i] = atol[i] + abs(y[i]) * rtol
    d0 = rms(y, scale)
    d1 = rms(f, scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, span)
    y1 = y + h0 * f
    f1 = np.empty(N)
    rhs(t + h0, y1, f1{call})
    d2 = rms(f1 - f, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100.0 * h0, h1, span)


def step(t, t_end, y, f, h_abs, n_err, rtol, atol, args, K, ytmp, ynew):
{unpack}    N = y.shape[0]
    min_step = 10.0 * {eps} * max(abs(t), 1e-300)
    rejected = 0
    h = 0.0
    t_new = t
    while True:
        if h_abs < min_step:
            return 1, t_new, h, h_abs, h_abs, rejected
        t_new = min(t + h_abs, t_end)
        h = t_new - t
        h_abs = abs(h)
        for i in range(N):
            K[0, i] = f[i]
{stages_step}
        for i in range(N):
            acc = 0.0
            for j in range({ns}):
                acc += _B[j] * K[j, i]
            ynew[i] = y[i] + h * acc
        rhs(t_new, ynew, K[{ns}]{call})
        e5 = 0.0
        e3 = 0.0
        finite = True
        for i in range(n_err):
            a5 = 0.0
            a3 = 0.0
            for j in range({ns} + 1):
                a5 += _E5[j] * K[j, i]
                a3 += _E3[j] * K[j, i]
            sc = atol[i] + max(abs(y[i]), abs(ynew[i])) * rtol
            e5 += (a5 / sc) ** 2
            e3 += (a3 / sc) ** 2
            if not math.isfinite(ynew[i]):
                finite = False
        if e5 == 0.0 and e3 == 0.0:
            err = 0.0
        else:
            err = h_abs * e5 / math.sqrt((e5 + 0.01 * e3) * n_err)
        if not finite or not math.isfinite(err):
            return 2, t_new, h, h_abs, h_abs, rejected
        if err < 1.0:
            if err == 0.0:
                factor = {max_factor}
            else:
                factor = min({max_factor}, {safety} * err ** {exponent})
            if rejected > 0:
                factor = min(1.0, factor)
            return 0, t_new, h, h_abs, h_abs * factor, rejected
        h_abs *= max({min_factor}, {safety} * err ** {exponent})
        rejected += 1


def dense(t, h, y, ynew, K, ytmp, F, args):
{unpack}    N = y.shape[0]
{stages_dense}
    for i in range(N):
        dy = ynew[i] - y[i]
        F[0, i] = dy
        F[1, i] = h * K[0, i] - dy
        F[2, i] = 2.0 * dy - h * (K[{ns}, i] + K[0, i])
        for r in range(4):
            acc = 0.0
            for j in range({ne}):
                acc += _D[r, j] * K[j, i]
            F[3 + r, i] = h * acc
"""
