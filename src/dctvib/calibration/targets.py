"""Target modes for a calibration: natural frequencies and damping ratios with tolerances.

A target file (TOML) lists the elastic modes in ascending frequency::

    [meta]
    name = "my-transmission"           # optional
    [[mode]]
    frequency_hz = 33.0                # damped natural frequency, Hz
    frequency_tolerance_hz = 0.5       # Hz, > 0
    damping_ratio = 0.113              # optional, fraction of critical (not %)
    damping_tolerance = 0.0005         # required with damping_ratio, > 0
    shape = { engine = 1.0, clutch = 0.62, synchronizer = -0.15 }   # optional
    shape_tolerance = 0.05             # per DOF (amplitude residuals), > 0; or
    shape_mac_min = 0.95               # MAC >= threshold (0 < MAC_min < 1)

Mode-shape targets (optional per mode): ``shape`` maps DOF names (at least two) to the
signed amplitudes of the mode, in any scale. The prediction is scaled the same way: the
mode's complex shape divided by its component at the *reference DOF* (the listed DOF of
largest ``|amplitude|``) times that amplitude, real part. With ``shape_tolerance`` every
other listed DOF is one target value, ``(predicted - target) / shape_tolerance``; with
``shape_mac_min`` the modal assurance criterion over the listed DOFs,
``MAC = |phi^H t|^2 / (|phi|^2 |t|^2)``, is one target value with target 1 and tolerance
``1 - shape_mac_min`` (within tolerance exactly when ``MAC >= shape_mac_min``). Give one of
the two.

The shipped ``table1`` targets are the elastic modes 2-6 of the paper's Table 1, with the
tolerance of its printed precision: +-0.5 Hz and +-0.05 percentage points (0.0005).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = ["ModeTarget", "TargetSet", "load_targets", "frequency_targets", "SHIPPED_TARGETS"]

#: Shipped target names -> file stem per model (``{model}`` is replaced).
SHIPPED_TARGETS = {"table1": "walker2014-table1-{model}"}
_MODE_KEYS = {"frequency_hz", "frequency_tolerance_hz", "damping_ratio", "damping_tolerance",
              "shape", "shape_tolerance", "shape_mac_min"}
_TOP_KEYS = {"meta", "mode"}


@dataclass(frozen=True)
class ModeTarget:
    """One elastic mode: frequency (Hz) +- tolerance (Hz), optional damping ratio
    (fraction) +- tolerance (fraction)."""

    frequency_hz: float
    frequency_tolerance_hz: float
    damping_ratio: float | None = None
    damping_tolerance: float | None = None
    shape: tuple[tuple[str, float], ...] | None = None
    shape_tolerance: float | None = None
    shape_mac_min: float | None = None

    @property
    def shape_reference(self) -> str | None:
        """The listed DOF of largest |amplitude| (the prediction's scale), or None."""
        if not self.shape:
            return None
        return max(self.shape, key=lambda kv: abs(kv[1]))[0]

    def to_dict(self) -> dict:
        """Plain dict (keys as in the TOML file; absent optional targets omitted)."""
        d = {"frequency_hz": self.frequency_hz,
             "frequency_tolerance_hz": self.frequency_tolerance_hz}
        if self.damping_ratio is not None:
            d["damping_ratio"] = self.damping_ratio
            d["damping_tolerance"] = self.damping_tolerance
        if self.shape:
            d["shape"] = dict(self.shape)
            if self.shape_tolerance is not None:
                d["shape_tolerance"] = self.shape_tolerance
            else:
                d["shape_mac_min"] = self.shape_mac_min
        return d


@dataclass(frozen=True)
class TargetSet:
    """The target modes of a calibration, in ascending frequency.

    Attributes
    ----------
    name : str
        Label (file stem or shipped name).
    modes : tuple of ModeTarget
        Elastic modes, ascending in frequency (rigid-body modes are not targets).
    """

    name: str
    modes: tuple[ModeTarget, ...]
    #: The model the modes belong to, from ``[meta] vehicle``: ``free`` (the full model,
    #: Table 1), ``grounded`` (Table 3) or None (not said).
    vehicle: str | None = None

    @property
    def n_modes(self) -> int:
        """Number of target modes."""
        return len(self.modes)

    @property
    def labels(self) -> tuple[str, ...]:
        """One label per target value, e.g. ``mode1_frequency_hz``, ``mode1_damping_ratio``,
        then the shape targets ``mode2_shape_clutch`` / ``mode2_shape_mac``."""
        out = []
        for k, m in enumerate(self.modes, start=1):
            out.append(f"mode{k}_frequency_hz")
            if m.damping_ratio is not None:
                out.append(f"mode{k}_damping_ratio")
        out += [f"mode{k + 1}_shape_{dof or 'mac'}" for k, dof, _ in self.shape_entries()]
        return tuple(out)

    def shape_entries(self) -> list[tuple[int, str | None, float]]:
        """The shape target values, after the frequency and damping ones: ``(mode index,
        DOF or None for the MAC, target value)``."""
        out = []
        for k, m in enumerate(self.modes):
            if not m.shape:
                continue
            if m.shape_tolerance is not None:
                ref = m.shape_reference
                out += [(k, d, v) for d, v in m.shape if d != ref]
            else:
                out.append((k, None, 1.0))
        return out

    def vector(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(values, tolerances, mode_index, is_damping)`` of every target value
        (frequencies and damping ratios, then the shape targets of :meth:`shape_entries`)."""
        vals, tols, idx, damp = [], [], [], []
        for k, m in enumerate(self.modes):
            vals.append(m.frequency_hz)
            tols.append(m.frequency_tolerance_hz)
            idx.append(k)
            damp.append(False)
            if m.damping_ratio is not None:
                vals.append(m.damping_ratio)
                tols.append(m.damping_tolerance)
                idx.append(k)
                damp.append(True)
        for k, dof, v in self.shape_entries():
            m = self.modes[k]
            vals.append(v)
            tols.append(m.shape_tolerance if dof is not None else 1.0 - m.shape_mac_min)
            idx.append(k)
            damp.append(False)
        return (np.array(vals, float), np.array(tols, float), np.array(idx, int),
                np.array(damp, bool))

    def to_list(self) -> list[dict]:
        """The modes as plain dicts (the ``targets`` of the JSON output)."""
        return [m.to_dict() for m in self.modes]


def _number(value, field: str, positive: bool = False, nonnegative: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError("must be a number", field=field, value=value)
    x = float(value)
    if not math.isfinite(x):
        raise InputError("must be finite", field=field, value=value)
    if positive and x <= 0:
        raise InputError("must be > 0", field=field, value=value)
    if nonnegative and x < 0:
        raise InputError("must be >= 0", field=field, value=value)
    return x


def _shape(m: dict, k: int):
    """(shape, shape_tolerance, shape_mac_min) of a [[mode]] table, validated."""
    keys = {"shape", "shape_tolerance", "shape_mac_min"} & set(m)
    if not keys:
        return None, None, None
    if "shape" not in m:
        raise InputError("needs a shape table", field=f"mode[{k}].{sorted(keys)[0]}",
                         value=m[sorted(keys)[0]])
    raw = m["shape"]
    if not isinstance(raw, dict) or len(raw) < 2:
        raise InputError("must map at least two DOF names to amplitudes",
                         field=f"mode[{k}].shape", value=raw)
    shape = tuple((str(d), _number(v, f"mode[{k}].shape.{d}")) for d, v in raw.items())
    if max(abs(v) for _, v in shape) == 0:
        raise InputError("amplitudes must not all be zero", field=f"mode[{k}].shape",
                         value=raw)
    if ("shape_tolerance" in m) == ("shape_mac_min" in m):
        raise InputError("give exactly one of shape_tolerance and shape_mac_min",
                         field=f"mode[{k}].shape_tolerance", value=m.get("shape_tolerance"))
    if "shape_tolerance" in m:
        return shape, _number(m["shape_tolerance"], f"mode[{k}].shape_tolerance",
                              positive=True), None
    mac = _number(m["shape_mac_min"], f"mode[{k}].shape_mac_min")
    if not 0 < mac < 1:
        raise InputError("must be between 0 and 1 (exclusive)",
                         field=f"mode[{k}].shape_mac_min", value=m["shape_mac_min"])
    return shape, None, mac


def targets_from_dict(data: dict, name: str = "targets") -> TargetSet:
    """Validate a parsed target file (see the module docstring) into a TargetSet.

    Raises
    ------
    InputError
        Unknown keys, no modes, non-positive tolerances, damping without a tolerance,
        frequencies not ascending.
    """
    unknown = set(data) - _TOP_KEYS
    if unknown:
        key = sorted(unknown)[0]
        raise InputError("unknown key in target file (known: meta, mode)", field=key,
                         value=data[key] if not isinstance(data[key], dict) else key)
    raw = data.get("mode")
    if not isinstance(raw, list) or not raw or not all(isinstance(m, dict) for m in raw):
        raise InputError("a target file needs at least one [[mode]] table", field="mode",
                         value=raw)
    meta = data.get("meta", {})
    if not isinstance(meta, dict):
        raise InputError("must be a table", field="meta", value=meta)
    modes = []
    for k, m in enumerate(raw, start=1):
        bad = set(m) - _MODE_KEYS
        if bad:
            key = sorted(bad)[0]
            raise InputError(f"unknown key (known: {', '.join(sorted(_MODE_KEYS))})",
                             field=f"mode[{k}].{key}", value=m[key])
        for req in ("frequency_hz", "frequency_tolerance_hz"):
            if req not in m:
                raise InputError("missing", field=f"mode[{k}].{req}", value=None)
        f = _number(m["frequency_hz"], f"mode[{k}].frequency_hz", nonnegative=True)
        ft = _number(m["frequency_tolerance_hz"], f"mode[{k}].frequency_tolerance_hz",
                     positive=True)
        z = zt = None
        if "damping_ratio" in m or "damping_tolerance" in m:
            if "damping_ratio" not in m or "damping_tolerance" not in m:
                key = "damping_tolerance" if "damping_ratio" in m else "damping_ratio"
                raise InputError("damping_ratio and damping_tolerance go together",
                                 field=f"mode[{k}].{key}", value=None)
            z = _number(m["damping_ratio"], f"mode[{k}].damping_ratio", nonnegative=True)
            if z >= 1:
                raise InputError("must be < 1 (a fraction of critical, not %)",
                                 field=f"mode[{k}].damping_ratio", value=m["damping_ratio"])
            zt = _number(m["damping_tolerance"], f"mode[{k}].damping_tolerance",
                         positive=True)
        shape, st, mac = _shape(m, k)
        if modes and f < modes[-1].frequency_hz:
            raise InputError("modes must be listed in ascending frequency",
                             field=f"mode[{k}].frequency_hz", value=m["frequency_hz"])
        modes.append(ModeTarget(f, ft, z, zt, shape, st, mac))
    vehicle = meta.get("vehicle")
    if vehicle is not None and vehicle not in ("free", "grounded"):
        raise InputError("must be 'free' (full model) or 'grounded'", field="meta.vehicle",
                         value=vehicle)
    return TargetSet(str(meta.get("name", name)), tuple(modes), vehicle)


def load_targets(source: str | Path | TargetSet, model: str = "single") -> TargetSet:
    """Load targets: a shipped name (``"table1"``, per ``model``) or a TOML file.

    Raises
    ------
    InputError
        ``field="--targets"`` for a missing or malformed file; see :func:`targets_from_dict`.
    """
    if isinstance(source, TargetSet):
        return source
    text_name = str(source)
    if text_name in SHIPPED_TARGETS:
        stem = SHIPPED_TARGETS[text_name].format(model=model)
        path = resources.files("dctvib").joinpath("data", "targets", f"{stem}.toml")
        return targets_from_dict(tomllib.loads(path.read_text(encoding="utf-8")), stem)
    path = Path(text_name)
    if not path.is_file():
        raise InputError(f"no such file and not a shipped target ({', '.join(SHIPPED_TARGETS)})",
                         field="--targets", value=text_name)
    from ..files import load_toml

    data = load_toml(path, "--targets")  # a regular file, size-limited, parsed
    return targets_from_dict(data, path.stem)


def frequency_targets(frequencies_hz, tolerances_hz, name: str = "command line") -> TargetSet:
    """Targets of the lowest elastic modes from frequencies (Hz, ascending) and their
    tolerances (Hz, > 0), checked as a target file's (:func:`targets_from_dict`)."""
    modes = [{"frequency_hz": f, "frequency_tolerance_hz": t}
             for f, t in zip(frequencies_hz, tolerances_hz, strict=True)]
    return targets_from_dict({"meta": {"name": name}, "mode": modes}, name)
