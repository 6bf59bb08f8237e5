"""Events on the stepper's dense output: the crossing rule and its location by bisection.

An event function ``g`` (one value per event, at a time and state) fires when it crosses
zero upwards within an accepted step: negative at the step's start and non-negative at
its end, or exactly zero at the start (a contact just made or left) and positive at the
end. The crossing is located on the 7th-order dense output (:func:`.dop853.dense_eval`)
by bisection down to the round-off of the time (``4 eps |t|``), as the event handling of
DOP853 in Hairer, Norsett & Wanner, *Solving ODEs I*, Sec. II.6 (dense output for
discontinuities), with bisection in place of their root finder so that the located
state is on the side where the event has fired.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ...compiled import njit
from .dop853 import EPS, dense_eval, n_args

__all__ = ["fires", "make_locator", "MAX_BISECTIONS"]

#: Halvings of the step at most (2^-60 of a step is below any time's round-off).
MAX_BISECTIONS = 60


@njit(cache=True)
def fires(g_start, g_end):
    """True if an event with value ``g_start`` at a step's start and ``g_end`` at its end
    crosses zero upwards (see the module docstring)."""
    return (g_start < 0.0 and g_end >= 0.0) or (g_start == 0.0 and g_end > 0.0)


def make_locator(event: Any) -> Callable[..., float]:
    """Compile the bisection for the event function ``event(t, x, g, *args)`` (an
    ``@njit`` function of fixed arguments writing every event's value at time ``t``, s,
    and state ``x`` into ``g``; ``locate`` takes ``args`` as one tuple and unpacks it
    once a call and is compiled without reference counting, as the step of
    :func:`.dop853.make_stepper` is).

    Returns
    -------
    locate(k, g_start, F, y, t, h, x, g, args) -> theta
        The fraction of the step ``h`` (s) from ``t`` at which event ``k``, of value
        ``g_start`` at the step's start ``y``, has fired on the dense output of
        coefficients ``F``: the upper end of the bracket once it is narrower than the
        round-off of ``t``. ``x`` and ``g`` are scratch (the state and the events at
        the last point tried).
    """

    names = [f"arg{k}" for k in range(n_args(event))]
    unpack = f"    {', '.join(names)}, = args\n" if names else ""
    call = "".join(", " + a for a in names)
    namespace = {"event": event, "dense_eval": dense_eval, "fires": fires}
    exec(_LOCATE_SOURCE.format(unpack=unpack, call=call, n=MAX_BISECTIONS, eps=repr(EPS)),
         namespace)  # noqa: S102 - the bisection below, with ``args`` unpacked once a call
    return njit(_nrt=False)(namespace["locate"])


_LOCATE_SOURCE = """def locate(k, g_start, F, y, t, h, x, g, args):
{unpack}    lo = 0.0
    hi = 1.0
    for _it in range({n}):
        mid = 0.5 * (lo + hi)
        dense_eval(F, y, mid, x)
        event(t + mid * h, x, g{call})
        if fires(g_start, g[k]):
            hi = mid
        else:
            lo = mid
        if (hi - lo) * h <= 4.0 * {eps} * max(abs(t), 1e-12):
            break
    return hi
"""
