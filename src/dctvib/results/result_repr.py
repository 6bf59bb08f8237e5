"""Concise ``repr`` and notebook HTML for the result objects (like python-control's).

A result class adds two lines to its body::

    __repr__ = result_repr
    _repr_html_ = result_repr_html

(a dataclass keeps a ``__repr__`` defined in its body). The text names the class and its
sizes (batch shape, DOFs, ...) and shows the main numbers: every array field with at most
:data:`MAX_VALUES` values in full (4 significant digits), larger ones as shape and range.
An optional class attribute ``_repr_fields`` (names of fields or properties) puts those
first. At most :data:`MAX_LINES` lines.
"""

from __future__ import annotations

import dataclasses
import html

import numpy as np

__all__ = ["MAX_LINES", "MAX_VALUES", "result_repr", "result_repr_html", "ReprMixin"]

#: Lines of the text repr at most (header included).
MAX_LINES = 12
#: Arrays with at most this many values are shown in full.
MAX_VALUES = 6


def _num(x) -> str:
    if isinstance(x, bool | np.bool_):
        return "yes" if x else "no"
    if isinstance(x, complex | np.complexfloating):
        return f"{abs(x):.4g}∠{np.degrees(np.angle(x)):.0f}°"
    if isinstance(x, float | np.floating | int | np.integer):
        return f"{x:.4g}"
    return str(x)


def _array_text(a: np.ndarray) -> str:
    a = np.asarray(a)
    if a.size == 0:
        return f"empty, shape {a.shape}"
    if a.size <= MAX_VALUES:
        vals = ", ".join(_num(v) for v in a.ravel())
        return f"[{vals}]" if a.ndim <= 1 else f"shape {a.shape}: [{vals}]"
    if a.dtype == bool:
        return f"shape {a.shape}, {int(a.sum())} of {a.size} true"
    if np.issubdtype(a.dtype, np.number):
        m = np.abs(a) if np.iscomplexobj(a) else a
        with np.errstate(all="ignore"):
            fin = m[np.isfinite(m)]
        if fin.size == 0:
            return f"shape {a.shape}, no finite value"
        rng = f"{'|.| ' if np.iscomplexobj(a) else ''}{_num(fin.min())} .. {_num(fin.max())}"
        return f"shape {a.shape}, {rng}"
    return f"shape {a.shape}"


def _sizes(obj) -> list[str]:
    parts = []
    shape = getattr(obj, "batch_shape", None)
    if isinstance(shape, tuple):
        parts.append(f"batch {shape}" if shape else "single variant")
    for f in dataclasses.fields(obj) if dataclasses.is_dataclass(obj) else ():
        v = getattr(obj, f.name, None)
        if isinstance(v, tuple) and v and all(isinstance(s, str) for s in v):
            parts.append(f"{len(v)} {f.name}")
    for name in ("n_modes", "n_orders", "n_variants", "n_steps", "n_samples"):
        v = getattr(type(obj), name, None)
        if isinstance(v, property):
            try:
                parts.append(f"{name[2:]} {int(getattr(obj, name))}")
            except Exception:  # noqa: BLE001 - a repr never raises
                pass
    t = getattr(obj, "time_s", None)
    if isinstance(t, np.ndarray) and t.ndim >= 1:
        parts.append(f"{t.shape[-1]} times")
    return parts[:5]


def _items(obj):
    """(name, value) of the numbers to show: ``_repr_fields`` first, then array and
    scalar fields."""
    names = list(getattr(obj, "_repr_fields", ()))
    if dataclasses.is_dataclass(obj):
        names += [f.name for f in dataclasses.fields(obj) if f.name not in names]
    for name in names:
        try:
            v = getattr(obj, name)
        except Exception:  # noqa: BLE001 - a property that needs more input is left out
            continue
        if isinstance(v, np.ndarray) and v.size == 0:
            continue  # an empty array says nothing
        if isinstance(v, np.ndarray) or (isinstance(v, float | int | np.number)
                                         and not isinstance(v, bool)):
            yield name, v


def result_repr(self) -> str:
    """``<ClassName: sizes>`` and one line per main number, at most MAX_LINES lines."""
    head = f"<{type(self).__name__}: {', '.join(_sizes(self)) or 'result'}>"
    lines = [head]
    items = list(_items(self))
    for name, v in items[: MAX_LINES - 2]:
        text = _array_text(v) if isinstance(v, np.ndarray) else _num(v)
        lines.append(f"  {name}: {text}")
    if len(items) > MAX_LINES - 2:
        lines.append(f"  ... {len(items) - (MAX_LINES - 2)} more")
    return "\n".join(lines)


def result_repr_html(self) -> str:
    """The same content as a small HTML table (Jupyter calls ``_repr_html_``)."""
    rows = "".join(
        f"<tr><th style='text-align:left'>{html.escape(n)}</th><td style='text-align:left'>"
        f"{html.escape(_array_text(v) if isinstance(v, np.ndarray) else _num(v))}</td></tr>"
        for n, v in list(_items(self))[:20])
    sizes = html.escape(", ".join(_sizes(self)))
    return (f"<div><b>{html.escape(type(self).__name__)}</b> <span>{sizes}</span>"
            f"<table>{rows}</table></div>")


class ReprMixin:
    """Mixin form of the two lines (for classes declared with ``repr=False``)."""

    __repr__ = result_repr
    _repr_html_ = result_repr_html
