"""``--vehicle grounded|free``: the one way every command chooses the vehicle model.

``free`` is the full model (Eqs. 1-12: the vehicle a finite inertia J6 behind the drive
shafts, the paper's Table 1); ``grounded`` the paper's simplified model (Eqs. 16-18: the
vehicle inertia held fixed, Table 3 and the forced-response Figs. 7-13).

The default is :data:`DEFAULT_VEHICLE` (``free``, :data:`dctvib.vocabulary.DEFAULT_VEHICLE`,
the same as ``vehicle=`` in Python) for every command that solves both models; a command
that solves the grounded model only (``sweep``, ``sweep-speed``) offers ``--vehicle
grounded`` as its one choice. ``--grounded`` (the old flag of ``modal`` and ``calibrate``)
is kept as a hidden, deprecated alias of ``--vehicle grounded`` that warns on stderr.
"""

from __future__ import annotations

import click

__all__ = ["VEHICLES", "DEFAULT_VEHICLE", "vehicle_option", "resolve_vehicle",
           "grounded_alias_option", "grounded_only_vehicle_option",
           "OptionDeprecationWarning"]

from ..vocabulary import DEFAULT_VEHICLE as _DEFAULT
from ..vocabulary import Vehicle

VEHICLES = tuple(v.value for v in Vehicle)

#: The single default of ``--vehicle`` across the commands (that of Python's ``vehicle=``).
DEFAULT_VEHICLE = _DEFAULT.value

HELP = ("free: the full driveline, the vehicle a finite inertia (Eqs. 1-12, Table 1); "
        "grounded: the paper's simplified model, vehicle inertia held fixed (Eqs. 16-18, "
        "Table 3, Figs. 7-13).")


def vehicle_option(f=None, *, default: str = DEFAULT_VEHICLE):
    """Decorator adding ``--vehicle grounded|free`` (parameter ``vehicle``)."""
    def wrap(g):
        return click.option("--vehicle", "vehicle", type=click.Choice(list(VEHICLES)),
                            default=default, show_default=True, help=HELP)(g)

    return wrap(f) if f is not None else wrap


class GroundedOnly(click.Choice):
    """The one choice ``grounded`` of a command that solves the simplified model only;
    any other value (``free``) is refused with one line naming the command."""

    def __init__(self):
        super().__init__([Vehicle.GROUNDED.value])

    def convert(self, value, param, ctx):  # noqa: D102 - click protocol
        from ..errors import InputError

        if value != Vehicle.GROUNDED.value:
            name = ctx.info_name if ctx is not None else "this command"
            raise InputError(f"{name} solves the grounded model only (Eqs. 16-18)",
                             field="--vehicle", value=value)
        return value


def grounded_only_vehicle_option(f):
    """``--vehicle grounded`` on a command that solves the grounded model only: its one
    choice, so not a second default; ``free`` refused with one line (not passed on)."""
    return click.option("--vehicle", "vehicle", type=GroundedOnly(),
                        default=Vehicle.GROUNDED.value, show_default=True,
                        expose_value=False,
                        help="grounded only: this command solves the paper's simplified "
                             "model (Eqs. 16-18).")(f)


def grounded_alias_option(f):
    """Hidden ``--grounded`` flag, deprecated alias of ``--vehicle grounded``."""
    return click.option("--grounded", "grounded_alias", is_flag=True, hidden=True,
                        help="Deprecated: use --vehicle grounded.")(f)


class OptionDeprecationWarning(DeprecationWarning):
    """A deprecated command-line spelling: printed after a successful run as one line
    ``dctvib: warning: ...`` on stderr (:func:`dctvib.cli.main.main`)."""


def resolve_vehicle(vehicle: str | None, grounded_alias: bool = False) -> str | None:
    """``vehicle`` (``"free"``/``"grounded"``, None if not given), or ``"grounded"`` for the
    deprecated ``--grounded``, which warns (:class:`OptionDeprecationWarning`, one line on
    stderr after a successful run; none before an error line); ``--grounded``
    with ``--vehicle free`` given on the command line is refused.

    Raises
    ------
    InputError
        ``--grounded`` together with ``--vehicle free``.
    """
    from ..errors import InputError

    if grounded_alias:
        ctx = click.get_current_context(silent=True)
        given = ctx is None or ctx.get_parameter_source("vehicle") not in (
            click.core.ParameterSource.DEFAULT, None)
        if vehicle == Vehicle.FREE.value and given:
            raise InputError("conflicts with --grounded (deprecated alias of --vehicle "
                             "grounded)", field="--vehicle", value=vehicle)
        import warnings

        warnings.warn("--grounded is deprecated and will be removed in the next release; "
                      "use --vehicle grounded", OptionDeprecationWarning, stacklevel=2)
        return Vehicle.GROUNDED.value
    return vehicle
