"""Validation of parameter-set TOML files (pydantic models of the file layout).

Layout::

    [meta]          name, title, citation, description
    [common]        symbols shared by both transmissions
    [single]        symbols of the single lay-shaft model (override [common])
    [dual]          symbols of the dual lay-shaft model (override [common])
    [gear_ratios]   gear1 ... gear6
    [vehicle]       mV rT CR CD AV rho g phi

Every entry is ``SYMBOL = { value = ..., provenance = "published"|"fitted"|"assumed"|
"measured"|"estimated"|"derived", note = "...", unit = "...", source = "..." }`` or a
bare number (provenance then "assumed").
``unit``, when given, must be the symbol's SI unit (no conversion is made). A file may
start with ``extends = "NAME-or-path"``: it then takes every value it does not set from
that set (``[meta]`` becomes optional).
"""

from __future__ import annotations

from enum import StrEnum

from pydantic import BaseModel, ConfigDict, field_validator

__all__ = ["Provenance", "Entry", "Meta", "ParameterFile"]


class Provenance(StrEnum):
    """Where a value comes from."""

    PUBLISHED = "published"
    FITTED = "fitted"
    ASSUMED = "assumed"
    MEASURED = "measured"
    ESTIMATED = "estimated"
    DERIVED = "derived"  # computed from other values (driveline files)


class Entry(BaseModel):
    """One parameter value with its provenance."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    value: float
    provenance: Provenance = Provenance.ASSUMED
    note: str = ""
    unit: str | None = None
    source: str = ""  # free text: where the value comes from (report, rig, data sheet)

    @field_validator("value", mode="before")
    @classmethod
    def _not_bool(cls, v):
        if isinstance(v, bool):
            raise ValueError("must be a number, not true/false")
        return v

    @field_validator("value")
    @classmethod
    def _finite(cls, v: float) -> float:
        if v != v or v in (float("inf"), float("-inf")):
            raise ValueError("must be finite")
        return v


def bare_numbers(cls, table):
    """A table's bare numbers as entries (``K1 = 4500.0`` -> ``{value = 4500.0}``): a
    pydantic ``mode="before"`` validator."""
    if isinstance(table, dict):
        return {k: ({"value": v} if isinstance(v, int | float) and not isinstance(v, bool)
                    else v) for k, v in table.items()}
    return table


class Meta(BaseModel):
    """Identification of a parameter set."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    name: str
    title: str = ""
    citation: str = ""
    description: str = ""


class ParameterFile(BaseModel):
    """The whole file."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    meta: Meta | None = None
    extends: str | None = None
    common: dict[str, Entry] = {}
    single: dict[str, Entry] = {}
    dual: dict[str, Entry] = {}
    gear_ratios: dict[str, Entry] = {}
    vehicle: dict[str, Entry] = {}

    bare = field_validator("common", "single", "dual", "gear_ratios", "vehicle",
                           mode="before")(bare_numbers)
