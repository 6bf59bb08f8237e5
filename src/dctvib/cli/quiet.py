"""The ``--quiet`` option, importable without numpy (see :mod:`dctvib.cli.commands.reproduce`)."""

from __future__ import annotations

import click

__all__ = ["quiet_option"]


def quiet_option(f):
    """--quiet: no progress report on standard error (see :mod:`dctvib.progress`)."""
    return click.option("--quiet", "-q", "quiet", is_flag=True,
                        help="No progress report on standard error (by default a bar on a "
                             "terminal, else a line every few seconds).")(f)
