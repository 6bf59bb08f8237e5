"""The report's sections, in order. Each module holds one builder ``build(ctx) -> Section``.

Later capabilities append their builders here.
"""

from . import free_vibration, parameters

SECTIONS = [
    parameters.build,
    free_vibration.build,
]

__all__ = ["SECTIONS"]
