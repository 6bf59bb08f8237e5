"""Engine speeds in rad/s (SI) or rpm, for the Python API and the command line alike.

A speed is a number in rad/s, or a string with its unit: ``"157.08"``, ``"157.08rad/s"``,
``"1500rpm"`` (one revolution per minute is 2 pi / 60 rad/s). :func:`rpm` converts
numbers or arrays in rpm. This module sits below every layer (it imports only
:mod:`dctvib.errors`), so models, excitations and analyses parse speeds the same way.
"""

from __future__ import annotations

import math
import re

import numpy as np

from .errors import InputError

__all__ = ["RPM_TO_RAD_S", "rpm", "speed_rad_s", "speeds_rad_s", "parse_speed_text", "is_rpm"]

#: rad/s per rpm (2 pi / 60).
RPM_TO_RAD_S = 2.0 * math.pi / 60.0

_NUM = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z/]*)\s*$")
_RAD_S = ("", "rad/s", "rads")


def rpm(value):
    """Speed ``value`` in rpm (a number or an array) -> rad/s (``value * 2 pi / 60``).

    >>> round(rpm(3000), 4)
    314.1593

    Raises
    ------
    InputError
        For a boolean, a string (give ``speed="3000rpm"`` to an entry point instead) or
        values that are not finite numbers.
    """
    if isinstance(value, bool | str | bytes) or value is None:
        raise InputError("must be a number of rpm", field="rpm", value=value)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError("must be a number of rpm", field="rpm", value=value) from None
    if not np.all(np.isfinite(arr)):
        raise InputError("must be finite", field="rpm", value=value)
    out = arr * RPM_TO_RAD_S
    return float(out) if out.ndim == 0 else out


def parse_speed_text(text: str, field: str = "speed") -> tuple[float, str]:
    """``"1500rpm"`` -> ``(1500.0, "rpm")``; ``"100"`` or ``"100rad/s"`` -> ``(100.0,
    "rad/s")``: the number as written and its unit (unconverted).

    Raises
    ------
    InputError
        Not a number, or an unknown unit suffix (``1500rmp``), naming ``field``.
    """
    m = _NUM.match(str(text))
    if not m:
        raise InputError("must be a speed in rad/s or rpm, e.g. 157.08 or 1500rpm",
                         field=field, value=text)
    unit = m.group(2).lower()
    if unit in _RAD_S:
        return float(m.group(1)), "rad/s"
    if unit == "rpm":
        return float(m.group(1)), "rpm"
    raise InputError("unknown unit: give rad/s (default) or rpm", field=field, value=text)


def is_rpm(text) -> bool:
    """Whether ``text`` is a string that names rpm (``"1500rpm"``)."""
    return isinstance(text, str) and parse_speed_text(text)[1] == "rpm"


def speed_rad_s(value, field: str = "speed"):
    """A speed as given by a user -> rad/s: numbers pass through untouched, strings are
    read with their unit (``"3000rpm"`` -> 314.159 rad/s, ``"100"`` -> 100.0 rad/s).

    Range checks are the caller's (e.g. :func:`dctvib.excitation.check_speed`).
    """
    if isinstance(value, str):
        number, unit = parse_speed_text(value, field)
        return number * RPM_TO_RAD_S if unit == "rpm" else number
    return value


def speeds_rad_s(values, field: str = "speed"):
    """:func:`speed_rad_s` of a speed or of each speed in a list or tuple that holds
    strings (``["1000rpm", "2000rpm"]`` -> ``[104.72, 209.44]`` rad/s); anything else
    (numbers, arrays) passes through untouched."""
    if isinstance(values, list | tuple) and any(isinstance(v, str) for v in values):
        return [speeds_rad_s(v, field) for v in values]
    return speed_rad_s(values, field)
