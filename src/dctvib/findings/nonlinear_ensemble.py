"""The nonlinear-damper findings (Figs. 12-13) on every set of the shipped ensembles, cached.

The harmonic balance solves one parameter set at a time (no batch), about 0.3 s per
damper alternative, so the ensemble's results are computed once by

    python -m dctvib.findings.nonlinear_ensemble

(``--workers N`` spreads the sets over processes; ``--model single`` / ``--model dual``
write partial files that ``--merge SINGLE.toml DUAL.toml`` joins; the result is the same)
and shipped (``data/ensembles/walker2014-nonlinear-findings.toml``) with two fingerprints:
``inputs`` (SHA-256 of the ensemble members, the operating point, the damper alternatives'
assumed values and the solver settings: a mismatch means the cache answers another
question and is not used) and ``code`` (SHA-256 of the sources of the harmonic balance, the
coupling laws and the dampers: a mismatch is reported, and
``tests/test_ensemble_nonlinear.py`` recomputes members and compares). Each member k is
solved exactly as the nonlinear report section solves the shipped set: grounded model
(Eqs. 16-18), the paper's operating point, harmonic balance with converged harmonics, the
library's default ``include_mean`` (mean torque applied for dampers with stages), and
additionally alt1 and alt4 without the mean torque (Eq. 19 alone) for the comparison.
"""

from __future__ import annotations

import hashlib
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = ["VARIANTS", "READING_VARIANTS", "NonlinearEnsemble", "solve_member", "compute",
           "load_cached", "inputs_fingerprint", "code_fingerprint", "nonlinear_verdicts",
           "reading_verdicts", "cache_path", "COMMAND", "STRONG_VARIATION_RATIO"]

MODELS = ("single", "dual")
#: (key, damper kind, include_mean: None = the library default)
VARIANTS = (("linear", "linear", None), ("alt1", "alt1", None), ("alt2", "alt2", None),
            ("alt3", "alt3", None), ("alt4", "alt4", None),
            ("alt1_no_mean", "alt1", False), ("alt4_no_mean", "alt4", False))
#: The other readings of Eq. 21 (:mod:`.hysteresis`) for the alternatives they change
#: (alt3, alt4: H1 != H2), in a second cache file ("readings"): (key, kind, include_mean,
#: reading).
READING_VARIANTS = tuple((f"{k}_{r}", k, None, r) for r in ("drive-coast", "stage")
                         for k in ("alt3", "alt4"))
CACHES = {"findings": VARIANTS, "readings": READING_VARIANTS}
QUANTITIES = ("angle_p2p_rad", "acceleration_p2p_rad_s2")
STRONG_VARIATION_RATIO = 1.2
COMMAND = "python -m dctvib.findings.nonlinear_ensemble"
SIG_DIGITS = 12
_CODE = ("nonlinear/harmonic_balance", "model/laws.py", "presets/dampers.py")


def cache_path(which: str = "findings"):
    """Location of a shipped cache: ``findings`` (:data:`VARIANTS`) or ``readings``
    (:data:`READING_VARIANTS`)."""
    return resources.files("dctvib").joinpath("data", "ensembles",
                                              f"walker2014-nonlinear-{which}.toml")


def inputs_fingerprint(members: dict, n: int, variants=VARIANTS) -> str:
    """SHA-256 of what the cache answers: members (12 significant digits), operating point,
    damper defaults, variants."""
    from ..parameters import operating_point
    from ..presets.dampers import DEFAULTS

    h = hashlib.sha256()
    for m in MODELS:
        for name in sorted(members[m]):
            vals = np.asarray(members[m][name], float)[:n]
            h.update(f"{m}.{name}:".encode() + ",".join(f"{v:.12g}" for v in vals).encode())
    h.update(repr(sorted(operating_point().items())).encode())
    h.update(repr(sorted((k.value, sorted(v.items())) for k, v in DEFAULTS.items())).encode())
    h.update(repr(variants).encode())
    return h.hexdigest()


def code_fingerprint() -> str:
    """SHA-256 of the sources the results depend on (harmonic balance, laws, dampers)."""
    from ..files import source_fingerprint

    return source_fingerprint(_CODE)


def solve_member(model: str, overrides: dict[str, float],
                 params: str = "walker2014-table1-fit", variants=VARIANTS
                 ) -> dict[str, dict[str, float]]:
    """One set: ``{variant: {angle_p2p_rad, acceleration_p2p_rad_s2, stable, residual}}``
    of element 4 at the paper's operating point (``variants``: :data:`VARIANTS` or
    :data:`READING_VARIANTS`)."""
    from ..calibration.model_forms import _with_reading
    from ..excitation import engine
    from ..nonlinear.harmonic_balance import periodic_response
    from ..parameters import operating_point
    from ..presets import powertrain
    from ..presets.dampers import damper, damper_system

    op = operating_point()
    eng = engine(op["engine"])
    pt = powertrain(model, params, gear=int(op["gear"]), vehicle="grounded",
                    overrides={k: float(v) for k, v in overrides.items()})
    K1 = float(pt.parameters.values["K1"])
    out = {}
    for key, kind, mean, *reading in variants:
        d = damper(kind, K1)
        if reading:
            d = _with_reading(d, reading[0])
        r = periodic_response(damper_system(pt, d), eng, speed=op["engine_speed_rad_s"],
                              torque=op["mean_torque_nm"], include_mean=mean)
        k = r.dof("synchronizer")
        out[key] = {"angle_p2p_rad": float(r.angle_p2p_rad[k]),
                    "acceleration_p2p_rad_s2": float(r.acceleration_p2p_rad_s2[k]),
                    "stable": float(bool(r.stable)), "residual": float(r.residual)}
    return out


@dataclass(frozen=True)
class NonlinearEnsemble:
    """Element 4's peak-to-peak per set, model and variant.

    ``data[model][variant][field]`` is an array (N,): ``angle_p2p_rad``,
    ``acceleration_p2p_rad_s2``, ``stable`` (1.0/0.0), ``residual``.
    """

    data: dict
    n: int
    inputs: str
    code: str
    which: str = "findings"

    def to_toml(self) -> str:
        """The cache file's text (values to 12 significant digits)."""
        cmd = COMMAND + ("" if self.which == "findings" else f" --cache {self.which}")
        lines = [f"# Nonlinear-damper {self.which} on the shipped ensembles (element 4 at the "
                 "paper's operating point).", f"# Regenerate: {cmd}", "",
                 "[meta]", f"n = {self.n}", f'inputs_fingerprint = "{self.inputs}"',
                 f'code_fingerprint = "{self.code}"', f'command = "{cmd}"',
                 f'cache = "{self.which}"', ""]
        for m in MODELS:
            for v, fields in self.data.get(m, {}).items():
                lines.append(f"[{m}.{v}]")
                for f, arr in fields.items():
                    lines.append(f"{f} = [" + ", ".join(
                        f"{x:.{SIG_DIGITS}g}" for x in np.asarray(arr, float)) + "]")
                lines.append("")
        return "\n".join(lines)


def _solve_args(args):
    return solve_member(*args)


def compute(members: dict, n: int, params: str = "walker2014-table1-fit",
            progress=None, workers: int = 1, models=MODELS, which: str = "findings"
            ) -> NonlinearEnsemble:
    """Solve every set k < n (``members[model]``: ``{name: array}``), one harmonic balance
    per set and variant; ``workers`` > 1 spreads the sets over processes (each set is
    solved alone either way, so the result does not depend on it)."""
    variants = CACHES[which]
    jobs = [(m, {p: float(v[k]) for p, v in members[m].items()}, params, variants)
            for m in models for k in range(n)]
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(workers) as pool:
            rows = []
            for i, r in enumerate(pool.map(_solve_args, jobs, chunksize=4)):
                rows.append(r)
                if progress is not None:
                    progress(jobs[i][0], i % n)
    else:
        rows = []
        for i, job in enumerate(jobs):
            rows.append(_solve_args(job))
            if progress is not None:
                progress(job[0], i % n)
    data = {}
    for j, m in enumerate(models):
        part = rows[j * n:(j + 1) * n]
        data[m] = {v[0]: {f: np.array([r[v[0]][f] for r in part]) for f in part[0][v[0]]}
                   for v in variants}
    return NonlinearEnsemble(data, n, inputs_fingerprint(members, n, variants),
                             code_fingerprint(), which)


def load_cached(path=None, models=MODELS, which: str = "findings") -> NonlinearEnsemble:
    """Read the shipped cache ``which`` (or ``path``; ``models``: the models it must hold).

    Raises
    ------
    InputError
        Missing or malformed file.
    """
    p = cache_path(which) if path is None else Path(path)
    try:
        d = tomllib.loads(p.read_text(encoding="utf-8"))
        meta = d["meta"]
        which = meta.get("cache", which)
        data = {m: {v[0]: {f: np.asarray(a, float) for f, a in d[m][v[0]].items()}
                    for v in CACHES[which]} for m in models}
        return NonlinearEnsemble(data, int(meta["n"]), meta["inputs_fingerprint"],
                                 meta["code_fingerprint"], which)
    except (OSError, KeyError, TypeError, ValueError, tomllib.TOMLDecodeError) as exc:
        raise InputError(f"not a readable nonlinear-ensemble cache ({exc})",
                         field="nonlinear_cache", value=str(p)) from None


def nonlinear_verdicts(res: NonlinearEnsemble, kinds=("alt1", "alt2", "alt3", "alt4")
                       ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The nonlinear section's findings per set: ``{key: (holds (N,), metric (N,))}``.

    ``kinds`` are the variants taken as the four alternatives (``alt1_no_mean`` ...
    for the Eq. 19 form). Same tests as :mod:`dctvib.reporting.sections.nonlinear`:
    strong variation (largest / smallest angle p2p over the alternatives >= 1.2 in both
    models; metric: the smaller of the two ratios), dual below single (angle and
    acceleration, every damper including the linear one; metric: largest dual / single
    angle ratio), converged and stable (metric: number of unstable solutions).
    """
    d = res.data
    A, Q = QUANTITIES
    ratio = np.min([np.max([d[m][k][A] for k in kinds], axis=0)
                    / np.min([d[m][k][A] for k in kinds], axis=0) for m in MODELS], axis=0)
    allk = ("linear", *kinds)
    below = np.all([(d["dual"][k][q] < d["single"][k][q]) for k in allk for q in (A, Q)],
                   axis=0)
    worst = np.max([d["dual"][k][A] / d["single"][k][A] for k in allk], axis=0)
    unstable = np.sum([d[m][k]["stable"] < 0.5 for m in MODELS for k in allk], axis=0)
    return {"nonlinear_strong_variation": (ratio >= STRONG_VARIATION_RATIO, ratio),
            "nonlinear_dual_below": (below, worst),
            "nonlinear_stable": (unstable == 0, unstable.astype(float))}


def reading_verdicts(res: NonlinearEnsemble, readings: NonlinearEnsemble
                     ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The hysteresis-readings section's findings per set, with its tests
    (:func:`.model_forms.nonlinear_findings_by_reading`): under *every* reading of Eq. 21
    (sign: ``res``; drive-coast and stage: ``readings`` for alt3/alt4, ``res`` for linear,
    alt1 and alt2, which no reading changes), the largest / smallest angle p2p over the
    five dampers is >= 1.2 in both models, and the dual's angle p2p is below the single's
    for every damper. Metrics: the smallest ratio, the largest dual / single ratio."""
    A = QUANTITIES[0]
    d, rd = res.data, readings.data
    forms = [{k: {m: d[m][k][A] for m in MODELS} for k in ("linear", "alt1", "alt2", "alt3",
                                                             "alt4")}]
    for r in ("drive-coast", "stage"):
        f = dict(forms[0])
        f.update({k: {m: rd[m][f"{k}_{r}"][A] for m in MODELS} for k in ("alt3", "alt4")})
        forms.append(f)
    ratio = np.min([np.max([f[k][m] for k in f], axis=0) / np.min([f[k][m] for k in f], axis=0)
                    for f in forms for m in MODELS], axis=0)
    worst = np.max([f[k]["dual"] / f[k]["single"] for f in forms for k in f], axis=0)
    return {"readings_strong_variation": (ratio >= STRONG_VARIATION_RATIO, ratio),
            "readings_dual_below": (worst < 1.0, worst)}


def main(argv=None) -> int:
    """Recompute the cache over the shipped ensembles and write it (atomically)."""
    import argparse

    from ..calibration.ensemble import load_ensemble
    from ..files import atomic_write

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=None, help="default: the shipped cache file")
    ap.add_argument("--members", type=int, default=None)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--model", choices=MODELS, default=None,
                    help="only this model (a partial file, for --merge)")
    ap.add_argument("--merge", nargs=2, default=None, metavar="PART.toml",
                    help="join two partial files (single, dual) into --out")
    ap.add_argument("--cache", choices=tuple(CACHES), default="findings")
    a = ap.parse_args(argv)
    out = a.out or str(cache_path(a.cache))
    ens = {m: load_ensemble(m) for m in MODELS}
    n = min(e.size for e in ens.values()) if a.members is None else a.members
    members = {m: e.overrides(np.arange(n)) for m, e in ens.items()}
    if a.merge:
        data = {}
        for part, m in zip(a.merge, MODELS, strict=True):
            data[m] = load_cached(part, models=(m,), which=a.cache).data[m]
        res = NonlinearEnsemble(data, n, inputs_fingerprint(members, n, CACHES[a.cache]),
                                code_fingerprint(), a.cache)
    else:
        res = compute(members, n, progress=lambda m, k: print(f"{m} {k + 1}/{n}", flush=True)
                      if (k + 1) % 20 == 0 else None, workers=a.workers,
                      models=(a.model,) if a.model else MODELS, which=a.cache)
    text = res.to_toml()
    atomic_write(out, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
