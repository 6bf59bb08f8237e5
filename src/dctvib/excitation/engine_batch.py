"""A batch of engines as padded order arrays, for the batched steady state (Eqs. 15, 19).

Engines have different numbers of harmonics (Table 2: two for the inline four,
three for the inline six and the V8). Stacked, each engine's orders are padded
to the longest list with entries of zero amplitude that are flagged in ``mask``
and never solved for.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import ExcitationError
from . import EngineModel, engine

__all__ = ["EngineBatch"]


@dataclass(frozen=True)
class EngineBatch:
    """Engines per variant: a table of distinct engines and an index array.

    Attributes
    ----------
    engines : tuple of EngineModel
        The distinct engines.
    index : ndarray of int
        Which engine each variant uses; its shape is the engine batch shape
        (``()`` for one engine).
    """

    engines: tuple[EngineModel, ...]
    index: np.ndarray

    @classmethod
    def of(cls, spec, index=None) -> EngineBatch:
        """Build from an engine, a preset name / TOML path, a sequence of those, or a batch.

        Parameters
        ----------
        spec : EngineModel, str, Path, sequence of them, or EngineBatch
            One engine (batch shape ``()``) or several (batch shape ``(len(spec),)``).
        index : array_like of int, optional
            Engine per variant (values in ``0 .. len(spec) - 1``); default one variant
            per engine given.

        Raises
        ------
        ExcitationError
            For an unknown engine or an index outside the table.
        """
        if isinstance(spec, EngineBatch):
            if index is None:
                return spec
            return cls(spec.engines, np.asarray(spec.index)[np.asarray(index)])
        if isinstance(spec, Sequence) and not isinstance(spec, str | bytes):
            engines = tuple(engine(e) for e in spec)
            if not engines:
                raise ExcitationError("at least one engine is needed", field="engine",
                                      value=[])
            idx = np.arange(len(engines)) if index is None else np.asarray(index)
        else:
            engines = (engine(spec),)
            idx = np.asarray(0 if index is None else index)
        if not np.issubdtype(idx.dtype, np.integer) or (
                idx.size and (idx.min() < 0 or idx.max() >= len(engines))):
            raise ExcitationError(f"engine index must be an integer in 0..{len(engines) - 1}",
                                  field="engine_index", value=idx.reshape(-1)[:3].tolist())
        return cls(engines, idx)

    @property
    def shape(self) -> tuple[int, ...]:
        """Engine batch shape."""
        return tuple(np.shape(self.index))

    @property
    def n_orders(self) -> int:
        """Length of the padded order axis (the most harmonics of any engine)."""
        return max(len(e.harmonics) for e in self.engines)

    def _table(self, attr: str, fill: float) -> np.ndarray:
        K = self.n_orders
        tab = np.full((len(self.engines), K), fill, dtype=float)
        for r, e in enumerate(self.engines):  # over distinct engines, not variants
            vals = getattr(e, attr)
            tab[r, :len(vals)] = vals
        return tab

    def orders(self) -> np.ndarray:
        """Harmonic orders n_k (per revolution), shape ``shape + (K,)``; padding 0."""
        return self._table("orders", 0.0)[self.index]

    def amplitudes(self) -> np.ndarray:
        """Amplitudes A_k (fraction of mean torque), shape ``shape + (K,)``; padding 0."""
        return self._table("amplitudes", 0.0)[self.index]

    def phases(self) -> np.ndarray:
        """Phases p_k (rad), shape ``shape + (K,)``; padding 0."""
        return self._table("phases", 0.0)[self.index]

    def mask(self) -> np.ndarray:
        """True where an order is a real harmonic, False for padding; ``shape + (K,)``."""
        K = self.n_orders
        tab = np.array([[k < len(e.harmonics) for k in range(K)] for e in self.engines])
        return tab[self.index]

    def fundamental_order(self) -> np.ndarray:
        """Lowest common order g of each variant's engine, shape ``shape``."""
        return np.array([e.fundamental_order() for e in self.engines])[self.index]

    def names(self) -> tuple[str, ...]:
        """Names of the distinct engines (indexed by :attr:`index`)."""
        return tuple(e.name for e in self.engines)
