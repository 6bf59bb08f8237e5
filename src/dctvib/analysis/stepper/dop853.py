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
        as one tuple, unpack it once a call and call ``rhs`` directly with its items.
        Their source is generated from the tableau, each stage written out with its
        coefficients as constants (no loop over the stages; with a stage helper called
        per stage and a wrapper unpacking ``args`` per call the kernels ran about 2x
        slower than the hand-written steps before).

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

    namespace = {"rhs": rhs, "math": math, "np": np, "rms": rms}
    exec(_step_source(n_args(rhs)), namespace)  # noqa: S102 - source generated from the tableau
    return Stepper(*(njit(namespace[name]) for name in ("initial_step", "step", "dense")))


def n_args(fn: Any) -> int:
    """The number of arguments of the ``@njit`` function ``fn`` after ``(t, y, out)``."""
    return len(inspect.signature(getattr(fn, "py_func", fn)).parameters) - 3


def _num(x: float) -> str:
    """``x`` as Python source that reads back as the same float64."""
    return repr(float(x))


def _stage(s: int, pad: str, extra: str) -> list[str]:
    """Source of stage ``s``: its state into ``ytmp``, its derivative into ``K[s]``, the
    sum over the earlier stages unrolled with the tableau's coefficients as literals (in
    the order, and with the zeros, of the loop ``acc += A[s, j] * K[j, i]``)."""
    lines = [f"{pad}for i in range(N):", f"{pad}    acc = 0.0"]
    lines += [f"{pad}    acc += {_num(_A[s, j])} * K[{j}, i]" for j in range(s)]
    lines += [f"{pad}    ytmp[i] = y[i] + h * acc",
              f"{pad}rhs(t + {_num(_C[s])} * h, ytmp, K[{s}]{extra})"]
    return lines


def _sum(coef, n: int, name: str, pad: str) -> list[str]:
    """``name = sum_j coef[j] * K[j, i]`` for ``j < n``, unrolled in the loop's order."""
    return [f"{pad}{name} = 0.0"] + [f"{pad}{name} += {_num(coef[j])} * K[{j}, i]"
                                     for j in range(n)]


def _step_source(n_extra: int) -> str:
    """Source of ``initial_step``, ``step`` and ``dense`` (documented in
    :func:`make_stepper`) for a right-hand side of ``n_extra`` arguments after
    ``(t, y, out)``: each stage written out with its coefficients as constants, and
    ``args`` unpacked once a call, so numba compiles no loop over the stages, no load of
    a coefficient and no unpacking of ``args`` for each stage."""
    p8, p12, p16 = " " * 8, " " * 12, " " * 16
    names = [f"arg{k}" for k in range(n_extra)]  # no clash with the locals
    extra = "".join(", " + a for a in names)
    unpack = [f"    {', '.join(names)}, = args"] if names else []
    src = ["def initial_step(t, y, f, rtol, atol, span, args):"] + unpack + [
           "    N = y.shape[0]",
           "    scale = np.empty(N)",
           "    for i in range(N):",
           "        scale[i] = atol[i] + abs(y[i]) * rtol",
           "    d0 = rms(y, scale)",
           "    d1 = rms(f, scale)",
           "    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1",
           "    h0 = min(h0, span)",
           "    y1 = y + h0 * f",
           "    f1 = np.empty(N)",
           f"    rhs(t + h0, y1, f1{extra})",
           "    d2 = rms(f1 - f, scale) / h0",
           "    if d1 <= 1e-15 and d2 <= 1e-15:",
           "        h1 = max(1e-6, h0 * 1e-3)",
           "    else:",
           "        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)",
           "    return min(100.0 * h0, h1, span)",
           "",
           "def step(t, t_end, y, f, h_abs, n_err, rtol, atol, args, K, ytmp, ynew):"] + unpack + [
           "    N = y.shape[0]",
           f"    min_step = 10.0 * {_num(EPS)} * max(abs(t), 1e-300)",
           "    rejected = 0",
           "    h = 0.0",
           "    t_new = t",
           "    while True:",
           "        if h_abs < min_step:",
           "            return 1, t_new, h, h_abs, h_abs, rejected",
           "        t_new = min(t + h_abs, t_end)",
           "        h = t_new - t",
           "        h_abs = abs(h)",
           "        for i in range(N):",
           "            K[0, i] = f[i]"]
    for s in range(1, N_STAGES):
        src += _stage(s, p8, extra)
    src += [f"{p8}for i in range(N):"] + _sum(_B, N_STAGES, "acc", p12)
    src += [f"{p12}ynew[i] = y[i] + h * acc",
            f"{p8}rhs(t_new, ynew, K[{N_STAGES}]{extra})",
            f"{p8}e5 = 0.0",
            f"{p8}e3 = 0.0",
            f"{p8}finite = True",
            f"{p8}for i in range(n_err):",
            f"{p12}a5 = 0.0",
            f"{p12}a3 = 0.0"]
    for j in range(N_STAGES + 1):
        src += [f"{p12}a5 += {_num(_E5[j])} * K[{j}, i]",
                f"{p12}a3 += {_num(_E3[j])} * K[{j}, i]"]
    src += [f"{p12}sc = atol[i] + max(abs(y[i]), abs(ynew[i])) * rtol",
            f"{p12}e5 += (a5 / sc) ** 2",
            f"{p12}e3 += (a3 / sc) ** 2",
            f"{p12}if not math.isfinite(ynew[i]):",
            f"{p16}finite = False",
            f"{p8}if e5 == 0.0 and e3 == 0.0:",
            f"{p12}err = 0.0",
            f"{p8}else:",
            f"{p12}err = h_abs * e5 / math.sqrt((e5 + 0.01 * e3) * n_err)",
            f"{p8}if not finite or not math.isfinite(err):",
            f"{p12}return 2, t_new, h, h_abs, h_abs, rejected",
            f"{p8}if err < 1.0:",
            f"{p12}if err == 0.0:",
            f"{p16}factor = {_num(_MAX_FACTOR)}",
            f"{p12}else:",
            f"{p16}factor = min({_num(_MAX_FACTOR)}, {_num(_SAFETY)} * err ** {_num(_EXPONENT)})",
            f"{p12}if rejected > 0:",
            f"{p16}factor = min(1.0, factor)",
            f"{p12}return 0, t_new, h, h_abs, h_abs * factor, rejected",
            f"{p8}h_abs *= max({_num(_MIN_FACTOR)}, {_num(_SAFETY)} * err ** {_num(_EXPONENT)})",
            f"{p8}rejected += 1",
            "",
            "def dense(t, h, y, ynew, K, ytmp, F, args):"] + unpack + [
            "    N = y.shape[0]"]
    for s in range(N_STAGES + 1, N_STAGES_EXTENDED):
        src += _stage(s, " " * 4, extra)
    src += ["    for i in range(N):",
            f"{p8}dy = ynew[i] - y[i]",
            f"{p8}F[0, i] = dy",
            f"{p8}F[1, i] = h * K[0, i] - dy",
            f"{p8}F[2, i] = 2.0 * dy - h * (K[{N_STAGES}, i] + K[0, i])"]
    for r in range(4):
        src += _sum(_D[r], N_STAGES_EXTENDED, "acc", p8) + [f"{p8}F[{3 + r}, i] = h * acc"]
    return "\n".join(src) + "\n"

