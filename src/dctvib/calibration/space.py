"""The calibrated variables: names, bounds, scaling (log or linear) and starting values.

The solvers work in unit coordinates ``z`` in [0, 1]: ``u = log(x)`` for a log-scaled
variable and ``u = x`` for a linear one, then ``z = (u - u_low) / (u_high - u_low)``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from ..errors import InputError

__all__ = ["Variable", "ParameterSpace", "parse_vary"]


@dataclass(frozen=True)
class Variable:
    """One calibrated parameter.

    Attributes
    ----------
    name : str
        Parameter symbol (e.g. ``"K1"``), SI units.
    low, high : float
        Bounds, ``low < high`` (``low > 0`` for a log-scaled variable).
    log : bool
        Log-scaled (multiplicative) search and sensitivities.
    start : float, optional
        Value of the first start (inside the bounds).
    """

    name: str
    low: float
    high: float
    log: bool = True
    start: float | None = None

    def __post_init__(self):
        for key, v in (("low", self.low), ("high", self.high)):
            if not isinstance(v, int | float) or isinstance(v, bool) or not math.isfinite(v):
                raise InputError(f"bound {key} must be a finite number", field=self.name,
                                 value=v)
        if self.low >= self.high:
            raise InputError("bounds need LOW < HIGH", field=self.name,
                             value=f"{self.low:g}:{self.high:g}")
        if self.log and self.low <= 0:
            raise InputError("a log-scaled variable needs LOW > 0 (use :lin)",
                             field=self.name, value=f"{self.low:g}:{self.high:g}")
        if self.start is not None and not (self.low <= self.start <= self.high):
            raise InputError(f"start outside its bounds [{self.low:g}, {self.high:g}]",
                             field=f"start {self.name}", value=self.start)


def parse_vary(item: str) -> Variable:
    """Parse ``NAME=LOW:HIGH[:log|:lin]`` (log by default when LOW > 0)."""
    name, sep, rest = item.partition("=")
    name = name.strip()
    parts = rest.split(":")
    if not sep or not name or len(parts) not in (2, 3):
        raise InputError("expected NAME=LOW:HIGH[:log|:lin]", field="--vary", value=item)
    try:
        low, high = float(parts[0]), float(parts[1])
    except ValueError:
        raise InputError("LOW and HIGH must be numbers", field="--vary", value=item) from None
    if len(parts) == 3 and parts[2] not in ("log", "lin"):
        raise InputError("scale must be log or lin", field="--vary", value=item)
    log = parts[2] == "log" if len(parts) == 3 else low > 0
    return Variable(name, low, high, log)


@dataclass(frozen=True)
class ParameterSpace:
    """The ordered calibrated variables and their unit-cube transform."""

    variables: tuple[Variable, ...]

    @classmethod
    def of(cls, variables: Iterable[Variable | str] | Mapping) -> ParameterSpace:
        """From Variables, ``NAME=LOW:HIGH`` strings, or ``{name: (low, high)}`` (log-scaled
        when low > 0)."""
        if isinstance(variables, Mapping):
            items = []
            for k, v in variables.items():
                lo, hi = (float(x) for x in v)
                items.append(Variable(k, lo, hi, lo > 0))
        else:
            items = [v if isinstance(v, Variable) else parse_vary(v) for v in variables]
        if not items:
            raise InputError("name at least one parameter to vary", field="--vary", value=None)
        names = [v.name for v in items]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise InputError("parameter varied twice", field="--vary", value=sorted(dup)[0])
        return cls(tuple(items))

    @property
    def names(self) -> tuple[str, ...]:
        """Variable names, in order."""
        return tuple(v.name for v in self.variables)

    @property
    def n(self) -> int:
        """Number of variables."""
        return len(self.variables)

    def _u_bounds(self):
        lo = np.array([math.log(v.low) if v.log else v.low for v in self.variables])
        hi = np.array([math.log(v.high) if v.log else v.high for v in self.variables])
        return lo, hi

    @property
    def is_log(self) -> np.ndarray:
        """Boolean mask of the log-scaled variables."""
        return np.array([v.log for v in self.variables])

    def to_physical(self, z: np.ndarray) -> np.ndarray:
        """Unit coordinates (..., n) -> parameter values (..., n), SI units."""
        lo, hi = self._u_bounds()
        u = lo + np.asarray(z, float) * (hi - lo)
        return np.where(self.is_log, np.exp(u), u)

    def to_unit(self, x: np.ndarray) -> np.ndarray:
        """Parameter values (..., n) -> unit coordinates (..., n)."""
        lo, hi = self._u_bounds()
        x = np.asarray(x, float)
        u = np.where(self.is_log, np.log(np.where(self.is_log, np.abs(x) + 1e-300, 1.0)), x)
        return (u - lo) / (hi - lo)

    def dlogx_dz(self, x: np.ndarray) -> np.ndarray:
        """d log(x) / dz per variable at ``x`` (chain rule to log-parameter sensitivities)."""
        lo, hi = self._u_bounds()
        return np.where(self.is_log, hi - lo, (hi - lo) / np.asarray(x, float))

    def first_start(self, base: Mapping[str, float]) -> np.ndarray:
        """The first start (unit coordinates): explicit starts, else the base value if
        inside the bounds, else the (geometric) middle of the bounds."""
        z = np.empty(self.n)
        for j, v in enumerate(self.variables):
            x = v.start
            if x is None:
                b = base.get(v.name)
                x = b if b is not None and v.low <= b <= v.high else None
            z[j] = 0.5 if x is None else float(self.to_unit(
                np.array([x if k == j else v2.low for k, v2 in enumerate(self.variables)]))[j])
        return np.clip(z, 0.0, 1.0)

    def starts(self, n: int, base: Mapping[str, float], seed: int | None) -> np.ndarray:
        """``n`` starts (n, n_var) in unit coordinates: the first start, then uniform
        random points (seeded) in the unit cube, i.e. log-uniform for log variables."""
        if n < 1:
            raise InputError("need at least one start", field="--starts", value=n)
        rng = np.random.default_rng(seed)
        z = rng.random((n, self.n))
        z[0] = self.first_start(base)
        return z
