"""Table 3 jointly with Table 1: can one parameter set give both?

Reading 1 (the paper's): Table 3 is the model of Table 1 with the vehicle grounded, in the
same gear. Grounding one inertia is a rank-one constraint, so the grounded undamped
frequencies interlace with the free ones, ``f_k(free) <= f_k(grounded) <= f_{k+1}(free)``;
Table 3 breaks this against Table 1, so no parameter set can give both (proved from the
printed numbers alone; checked in the free-vibration section).

Reading 2: Table 3 is the grounded model in another engaged gear (another ``i1``), the rest
of the parameters unchanged. Search: every ensemble member (all reproduce Table 1) over a
grid of ``i1`` in one batched modal analysis of the grounded model, then a joint fit of
the best candidates to both tables at once (Table 1 full model in fourth gear, i1 = 1;
Table 3 grounded model with i1 free), with the ensemble's bounds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..parameters import paper_table
from .calibrate import WITHIN
from .ensemble import BASE_SET, Ensemble, ensemble_problem, ensemble_space
from .problem import ModalProblem, make_problem
from .solver import EXACT, batched_lm, polish
from .space import ParameterSpace, Variable
from .targets import ModeTarget, TargetSet

__all__ = ["Table3Search", "table3_targets", "search_table3", "I1_RANGE"]

I1_RANGE = (0.5, 5.0)


def table3_targets(model: str) -> TargetSet:
    """Table 3 (grounded models, 5 modes) with the printed precision as tolerance."""
    t = paper_table("table3", model)
    return TargetSet(f"walker2014-table3-{model}", tuple(
        ModeTarget(float(f), 0.5, float(z), 0.0005)
        for f, z in zip(t.frequency_hz, t.damping_ratio, strict=True)))


class JointProblem:
    """Table 1 (full model, gear 4) and Table 3 (grounded, i1 = last variable) at once;
    the interface of :class:`ModalProblem` that the solvers use."""

    def __init__(self, model: str, frequencies_only: bool = False):
        base_space = ensemble_space(model)
        self.space = ParameterSpace(base_space.variables + (Variable("i1", *I1_RANGE),))
        self.full = ensemble_problem(model, base_space)
        self.grounded = make_problem(model, self.space, table3_targets(model), params=BASE_SET,
                                     vehicle="grounded")
        self.values = np.concatenate([self.full.values, self.grounded.values])
        self.tolerances = np.concatenate([self.full.tolerances, self.grounded.tolerances])
        self.is_damping = np.concatenate([self.full.is_damping, self.grounded.is_damping])
        self.weight = np.where(self.is_damping & frequencies_only, 0.0, 1.0)

    def predict(self, x):
        """Table 1 then Table 3 predictions, (B, 20)."""
        x = np.atleast_2d(x)
        return np.concatenate([self.full.predict(x[:, :-1]), self.grounded.predict(x)], axis=1)

    def residual(self, z, centers=None):
        """Tolerance-scaled residuals (damping weighted 0 for a frequency-only search)."""
        c = self.values if centers is None else centers
        return self.weight * (self.predict(self.space.to_physical(z)) - c) / self.tolerances

    jacobian = ModalProblem.jacobian


@dataclass(frozen=True)
class Table3Search:
    """Outcome of the joint search for one transmission.

    Attributes
    ----------
    model : str
    grid_best_error : float
        Smallest ``max |error| / tolerance`` over Table 3 among ensemble members x i1 grid
        (Table 1 holds for every member by construction).
    grid_best_member, grid_best_i1 : int, float
    fit_error : float
        Best ``max |error| / tolerance`` over both tables after the joint fit.
    fit_table1_error, fit_table3_error : float
        Its parts per table.
    fit_parameters : dict
        The jointly fitted set (SI units), including i1 for Table 3.
    fit_frequency_hz : ndarray (10,)
        Table 1 (modes 2-6) then Table 3 (modes 1-5) frequencies of that set, Hz.
    frequencies_only : bool
        Damping targets ignored.
    """

    model: str
    grid_best_error: float
    grid_best_member: int
    grid_best_i1: float
    fit_error: float
    fit_table1_error: float
    fit_table3_error: float
    fit_parameters: dict
    fit_frequency_hz: np.ndarray
    frequencies_only: bool

    @property
    def possible(self) -> bool:
        """Both tables reproduced within the printed precision."""
        return self.fit_error <= WITHIN


def search_table3(ens: Ensemble, n_i1: int = 181, n_fit: int = 12,
                  frequencies_only: bool = False) -> Table3Search:
    """Grid over (member, i1), then a joint fit from the ``n_fit`` best grid points."""
    prob = JointProblem(ens.model, frequencies_only)
    i1 = np.geomspace(*I1_RANGE, n_i1)
    N = ens.size
    X = np.concatenate([np.repeat(ens.values, n_i1, axis=0),
                        np.tile(i1, N)[:, None]], axis=1)
    g = prob.grounded
    r3 = (g.predict(X) - g.values) / g.tolerances
    w = prob.weight[len(prob.full.values):]
    err3 = np.max(np.abs(w * r3), axis=1).reshape(N, n_i1)
    flat = np.argsort(err3, axis=None)[:n_fit]
    mem, col = np.unravel_index(flat, err3.shape)
    z0 = prob.space.to_unit(np.concatenate([ens.values[mem], i1[col][:, None]], axis=1))
    z, cost = batched_lm(prob, np.clip(z0, 0, 1))
    for s in range(len(z)):
        if cost[s] > EXACT:
            z[s], _, _ = polish(prob, z[s])
    r = prob.residual(z)
    e = np.max(np.abs(r), axis=1)
    b = int(np.argmin(e))
    n1 = len(prob.full.values)
    x = prob.space.to_physical(z[b])
    f1, _ = prob.full.modes(x[None, :-1])
    f3, _ = g.modes(x[None])
    return Table3Search(ens.model, float(err3.flat[flat[0]]), int(mem[0]), float(i1[col[0]]),
                        float(e[b]), float(np.max(np.abs(r[b, :n1]))),
                        float(np.max(np.abs(r[b, n1:]))),
                        dict(zip(prob.space.names, x.tolist(), strict=True)),
                        np.concatenate([f1[0], f3[0]]), frequencies_only)


STORE = "walker2014-table3-search"
COMMAND = "python -m dctvib.calibration.table3"


def store_path():
    """Location of the shipped search results."""
    from importlib import resources

    return resources.files("dctvib").joinpath("data", "ensembles", f"{STORE}.toml")


def run_all() -> list[Table3Search]:
    """The four searches: each transmission, with and without the damping targets."""
    from .ensemble import load_ensemble

    return [search_table3(load_ensemble(m), frequencies_only=fo)
            for m in ("single", "dual") for fo in (False, True)]


def to_toml(results: list[Table3Search]) -> str:
    """The stored search results, with provenance."""
    from .. import __version__

    out = ["# dctvib: joint search of the Table 1 ensembles and the engaged gear ratio for",
           "# Table 3 (grounded model). Regenerate with:", f"#   {COMMAND}", "", "[meta]",
           f'command = "{COMMAND}"', f'code_version = "{__version__}"']
    for r in results:
        out += ["", "[[search]]", f'model = "{r.model}"',
                f"frequencies_only = {str(r.frequencies_only).lower()}"]
        for k in ("grid_best_error", "grid_best_member", "grid_best_i1", "fit_error",
                  "fit_table1_error", "fit_table3_error"):
            out.append(f"{k} = {getattr(r, k)!r}")
        out.append("parameters = { " + ", ".join(f"{k} = {v!r}" for k, v in
                                                 r.fit_parameters.items()) + " }")
    return "\n".join(out) + "\n"


def load_stored() -> list[dict]:
    """The shipped search results, each re-checked with the current code: adds
    ``recomputed_error`` (both tables), ``recomputed_table1_error``,
    ``recomputed_table3_error``, ``damping_table1_error`` and ``damping_table3_error``
    (largest damping-ratio error per table in tolerances, fitted or not),
    ``frequency_hz`` and ``damping_ratio`` (Table 1 modes 2-6 then Table 3 modes 1-5) and
    ``matches_code`` (recomputed errors equal the stored ones to 1e-6)."""
    import tomllib

    data = tomllib.loads(store_path().read_text(encoding="utf-8"))
    out = []
    for s in data["search"]:
        prob = JointProblem(s["model"], s["frequencies_only"])
        x = np.array([s["parameters"][n] for n in prob.space.names])
        r = prob.weight * (prob.predict(x[None])[0] - prob.values) / prob.tolerances
        n1 = len(prob.full.values)
        f1, z1 = prob.full.modes(x[None, :-1])
        f3, z3 = prob.grounded.modes(x[None])
        # the damping targets, also where a frequency-only search left them unfitted
        rd = np.where(prob.is_damping, (prob.predict(x[None])[0] - prob.values)
                      / prob.tolerances, 0.0)
        rec = dict(s, recomputed_error=float(np.max(np.abs(r))),
                   recomputed_table1_error=float(np.max(np.abs(r[:n1]))),
                   recomputed_table3_error=float(np.max(np.abs(r[n1:]))),
                   damping_table1_error=float(np.max(np.abs(rd[:n1]))),
                   damping_table3_error=float(np.max(np.abs(rd[n1:]))),
                   frequency_hz=np.concatenate([f1[0], f3[0]]),
                   damping_ratio=np.concatenate([z1[0], z3[0]]))
        rec["matches_code"] = bool(abs(rec["recomputed_error"] - s["fit_error"])
                                   <= 1e-6 * max(1.0, s["fit_error"]))
        out.append(rec)
    return out


if __name__ == "__main__":  # pragma: no cover - the documented regeneration command
    from ..files import atomic_write

    results = run_all()
    atomic_write(str(store_path()), lambda tmp: open(tmp, "w", encoding="utf-8").write(
        to_toml(results)))
    for r in results:
        print(r.model, "frequencies only" if r.frequencies_only else "with damping",
              f"fit error {r.fit_error:.3g} tolerances, possible={r.possible}")
