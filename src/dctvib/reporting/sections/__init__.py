"""The report's sections, in order. Each module holds one builder ``build(ctx) -> Section``.

Later capabilities append their builders here.
"""

from . import (
    campbell_chart,
    design_sweep,
    engagement,
    engine_harmonics,
    engine_phases,
    forced_response,
    free_vibration,
    gear_rattle,
    hysteresis_readings,
    nonlinear,
    parameters,
    physical_engine,
    robustness,
    summary,
    table3_search,
    transient,
)

SECTIONS = [
    summary.build,
    parameters.build,
    free_vibration.build,
    engine_harmonics.build,
    forced_response.build,
    robustness.build,
    table3_search.build,
    engine_phases.build,
    physical_engine.build,
    campbell_chart.build,
    transient.build,
    design_sweep.build,
    nonlinear.build,
    hysteresis_readings.build,
    engagement.build,
    gear_rattle.build,
]

__all__ = ["SECTIONS"]
