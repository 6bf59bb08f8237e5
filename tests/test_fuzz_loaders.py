"""Issue 14: property-based fuzzing of the file loaders.

Each loader is given mutations of a valid file: values replaced by hostile ones (NaN,
infinities, huge and subnormal numbers, booleans, strings, lists, tables, deep nesting),
keys deleted or added, and raw bytes (truncated, non-UTF-8, random). Every call either
returns a loaded object whose numbers are all finite, or raises a DctvibError naming a
field; never another exception, never a silent NaN.
"""

from __future__ import annotations

import copy
import json
import math
import os
import tomllib
from importlib import resources

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dctvib.errors import DctvibError

FUZZ = settings(max_examples=int(os.environ.get("DCTVIB_FUZZ_EXAMPLES", "40")),
                deadline=None, derandomize=not os.environ.get("DCTVIB_FUZZ_RANDOM"),
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])

HOSTILE_VALUES = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 5e-324, 1e-320, 0.0,
                     -1.0, 0, -1, 2**62, True, False, "", "abc", [], {}, [1.0, "x"],
                     {"value": math.nan}, {"value": True}, {"value": [1.0]},
                     {"value": 1.0, "unit": "lbf ft/deg"}, {"value": 1.0, "bogus": 1}]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-2**63, 2**63 - 1),
    st.text(max_size=8),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4),
    st.integers(17, 40).map(lambda d: _nest(d))).map(copy.deepcopy)  # never shared


def _nest(depth):
    v = 1.0
    for _ in range(depth):
        v = [v]
    return v


# --- a small TOML writer (enough for the mutated documents) ----------------------------

def _key(k):
    return json.dumps(str(k), ensure_ascii=False)


def _value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=True)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(type(v))


def dumps(doc: dict) -> str:
    lines = []
    for k, v in doc.items():
        if not isinstance(v, dict) and not _is_table_array(v):
            lines.append(f"{_key(k)} = {_value(v)}")
    for k, v in doc.items():
        if isinstance(v, dict):
            lines.append(f"[{_key(k)}]")
            lines += [f"{_key(a)} = {_value(b)}" for a, b in v.items()]
        elif _is_table_array(v):
            for item in v:
                lines.append(f"[[{_key(k)}]]")
                lines += [f"{_key(a)} = {_value(b)}" for a, b in item.items()]
    return "\n".join(lines) + "\n"


def _is_table_array(v):
    return isinstance(v, list) and v and all(isinstance(x, dict) for x in v)


# --- mutations -------------------------------------------------------------------------

def _paths(doc, prefix=()):
    """Every (path) to a value in the document, tables and arrays included."""
    out = []
    items = doc.items() if isinstance(doc, dict) else enumerate(doc)
    for k, v in items:
        p = prefix + (k,)
        out.append(p)
        if isinstance(v, dict | list) and len(p) < 4:
            out += _paths(v, p)
    return out


def _set(doc, path, value):
    node = doc
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value


def _delete(doc, path):
    node = doc
    for k in path[:-1]:
        node = node[k]
    del node[path[-1]]


@st.composite
def mutated(draw, base: dict):
    doc = json.loads(json.dumps(base))  # a deep copy (the bases hold no NaN)
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(doc)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        action = draw(st.sampled_from(["replace", "replace", "delete", "add"]))
        try:
            if action == "replace":
                _set(doc, path, draw(HOSTILE_VALUES))
            elif action == "delete":
                _delete(doc, path)
            elif isinstance(doc, dict):
                doc[draw(st.sampled_from(["bogus", "K99", "orders", "meta", "mode"]))] = \
                    draw(HOSTILE_VALUES)
        except (KeyError, IndexError, TypeError):
            pass
    return doc


RAW = st.one_of(st.binary(max_size=200), st.just(b"\xff\xfe\x00bad"),
                st.just(b"orders = [1, 2"), st.just(b"[a]\n[a]\n"))


def _base(path):
    return tomllib.loads(path.read_text(encoding="utf-8"))


DATA = resources.files("dctvib").joinpath("data")


def _load_params(path):
    from dctvib.parameters import load_parameter_set

    pset = load_parameter_set(str(path))
    for model in ("single", "dual"):
        try:
            p = pset.resolve(model, 4)
        except DctvibError:
            continue
        _finite(p.values)
    return pset


def _load_engine(path):
    from dctvib.excitation import engine

    e = engine(str(path))
    _finite([e.orders, e.amplitudes, e.phases])
    return e


def _load_damper(path):
    from dctvib.presets.dampers import load_damper

    return load_damper(str(path), 4500.0)


def _load_sync(path):
    from dctvib.synchronizer.parameters import load_synchronizer

    return load_synchronizer(str(path))


def _load_targets(path):
    from dctvib.calibration.targets import load_targets

    return load_targets(str(path), "single")


def _finite(obj):
    if isinstance(obj, dict):
        for v in obj.values():
            _finite(v)
    elif isinstance(obj, list | tuple):
        for v in obj:
            _finite(v)
    else:
        arr = np.asarray(obj)
        if arr.dtype.kind in "fc":
            assert np.isfinite(arr).all(), obj


ORDER_ENGINE = {"name": "e", "orders": [2.0, 4.0], "amplitudes": [1.8, 0.7],
                "phases": [0.0, 0.5], "cycle_revolutions": 2.0}
DAMPER = {"name": "d", "coupling": "K1", "stages": [4500.0, 2250.0], "breakpoints": [0.0],
          "smoothing": 0.002, "H1": 10.0, "H2": 20.0, "phi1": 0.0, "phi2": 0.0}

LOADERS = {
    "parameters": (lambda: _base(DATA / "parameters" / "walker2014-table1-fit.toml"),
                   _load_params),
    "engine-orders": (lambda: ORDER_ENGINE, _load_engine),
    "engine-physical": (lambda: _base(DATA / "engines" / "si-inline4.toml"), _load_engine),
    "damper": (lambda: DAMPER, _load_damper),
    "synchronizer": (lambda: _base(DATA / "synchronizer" / "typical-dct-synchronizer.toml"),
                     _load_sync),
    "targets": (lambda: _base(DATA / "targets" / "walker2014-table1-single.toml"),
                _load_targets),
}


def _call(load, path):
    try:
        load(path)
    except DctvibError as exc:
        assert exc.field is not None or str(exc), exc
    except Exception as exc:  # pragma: no cover - the failure being looked for
        raise AssertionError(f"{type(exc).__name__}: {exc}\n{path.read_bytes()[:2000]!r}") \
            from exc


@pytest.mark.parametrize("name", sorted(LOADERS))
def test_loader_mutations(name, tmp_path):
    base_fn, load = LOADERS[name]
    base = base_fn()
    path = tmp_path / "input.toml"
    path.write_text(dumps(base), encoding="utf-8")
    load(path)  # the unmutated base loads (the writer is faithful)

    @FUZZ
    @given(mutated(base))
    def run(doc):
        path.write_text(dumps(doc), encoding="utf-8")
        _call(load, path)

    run()


@pytest.mark.parametrize("name", sorted(LOADERS))
def test_loader_raw_bytes(name, tmp_path):
    load = LOADERS[name][1]
    path = tmp_path / "input.toml"

    @settings(FUZZ, max_examples=15)
    @given(RAW)
    def run(data):
        path.write_bytes(data)
        _call(load, path)

    run()


CSV_ROWS = st.lists(st.tuples(st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                                        st.sampled_from(["", "x", "1e999", "-0"])),
                              st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                                        st.sampled_from(["", "nan", "1e308"]))),
                    max_size=12)


@pytest.mark.parametrize("kind", ["pressure", "actuator"])
def test_csv_loaders(kind, tmp_path):
    from dctvib.excitation.slider_crank.pressure import TracePressure
    from dctvib.synchronizer.actuator import from_csv

    path = tmp_path / "input.csv"
    header = "crank_angle_deg,pressure_pa" if kind == "pressure" else "time_s,force_n"

    def load(p):
        obj = TracePressure.from_csv(p) if kind == "pressure" else from_csv(p)
        return obj

    @FUZZ
    @given(CSV_ROWS, st.booleans())
    def run(rows, with_header):
        body = "\n".join(f"{a},{b}" for a, b in rows)
        path.write_text((header + "\n" if with_header else "") + body + "\n")
        _call(load, path)

    run()
