"""How the report shows numbers, column headers and booleans to a reader.

The CSV files beside the report keep the machine column names (``frequency_hz``) and
full precision; only the HTML page uses these human forms: 4 significant digits,
round-off (a value below ``1e-12`` of its column's largest magnitude) shown as 0, very
small or large magnitudes in one scientific form (``3.796e-17``), booleans as yes / no,
and headers with their unit (``Frequency (Hz)``) from :data:`UNIT_SUFFIXES`.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["UNIT_SUFFIXES", "SIGNIFICANT", "human_header", "format_number",
           "format_column", "format_frame"]

#: Column-name suffix -> unit shown in the header. The longest matching suffix wins,
#: so ``_rad_s2`` is tried before ``_rad_s`` and ``_rad``.
UNIT_SUFFIXES: dict[str, str] = {
    "_hz": "Hz",
    "_rpm": "rpm",
    "_rad": "rad",
    "_rad_s": "rad/s",
    "_rad_s2": "rad/s²",
    "_deg": "°",
    "_nm": "N m",
    "_n_m": "N m",
    "_n_m_per_rad": "N m/rad",
    "_n_m_s_per_rad": "N m s/rad",
    "_nm_per_rad": "N m/rad",
    "_nm_s_per_rad": "N m s/rad",
    "_kg_m2": "kg m²",
    "_w_mm2": "W/mm²",
    "_j_mm2": "J/mm²",
    "_s": "s",
    "_ms": "ms",
    "_w": "W",
    "_j": "J",
    "_n": "N",
    "_m": "m",
    "_pa": "Pa",
    "_per_s": "1/s",
    "_percent": "%",
    "_damping_points": "percentage points",
}

#: Suffixes whose unit is the dimensionless "-" but whose word stays in the header
#: (``damping_ratio`` -> ``Damping ratio (-)``).
_KEEP_WORD = {"_ratio": "-", "_fraction": "-"}

#: Words written differently from their snake_case spelling.
_WORDS = {"p2p": "peak-to-peak", "dctvib": "dctvib", "k1": "K1", "c1": "C1", "i1": "i1",
          "i2": "i2", "i3": "i3", "dof": "DOF", "dofs": "DOFs", "rms": "RMS", "pct": "%"}

#: Significant digits shown in the HTML tables.
SIGNIFICANT = 4

#: Relative size below which a value counts as round-off of its column (shown as 0).
ROUND_OFF = 1e-12


def human_header(name: str) -> str:
    """``frequency_hz`` -> ``Frequency (Hz)``; a name without a known unit suffix just
    loses its underscores (``mode`` -> ``Mode``)."""
    unit = None
    stem = str(name)
    for suffix in sorted(UNIT_SUFFIXES, key=len, reverse=True):
        if stem.endswith(suffix) and len(stem) > len(suffix):
            stem, unit = stem[: -len(suffix)], UNIT_SUFFIXES[suffix]
            if suffix == "_damping_points":
                stem += "_damping"
            break
    else:
        for suffix, u in _KEEP_WORD.items():
            if stem.endswith(suffix) and len(stem) > len(suffix):
                unit = u
                break
    words = [_WORDS.get(w, w) for w in stem.split("_") if w]
    text = " ".join(words) if words else stem
    if text and text[0].islower() and not text.startswith("dctvib"):
        text = text[0].upper() + text[1:]
    return f"{text} ({unit})" if unit else text


def format_number(x, scale: float | None = None, integer: bool = False) -> str:
    """One value as the report shows it.

    Parameters
    ----------
    x : number, bool or other
        The value; booleans give ``yes`` / ``no``, NaN gives ``–``, anything that is not
        a number is shown with ``str``.
    scale : float, optional
        Largest magnitude of the value's column; ``|x| < ROUND_OFF * scale`` shows 0.
    integer : bool
        The column holds whole numbers only: shown without decimals.
    """
    if isinstance(x, bool | np.bool_):
        return "yes" if x else "no"
    if x is None:
        return "–"
    if isinstance(x, int | np.integer):
        return str(int(x))
    if not isinstance(x, float | np.floating):
        return str(x)
    v = float(x)
    if math.isnan(v):
        return "–"
    if math.isinf(v):
        return "∞" if v > 0 else "−∞"
    if v == 0 or (scale is not None and scale > 0 and abs(v) < ROUND_OFF * scale):
        return "0"
    if integer and abs(v) < 1e15:
        return str(int(round(v)))
    e = math.floor(math.log10(abs(v)))
    if -3 <= e < 6:
        decimals = max(0, SIGNIFICANT - 1 - e)
        text = f"{v:.{decimals}f}"
        if float(text) == 0:
            return "0"
        return text
    return f"{v:.{SIGNIFICANT - 1}e}"


def format_column(values) -> list[str]:
    """Format one column with a shared scale (round-off relative to the column)."""
    arr = list(values)
    floats = [float(v) for v in arr if isinstance(v, float | np.floating)
              and not isinstance(v, bool | np.bool_) and math.isfinite(float(v))]
    scale = max((abs(v) for v in floats), default=0.0)
    integer = bool(floats) and all(v == round(v) for v in floats) and len(floats) == len(
        [v for v in arr if isinstance(v, float | np.floating)])
    return [format_number(v, scale=scale, integer=integer) for v in arr]


def format_frame(frame):
    """A copy of ``frame`` as strings with human headers, for the HTML page only."""
    import pandas as pd

    out = pd.DataFrame({human_header(c): format_column(frame[c].tolist())
                        for c in frame.columns}, index=frame.index)
    if len(set(out.columns)) < len(out.columns):  # two names map to one header: keep raw
        out.columns = list(frame.columns)
    return out
