"""Identifiability of the calibrated parameters at a fit.

The sensitivity matrix ``S[i, j] = d (y_i / tol_i) / d log(x_j)`` of the target values
``y`` (each scaled by its tolerance) to the log-parameters is computed by central
differences, all ``2 n`` perturbed sets in one batched modal analysis. Its singular value
decomposition ``S = U diag(s) V^T`` gives, per row of ``V^T``, a combination of
log-parameters and ``s``, the change of the scaled targets per unit change along it
(a singular value of 1 moves the targets by one tolerance when the combination changes by
a factor e). Combinations with ``s / s_max`` below ``rank_tol`` (and the ``n - m``
combinations a set of ``m < n`` targets cannot see at all) are free: Table 1 leaves them
open. A parameter is identifiable when it has no component along a free combination.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..results.figure import returns_figure
from .problem import ModalProblem

__all__ = ["Identifiability", "identifiability"]


@dataclass(frozen=True)
class Identifiability:
    """Sensitivity matrix and its SVD at one parameter set.

    Attributes
    ----------
    parameters : tuple of str
        Parameter names (columns of ``sensitivity``, entries of each direction).
    targets : tuple of str
        Target labels (rows of ``sensitivity``).
    values : ndarray (n_var,)
        The parameter set, SI units.
    sensitivity : ndarray (n_targets, n_var)
        ``d (y / tol) / d log x``, tolerances per unit log-parameter.
    singular_values : ndarray (n_var,)
        Descending; zero-padded when there are fewer targets than parameters.
    directions : ndarray (n_var, n_var)
        Row k: unit combination of log-parameters with singular value k (sign fixed so
        that its largest entry is positive).
    free : ndarray of bool (n_var,)
        Direction k is free (``s_k <= rank_tol * s_max``).
    identifiable : ndarray of bool (n_var,)
        Parameter j has (numerically) no component along a free direction.
    rank_tol : float
        Relative singular-value threshold.
    """

    parameters: tuple[str, ...]
    targets: tuple[str, ...]
    values: np.ndarray
    sensitivity: np.ndarray
    singular_values: np.ndarray
    directions: np.ndarray
    free: np.ndarray
    identifiable: np.ndarray
    rank_tol: float

    @property
    def relative_singular_values(self) -> np.ndarray:
        """``s / s_max``."""
        smax = self.singular_values[0] if self.singular_values[0] > 0 else 1.0
        return self.singular_values / smax

    def describe(self, k: int, threshold: float = 0.1) -> str:
        """Direction ``k`` as a readable product of powers, e.g. ``C1^0.71 K1^-0.70``."""
        v = self.directions[k]
        order = np.argsort(-np.abs(v))
        terms = [f"{self.parameters[j]}^{v[j]:+.2f}" for j in order if abs(v[j]) >= threshold]
        return " ".join(terms) if terms else "(none)"

    def to_dataframe(self):
        """One row per direction: singular value (absolute, relative), free flag and the
        direction's entry per parameter (``dir_<name>``)."""
        import pandas as pd

        df = pd.DataFrame({"direction": np.arange(1, len(self.singular_values) + 1),
                           "singular_value": self.singular_values,
                           "relative_singular_value": self.relative_singular_values,
                           "free": self.free,
                           "combination": [self.describe(k) for k in
                                           range(len(self.singular_values))]})
        for j, name in enumerate(self.parameters):
            df[f"dir_{name}"] = self.directions[:, j]
        return df

    def parameters_dataframe(self):
        """One row per parameter: value and whether it is identifiable."""
        import pandas as pd

        return pd.DataFrame({"parameter": self.parameters, "value_si": self.values,
                             "identifiable": self.identifiable})

    def to_dict(self) -> dict:
        """The ``identifiability`` object of ``dctvib calibrate --format json``."""
        return {"parameters": list(self.parameters),
                "singular_values": [float(s) for s in self.singular_values],
                "directions": [[float(x) for x in row] for row in self.directions],
                "free": [bool(f) for f in self.free],
                "identifiable": {p: bool(i) for p, i in
                                 zip(self.parameters, self.identifiable, strict=True)}}

    @returns_figure
    def plot(self, axes=None):
        """Singular values and directions (heat map)."""
        from ..plotting.calibration import plot_identifiability

        return plot_identifiability(self, axes=axes)


def sensitivity_matrix(problem: ModalProblem, x: np.ndarray, step: float = 1e-5) -> np.ndarray:
    """``d (y / tol) / d log x`` at ``x`` (n_var,), central differences, one batched call."""
    x = np.asarray(x, float)
    n = x.size
    f = np.exp(step * np.vstack([np.eye(n), -np.eye(n)]))
    X = x[None, :] * f
    Y = problem.predict(X) / problem.tolerances
    S = (Y[:n] - Y[n:]).T / (2.0 * step)
    return np.where(x[None, :] != 0, S, 0.0)


def identifiability(problem: ModalProblem, x: np.ndarray, rank_tol: float = 1e-6,
                    component_tol: float = 1e-3) -> Identifiability:
    """Sensitivity matrix, SVD, free directions and identifiable parameters at ``x``.

    Parameters
    ----------
    problem : ModalProblem
    x : ndarray (n_var,)
        Parameter values (SI units), usually a fit.
    rank_tol : float
        A direction with ``s / s_max <= rank_tol`` is free.
    component_tol : float
        A parameter is identifiable if the norm of its projection on the free directions
        is below this.
    """
    S = sensitivity_matrix(problem, x)
    n = S.shape[1]
    _, s, Vt = np.linalg.svd(S, full_matrices=True)
    s = np.concatenate([s, np.zeros(n - s.size)])
    big = np.argmax(np.abs(Vt), axis=1)
    Vt = Vt * np.sign(Vt[np.arange(n), big])[:, None]
    smax = s[0] if s[0] > 0 else 1.0
    free = s <= rank_tol * smax
    proj = np.linalg.norm(Vt[free], axis=0) if free.any() else np.zeros(n)
    return Identifiability(problem.space.names, problem.targets.labels, np.array(x, float),
                           S, s, Vt, free, proj < component_tol, rank_tol)
