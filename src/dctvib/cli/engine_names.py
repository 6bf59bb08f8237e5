"""The engine names every ``--engine`` option accepts, for its help text: generated from
the registries (the paper's Table 2, :data:`dctvib.excitation.ENGINES`, and the
slider-crank presets, :data:`dctvib.excitation.slider_crank.presets.PHYSICAL_ENGINES`),
so that a help text cannot list fewer engines than the option takes."""

from __future__ import annotations

from ..excitation import ENGINES
from ..excitation.slider_crank.presets import PHYSICAL_ENGINES

__all__ = ["ENGINE_METAVAR", "engine_help"]

#: ``inline4|inline6|v8|si-inline4|...|FILE.toml``: every accepted name.
ENGINE_METAVAR = "|".join((*ENGINES, *PHYSICAL_ENGINES, "FILE.toml"))


def engine_help(physical: str = "its order spectrum taken at each speed") -> str:
    """Help of an ``--engine`` option: every Table 2 and slider-crank name, what is done
    with a slider-crank engine (``physical``), and the TOML file form."""
    return (f"Engine: the paper's Table 2 ({', '.join(ENGINES)}); a slider-crank preset "
            f"({', '.join(PHYSICAL_ENGINES)}, with modifiers such as si-inline4:misfire=3; "
            f"{physical}); or a TOML file with 'orders', 'amplitudes' and optional 'phases' "
            "(rad).")
