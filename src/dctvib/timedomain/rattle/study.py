"""Rattle of the paper's powertrains over engine speed (issue 10's study, beyond the paper).

For both transmissions, the three Table 2 engines, gears 1-6, the linear damper and the
paper's nonlinear dampers ``alt1``-``alt4`` (Eqs. 20-21), over engine speed, the meshes
get a clearance (the engaged pair ``i1``; on the dual lay-shaft also the second
lay-shaft's final-drive pair ``i3``, whose path carries no mean torque) with the ISO 6336
mesh stiffness of :mod:`dctvib.presets.meshes` (both ASSUMED values), and the free
powertrain (vehicle at the incline that balances the mean torque, Eq. 13) is integrated
with event-located contacts (:func:`.run.rattle`) from its periodic closed-mesh state.
Per point and mesh: contact-loss fraction, impacts per second, largest impact speed and
the rattle index; the synchronizer's (element 4) speed peak-to-peak with the clearance
and with the same meshes permanently closed (the linear-mesh reference, same kernel);
and the linear model's (rigid meshes, grounded) minimum torque through the mesh, from
:meth:`~dctvib.linear.steady_result.SteadyStateResult.transmitted_torque`.

Each simulation is independent: the study runs them in worker processes
(``workers``). The paper's study is shipped as data (:func:`shipped_study`) with a
fingerprint of its inputs; ``dctvib rattle-study --out FILE`` regenerates it.
"""

from __future__ import annotations

import hashlib
import json
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from importlib import resources

import numpy as np
import pandas as pd

from ...errors import InputError
from ...results.figure import returns_figure
from ...results.result_repr import result_repr, result_repr_html

__all__ = ["RattleStudyGrid", "RattleStudyResult", "rattle_study", "shipped_study",
           "study_fingerprint", "study_meshes", "STUDY_COMMAND", "rattles", "floats"]

#: How the shipped study is regenerated.
STUDY_COMMAND = ("dctvib rattle-study --workers 2 --out "
                 "src/dctvib/data/rattle/walker2014-table1-fit-rattle-study.csv")

#: Meshes given the clearance, per transmission.
MESHES = {"single": ("i1",), "dual": ("i1", "i3")}


@dataclass(frozen=True)
class RattleStudyGrid:
    """What the study covers (SI units).

    Attributes
    ----------
    models, engines, dampers : tuple of str
    gears : tuple of int
    speeds_rad_s : tuple of float
        Engine speeds, rad/s (> 0); given as strings they carry their unit
        (``("1000rpm", "2000rpm")``), stored converted to rad/s.
    backlash_rad : float or None
        Total clearance of each mesh, rad (ASSUMED); None (a driveline only): each
        mesh's clearance in the file.
    meshes : tuple of str
        The meshes given the clearance; empty: the paper's (``i1``, on the dual also
        ``i3``), or a driveline's meshes with backlash in its file.
    mean_torque_nm : float
        Mean engine torque T_E0, N m.
    duration_s, settle_s : float
        Simulated time and the start of the metrics window, s; the window holds at least
        one period of each engine's lowest order at the lowest speed
        (:func:`.result.check_metrics_window`).
    """

    models: tuple[str, ...] = ("single", "dual")
    engines: tuple[str, ...] = ("inline4", "inline6", "v8")
    gears: tuple[int, ...] = (1, 2, 3, 4, 5, 6)
    dampers: tuple[str, ...] = ("linear", "alt1", "alt2", "alt3", "alt4")
    speeds_rad_s: tuple[float, ...] = (60.0, 80.0, 100.0, 130.0, 170.0, 220.0, 290.0,
                                       380.0, 480.0, 600.0)
    backlash_rad: float | None = 1e-3
    mean_torque_nm: float = 100.0
    duration_s: float = 0.5
    settle_s: float = 0.2
    meshes: tuple[str, ...] = ()

    def __post_init__(self):
        if isinstance(self.meshes, str) or not all(isinstance(m, str) for m in self.meshes):
            raise InputError("must be a sequence of mesh names", field="meshes",
                             value=self.meshes)
        object.__setattr__(self, "meshes", tuple(self.meshes))
        for name in ("backlash_rad", "mean_torque_nm", "duration_s"):
            v = getattr(self, name)
            if name == "backlash_rad" and v is None:  # a driveline's own clearances
                continue
            if not (isinstance(v, int | float) and not isinstance(v, bool)
                    and np.isfinite(v) and v > 0):
                raise InputError("must be a finite number > 0", field=name, value=v)
        if not 0 <= self.settle_s < self.duration_s:
            raise InputError("must be in [0, duration_s)", field="settle_s",
                             value=self.settle_s)
        from ...excitation import check_speed

        try:
            speeds = () if isinstance(self.speeds_rad_s, str) else tuple(self.speeds_rad_s)
        except TypeError:
            speeds = ()
        if not speeds:
            raise InputError("must be a non-empty sequence of speeds", field="speeds_rad_s",
                             value=self.speeds_rad_s)
        speeds = tuple(check_speed(w, "speeds_rad_s") for w in speeds)  # "1000rpm" too
        if min(speeds) <= 0:
            raise InputError("speeds must be > 0 rad/s", field="speeds_rad_s",
                             value=self.speeds_rad_s)
        object.__setattr__(self, "speeds_rad_s", speeds)
        from ...excitation import engine
        from .result import check_metrics_window

        for name in self.engines:  # the longest period: the lowest order at the lowest speed
            orders = engine(name, speed=min(speeds), torque=self.mean_torque_nm).orders
            check_metrics_window(orders, min(speeds), self.duration_s, self.settle_s,
                                 ("duration_s", "settle_s"))

    def cases(self) -> list[tuple]:
        """Every (model, engine, gear, damper, speed) simulated."""
        return [(m, e, g, d, float(w)) for m in self.models for e in self.engines
                for g in self.gears for d in self.dampers for w in self.speeds_rad_s]

    def as_dict(self) -> dict:
        """JSON-able description."""
        out = {"models": list(self.models), "engines": list(self.engines),
                "gears": list(self.gears), "dampers": list(self.dampers),
                "speeds_rad_s": list(self.speeds_rad_s), "backlash_rad": self.backlash_rad,
                "mean_torque_nm": self.mean_torque_nm, "duration_s": self.duration_s,
                "settle_s": self.settle_s}
        if self.meshes:  # left out when empty: the shipped study's fingerprint kept
            out["meshes"] = list(self.meshes)
        return out


@dataclass(frozen=True)
class RattleStudyResult:
    """Rows of the study (one per case and mesh with backlash) and how it was made.

    Columns: ``model``, ``engine``, ``gear``, ``damper``, ``speed_rad_s``, ``mesh``,
    ``contact_loss_fraction`` (-), ``impacts_per_s`` (1/s), ``max_impact_speed_rad_s``,
    ``rattle_index_w`` (W), ``sync_speed_p2p_rad_s`` (element 4 with the clearance),
    ``closed_sync_speed_p2p_rad_s`` (same meshes closed), ``sync_p2p_change`` (their
    ratio minus one, -), ``linear_min_torque_nm`` (the linear rigid-mesh model's minimum
    torque through the mesh over the cycle, N m) and ``linear_reversal`` (it is < 0).
    """

    __repr__ = result_repr
    _repr_html_ = result_repr_html

    table: pd.DataFrame
    grid: RattleStudyGrid
    params: str
    info: dict = field(default_factory=dict)

    def to_dataframe(self) -> pd.DataFrame:
        """The study's rows (a copy)."""
        return self.table.copy()

    def summary(self) -> pd.DataFrame:
        """Per model, engine, damper and mesh: share of the (gear, speed) points where the
        mesh rattles (:func:`rattles`), where it floats in its clearance without an
        impact (:func:`floats`), where the linear model's torque through it reverses,
        and the median and largest change of element 4's speed peak-to-peak (clearance
        against closed meshes) where it reverses and where it does not."""
        rows = []
        for (m, e, d, mesh), g in self.table.groupby(["model", "engine", "damper", "mesh"],
                                                      sort=False):
            rev, non = g[g.linear_reversal], g[~g.linear_reversal]
            rows.append({
                "model": m, "engine": e, "damper": d, "mesh": mesh, "points": len(g),
                "rattle_share": float(rattles(g).mean()),
                "floating_share": float(floats(g).mean()),
                "linear_reversal_share": float(g.linear_reversal.mean()),
                "median_sync_change_reversing": float(rev.sync_p2p_change.abs().median())
                if len(rev) else np.nan,
                "max_sync_change_reversing": float(rev.sync_p2p_change.abs().max())
                if len(rev) else np.nan,
                "median_sync_change_not_reversing": float(
                    non.sync_p2p_change.abs().median()) if len(non) else np.nan})
        return pd.DataFrame(rows)

    @returns_figure
    def plot(self, model: str = "single", engine: str = "inline4", damper: str = "linear",
             axes=None, legend: bool = True):
        """Contact-loss fraction and element 4's change over speed, one line per gear
        (:mod:`dctvib.plotting.rattle`); ``legend`` False leaves out the gears' legend."""
        from ...plotting.rattle import plot_rattle_study

        return plot_rattle_study(self, model, engine, damper, axes=axes, legend=legend)


#: Contact lost for more than this fraction of the time counts as losing contact.
CONTACT_LOSS = 0.01


def rattles(table: pd.DataFrame) -> pd.Series:
    """Rows where the mesh rattles: contact lost more than :data:`CONTACT_LOSS` of the
    time and its flanks hit (impacts > 0)."""
    return (table.contact_loss_fraction > CONTACT_LOSS) & (table.impacts_per_s > 0)


def floats(table: pd.DataFrame) -> pd.Series:
    """Rows where the mesh floats in its clearance: contact lost and no impact at all in
    the metrics window (a mesh with no torque and nothing to hold it on a flank)."""
    return (table.contact_loss_fraction > CONTACT_LOSS) & (table.impacts_per_s == 0)


def _case(args) -> list[dict]:
    """Simulate one case (in a worker process); rows per mesh with backlash."""
    params, model, eng, gear, dname, w, grid = args
    from dataclasses import replace

    from ...linear.torque_reversal import torque_reversal
    from ...model import Backlash
    from ...presets import powertrain
    from ...presets.dampers import damper, damper_stiffness, damper_system
    from ..transient import operating_point as balance_point
    from ..transient import powertrain_loads
    from .run import rattle

    T0 = grid.mean_torque_nm
    names = study_meshes(model, grid)
    gap = {} if grid.backlash_rad is None else {"backlash": grid.backlash_rad}
    pt = powertrain(model, params, gear, "free", None, {m: gap for m in names})
    bal = balance_point(pt, speed=w, torque=T0, balance="incline")
    loads = powertrain_loads(pt, eng, speed=w, torque=T0, incline=bal.incline)
    s0 = pt.system if dname == "linear" else damper_system(
        pt, damper(dname, damper_stiffness(pt)))
    laws = list(s0.laws)
    for nm in names:  # the same meshes permanently closed: linear contacts
        c = s0.couplings.index(nm)
        laws[c] = Backlash(0.0, laws[c].contact_stiffness, laws[c].contact_damping)
    closed = replace(s0, laws=tuple(laws))
    p2p, res = [], None
    for s in (s0, closed):
        r = rattle(s, loads, grid.duration_s, initial="periodic", sample_interval=2e-4)
        keep = r.time_s >= grid.settle_s
        p2p.append(float(np.ptp(r.speed_rad_s[keep, r.dofs.index(_hub(pt, r.dofs))])))
        res = res or r
    if isinstance(model, str):  # the paper's linear model: grounded, rigid meshes
        lin = torque_reversal(powertrain(model, params, gear, vehicle="grounded"), eng, w,
                              T0).as_dict()
    else:  # grounded when it has a vehicle, the meshes with backlash rigid
        from .linear_check import linear_reversal

        lin = linear_reversal(pt, eng, w, T0).as_dict()
    label = model if isinstance(model, str) else model.name
    rows = []
    for _, row in res.metrics(t_from=grid.settle_s).iterrows():
        mesh = row["coupling"]
        rows.append({"model": label, "engine": eng, "gear": gear, "damper": dname,
                     "speed_rad_s": w, "mesh": mesh,
                     "contact_loss_fraction": float(row["contact_loss_fraction"]),
                     "impacts_per_s": float(row["impacts_per_s"]),
                     "max_impact_speed_rad_s": float(row["max_impact_speed_rad_s"]),
                     "rattle_index_w": float(row["rattle_index_w"]),
                     "sync_speed_p2p_rad_s": p2p[0],
                     "closed_sync_speed_p2p_rad_s": p2p[1],
                     "sync_p2p_change": p2p[0] / p2p[1] - 1.0 if p2p[1] > 0 else 0.0,
                     "linear_min_torque_nm": float(lin[mesh]["min_torque_nm"]),
                     "linear_reversal": bool(lin[mesh]["torque_reversal"])})
    return rows


def _hub(pt, dofs) -> str:
    """The DOF whose speed the study follows: the first synchronizer's hub (the paper's
    element 4), else the last DOF."""
    syncs = pt.roles.synchronizers
    return syncs[0].hub if syncs and syncs[0].hub in dofs else dofs[-1]


def study_meshes(model, grid: RattleStudyGrid) -> tuple[str, ...]:
    """The meshes given the clearance: ``grid.meshes``, else the paper's (:data:`MESHES`)
    or a driveline's meshes with backlash in its file.

    Raises
    ------
    InputError
        A mesh the model does not have (the message lists its meshes), a driveline with
        no mesh to rattle, or ``backlash_rad`` None for a mesh without a clearance of its
        own (or for the paper's models).
    """
    if isinstance(model, str):
        known = ("i1", "i2", "i3") if model == "dual" else ("i1", "i2")
        names = grid.meshes or MESHES[model]
        own = {}
    else:
        known = tuple(m.name for m in model.meshes)
        own = {k: v for k, v in model.flexible_meshes().items() if v["backlash"] > 0}
        names = grid.meshes or tuple(own)
    for m in names:
        if m not in known:
            raise InputError(f"the {model if isinstance(model, str) else model.name} model "
                             f"has no such gear mesh (its meshes: {', '.join(known)})",
                             field="meshes", value=m)
    if not names:
        raise InputError(f"no mesh of driveline {model.name!r} has backlash: name the "
                         f"meshes to give a clearance (its meshes: {', '.join(known)})",
                         field="meshes", value=list(names))
    if grid.backlash_rad is None:
        bare = [m for m in names if m not in own]
        if bare:
            raise InputError("has no clearance of its own in the file: give backlash_rad for it",
                             field="meshes", value=bare[0])
    return tuple(names)


def rattle_study(params: str = "walker2014-table1-fit", grid: RattleStudyGrid | None = None,
                 *, workers: int = 1, progress=None, driveline=None) -> RattleStudyResult:
    """Run the rattle study (module docstring) over ``grid``.

    Parameters
    ----------
    params : str
        Parameter set (shipped name or TOML path).
    grid : RattleStudyGrid, optional
        Default: both transmissions, three engines, gears 1-6, five dampers, ten speeds
        from 60 to 600 rad/s, 1 mrad clearance, 100 N m.
    workers : int
        Worker processes (>= 1); 1 runs in this process.
    progress : callable, optional
        ``progress(done, total)`` after each case.
    driveline : Driveline, str or Path, optional
        Study this driveline (:func:`dctvib.load_driveline`) instead of the paper's
        models: ``grid.models`` is then its name alone, ``grid.gears`` gears of its
        table, ``grid.meshes`` its mesh names (empty: its meshes with backlash),
        ``grid.backlash_rad`` None keeps each mesh's own clearance, and a damper other
        than ``linear`` needs its damper role. ``params`` stays the default for a
        driveline with values of its own.
    """
    grid = grid or RattleStudyGrid()
    if not (isinstance(workers, int) and not isinstance(workers, bool) and workers >= 1):
        raise InputError("must be an integer >= 1", field="workers", value=workers)
    models: dict = {m: m for m in grid.models}
    if driveline is not None:
        from ...driveline import load_driveline

        d = load_driveline(driveline)
        if tuple(grid.models) != (d.name,):
            raise InputError(f"with a driveline the grid's models are its name alone "
                             f"(({d.name!r},))", field="models", value=grid.models)
        for g in grid.gears:
            d.check_gear(g)
        models = {d.name: d}
    else:
        for m in grid.models:
            if m not in MESHES:
                raise InputError("unknown model (single, dual; or give driveline=)",
                                 field="models", value=m)
    for m in models.values():
        study_meshes(m, grid)  # fail fast, before any worker starts
    cases = [(str(params), models[c[0]], *c[1:], grid) for c in grid.cases()]
    rows: list[dict] = []
    if workers == 1:
        for k, c in enumerate(cases):
            rows.extend(_case(c))
            if progress:
                progress(k + 1, len(cases))
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            for k, r in enumerate(pool.map(_case, cases, chunksize=4)):
                rows.extend(r)
                if progress:
                    progress(k + 1, len(cases))
    table = pd.DataFrame(rows)
    fp = study_fingerprint(str(params), grid, driveline=models.get(grid.models[0])
                           if driveline is not None else None)
    from ...presets.powertrain import values_name

    name = values_name(models[grid.models[0]], params) if driveline is not None else str(params)
    return RattleStudyResult(table, grid, name, {"fingerprint": fp})


def study_fingerprint(params: str, grid: RattleStudyGrid, driveline=None) -> str:
    """SHA-256 of the study's inputs: the grid, the parameter values (12 significant
    digits), the mesh defaults and the damper defaults; with ``driveline`` (a
    Driveline) also its content (its export)."""
    from ...presets import meshes, powertrain
    from ...presets.dampers import DEFAULTS

    h = hashlib.sha256(json.dumps(grid.as_dict(), sort_keys=True).encode())
    if driveline is not None:
        from ...driveline import export_driveline

        h.update(export_driveline(driveline).encode())
    for model in grid.models:
        m = model if driveline is None else driveline
        vals = powertrain(m, params, None if driveline is not None else 4,
                          "free").parameters.values
        h.update(",".join(f"{k}={float(v):.12g}" for k, v in sorted(vals.items())).encode())
    h.update(repr((meshes.C_GAMMA_N_M2, meshes.FACE_WIDTH_M, sorted(meshes.BASE_RADIUS_M.items()),
                   meshes.MESH_DAMPING_RATIO)).encode())
    h.update(repr(sorted((k.value, sorted(v.items())) for k, v in DEFAULTS.items())).encode())
    return h.hexdigest()


def _cache_file():
    return resources.files("dctvib").joinpath("data", "rattle",
                                              "walker2014-table1-fit-rattle-study.csv")


def write_study(result: RattleStudyResult, path) -> None:
    """Write the study as CSV with a JSON header line (``# {...}``), atomically."""
    from ...files import atomic_write

    head = json.dumps({"params": result.params, "grid": result.grid.as_dict(),
                       "fingerprint": result.info.get("fingerprint"),
                       "command": STUDY_COMMAND}, sort_keys=True)
    text = "# " + head + "\n" + result.table.to_csv(index=False, float_format="%.12g")

    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)

    atomic_write(path, write, field="--out")


def read_study(path) -> RattleStudyResult:
    """Read a file written by :func:`write_study`."""
    import io
    from pathlib import Path

    text = (path if hasattr(path, "read_text") else Path(path)).read_text(encoding="utf-8")
    first, _, body = text.partition("\n")
    if not first.startswith("# "):
        raise InputError("not a rattle study file (no header line)", field="path",
                         value=str(path))
    head = json.loads(first[2:])
    g = head["grid"]
    grid = RattleStudyGrid(**{k: tuple(v) if isinstance(v, list) else v for k, v in g.items()})
    table = pd.read_csv(io.StringIO(body))
    table["linear_reversal"] = table["linear_reversal"].astype(bool)
    return RattleStudyResult(table, grid, head["params"],
                             {"fingerprint": head["fingerprint"], "source": str(path)})


def shipped_study(params: str = "walker2014-table1-fit",
                  grid: RattleStudyGrid | None = None) -> RattleStudyResult | None:
    """The shipped study if it answers ``params`` and ``grid`` (same input fingerprint),
    else None (then run :func:`rattle_study`)."""
    grid = grid or RattleStudyGrid()
    f = _cache_file()
    if not f.is_file():
        return None
    res = read_study(f)
    if res.info["fingerprint"] != study_fingerprint(str(params), grid):
        return None
    return res
