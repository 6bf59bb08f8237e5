"""Sleeve actuator force against time: a constant force (step), a ramp, or a table.

All forms are piecewise linear in time and held constant after their last point, so the
compiled engagement kernel evaluates every one of them the same way (N, s).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = ["ActuatorForce", "step", "ramp", "table", "from_csv", "TIME_COLUMNS",
           "FORCE_COLUMNS"]


@dataclass(frozen=True)
class ActuatorForce:
    """Sleeve force F(t), N, piecewise linear through ``(time_s[k], force_n[k])``.

    Attributes
    ----------
    time_s : ndarray
        Strictly increasing times, s, the first 0.
    force_n : ndarray
        Forces at those times, N (> 0 after the first point for a table).
    kind : str
        ``step``, ``ramp`` or ``table``.
    """

    time_s: np.ndarray
    force_n: np.ndarray
    kind: str = "table"

    def __post_init__(self):
        t = np.asarray(self.time_s, dtype=float).reshape(-1)
        f = np.asarray(self.force_n, dtype=float).reshape(-1)
        if t.size == 0 or t.size != f.size:
            raise InputError("an actuator table needs as many forces as times, at least one",
                             field="actuator", value=f"{t.size} times, {f.size} forces")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(f))):
            raise InputError("times and forces must be finite", field="actuator",
                             value=t.tolist()[:4])
        if t[0] != 0:
            raise InputError("actuator times must start at 0 s: the force before the first "
                             "point is not defined (add a point at 0 s)",
                             field="actuator_time_s", value=float(t[0]))
        if np.any(np.diff(t) <= 0):
            raise InputError("actuator times must strictly increase",
                             field="actuator_time_s", value=float(t[1:][np.diff(t) <= 0][0]))
        if np.any(f < 0) or f.max() <= 0:
            raise InputError("actuator forces must be >= 0 N and not all zero",
                             field="actuator_force_n", value=float(f.min()))
        object.__setattr__(self, "time_s", t)
        object.__setattr__(self, "force_n", f)

    @property
    def peak(self) -> float:
        """Largest force, N."""
        return float(self.force_n.max())

    @property
    def constant(self) -> float | None:
        """The force (N) when it is constant from t = 0, else None."""
        return float(self.force_n[0]) if np.all(self.force_n == self.force_n[0]) else None

    def __call__(self, t):
        """F(t), N."""
        return np.interp(t, self.time_s, self.force_n)


def step(force: float) -> ActuatorForce:
    """A constant force ``force`` (N) from t = 0."""
    if not (isinstance(force, int | float) and math.isfinite(force) and force > 0):
        raise InputError("must be a force > 0 N", field="actuator_force", value=force)
    return ActuatorForce(np.array([0.0]), np.array([float(force)]), "step")


def ramp(force: float, rise_time: float) -> ActuatorForce:
    """A force rising linearly from 0 to ``force`` (N) in ``rise_time`` (s), then held."""
    step(force)
    if not (math.isfinite(rise_time) and rise_time >= 0):
        raise InputError("must be >= 0 s", field="actuator_ramp_time", value=rise_time)
    if rise_time == 0:
        return step(force)
    return ActuatorForce(np.array([0.0, rise_time]), np.array([0.0, float(force)]), "ramp")


def table(times, forces) -> ActuatorForce:
    """A force table ``(times s, forces N)`` from t = 0, linear between points, held after
    the last."""
    return ActuatorForce(np.asarray(times, dtype=float), np.asarray(forces, dtype=float),
                         "table")


#: Header names of an actuator table's columns -> factor to SI (s, N).
TIME_COLUMNS = {"time_s": 1.0, "time_ms": 1e-3}
FORCE_COLUMNS = {"force_n": 1.0, "force_kn": 1e3}


def _column_factors(row, path) -> tuple[float, float]:
    """The SI factors of a header line ``time_s|time_ms, force_n|force_kn`` (any case)."""
    names = [c.strip().lower() for c in row]
    if len(names) != 2 or names[0] not in TIME_COLUMNS or names[1] not in FORCE_COLUMNS:
        raise InputError(f"the header of {path} must name the columns' units: "
                         f"{'|'.join(TIME_COLUMNS)},{'|'.join(FORCE_COLUMNS)}",
                         field="actuator_table header", value=",".join(c.strip() for c in row))
    return TIME_COLUMNS[names[0]], FORCE_COLUMNS[names[1]]


def from_csv(path: str | Path) -> ActuatorForce:
    """Read a two-column CSV of force against time, linear between rows, held after the
    last; the first row at t = 0.

    The header names the units: ``time_s`` or ``time_ms``, then ``force_n`` or
    ``force_kn`` (any case), converted to s and N; without a header the columns are s
    and N. Lines starting with ``#`` are skipped.

    Raises
    ------
    InputError
        An unknown header (``t,force_kN``), a row that is not two numbers, no rows, or
        rows that do not start at 0 s and strictly increase.
    """
    import io

    from ..files import read_text_limited

    rows = []
    factors = (1.0, 1.0)
    try:
        text = read_text_limited(path, "actuator_table")
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", field="actuator_table",
                         value=str(path)) from None
    header_allowed = True  # the first line that is not blank or a comment
    with io.StringIO(text, newline="") as fh:
        for i, row in enumerate(csv.reader(fh)):
            if not "".join(row).strip() or row[0].strip().startswith("#"):
                continue
            try:
                if len(row) != 2:
                    raise ValueError
                rows.append((float(row[0]), float(row[1])))
            except ValueError:
                if header_allowed:
                    factors = _column_factors(row, path)
                    header_allowed = False
                    continue
                raise InputError(f"line {i + 1} is not two numbers (time, force)",
                                 field="actuator_table", value=str(path)) from None
            header_allowed = False
    if not rows:
        raise InputError("no rows", field="actuator_table", value=str(path))
    t, f = zip(*rows, strict=True)
    return table(np.asarray(t) * factors[0], np.asarray(f) * factors[1])

