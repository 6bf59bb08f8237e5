"""Batched modal predictions and target residuals of a calibration.

One call of :meth:`ModalProblem.predict` assembles a whole batch of parameter sets
(``powertrain(..., overrides={name: array})`` or a user's network builder) and solves the
damped eigenproblem of Eq. 14 for all of them at once (:func:`dctvib.modal_analysis`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..deprecation import renamed
from ..errors import DctvibError, InputError, ParameterError
from ..linear.modal import modal_analysis
from ..model import AssembledSystem, TorsionalNetwork, assemble
from ..vocabulary import DEFAULT_VEHICLE, grounded_to_vehicle, vehicle_of
from .space import ParameterSpace
from .targets import TargetSet

__all__ = ["ModalProblem", "make_problem", "PENALTY"]

#: Prediction used for a variant whose eigenproblem fails (never returned to users).
PENALTY = 1e6


@dataclass(frozen=True)
class ModalProblem:
    """Targets, variables and the model that maps parameter values to modes.

    Attributes
    ----------
    model : str or callable
        ``"single"``/``"dual"`` (a preset) or ``build(values) -> TorsionalNetwork`` for a
        network of your own (values: dict of scalars or arrays, SI units).
    space : ParameterSpace
        The varied parameters.
    targets : TargetSet
        Target modes (elastic modes, ascending).
    base : dict
        Values of every parameter not varied (base set plus fixed values), SI units.
    gear, vehicle, params : preset options (ignored for a user network).
    """

    model: Any
    space: ParameterSpace
    targets: TargetSet
    base: Mapping[str, float]
    gear: int = 4
    vehicle: str = DEFAULT_VEHICLE
    params: Any = None
    _vec: tuple = field(default=(), repr=False, compare=False)
    _shape: tuple = field(default=(), repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "_vec", self.targets.vector())
        n_el = self.n_elastic()
        if self.targets.n_modes > n_el:
            raise InputError(f"the model has only {n_el} elastic modes, the target file lists "
                             f"{self.targets.n_modes}", field="targets",
                             value=self.targets.name)
        entries = self.targets.shape_entries()
        if entries:
            dofs = self.system(self.space.to_physical(np.full((1, self.space.n), 0.5))).dofs
            for k, m in enumerate(self.targets.modes, start=1):
                for d, _ in m.shape or ():
                    if d not in dofs:
                        raise InputError(f"unknown DOF (known: {', '.join(dofs)})",
                                         field=f"mode[{k}].shape.{d}", value=d)
            first = len(self.values) - len(entries)
            spec = []
            for j, (k, dof, _) in enumerate(entries):
                m = self.targets.modes[k]
                names = [d for d, _ in m.shape]
                spec.append((first + j, k, dofs.index(m.shape_reference),
                             dict(m.shape)[m.shape_reference],
                             None if dof is None else dofs.index(dof),
                             [dofs.index(d) for d in names],
                             np.array([v for _, v in m.shape], float)))
            object.__setattr__(self, "_shape", tuple(spec))

    # -- model evaluation -------------------------------------------------------------
    def system(self, x: np.ndarray) -> AssembledSystem:
        """Assembled batch for parameter values ``x`` (B, n_var)."""
        x = np.atleast_2d(np.asarray(x, float))
        values = {n: x[:, j] for j, n in enumerate(self.space.names)}
        if callable(self.model):
            vals = dict(self.base)
            vals.update(values)
            net = self.model(vals)
            if not isinstance(net, TorsionalNetwork):
                raise InputError("the model builder must return a TorsionalNetwork",
                                 field="model", value=type(net).__name__)
            return assemble(net)
        from ..presets import powertrain

        over = dict(self.base)
        over.update(values)
        return powertrain(self.model, self.params, self.gear, self.vehicle, over).system

    def n_elastic(self) -> int:
        """Number of elastic (non rigid-body) modes of the model."""
        x = self.space.to_physical(np.full((1, self.space.n), 0.5))
        sys = self.system(x)
        return sys.n - sys.n_rigid

    def modes(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Damped frequencies (Hz) and damping ratios of the elastic modes, (B, n_el)."""
        return self._modes(x, False)[:2]

    def _modes(self, x: np.ndarray, shapes: bool):
        """(frequencies, damping ratios, complex shapes (B, n_dof, n_el) or None)."""
        x = np.atleast_2d(np.asarray(x, float))
        try:
            sys = self.system(x)
            res = modal_analysis(sys)
            nr = sys.n_rigid
            f, z = res.frequency_hz[..., nr:], res.damping_ratio[..., nr:]
            phi = (res.shape[..., nr:].reshape((len(x),) + res.shape.shape[-2:-1] + (-1,))
                   if shapes else None)
            return f.reshape(len(x), -1), z.reshape(len(x), -1), phi
        except ParameterError:
            raise
        except DctvibError:
            if len(x) == 1:
                n = self.n_elastic()
                sys = self.system(x)
                return (np.full((1, n), PENALTY), np.full((1, n), PENALTY),
                        np.full((1, sys.n, n), PENALTY, complex) if shapes else None)
            parts = [self._modes(row[None, :], shapes) for row in x]
            return (np.concatenate([p[0] for p in parts]),
                    np.concatenate([p[1] for p in parts]),
                    np.concatenate([p[2] for p in parts]) if shapes else None)

    def predict(self, x: np.ndarray) -> np.ndarray:
        """The predicted target values (B, n_targets) for parameter values (B, n_var):
        frequencies (Hz), damping ratios, then shape amplitudes (the target's scale, see
        :mod:`.targets`) or MAC values."""
        f, z, phi = self._modes(x, bool(self._shape))
        _, _, idx, damp = self._vec
        out = np.where(damp, z[:, idx], f[:, idx])
        for col, k, ref, ref_value, dof, listed, t in self._shape:
            p = phi[:, :, k]
            if dof is not None:
                with np.errstate(divide="ignore", invalid="ignore"):
                    v = np.real(p[:, dof] / p[:, ref]) * ref_value
                out[:, col] = np.where(np.isfinite(v), v, PENALTY)
            else:
                q = p[:, listed]
                num = np.abs(q.conj() @ t) ** 2
                den = np.sum(np.abs(q) ** 2, axis=1) * float(t @ t)
                out[:, col] = num / np.maximum(den, 1e-300)
        return out

    @property
    def values(self) -> np.ndarray:
        """Target values (n_targets,)."""
        return self._vec[0]

    @property
    def tolerances(self) -> np.ndarray:
        """Target tolerances (n_targets,)."""
        return self._vec[1]

    @property
    def is_damping(self) -> np.ndarray:
        """Which targets are damping ratios (n_targets,)."""
        return self._vec[3]

    @property
    def mode_index(self) -> np.ndarray:
        """Target mode (0-based among the elastic modes) of each target value."""
        return self._vec[2]

    def residual(self, z: np.ndarray, centers: np.ndarray | None = None) -> np.ndarray:
        """Tolerance-scaled residuals ``(prediction - center) / tolerance``, (B, n_targets).

        ``|residual| <= 1`` everywhere means the set reproduces the targets.
        """
        c = self.values if centers is None else centers
        return (self.predict(self.space.to_physical(z)) - c) / self.tolerances

    def jacobian(self, z: np.ndarray, r: np.ndarray, centers=None, step: float = 1e-7,
                 ) -> np.ndarray:
        """Forward-difference Jacobian d residual / dz, (B, n_targets, n_var), with all
        ``B * n_var`` perturbed sets evaluated in one batched call."""
        z = np.atleast_2d(z)
        B, n = z.shape
        h = np.where(z + step <= 1.0, step, -step)  # stay inside the box
        zp = np.repeat(z[:, None, :], n, axis=1)
        zp[:, np.arange(n), np.arange(n)] += h
        c = None if centers is None else np.repeat(np.atleast_2d(centers), n, axis=0)
        rp = self.residual(zp.reshape(B * n, n), c).reshape(B, n, -1)
        return np.swapaxes((rp - r[:, None, :]) / h[:, :, None], 1, 2)


@renamed(grounded=("vehicle", grounded_to_vehicle))
def make_problem(model, space: ParameterSpace, targets: TargetSet, *, params=None,
                 gear: int | None = None, vehicle: str = DEFAULT_VEHICLE,
                 fixed: Mapping[str, float] | None = None,
                 base: Mapping[str, float] | None = None) -> ModalProblem:
    """Check names and build a :class:`ModalProblem` (preset or user network).

    Raises
    ------
    ParameterError
        A varied or fixed parameter unknown to the model, or both fixed and varied.
    """
    fixed = dict(fixed or {})
    both = set(fixed) & set(space.names)
    if both:
        raise ParameterError("parameter both fixed and varied", field="--set",
                             value=sorted(both)[0])
    if callable(model):
        vals = dict(base or {})
        vals.update(fixed)
        return ModalProblem(model, space, targets, vals)
    from ..driveline import Driveline

    if isinstance(model, Driveline):
        return _driveline_problem(model, space, targets, params, gear, vehicle, fixed)
    from ..parameters import (
        DEFAULT_SET,
        MODEL_SYMBOLS,
        check_model,
        check_value,
        load_parameter_set,
    )

    model = check_model(model)
    gear = 4 if gear is None else gear  # the paper's default gear
    pset = load_parameter_set(params if params is not None else DEFAULT_SET)
    known = MODEL_SYMBOLS[model]
    for name in list(space.names) + list(fixed):
        if name not in known:
            raise ParameterError(f"not a parameter of the {model} model (known: "
                                 f"{', '.join(known)})", field="parameter", value=name)
    for name, v in fixed.items():
        check_value(name, v)
    for var in space.variables:
        check_value(var.name, var.low if var.low != 0 else 0.0)
        check_value(var.name, var.high)
    resolved = pset.resolve(model, gear).scalars()
    vals = {k: resolved[k] for k in known}
    vals.update(fixed)
    return ModalProblem(model, space, targets, vals, gear, vehicle_of(vehicle), pset)



def _driveline_problem(d, space: ParameterSpace, targets: TargetSet, params, gear, vehicle,
                       fixed: Mapping[str, float]) -> ModalProblem:
    """:func:`make_problem` of a :class:`~dctvib.driveline.Driveline`: the varied and
    fixed names are its values (``settable``), checked against their quantities' ranges;
    the base is its values in ``gear`` (None: its default)."""
    gear = d.default_gear if gear is None else d.check_gear(gear)
    for name, v in fixed.items():
        d.check_value(name, v)
    for var in space.variables:
        d.check_value(var.name, var.low)
        d.check_value(var.name, var.high)
    from ..parameters import DEFAULT_SET

    own = d.parameter_set is None and (params is None or str(params) == DEFAULT_SET)
    resolved = d.parameters_for(gear, None, None if own else params).values
    vals = {k: float(resolved[k]) for k in d.settable if k in resolved}
    vals.update(fixed)
    return ModalProblem(d, space, targets, vals, gear, vehicle_of(vehicle),
                        DEFAULT_SET if own else params)
