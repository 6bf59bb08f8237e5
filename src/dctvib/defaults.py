"""Defaults shared by the layers and the command line, importable without numpy (so that
``dctvib reproduce`` can start its worker processes before the heavy imports)."""

from __future__ import annotations

__all__ = ["DEFAULT_SET"]

#: The parameter set used when none is given: the shipped fit of the paper's Table 1.
DEFAULT_SET = "walker2014-table1-fit"
