"""The published results of Walker & Zhang (2014): Tables 1 and 3 and the operating point."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from functools import cache
from importlib import resources

import numpy as np

__all__ = ["PaperTable", "paper_table", "operating_point", "PAPER_FREQUENCY_PRECISION_HZ",
           "PAPER_DAMPING_PRECISION"]

#: The paper prints frequencies to whole Hz and damping ratios to 0.1 %.
PAPER_FREQUENCY_PRECISION_HZ = 1.0
PAPER_DAMPING_PRECISION = 0.001


@dataclass(frozen=True)
class PaperTable:
    """One table for one model: frequencies (Hz) and damping ratios (fraction)."""

    table: str
    model: str
    caption: str
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray


@cache
def _raw() -> dict:
    path = resources.files("dctvib").joinpath("data", "paper", "walker2014-results.toml")
    return tomllib.loads(path.read_text(encoding="utf-8"))


def paper_table(table: str, model: str) -> PaperTable:
    """Table ``"table1"`` or ``"table3"`` for ``model`` ``"single"`` or ``"dual"``."""
    t = _raw()[table]
    return PaperTable(table, model, t["caption"], np.array(t[f"{model}_frequency_hz"], float),
                      np.array(t[f"{model}_damping_percent"], float) / 100.0)


def operating_point() -> dict:
    """The operating point of the paper's parametric studies (Figs. 7-13)."""
    return dict(_raw()["operating_point"])
