"""The subcommands of ``dctvib``; each module holds one command."""

from .campbell import campbell
from .engage import engage, engage_map
from .modal import modal
from .models import models
from .rattle import rattle_cmd
from .reproduce import reproduce
from .response import response
from .simulate import simulate_cmd
from .sweep import sweep
from .sweep_speed import sweep_speed

COMMANDS = [models, modal, response, campbell, reproduce, simulate_cmd, sweep, sweep_speed,
            engage, engage_map, rattle_cmd]

__all__ = ["COMMANDS"]
