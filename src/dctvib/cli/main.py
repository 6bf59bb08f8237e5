"""The ``dctvib`` command: a click group and the one-line error handling.

Any error caused by bad input prints one line ``dctvib: error: ...`` to
standard error and exits with status 2; no traceback is shown.
"""

from __future__ import annotations

import sys

import click

from ..errors import DctvibError
from .commands import COMMANDS


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="dctvib")
def cli():
    """dctvib: torsional vibration of DCT powertrains (Walker & Zhang 2014 and beyond).

    SI units throughout: rad, rad/s, N m, N m/rad, N m s/rad, kg m^2.
    """


for _cmd in COMMANDS:
    cli.add_command(_cmd)


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the CLI, turning every expected error into one line and exit 2.

    ``dctvib`` with no arguments prints its usage (exit 0). Warnings raised while a
    command runs are held back: shown after a success, dropped before an error line (the
    error says what went wrong in one line).
    """
    import warnings

    args = sys.argv[1:] if argv is None else list(argv)
    if not args:
        click.echo(cli.get_help(click.Context(cli, info_name="dctvib")))
        return 0
    with warnings.catch_warnings(record=True) as held:
        warnings.simplefilter("default")
        code = _run(args)
    if code == 0:
        for w in held:
            warnings.showwarning(w.message, w.category, w.filename, w.lineno)
    return code


def _run(argv: list[str]) -> int:
    try:
        cli.main(args=argv, prog_name="dctvib", standalone_mode=False)
    except DctvibError as exc:
        _fail(str(exc))
        return 2
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.ClickException as exc:
        _fail(exc.format_message())
        return 2
    except click.exceptions.Abort:
        _fail("aborted")
        return 2
    except BrokenPipeError:
        return 0
    except OSError as exc:  # a file could not be read or written (disk full, permissions)
        where = f" ({exc.filename})" if exc.filename else ""
        _fail(f"{exc.strerror or exc}{where}")
        return 2
    return 0


def _fail(message: str) -> None:
    line = " ".join(str(message).split())
    click.echo(f"dctvib: error: {line}", err=True)


def run() -> None:
    """Console-script wrapper: exit with :func:`main`'s status."""
    sys.exit(main())
