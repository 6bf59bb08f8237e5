"""Typed exceptions of dctvib.

Every error raised for bad input names the offending field and its value, so
that the command-line interface can print it as one line and exit with
status 2.
"""

from __future__ import annotations

__all__ = [
    "DctvibError",
    "InputError",
    "OutputError",
    "ParameterError",
    "ModelError",
    "ExcitationError",
    "SolverError",
    "ConvergenceError",
    "ResonanceError",
]


def _fmt(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 400 else text[:397] + "..."


class DctvibError(Exception):
    """Base class of every error dctvib raises on purpose.

    Parameters
    ----------
    message : str
        One-line explanation.
    field : str, optional
        Name of the offending field (parameter symbol, option, file key).
    value : object, optional
        The offending value.
    """

    def __init__(self, message: str, *, field: str | None = None, value: object = None):
        self.field = field
        self.value = value
        self.message = message
        super().__init__(self.__str__())

    def __str__(self) -> str:
        if self.field is None:
            return self.message
        return f"{self.field} = {_fmt(self.value)}: {self.message}"


class InputError(DctvibError, ValueError):
    """A value given by the user is not acceptable (wrong range, type, format)."""


class OutputError(DctvibError, OSError):
    """An output file could not be written (no space, no permission); an ``OSError``
    too, naming the option and the user's path rather than a temporary file."""


class ParameterError(InputError):
    """A parameter set or a parameter value is unknown, missing or invalid."""


class ModelError(InputError):
    """A torsional network is ill-formed (disconnected, unknown node, duplicate name)."""


class ExcitationError(InputError):
    """An engine or load description is invalid (order, amplitude, speed, file)."""


class SolverError(DctvibError, RuntimeError):
    """A numerical solver failed (integration error, singular system)."""


class ConvergenceError(SolverError):
    """An iterative method did not converge; carries where and the residual reached."""

    def __init__(self, message: str, *, field: str | None = None, value: object = None,
                 residual: float | None = None):
        self.residual = residual
        super().__init__(message, field=field, value=value)


class ResonanceError(SolverError):
    """The forcing frequency sits on an undamped resonance: the response is unbounded."""
