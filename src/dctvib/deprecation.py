"""Deprecated keyword spellings kept for one release (:func:`renamed`).

A keyword renamed to the one spelling of :mod:`dctvib.vocabulary` keeps working under its
old name with a :class:`DeprecationWarning` that names the new spelling::

    @renamed(mean_torque="torque", grounded=("vehicle", grounded_to_vehicle))
    def powertrain_loads(pt, engine, speed=speed, torque=*, torque): ...

``inspect.signature`` of the decorated function is the new one (``__wrapped__``); its
``__renamed__`` maps each old spelling to the new one.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable

from .errors import InputError

__all__ = ["renamed", "warn_renamed"]


def warn_renamed(where: str, old: str, new: str, stacklevel: int = 3) -> None:
    """Emit the one :class:`DeprecationWarning` of a renamed spelling."""
    warnings.warn(f"{where}: {old} is deprecated and will be removed in the next release; "
                  f"use {new}", DeprecationWarning, stacklevel=stacklevel)


def renamed(**aliases: str | tuple[str, Callable]):
    """Decorator: accept each ``old=`` keyword as its new name, with a DeprecationWarning.

    Parameters
    ----------
    **aliases : str or (str, callable)
        ``old="new"``, or ``old=("new", convert)`` when the old value means something
        else (``grounded=True`` -> ``vehicle="grounded"``).

    Raises
    ------
    InputError
        (from the decorated function) when both the old and the new spelling are given.
    """
    table = {old: (new, None) if isinstance(new, str) else (new[0], new[1])
             for old, new in aliases.items()}

    def decorate(func):
        name = getattr(func, "__qualname__", func.__name__)

        @functools.wraps(func)
        def wrapper(*args, **kwargs):
            for old, (new, convert) in table.items():
                if old in kwargs:
                    value = kwargs.pop(old)
                    if new in kwargs:
                        raise InputError(f"give {new}= only ({old}= is its deprecated "
                                         "spelling)", field=old, value=value)
                    warn_renamed(f"{name}()", f"{old}=", f"{new}=")
                    kwargs[new] = convert(value) if convert is not None else value
            return func(*args, **kwargs)

        wrapper.__renamed__ = {old: new for old, (new, _) in table.items()}
        return wrapper

    return decorate
