"""The report's engagement study, shipped as data: Monte Carlo engagements with and without
engine harmonics at the paper's operating point and over gears 1-5.

The study (what the report section "Synchronizer engagement under engine harmonics"
shows): at the paper's operating point (gear 4 engaged, 100 rad/s, 100 N m, free vehicle)
the synchronizer pre-selects gear 5, a Monte Carlo of :data:`SAMPLES` engagements over the
start crank angle and the dog-tooth offset (seed :data:`SEED`) runs once with the engine
orders (Eq. 15) and once, on the same samples, on the mean torque alone, for both
transmissions and the three engines; and over gears 1-5 (target the next gear, inline
four, :data:`SWEEP_SAMPLES` each). That is 6 800 event-driven engagements (7.4 s on the
idle 2-core development machine, 2026-12-17, against 0.35 s to read them and check the
fingerprints), so the samples are computed once by

    python -m dctvib.timedomain.engagement.study

and shipped (``data/engagement/walker2014-table1-fit-engagement-study.csv.gz``) with two
fingerprints: ``inputs``, SHA-256 of every array the kernel receives for each case
(:func:`inputs_fingerprint`, after :func:`~dctvib.timedomain.engagement.prepare`: the
powertrain's matrices, the engine's orders, the synchronizer, the start state, the setup's
description; each value to 9 significant digits, so last-bit differences between platforms
do not count), and ``code``, SHA-256 of the sources of the engagement package (but this file)
and of the law kernel. The
shipped samples are used only when both match; otherwise the study is computed here.
``tests/test_engagement_study.py`` recomputes random engagements of the shipped file.
"""

from __future__ import annotations

import gzip
import hashlib
import io
import json
from dataclasses import dataclass, field
from importlib import resources

import numpy as np
import pandas as pd

from ...errors import InputError
from ...results.figure import returns_figure
from .inputs import EngagementSetup, prepare
from .result import MonteCarloResult
from .run import monte_carlo, statistics

__all__ = ["MODELS", "ENGINES", "SAMPLES", "SWEEP_SAMPLES", "SEED", "SWEEP_ENGINE",
           "SWEEP_GEARS", "StudyCase", "EngagementStudy", "cases", "engagement_study",
           "inputs_fingerprint", "code_fingerprint", "write_study", "read_study",
           "shipped_path", "STUDY_COMMAND", "write_table", "read_table", "BAD_FILE"]

MODELS = ("single", "dual")
ENGINES = ("inline4", "inline6", "v8")
#: Monte Carlo engagements per model and engine at the operating point, and per cell of
#: the gear sweep; one seed everywhere (common random numbers).
SAMPLES = 400
SWEEP_SAMPLES = 100
SEED = 0
SWEEP_ENGINE = "inline4"
SWEEP_GEARS = (1, 2, 3, 4, 5)
STUDY_COMMAND = "python -m dctvib.timedomain.engagement.study"
#: Significant digits (of each array's largest magnitude) in the inputs fingerprint.
FINGERPRINT_DIGITS = 9
#: Sources the kernel's results depend on beyond its numeric inputs.
_CODE = ("timedomain/engagement", "timedomain/law_kernel.py",
         "timedomain/stepper")
#: Columns of the samples file that say which case a row belongs to.
CASE_COLUMNS = ("study", "model", "engine", "gear", "harmonics")


@dataclass(frozen=True)
class StudyCase:
    """One Monte Carlo of the study: ``study`` is ``operating_point`` or ``gear_sweep``."""

    study: str
    model: str
    engine: str
    gear: int
    samples: int


def cases(gear: int = 4) -> list[StudyCase]:
    """The study's cases in order: the operating point (gear ``gear``, every model and
    engine), then the gear sweep (every model, :data:`SWEEP_GEARS`)."""
    out = [StudyCase("operating_point", m, e, int(gear), SAMPLES)
           for m in MODELS for e in ENGINES]
    out += [StudyCase("gear_sweep", m, SWEEP_ENGINE, g, SWEEP_SAMPLES)
            for m in MODELS for g in SWEEP_GEARS]
    return out


@dataclass(frozen=True)
class EngagementStudy:
    """Every engagement of the study.

    Attributes
    ----------
    samples : pandas.DataFrame
        One row per engagement: the case (``study``, ``model``, ``engine``, ``gear``,
        ``harmonics``) and the Monte Carlo sample columns (``crank_angle_rad``,
        ``dog_offset_rad``, ``sync_time_s``, ``friction_work_j``, ...; SI units).
    params : str
        Parameter set.
    info : dict
        ``inputs`` and ``code`` fingerprints, ``source`` (``shipped`` or ``computed``).
    """

    samples: pd.DataFrame
    params: str
    info: dict = field(default_factory=dict)

    def monte_carlo(self, case: StudyCase, setup: EngagementSetup) -> MonteCarloResult:
        """The Monte Carlo of ``case`` (``setup``: its prepared engagement, for ``info``),
        with its statistics and the baseline without harmonics."""
        return self._result(case, dict(setup.info))

    def _result(self, case: StudyCase, info: dict) -> MonteCarloResult:
        s = self.samples
        rows = s[(s.study == case.study) & (s.model == case.model)
                 & (s.engine == case.engine) & (s.gear == case.gear)]
        on = rows[rows.harmonics].drop(columns=list(CASE_COLUMNS)).reset_index(drop=True)
        off = rows[~rows.harmonics].drop(columns=list(CASE_COLUMNS)).reset_index(drop=True)
        return MonteCarloResult(on, statistics(on), info, SEED, statistics(off), off)

    def to_dataframe(self) -> pd.DataFrame:
        """The samples of every case."""
        return self.samples.copy()

    @returns_figure
    def plot(self, ax=None, case: StudyCase | None = None):
        """Histograms of one case (default the first: single lay-shaft, inline four at the
        operating point) with the value without harmonics marked."""
        case = case or cases()[0]
        info = {"model": case.model, "engine": case.engine, "gear": case.gear}
        return self._result(case, info).plot(ax)


def _setup(case: StudyCase, params: str, speed: float, torque: float) -> EngagementSetup:
    return prepare(case.model, case.gear, case.engine, speed, torque, params=params)


#: ``info`` keys left out of :func:`inputs_fingerprint`: names, not inputs.
_LABELS = ("synchronizer_role", "hub_node")


def inputs_fingerprint(setups: list[EngagementSetup], study_cases: list[StudyCase]) -> str:
    """SHA-256 of the cases and of every array, number and description (``info``) the
    kernel receives for each (but the :data:`_LABELS`): each value to
    :data:`FINGERPRINT_DIGITS` significant digits, values below 1e-12 of their array's
    largest as zero (so round-off differences between platforms give the same value)."""
    h = hashlib.sha256(json.dumps([c.__dict__ for c in study_cases]).encode())
    h.update(f"seed={SEED}".encode())
    for s in setups:
        arrays = [s.y0, s.pr, s.Minv, s.J, s.K, s.C, s.ge, s.gv, s.orders, s.amps,
                  s.phases, s.actuator.time_s, s.actuator.force_n, s.lw, s.dl,
                  s.engine_orders, s.engine_phases, s.engine_amps, s.q_mean, s.v_mean,
                  s.X, s.x_orders, s.Xv, np.array([s.i4, s.cycle_angle,
                                                   s.synchronizer.dog_pitch])]
        for a in arrays:
            a = np.asarray(a)
            parts = [a.real, a.imag] if np.iscomplexobj(a) else [a.astype(float)]
            for p in parts:
                scale = float(np.max(np.abs(p))) if p.size else 0.0
                # each value to its own 9 digits; round-off near zero (below 1e-12 of
                # the array's largest) counts as zero
                q = np.where(np.abs(p) > 1e-12 * scale, p, 0.0) + 0.0  # no -0
                h.update(f"{p.shape}:".encode() + ",".join(
                    f"{v:.{FINGERPRINT_DIGITS}g}" for v in q.ravel()).encode() + b";")
        # the engaging synchronizer's and its hub's names only label what the arrays
        # (and the hub's index i4) already hold
        info = {k: v for k, v in s.info.items() if k not in _LABELS}
        h.update(json.dumps(info, sort_keys=True, default=str).encode())
    return h.hexdigest()


def code_fingerprint() -> str:
    """SHA-256 of the sources the engagements depend on beyond their inputs (the
    engagement package, the coupling-law kernel, the integrator's tableau)."""
    from ...files import source_fingerprint

    # this file only stores them; the synchronizer ensemble has its own fingerprint
    return source_fingerprint(_CODE, skip=("study.py", "sync_ensemble.py"))


def shipped_path():
    """Where the shipped study lives."""
    return resources.files("dctvib").joinpath(
        "data", "engagement", "walker2014-table1-fit-engagement-study.csv.gz")


def engagement_study(params: str = "walker2014-table1-fit", speed: float = 100.0,
                     torque: float = 100.0, gear: int = 4, *, use_shipped: bool = True,
                     progress=None) -> tuple[EngagementStudy, list[EngagementSetup]]:
    """The study's samples and the prepared setups of :func:`cases` (same order).

    The shipped samples are used when ``use_shipped`` and both fingerprints match;
    otherwise every Monte Carlo is run (``progress(k, n)`` after each case).
    """
    study_cases = cases(gear)
    setups = [_setup(c, params, speed, torque) for c in study_cases]
    inputs, code = inputs_fingerprint(setups, study_cases), code_fingerprint()
    if use_shipped:
        f = shipped_path()
        if f.is_file():
            shipped = read_study(f)
            if shipped.info.get("inputs") == inputs and shipped.info.get("code") == code:
                return EngagementStudy(shipped.samples, str(params),
                                       {"inputs": inputs, "code": code,
                                        "source": "shipped"}), setups
    frames = []
    for k, (c, setup) in enumerate(zip(study_cases, setups, strict=True)):
        mc = monte_carlo(setup, c.samples, SEED)
        for harmonics, table in ((True, mc.samples), (False, mc.baseline_samples)):
            keys = pd.DataFrame({"study": c.study, "model": c.model, "engine": c.engine,
                                 "gear": c.gear, "harmonics": harmonics},
                                index=table.index)
            frames.append(pd.concat([keys, table], axis=1))
        if progress:
            progress(k + 1, len(study_cases))
    samples = pd.concat(frames, ignore_index=True)
    return EngagementStudy(samples, str(params), {"inputs": inputs, "code": code,
                                                  "source": "computed"}), setups


def write_table(path, head: dict, frame: pd.DataFrame) -> None:
    """Write ``frame`` as gzipped CSV with a JSON header line (``# {...}``), atomically;
    floats to 17 significant digits (they read back bit for bit)."""
    from ...files import atomic_write

    text = "# " + json.dumps(head, sort_keys=True) + "\n" + frame.to_csv(
        index=False, float_format="%.17g")

    def write(tmp):
        with gzip.open(tmp, "wt", encoding="utf-8", compresslevel=9) as f:
            f.write(text)

    atomic_write(path, write, field="--out")


def read_table(path) -> tuple[dict, pd.DataFrame]:
    """The header and the frame of a file written by :func:`write_table` (raises
    OSError, ValueError, KeyError, EOFError or gzip.BadGzipFile on a bad file)."""
    with (path.open("rb") if hasattr(path, "open") else open(path, "rb")) as raw:
        text = gzip.decompress(raw.read()).decode("utf-8")
    first, _, body = text.partition("\n")
    if not first.startswith("# "):
        raise ValueError("no header line")
    head = json.loads(first[2:])
    # pandas 3 parses floats round-trip by default and deprecates the option
    exact = {"float_precision": "round_trip"} if int(
        pd.__version__.split(".")[0]) < 3 else {}
    return head, pd.read_csv(io.StringIO(body), **exact)


#: What a bad table file raises in :func:`read_table`.
BAD_FILE = (OSError, ValueError, KeyError, EOFError, gzip.BadGzipFile)


def write_study(study: EngagementStudy, path) -> None:
    """Write the samples (:func:`write_table`) with the fingerprints in the header."""
    write_table(path, {"params": study.params, "inputs": study.info["inputs"],
                       "code": study.info["code"], "command": STUDY_COMMAND},
                study.samples)


def read_study(path) -> EngagementStudy:
    """Read a file written by :func:`write_study`."""
    try:
        head, samples = read_table(path)
        for col in samples.columns:
            if col in ("harmonics", "premature_unblock", "clash"):
                samples[col] = samples[col].astype(bool)
            elif col not in CASE_COLUMNS and samples[col].dtype.kind in "iu":
                samples[col] = samples[col].astype(float)  # kernel counts are floats
        return EngagementStudy(samples, head["params"], {"inputs": head["inputs"],
                                                         "code": head["code"],
                                                         "source": str(path)})
    except BAD_FILE as exc:
        raise InputError(f"not a readable engagement study ({exc})", field="path",
                         value=str(path)) from None


def _main(argv=None) -> int:
    import argparse

    ap = argparse.ArgumentParser(prog=STUDY_COMMAND, description=__doc__.split("\n")[0])
    ap.add_argument("--params", default="walker2014-table1-fit")
    ap.add_argument("--out", default=str(shipped_path()))
    a = ap.parse_args(argv)
    study, _ = engagement_study(a.params, use_shipped=False,
                                progress=lambda k, n: print(f"{k}/{n} cases", flush=True))
    write_study(study, a.out)
    print(f"wrote {a.out} ({len(study.samples)} engagements)")
    return 0


if __name__ == "__main__":
    raise SystemExit(_main())
