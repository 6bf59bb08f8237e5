"""The report's ensemble verdicts, shipped as data with two fingerprints.

Every parameter-dependent finding of the report is evaluated on every pair of members of
the shipped ensembles (:func:`.all_verdicts.evaluate_all`, against the base set
:data:`.ensemble.BASE_SET`) and on the shipped set itself; ten report sections read the
result. That is about 3 s of the report's work (the batched linear studies, the design
sweep's sampling and rank correlations, and the harmonic balance of the shipped set), the
same every time, so it is computed once by

    python -m dctvib.findings.verdict_store

and shipped (``data/ensembles/walker2014-ensemble-verdicts.json.gz``: per finding its
statement, metric name and the per-set verdicts and metrics, floats exactly) with

- ``inputs``: SHA-256 of the members' values (exact), of the base set's and of the shipped
  set's values (:func:`set_fingerprint`);
- ``code``: SHA-256 of every source and data file the verdicts can depend on
  (:func:`code_fingerprint`: the whole package but the report, the CLI and the plots, and
  but the engagement and rattle studies' data).

The fingerprints do not cover the versions of numpy, scipy or the BLAS: the stored numbers
are this development machine's, and another platform may differ in the last bits (a
verdict exactly at its threshold could differ); ``tests/test_verdict_store.py`` recomputes
them on every platform the suite runs on (CI: the newest releases and the lower bounds).

:func:`read` answers the members' part when the members, the base set and the code match,
and the shipped set's part when, in addition, the report's parameter set has the shipped
set's values; whatever does not match is computed. ``tests/test_verdict_store.py``
recomputes both parts and fails when the file is stale.
"""

from __future__ import annotations

import gzip
import hashlib
import json
from dataclasses import dataclass
from importlib import resources

import numpy as np

from .verdicts import EnsembleVerdicts, FindingVerdict

__all__ = ["COMMAND", "StoredVerdicts", "code_fingerprint", "set_fingerprint",
           "members_fingerprint", "read", "write", "compute", "store_path",
           "shipped_members"]

COMMAND = "python -m dctvib.findings.verdict_store"
MODELS = ("single", "dual")
#: Package folders whose sources cannot change a verdict (drawing, text, the CLI).
_NOT_CODE = ("reporting", "cli", "plotting")
#: Data folders no verdict reads (the engagement and rattle studies).
_NOT_DATA = ("engagement", "rattle")
_NAME = "walker2014-ensemble-verdicts.json.gz"
#: The data files an installation holds (``[tool.setuptools.package-data]``).
_DATA_SUFFIXES = (".toml", ".csv", ".csv.gz", ".json.gz")


def store_path():
    """Where the shipped verdicts live."""
    return resources.files("dctvib").joinpath("data", "ensembles", _NAME)


def code_fingerprint() -> str:
    """SHA-256 of the installed package's ``*.py`` files (but :data:`_NOT_CODE`) and data
    files (those a wheel installs, but :data:`_NOT_DATA` and the store itself), each as
    its relative path and bytes, in sorted order."""
    from pathlib import Path

    root = Path(str(resources.files("dctvib")))
    h = hashlib.sha256()
    files = [p for p in root.rglob("*.py") if p.relative_to(root).parts[0] not in _NOT_CODE]
    data = root / "data"
    files += [p for p in data.rglob("*") if p.is_file() and p.name != _NAME
              and p.name.endswith(_DATA_SUFFIXES)  # what a wheel installs (package-data)
              and p.relative_to(data).parts[0] not in _NOT_DATA]
    for p in sorted(files):
        h.update(p.relative_to(root).as_posix().encode() + b"\0" + p.read_bytes())
    return h.hexdigest()


def set_fingerprint(params: str) -> str:
    """SHA-256 of a parameter set's values (every model's table, the gear ratios and the
    vehicle, by name, exactly): two sets with the same values give the same verdicts."""
    from ..parameters import load_parameter_set

    ps = load_parameter_set(params)
    rows = [(m, k, float(e.value).hex()) for m in sorted(ps.tables)
            for k, e in sorted(ps.tables[m].items())]
    rows += [(table, k, float(e.value).hex()) for table, entries in
             (("gear_ratios", ps.gear_ratios), ("vehicle", ps.vehicle))
             for k, e in sorted(entries.items())]
    return hashlib.sha256(json.dumps(rows).encode()).hexdigest()


def members_fingerprint(members: dict, base: str) -> str:
    """SHA-256 of the members (model -> name -> (N,) values, exactly) and of the base
    set's values."""
    h = hashlib.sha256(set_fingerprint(base).encode())
    for m in sorted(members):
        for k in sorted(members[m]):
            v = np.ascontiguousarray(members[m][k], dtype="<f8")
            h.update(f"{m}.{k}:{v.size};".encode() + v.tobytes())
    return h.hexdigest()


def shipped_members() -> tuple[dict, int, dict]:
    """The shipped ensembles (model -> Ensemble), the number N of pairs of sets (the
    smaller ensemble's size) and their members (model -> name -> (N,) values): the sets
    the report's verdicts are evaluated on."""
    from ..calibration.ensemble import load_ensemble

    ens = {m: load_ensemble(m) for m in MODELS}
    n = min(e.size for e in ens.values())
    return ens, n, {m: e.overrides(np.arange(n)) for m, e in ens.items()}


@dataclass(frozen=True)
class StoredVerdicts:
    """What :func:`read` found: the members' verdicts and note (None if not usable), the
    shipped set's verdicts (None if not usable), and why a part was not usable ("" if
    both were)."""

    members: EnsembleVerdicts | None
    note: str
    shipped: EnsembleVerdicts | None
    why: str


def _encode(v: EnsembleVerdicts) -> dict:
    return {"n_sets": v.n_sets, "findings": [
        {"key": f.key, "statement": f.statement, "metric_name": f.metric_name,
         "holds": [bool(x) for x in f.holds], "metric": [float(x) for x in f.metric]}
        for f in v.findings]}


def _decode(d: dict) -> EnsembleVerdicts:
    return EnsembleVerdicts(tuple(
        FindingVerdict(f["key"], f["statement"], f["metric_name"],
                       np.array(f["holds"], bool), np.array(f["metric"], float))
        for f in d["findings"]), int(d["n_sets"]))


def compute(members: dict, base: str, params: str) -> tuple[EnsembleVerdicts, str,
                                                            EnsembleVerdicts]:
    """The members' verdicts (nonlinear findings from the shipped cache) with the note on
    their nonlinear part, and the shipped set's (harmonic balance solved)."""
    from .all_verdicts import evaluate_all

    verdicts, note = evaluate_all(members, base, nonlinear="cache")
    shipped, _ = evaluate_all({m: {} for m in MODELS}, params, nonlinear="solve")
    return verdicts, note, shipped


def write(path, members: dict, base: str, params: str) -> None:
    """Compute (:func:`compute`) and write the store atomically (gzipped JSON; floats
    written as Python's shortest repr, which reads back bit for bit)."""
    from ..files import atomic_write

    verdicts, note, shipped = compute(members, base, params)
    doc = {"command": COMMAND, "code": code_fingerprint(),
           "members": members_fingerprint(members, base), "shipped_set": params,
           "shipped_values": set_fingerprint(params), "note": note,
           "verdicts": _encode(verdicts), "shipped": _encode(shipped)}
    text = json.dumps(doc, sort_keys=True, allow_nan=True)

    def put(tmp):
        with gzip.open(tmp, "wt", encoding="utf-8", compresslevel=9) as f:
            f.write(text)

    atomic_write(path, put, field="--out")


def read(members: dict, base: str, params: str, path=None) -> StoredVerdicts:
    """The stored verdicts where they answer this question (see the module)."""
    try:
        with (path or store_path()).open("rb") as raw:
            doc = json.loads(gzip.decompress(raw.read()).decode("utf-8"))
    except (OSError, EOFError, ValueError) as exc:  # missing, truncated, not JSON
        return StoredVerdicts(None, "", None, f"no readable store ({exc})")
    if doc.get("code") != code_fingerprint():
        return StoredVerdicts(None, "", None, "the code changed since the verdicts were "
                              f"stored (rerun '{COMMAND}')")
    if doc.get("members") != members_fingerprint(members, base):
        return StoredVerdicts(None, "", None, "stored for other members or base set")
    verdicts = _decode(doc["verdicts"])
    if doc.get("shipped_values") != set_fingerprint(params):
        return StoredVerdicts(verdicts, doc["note"], None,
                              "the parameter set's values differ from the shipped set's")
    return StoredVerdicts(verdicts, doc["note"], _decode(doc["shipped"]), "")


def main(argv=None) -> int:
    """Recompute the shipped store (the members of the shipped ensembles, the shipped
    set)."""
    import argparse
    from pathlib import Path

    from ..calibration.ensemble import BASE_SET

    ap = argparse.ArgumentParser(prog=COMMAND, description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=None, help="file to write (default: the shipped one)")
    args = ap.parse_args(argv)
    _, n, members = shipped_members()
    out = Path(args.out) if args.out else Path(str(store_path()))
    write(out, members, BASE_SET, BASE_SET)
    print(f"wrote {out} ({n} sets)")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
