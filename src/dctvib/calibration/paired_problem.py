"""Joint calibration of both transmissions: shared symbols once, each model's own beside.

The paper's two models use the same symbols for the engine, the clutch damper, the input
shaft and the vehicle (J1, J2, K1, C1, K2 in Eqs. 1-2 and 7-8; K5, C5, J6 in Eqs. 5-6 and
11-12) and compare the transmission formats with them. A :class:`PairedProblem` stacks the
single and the dual lay-shaft Table 1 problems (:class:`.problem.ModalProblem`) over one
parameter vector: the shared variables once, then ``single.NAME`` and ``dual.NAME`` for
each model's own (gear pair, synchronizer, lay-shafts, final drives). Its residuals are
the two models' residuals side by side (both Table 1 columns), its Jacobian the two
models' Jacobians in their blocks (a model's residuals do not depend on the other's own
parameters: exact zeros there), so the solvers of :mod:`.solver` fit both columns at once.

The other symbols the two sets of equations both print (J3A, J3B, J4, J5A, J5B, K3, K4, i2)
belong to the transmission itself, whose layout differs (K3 and K4 are other shafts in
Eqs. 3-5 than in 9-11, i2 drives one of two lay-shafts; in the shipped set the single's J3B
is the engaged gear with its lay-shaft, the dual's the gear alone), so each model keeps its
own. J5B (final drive and differential) is arguably
one part in both; it is not shared here, as in the issue that asked for the joint ensemble.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .problem import ModalProblem
from .space import ParameterSpace

__all__ = ["PairedProblem", "SHARED", "JOINT_MODELS"]

#: The symbols both models share (Eqs. 1-2, 5-6 with 7-8, 11-12); ``J6`` is fixed.
SHARED = ("J1", "J2", "K1", "C1", "K2", "K5", "C5")
JOINT_MODELS = ("single", "dual")


@dataclass(frozen=True)
class PairedProblem:
    """Both models' Table 1 problems over one parameter vector.

    Attributes
    ----------
    problems : dict
        ``{model: ModalProblem}`` (``single``, ``dual``), each with its own space.
    space : ParameterSpace
        Shared variables (their names), then ``model.NAME`` for each model's own, with the
        models' bounds (the shared bounds must agree).
    """

    problems: dict[str, ModalProblem]
    space: ParameterSpace

    @classmethod
    def of(cls, problems: dict[str, ModalProblem]) -> PairedProblem:
        """Stack ``{model: ModalProblem}``; the shared variables must have equal bounds.

        Raises
        ------
        ValueError
            A shared variable missing from a model or with other bounds.
        """
        first = problems[JOINT_MODELS[0]].space.variables
        shared = [v for v in first if v.name in SHARED]
        for m, p in problems.items():
            mine = {v.name: v for v in p.space.variables}
            for v in shared:
                if mine.get(v.name) != v:
                    raise ValueError(f"shared variable {v.name} differs in model {m}")
        own = [type(v)(f"{m}.{v.name}", v.low, v.high, v.log)
               for m in JOINT_MODELS for v in problems[m].space.variables
               if v.name not in SHARED]
        return cls(dict(problems), ParameterSpace(tuple(shared) + tuple(own)))

    def columns(self, model: str) -> np.ndarray:
        """Indices into the joint vector of ``model``'s own space's variables, in order."""
        names = self.space.names
        return np.array([names.index(n if n in SHARED else f"{model}.{n}")
                         for n in self.problems[model].space.names])

    def split(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """Joint values or unit coordinates (..., n) -> ``{model: (..., n_model)}``."""
        x = np.asarray(x, float)
        return {m: x[..., self.columns(m)] for m in JOINT_MODELS}

    def _rows(self):
        out, first = {}, 0
        for m in JOINT_MODELS:
            k = len(self.problems[m].values)
            out[m] = slice(first, first + k)
            first += k
        return out

    @property
    def values(self) -> np.ndarray:
        """Target values: the single's Table 1 column, then the dual's."""
        return np.concatenate([self.problems[m].values for m in JOINT_MODELS])

    @property
    def tolerances(self) -> np.ndarray:
        """Target tolerances, in the order of :attr:`values`."""
        return np.concatenate([self.problems[m].tolerances for m in JOINT_MODELS])

    def predict(self, x: np.ndarray) -> np.ndarray:
        """Both models' target predictions (B, n_targets) for joint values (B, n_var)."""
        parts = self.split(np.atleast_2d(x))
        return np.concatenate([self.problems[m].predict(parts[m]) for m in JOINT_MODELS],
                              axis=1)

    def residual(self, z: np.ndarray, centers: np.ndarray | None = None) -> np.ndarray:
        """Tolerance-scaled residuals of both columns (B, n_targets), as
        :meth:`.problem.ModalProblem.residual`."""
        c = self.values if centers is None else centers
        return (self.predict(self.space.to_physical(z)) - c) / self.tolerances

    def jacobian(self, z: np.ndarray, r: np.ndarray, centers=None, step: float = 1e-7
                 ) -> np.ndarray:
        """Forward-difference Jacobian (B, n_targets, n_var): each model's own
        :meth:`.problem.ModalProblem.jacobian` in its block, exact zeros elsewhere."""
        z = np.atleast_2d(z)
        c = np.broadcast_to(self.values if centers is None else centers,
                            (len(z), len(self.values)))
        J = np.zeros((len(z), len(self.values), self.space.n))
        parts = self.split(z)
        for m, rows in self._rows().items():
            J[:, rows, self.columns(m)] = self.problems[m].jacobian(parts[m], r[:, rows],
                                                                    c[:, rows], step)
        return J
