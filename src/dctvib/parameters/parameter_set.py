"""Parameter sets: loading shipped or user TOML files and resolving them for one model.

A parameter set is named after the paper it comes from (as PyBaMM names its
sets) and every value carries its provenance: ``published``, ``fitted`` or
``assumed``; values changed by the user are marked ``override``.
"""

from __future__ import annotations

import copy
import functools
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError

from ..defaults import DEFAULT_SET
from ..errors import ParameterError
from .schema import Entry, ParameterFile
from .symbols import GEAR_KEYS, GEARS, MODEL_SYMBOLS, SYMBOLS, VEHICLE_SYMBOLS

__all__ = ["ParameterSet", "Parameters", "shipped_sets", "load_parameter_set", "MODELS",
           "DEFAULT_SET", "check_number", "check_broadcast"]

MODELS = ("single", "dual")


def _data_dir():
    return resources.files("dctvib").joinpath("data", "parameters")


def shipped_sets() -> list[str]:
    """Names of the parameter sets shipped with dctvib."""
    return list(_shipped_names())


@functools.cache
def _shipped_names() -> tuple[str, ...]:
    return tuple(sorted(p.name[:-5] for p in _data_dir().iterdir()
                        if p.name.endswith(".toml")))


def check_model(model: str) -> str:
    """Return ``model`` if it is ``"single"`` or ``"dual"``, else raise ParameterError."""
    value = getattr(model, "value", model)
    if value not in MODELS:
        raise ParameterError("model must be one of: single, dual", field="model", value=model)
    return value


def check_gear(gear: Any) -> int:
    """Return the gear as an int in 1..6, else raise ParameterError."""
    if isinstance(gear, bool):
        raise ParameterError("gear must be an integer from 1 to 6", field="gear", value=gear)
    try:
        g = int(gear)
        ok = g == gear or (isinstance(gear, str) and str(g) == gear.strip())
    except (TypeError, ValueError):
        ok = False
    if not ok or g not in GEARS:
        raise ParameterError("gear must be an integer from 1 to 6", field="gear", value=gear)
    return g


#: Largest and smallest non-zero magnitude of a parameter value, SI units: products and
#: squares of values within them (eigenvalues ~ K / J) stay far from overflow (1e308) and
#: from the subnormal range (1e-308) in double precision.
MAX_MAGNITUDE = 1e30
MIN_MAGNITUDE = 1e-30


def check_value(symbol: str, value: Any) -> float | np.ndarray:
    """Check a value (scalar or array) against the range of ``symbol``."""
    if symbol not in SYMBOLS:
        raise ParameterError(f"unknown parameter (known: {', '.join(SYMBOLS)})",
                             field="parameter", value=symbol)
    return check_number(symbol, value, SYMBOLS[symbol].bound, SYMBOLS[symbol].unit)


def check_number(field: str, value: Any, bound, unit: str) -> float | np.ndarray:
    """Check a value (scalar or array) of ``field``: a finite number within the
    magnitudes double precision handles and admitted by ``bound`` (a
    :class:`~dctvib.parameters.symbols.Bound`; ``unit`` for the message)."""
    symbol = field
    try:
        if np.asarray(value).dtype == bool:
            raise TypeError  # True is not 1.0
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError("must be a number", field=symbol, value=value) from None
    flat = arr.reshape(-1)
    bad = ~np.isfinite(flat)
    if bad.any():
        raise ParameterError("must be finite", field=symbol, value=float(flat[bad][0]))
    mag = np.abs(flat)
    bad = (mag > MAX_MAGNITUDE) | ((mag > 0) & (mag < MIN_MAGNITUDE))
    if bad.any():
        raise ParameterError(f"magnitude outside {MIN_MAGNITUDE:g} .. {MAX_MAGNITUDE:g} (SI "
                             "units): products of such values over- or underflow in double "
                             "precision", field=symbol, value=float(flat[bad][0]))
    for x in flat:
        if not bound.admits(float(x)):
            raise ParameterError(f"must be {bound.value} ({unit})", field=symbol,
                                 value=float(x))
    return float(arr) if arr.ndim == 0 else arr


def check_broadcast(values: Mapping[str, Any]) -> None:
    """Raise ParameterError if the array-valued ``values`` do not broadcast together."""
    try:
        np.broadcast_shapes(*(np.shape(v) for v in values.values()))
    except ValueError:
        raise ParameterError("parameter arrays do not broadcast together",
                             field="parameters",
                             value={k: np.shape(v) for k, v in values.items()
                                    if np.ndim(v)}) from None


@dataclass(frozen=True)
class Parameters:
    """Parameter values resolved for one model and gear.

    Values may be scalars or arrays (a batch of variants); the arrays must
    broadcast together. Units are those of :data:`dctvib.parameters.SYMBOLS`.

    Attributes
    ----------
    model : str
        ``"single"`` or ``"dual"``.
    gear : int
        Engaged gear (1-6) from which ``i1`` was taken.
    values : dict
        Symbol -> value (float or ndarray).
    provenance : dict
        Symbol -> ``published``/``fitted``/``assumed``/``override``.
    set_name, citation : str
        Where the values come from.
    """

    model: str
    gear: int
    values: Mapping[str, Any]
    provenance: Mapping[str, str]
    set_name: str = ""
    citation: str = ""
    notes: Mapping[str, str] = field(default_factory=dict)

    def __getitem__(self, symbol: str):
        try:
            return self.values[symbol]
        except KeyError:
            raise ParameterError(f"missing parameter for the {self.model} model",
                                 field=symbol, value=None) from None

    def __contains__(self, symbol: str) -> bool:
        return symbol in self.values

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Broadcast shape of all array-valued parameters (``()`` if all scalar)."""
        return np.broadcast_shapes(*(np.shape(v) for v in self.values.values()))

    def varying(self) -> dict[str, np.ndarray]:
        """The array-valued parameters (the batch coordinates)."""
        return {k: np.asarray(v) for k, v in self.values.items() if np.ndim(v) > 0}

    def scalars(self) -> dict[str, float]:
        """The scalar parameters, as plain floats."""
        return {k: float(v) for k, v in self.values.items() if np.ndim(v) == 0}

    def with_values(self, overrides: Mapping[str, Any]) -> Parameters:
        """Return a copy with ``overrides`` applied and checked.

        Overriding the selected gear's ratio (``gear4`` in fourth gear) also
        changes ``i1``, unless ``i1`` is given too.
        """
        allowed = set(MODEL_SYMBOLS[self.model]) | set(VEHICLE_SYMBOLS) | set(GEAR_KEYS)
        values = dict(self.values)
        prov = dict(self.provenance)
        for key, val in overrides.items():
            if key not in allowed:
                raise ParameterError(
                    f"unknown parameter for the {self.model} model "
                    f"(known: {', '.join(sorted(allowed))})", field="parameter", value=key)
            values[key] = check_value(key, val)
            prov[key] = "override"
        gkey = f"gear{self.gear}"
        if gkey in overrides and "i1" not in overrides:
            values["i1"] = values[gkey]
            prov["i1"] = "override"
        check_broadcast(values)
        return Parameters(self.model, self.gear, values, prov, self.set_name, self.citation,
                          self.notes)


@dataclass(frozen=True)
class ParameterSet:
    """A named parameter set for both transmissions, as read from a TOML file.

    Use :meth:`resolve` to get the values for one model and gear.
    """

    name: str
    title: str
    citation: str
    description: str
    source: str
    tables: Mapping[str, Mapping[str, Entry]]
    gear_ratios: Mapping[str, Entry]
    vehicle: Mapping[str, Entry]

    @classmethod
    def load(cls, name_or_path: str | Path = DEFAULT_SET) -> ParameterSet:
        """Load a shipped set by name, or a user's TOML file by path."""
        return load_parameter_set(name_or_path)

    def entries(self, model: str) -> dict[str, Entry]:
        """All entries (model, gear ratios, vehicle) for ``model``."""
        model = check_model(model)
        return {**self.tables[model], **self.gear_ratios, **self.vehicle}

    def resolve(self, model: str = "single", gear: int = 4,
                overrides: Mapping[str, Any] | None = None) -> Parameters:
        """Values for ``model`` in ``gear`` (i1 = that gear's ratio), with ``overrides``.

        Raises
        ------
        ParameterError
            For an unknown model, a gear outside 1-6, a missing or unknown
            parameter, or a value out of range.
        """
        model = check_model(model)
        gear = check_gear(gear)
        table = self.tables[model]
        for sym in MODEL_SYMBOLS[model]:
            if sym != "i1" and sym not in table:
                raise ParameterError(f"missing parameter for the {model} model in set "
                                     f"{self.name!r}", field=sym, value=None)
        gkey = f"gear{gear}"
        if gkey not in self.gear_ratios and not (overrides and "i1" in overrides):
            raise ParameterError(f"missing gear ratio in set {self.name!r}", field=gkey,
                                 value=None)
        entries = self.entries(model)
        values = {k: check_value(k, e.value) for k, e in entries.items()}
        prov = {k: e.provenance.value for k, e in entries.items()}
        notes = {k: e.note for k, e in entries.items() if e.note}
        if gkey in values:
            values["i1"] = values[gkey]
            prov["i1"] = prov[gkey]
        params = Parameters(model, gear, values, prov, self.name, self.citation, notes)
        return params.with_values(overrides) if overrides else params


def _read_toml(path: Path, label: str) -> dict:
    from ..files import read_text_limited

    try:
        text = read_text_limited(path, "params")
    except FileNotFoundError:
        raise ParameterError("no such parameter set or file (shipped sets: "
                             f"{', '.join(shipped_sets())})", field="params",
                             value=label) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ParameterError(f"cannot read file: {exc}", field="params", value=label) from None
    from ..files import MAX_NESTING, nesting_depth

    try:
        data = _parse(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"malformed TOML: {exc}", field="params", value=label) from None
    except RecursionError:
        data = None
    if data is None or nesting_depth(data) > MAX_NESTING:
        raise ParameterError(f"nested too deeply to read (more than {MAX_NESTING} arrays or "
                             "tables within each other)", field="params", value=label)
    return copy.deepcopy(data)


@functools.lru_cache(maxsize=16)
def _parse(text: str) -> dict:
    """The TOML text parsed, once per distinct text (a report loads the same set about
    200 times; parsing is most of the cost). Callers get a deep copy."""
    return tomllib.loads(text)


def _line_of(path: Path, table: str, key: str) -> int | None:
    """Line (1-based) of ``key`` under ``[table]`` in the TOML file, or None."""
    import re

    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError):
        return None
    current = ""
    for n, line in enumerate(lines, 1):
        text = line.strip()
        head = re.match(r"^\[\s*([A-Za-z0-9_.-]+)\s*\]", text)
        if head:
            current = head.group(1)
        elif current == table and re.match(rf"^{re.escape(key)}\s*=", text):
            return n
        elif not current and table and re.match(rf"^{re.escape(table)}\s*=", text):
            return n  # a top-level key (extends, or an inline table)
    return None


def _where(path: Path, label: str, table: str, key: str) -> str:
    """``in FILE, line N`` for an entry (the line left out when not found)."""
    n = _line_of(path, table, key)
    return f"in {label}, line {n}" if n else f"in {label}"


def _from_validation_error(exc: ValidationError, label: str,
                           path: Path | None = None) -> ParameterError:
    err = exc.errors()[0]
    loc = ".".join(str(x) for x in err["loc"])
    where = f"in {label}"
    if path is not None and err["loc"]:
        table = str(err["loc"][0])
        key = str(err["loc"][1]) if len(err["loc"]) > 1 else table
        where = _where(path, label, table if len(err["loc"]) > 1 else "", key)
    return ParameterError(f"{err['msg']} {where}", field=loc or "params",
                          value=err.get("input"))


class _ReadOnly(dict):
    """A dict that refuses to change (the tables of a shared shipped set); it pickles and
    copies as a plain dict."""

    def _refuse(self, *args, **kwargs):
        raise TypeError("the tables of a shipped parameter set are shared and read-only: "
                        "give overrides (ParameterSet.resolve, Parameters.with_values) "
                        "or a TOML file that extends the set")

    __setitem__ = __delitem__ = __ior__ = _refuse
    clear = pop = popitem = setdefault = update = _refuse

    def __reduce__(self):
        return dict, (dict(self),)

    def __copy__(self):
        return dict(self)

    def __deepcopy__(self, memo):
        return copy.deepcopy(dict(self), memo)


@functools.cache
def _shipped_set(label: str) -> ParameterSet:
    """The shipped set ``label``, read once per process, its tables :class:`_ReadOnly`."""
    ps = _read_set(label, ())
    return ParameterSet(
        name=ps.name, title=ps.title, citation=ps.citation, description=ps.description,
        source=ps.source, tables=_ReadOnly({m: _ReadOnly(t) for m, t in ps.tables.items()}),
        gear_ratios=_ReadOnly(ps.gear_ratios), vehicle=_ReadOnly(ps.vehicle))


def load_parameter_set(name_or_path: str | Path = DEFAULT_SET, *,
                       _chain: tuple[str, ...] = ()) -> ParameterSet:
    """Load a parameter set: a shipped name (see :func:`shipped_sets`) or a TOML path.

    A file with ``extends = "NAME-or-path"`` (a path relative to the file) takes every
    value it does not set from that set, recursively. A shipped set is read once per
    process and shared, its tables read-only (:class:`_ReadOnly`: the report loads the
    shipped set some 150 times, 2.5 ms each; measured 2026-12-17); a file is read anew at
    every call.

    Raises
    ------
    ParameterError
        If the file does not exist, is malformed TOML, has unknown keys or symbols,
        values out of range or units other than the SI unit, extends a missing set, or
        its extensions form a cycle.
    """
    label = str(name_or_path)
    if not _chain and label in _shipped_names():
        return _shipped_set(label)
    return _read_set(label, _chain)


def _read_set(label: str, _chain: tuple[str, ...]) -> ParameterSet:
    """:func:`load_parameter_set` from the file, without the shared shipped sets."""
    if label in _shipped_names():
        path = Path(str(_data_dir().joinpath(label + ".toml")))
        source = "shipped"
    else:
        path = Path(label)
        source = str(path)
    key = label if source == "shipped" else str(path.resolve())
    if key in _chain:
        raise ParameterError("the extensions form a cycle: " + " -> ".join(
            _chain + (key,)), field="extends", value=label)
    raw = _read_toml(path, label)
    try:
        pf = ParameterFile.model_validate(raw)
    except ValidationError as exc:
        raise _from_validation_error(exc, label, path) from None
    base = None
    if pf.extends is not None:
        ref = pf.extends
        if ref not in shipped_sets() and source != "shipped" and not Path(ref).is_absolute():
            ref = str(path.parent / ref)
        try:
            base = load_parameter_set(ref, _chain=_chain + (key,))
        except ParameterError as exc:
            if exc.field == "params":
                raise ParameterError(f"the set it extends cannot be loaded: {exc.message}",
                                     field=f"{label}: extends", value=pf.extends) from None
            raise
    elif pf.meta is None:
        raise ParameterError(f"Field required in {label} (or give extends = ...)",
                             field="meta", value=None)
    union = set(MODEL_SYMBOLS["single"]) | set(MODEL_SYMBOLS["dual"])
    allowed = {"common": union, "single": set(MODEL_SYMBOLS["single"]),
               "dual": set(MODEL_SYMBOLS["dual"]), "gear_ratios": set(GEAR_KEYS),
               "vehicle": set(VEHICLE_SYMBOLS)}
    for table, keys in allowed.items():
        for key, entry in getattr(pf, table).items():
            if key == "i1":
                raise ParameterError("give i1 through [gear_ratios] gear1..gear6 "
                                     + _where(path, label, table, key),
                                     field=f"{table}.i1", value=entry.value)
            if key not in keys:
                raise ParameterError(f"unknown parameter in [{table}] "
                                     f"{_where(path, label, table, key)} "
                                     f"(allowed: {', '.join(sorted(keys - {'i1'}))})",
                                     field=f"{table}.{key}", value=entry.value)
            try:
                check_value(key, entry.value)
            except ParameterError as exc:
                raise ParameterError(f"{exc.message} [{table}] {_where(path, label, table, key)}",
                                     field=exc.field, value=exc.value) from None
            if entry.unit is not None and entry.unit.strip() != SYMBOLS[key].unit:
                raise ParameterError(f"unit must be the SI unit {SYMBOLS[key].unit!r} "
                                     "(values are not converted) "
                                     + _where(path, label, table, key),
                                     field=f"{table}.{key}.unit", value=entry.unit)
    tables = {m: {**(dict(base.tables[m]) if base else {}),
                  **{k: v for k, v in pf.common.items() if k in MODEL_SYMBOLS[m]},
                  **getattr(pf, m)} for m in MODELS}
    meta = pf.meta
    name = meta.name if meta else f"{path.stem} (extends {base.name})"
    return ParameterSet(
        name=name, title=meta.title if meta and meta.title else (base.title if base else ""),
        citation=meta.citation if meta and meta.citation else (base.citation if base else ""),
        description=meta.description if meta else f"{base.name} with the values of {label}",
        source=source, tables=tables,
        gear_ratios={**(dict(base.gear_ratios) if base else {}), **dict(pf.gear_ratios)},
        vehicle={**(dict(base.vehicle) if base else {}), **dict(pf.vehicle)},
    )
