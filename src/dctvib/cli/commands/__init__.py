"""The subcommands of ``dctvib``; each module holds one command."""

from .calibrate import calibrate_cmd
from .campbell import campbell
from .engage import engage, engage_map
from .engine import engine_cmd
from .modal import modal
from .models import models
from .rattle import rattle_cmd
from .reproduce import reproduce
from .response import response
from .simulate import simulate_cmd
from .sweep import sweep
from .sweep_speed import sweep_speed

COMMANDS = [models, modal, response, campbell, reproduce, simulate_cmd, sweep, sweep_speed,
            engage, engage_map, calibrate_cmd, rattle_cmd]
COMMANDS.append(engine_cmd)  # issue 13: dctvib engine

__all__ = ["COMMANDS"]
