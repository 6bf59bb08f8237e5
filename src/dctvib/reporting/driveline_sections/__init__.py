"""The driveline report's sections, in order (:mod:`dctvib.reporting.driveline_report`).
Each module holds one builder ``build(ctx: DrivelineContext) -> Section``."""

from . import engagement, forced_response, modes, overview, rattle, resonances

SECTIONS = [overview.build, modes.build, resonances.build, forced_response.build,
            engagement.build, rattle.build]

__all__ = ["SECTIONS"]
