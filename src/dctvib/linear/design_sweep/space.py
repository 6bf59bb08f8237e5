"""A design space: ranges of the paper's parameters and how to sample them."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from ...errors import InputError
from ...parameters import MODEL_SYMBOLS, SYMBOLS, VEHICLE_SYMBOLS, check_value
from ...parameters.symbols import Bound
from .sampling import latin_hypercube

__all__ = ["Scale", "Sampling", "Dimension", "DesignSpace"]


class Scale(StrEnum):
    """How a range is sampled: evenly in the value or in its logarithm."""

    LINEAR = "linear"
    LOG = "log"


class Sampling(StrEnum):
    """Sampling plan of the unit hypercube."""

    LHS = "lhs"  # Latin hypercube (SciPy's samples: .sampling.latin_hypercube)
    SOBOL = "sobol"  # scrambled Sobol' sequence
    RANDOM = "random"  # plain uniform random
    GRID = "grid"  # full factorial grid (n points per dimension)


@dataclass(frozen=True)
class Dimension:
    """One varied parameter: ``symbol`` from ``low`` to ``high`` (SI units of the symbol).

    ``driveline`` (a :class:`~dctvib.driveline.Driveline`, optional): ``symbol`` names one
    of its values (a ``[parameters]`` name, its gear parameter or a road-load symbol,
    :attr:`~dctvib.driveline.Driveline.settable`), checked against that value's quantity;
    None: one of the paper's symbols (Table 1)."""

    symbol: str
    low: float
    high: float
    scale: Scale = Scale.LINEAR
    driveline: object = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        if self.driveline is not None:
            self._check_driveline()
        elif self.symbol not in SYMBOLS:
            raise InputError(f"unknown parameter (known: {', '.join(SYMBOLS)})",
                             field="--vary", value=self.symbol)
        if self.driveline is None:
            for v in (self.low, self.high):
                check_value(self.symbol, v)
            if SYMBOLS[self.symbol].bound is Bound.NONZERO and self.low <= 0:
                raise InputError("a gear ratio's range must be > 0 (the paper's ratios are "
                                 "magnitudes; a range through 0 reaches a singular model)",
                                 field=self.symbol, value=self.low)
        if not self.low < self.high:
            raise InputError("LOW must be smaller than HIGH", field=self.symbol,
                             value=f"{self.low}:{self.high}")
        scale = Scale(self.scale)
        object.__setattr__(self, "scale", scale)
        if scale is Scale.LOG and self.low <= 0:
            raise InputError("a log range needs LOW > 0", field=self.symbol, value=self.low)

    def _check_driveline(self) -> None:
        """The symbol a value of the driveline, ``low`` and ``high`` in its range."""
        from ...driveline.quantities import Quantity
        from ...errors import DctvibError

        d = self.driveline
        try:
            for v in (self.low, self.high):
                d.check_value(self.symbol, v)
        except DctvibError as e:
            raise InputError(e.message, field="--vary" if e.field == "parameter" else e.field,
                             value=e.value) from None
        if d.quantity_of(self.symbol) is Quantity.RATIO and self.low <= 0:
            raise InputError("a gear ratio's range must be > 0 (a range through 0 reaches "
                             "a singular model)", field=self.symbol, value=self.low)

    @classmethod
    def parse(cls, text: str, driveline=None) -> Dimension:
        """Parse ``SYMBOL=LOW:HIGH[:log|linear]``, e.g. ``K1=500:50000:log``; with
        ``driveline`` SYMBOL names one of its values."""
        sym, sep, rng = text.partition("=")
        parts = rng.split(":")
        if not sep or len(parts) not in (2, 3):
            raise InputError("expected SYMBOL=LOW:HIGH[:log|linear]", field="--vary", value=text)
        try:
            low, high = float(parts[0]), float(parts[1])
        except ValueError:
            raise InputError("LOW and HIGH must be numbers", field="--vary", value=text) from None
        if not (math.isfinite(low) and math.isfinite(high)):
            raise InputError("LOW and HIGH must be finite", field="--vary", value=text)
        scale = parts[2] if len(parts) == 3 else "linear"
        if scale not in {s.value for s in Scale}:
            raise InputError("scale must be log or linear", field="--vary", value=text)
        return cls(sym.strip(), low, high, Scale(scale), driveline)

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Map unit-interval samples ``u`` to values of the symbol."""
        if self.scale is Scale.LOG:
            return np.exp(np.log(self.low) + u * (np.log(self.high) - np.log(self.low)))
        return self.low + u * (self.high - self.low)


@dataclass(frozen=True)
class DesignSpace:
    """The varied parameters; the others keep their parameter-set values."""

    dimensions: tuple[Dimension, ...]

    def __post_init__(self):
        if not self.dimensions:
            raise InputError("a design space needs at least one --vary", field="--vary",
                             value=None)
        names = [d.symbol for d in self.dimensions]
        if len(set(names)) != len(names):
            raise InputError("a parameter is varied twice", field="--vary", value=names)

    @property
    def symbols(self) -> tuple[str, ...]:
        """The varied symbols."""
        return tuple(d.symbol for d in self.dimensions)

    def check_model(self, model) -> None:
        """Raise InputError if a varied symbol does not belong to ``model`` ("single",
        "dual" or a :class:`~dctvib.driveline.Driveline`)."""
        if not isinstance(model, str):
            for d in self.dimensions:
                if d.driveline is None or d.driveline != model:
                    Dimension(d.symbol, d.low, d.high, d.scale, model)  # checked on it
            return
        allowed = set(MODEL_SYMBOLS[model]) | set(VEHICLE_SYMBOLS) | {
            f"gear{g}" for g in range(1, 7)}
        for d in self.dimensions:
            if d.symbol not in allowed:
                raise InputError(f"parameter does not occur in the {model} model",
                                 field="--vary", value=d.symbol)

    def sample(self, n: int, method: Sampling = Sampling.LHS, seed: int = 0
               ) -> dict[str, np.ndarray]:
        """``n`` designs (for GRID: ``n`` points per dimension, n^d designs).

        Returns symbol -> array of values, one per design.
        """
        method = Sampling(method)
        d = len(self.dimensions)
        if not (isinstance(n, int | np.integer) and n >= 1):
            raise InputError("must be a positive integer", field="samples", value=n)
        if method is Sampling.GRID:
            axes = np.meshgrid(*[np.linspace(0.0, 1.0, n)] * d, indexing="ij")
            u = np.stack([a.reshape(-1) for a in axes], axis=1)
        elif method is Sampling.LHS:  # SciPy's LatinHypercube(d, seed=seed).random(n)
            u = latin_hypercube(n, d, seed)
        elif method is Sampling.SOBOL:
            from scipy.stats import qmc

            m = int(np.ceil(np.log2(max(n, 2))))
            u = qmc.Sobol(d=d, scramble=True, seed=seed).random_base2(m)[:n]
        else:
            u = np.random.default_rng(seed).random((n, d))
        return {dim.symbol: dim.from_unit(u[:, j]) for j, dim in enumerate(self.dimensions)}
