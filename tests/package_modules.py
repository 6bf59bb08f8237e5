"""dctvib's numerics modules, found by walking the package: what inventory tests (every
result class has a repr, a ``plot()``) go through, whatever folder a module lives in (the
same list before and after tools/relayout.py moves the analyses)."""

from __future__ import annotations

import functools
import importlib
import pkgutil

import dctvib

#: the layers above the numerics (figures, the report, the command line), left out
UPPER = ("dctvib.plotting", "dctvib.reporting", "dctvib.cli", "dctvib.__main__")


@functools.cache
def numerics_modules() -> tuple:
    """Every module of dctvib below ``plotting`` (imported), in the order pkgutil walks."""
    out = []
    for info in pkgutil.walk_packages(dctvib.__path__, "dctvib."):
        if info.name in UPPER or info.name.startswith(tuple(u + "." for u in UPPER)):
            continue
        out.append(importlib.import_module(info.name))
    return tuple(out)
