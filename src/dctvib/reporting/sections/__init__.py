"""The report's sections, in order. Each module holds one builder ``build(ctx) -> Section``.

Later capabilities append their builders here.
"""

from . import (
    campbell_chart,
    design_sweep,
    engagement,
    engine_harmonics,
    forced_response,
    free_vibration,
    gear_rattle,
    nonlinear,
    parameters,
    transient,
)

SECTIONS = [
    parameters.build,
    free_vibration.build,
    engine_harmonics.build,
    forced_response.build,
    campbell_chart.build,
    transient.build,
    design_sweep.build,
    nonlinear.build,
    engagement.build,
    gear_rattle.build,
]

__all__ = ["SECTIONS"]
