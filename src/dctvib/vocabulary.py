"""The one name, default and argument order of each concept the API and the CLI share.

Documented in ``docs/api/vocabulary.md`` (the table of names, defaults and the order);
``tests/test_vocabulary.py`` walks every public signature and every command's options
against that table. This module sits below every layer (it imports only
:mod:`dctvib.errors`).
"""

from __future__ import annotations

from enum import StrEnum

from .errors import InputError

# (grounded_to_vehicle: the deprecated spelling's converter, for dctvib's own use)
__all__ = ["Vehicle", "DEFAULT_VEHICLE", "vehicle_of"]


class Vehicle(StrEnum):
    """The vehicle side of a powertrain (``vehicle=``, ``--vehicle``).

    ``free``: the physical driveline, the vehicle a finite inertia J6 behind the drive
    shafts (Eqs. 1-12; the paper's Table 1 model). ``grounded``: the paper's simplified
    model, the vehicle inertia held fixed (Eqs. 16-18; Table 3, Figs. 7-13).
    """

    FREE = "free"
    GROUNDED = "grounded"


#: The one default of ``vehicle=`` in Python and ``--vehicle`` on the command line.
DEFAULT_VEHICLE = Vehicle.FREE


def vehicle_of(value, field: str = "vehicle") -> Vehicle:
    """``value`` as a :class:`Vehicle`: ``"free"``, ``"grounded"`` or the enum.

    Raises
    ------
    InputError
        Anything else, a boolean included (``grounded=True`` is the deprecated spelling,
        translated by :func:`grounded_to_vehicle` before it gets here).
    """
    if isinstance(value, Vehicle):
        return value
    if isinstance(value, str):
        try:
            return Vehicle(value.strip().lower())
        except ValueError:
            pass
    raise InputError("must be 'free' or 'grounded'", field=field, value=value)


def grounded_to_vehicle(grounded) -> Vehicle:
    """The old ``grounded=`` flag (True/False) as a :class:`Vehicle`.

    Raises
    ------
    InputError
        For anything but True or False.
    """
    if not isinstance(grounded, bool):
        raise InputError("must be True or False (deprecated: use vehicle='free' or "
                         "'grounded')", field="grounded", value=grounded)
    return Vehicle.GROUNDED if grounded else Vehicle.FREE
