"""The subcommands of ``dctvib``; each module holds one command."""

from .modal import modal
from .models import models
from .reproduce import reproduce

COMMANDS = [models, modal, reproduce]

__all__ = ["COMMANDS"]
