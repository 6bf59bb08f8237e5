"""Speeds on the command line in rad/s (the default) or rpm: ``--speed 157.08``,
``--speed 1500rpm``, ``--speed 157.08rad/s``; ranges ``--speed-range 1000rpm:6000rpm:50``.
Values are converted to rad/s (SI) before anything else sees them."""

from __future__ import annotations

import math

import click

from ..errors import InputError
from ..units import RPM_TO_RAD_S, speed_rad_s

__all__ = ["SPEED", "parse_speed", "RPM_TO_RAD_S"]


def parse_speed(text, field: str = "--speed") -> float:
    """``"1500rpm"`` -> 157.0796 rad/s; ``"100"`` or ``"100rad/s"`` -> 100.0 rad/s
    (:func:`dctvib.units.speed_rad_s`), within the engine speed bounds.

    Raises
    ------
    InputError
        An unknown unit suffix (``1500rmp``), not a number or out of bounds, naming
        ``field``.
    """
    if isinstance(text, int | float) and not isinstance(text, bool):
        return _bounded(float(text), field, text)
    return _bounded(speed_rad_s(str(text), field), field, text)


def _bounded(v: float, field: str, text) -> float:
    """``v`` if finite and its magnitude 0 or within the engine speed bounds (rad/s)."""
    from ..excitation.engine import MAX_SPEED_RAD_S, MIN_SPEED_RAD_S

    if not math.isfinite(v) or abs(v) > MAX_SPEED_RAD_S or 0 < abs(v) < MIN_SPEED_RAD_S:
        raise InputError(f"must be 0 or from {MIN_SPEED_RAD_S:g} to {MAX_SPEED_RAD_S:g} "
                         "rad/s in magnitude", field=field, value=text)
    return v


class SpeedType(click.ParamType):
    """A click type for speeds in rad/s or rpm."""

    name = "RAD_S|RPMrpm"

    def convert(self, value, param, ctx):  # noqa: D102 - click protocol
        if isinstance(value, float):
            return value
        field = f"--{param.name.replace('_', '-')}" if param else "--speed"
        v = parse_speed(value, field=field)
        if v < 0 and field == "--speed":  # an engine speed; named as typed (-100rpm)
            raise InputError("must be a finite speed >= 0 rad/s", field=field, value=value)
        return v


SPEED = SpeedType()
