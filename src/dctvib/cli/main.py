"""The ``dctvib`` command: a click group and the one-line error handling.

Any error caused by bad input prints one line ``dctvib: error: FIELD = VALUE: reason``
to standard error and exits with status 2; no traceback is shown. That covers dctvib's
own errors, click's usage errors (unknown option, missing or bad value), operating
system errors (naming the user's path), an interrupt (Ctrl-C) and, as a last resort, a
computation that runs out of memory or recursion depth. The subcommands are imported
only when a command is run, so that ``--help`` and an early Ctrl-C are quick.
"""

from __future__ import annotations

import sys

__all__ = ["main", "run"]  # and ``cli``, the click group (module __getattr__)

# Nothing else is imported at module level: an interrupt during start-up (click, numpy,
# scipy, numba) then happens inside main() and gives the one line too.
_CLI = None


def _group():
    """The click group (built on first use); its commands are imported on first use."""
    global _CLI
    if _CLI is not None:
        return _CLI
    import click

    class _LazyGroup(click.Group):
        _loaded = False

        def _load(self) -> None:
            if not self._loaded:
                from .commands import COMMANDS

                for cmd in COMMANDS:
                    self.add_command(cmd)
                type(self)._loaded = True

        def list_commands(self, ctx):  # noqa: D102 - click protocol
            self._load()
            return super().list_commands(ctx)

        def get_command(self, ctx, cmd_name):  # noqa: D102 - click protocol
            if not self._loaded and cmd_name not in self.commands:
                from .commands import load  # only this command's module

                cmd = load(cmd_name)
                if cmd is not None:
                    self.add_command(cmd)
                    return cmd
                self._load()  # unknown name: the full list for click's suggestion
            return super().get_command(ctx, cmd_name)

    @click.group(cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
    @click.version_option(package_name="dctvib")
    def cli():
        """dctvib: torsional vibration of DCT powertrains (Walker & Zhang 2014 and beyond).

        SI units throughout: rad, rad/s, N m, N m/rad, N m s/rad, kg m^2.
        """

    _CLI = cli
    return cli


def __getattr__(name: str):
    if name == "cli":  # ``from dctvib.cli.main import cli`` keeps working
        return _group()
    raise AttributeError(name)


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the CLI, turning every expected error into one line and exit 2.

    ``dctvib`` with no arguments prints its usage (exit 0). Warnings raised while a
    command runs are held back: shown after a success, dropped before an error line (the
    error says what went wrong in one line).
    """
    args = sys.argv[1:] if argv is None else [str(a) for a in argv]
    if sys.stderr is None:  # no standard error: nothing to track
        return _main(args)
    tracked = sys.stderr = _LineTracker(sys.stderr)
    try:
        return _main(args)
    finally:
        if sys.stderr is tracked:
            sys.stderr = tracked.stream


def _main(args: list[str]) -> int:
    try:
        import warnings

        import click

        cli = _group()
        if not args:
            click.echo(cli.get_help(click.Context(cli, info_name="dctvib")))
            return 0
        with warnings.catch_warnings(record=True) as held:
            warnings.simplefilter("default")
            code = _run(args)
        if code == 0:
            from .vehicle_option import OptionDeprecationWarning

            for w in held:
                if issubclass(w.category, OptionDeprecationWarning):  # one line, no source
                    click.echo(f"dctvib: warning: {w.message}", err=True)
                else:
                    warnings.showwarning(w.message, w.category, w.filename, w.lineno)
        return code
    except KeyboardInterrupt:
        _fail("interrupt = 'Ctrl-C': stopped by the user before the command finished "
              "(output files are replaced only when complete)")
        return 2


def _run(argv: list[str]) -> int:
    import click

    from ..errors import DctvibError

    try:
        _check_empty_values(argv)
        cli = _group()
        # as cli.main(standalone_mode=False), without its blank line on Ctrl-C
        with cli.make_context("dctvib", list(argv)) as ctx:
            cli.invoke(ctx)
    except DctvibError as exc:
        _fail(str(exc))
        return 2
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.ClickException as exc:
        _fail(_click_message(exc, argv))
        return 2
    except click.exceptions.Abort:
        _fail("interrupt = 'Ctrl-C': stopped by the user")
        return 2
    except BrokenPipeError:
        return 0
    except OSError as exc:  # a file could not be read or written (disk full, permissions)
        _fail(_os_message(exc))
        return 2
    except MemoryError:
        from ..limits import ENV_VAR

        _fail(f"memory = 'exhausted': the computation ran out of memory before its estimate "
              f"caught it; give smaller inputs (or a lower {ENV_VAR} to refuse earlier)")
        return 2
    except RecursionError:
        _fail("input = 'nested too deeply': an input (a TOML file or value) is nested too "
              "deeply to read")
        return 2
    return 0


def _check_empty_values(argv: list[str]) -> None:
    """Refuse an option given an empty value (``--out ''``, ``--metric=``): click would
    pass it on and a command could take it for 'not given'."""
    from ..errors import InputError

    for i, tok in enumerate(argv):
        if "\x00" in tok:  # cannot come from a shell; a file name with one is refused
            raise InputError("contains a NUL character", field="argument", value=tok)
        if tok == "--":
            return
        if tok.startswith("--") and "=" in tok and not tok.split("=", 1)[1].strip():
            raise InputError("an empty value", field=tok.split("=", 1)[0], value="")
        if tok.startswith("--") and "=" not in tok and i + 1 < len(argv) \
                and not argv[i + 1].strip():
            raise InputError("an empty value", field=tok, value=argv[i + 1])


def _given_value(argv: list[str], names) -> str | None:
    """The text the user gave for an option called one of ``names`` (last occurrence)."""
    found = None
    for i, tok in enumerate(argv):
        for name in names:
            if tok == name and i + 1 < len(argv):
                found = argv[i + 1]
            elif tok.startswith(name + "=") and name.startswith("--"):
                found = tok[len(name) + 1:]
    return found


def _click_message(exc, argv: list[str]) -> str:
    """A click usage error (a ``click.ClickException``) as ``FIELD = VALUE: reason``."""
    import click

    from ..errors import _fmt

    ex = click.exceptions
    cmd = exc.ctx.command_path if getattr(exc, "ctx", None) is not None else "dctvib"
    if isinstance(exc, ex.NoSuchOption):
        hint = ""
        if exc.possibilities:
            hint = f" (did you mean {', '.join(sorted(exc.possibilities))}?)"
        return f"option = {_fmt(exc.option_name)}: no such option of '{cmd}'{hint}"
    if isinstance(exc, ex.BadOptionUsage):
        return f"{exc.option_name} = (no value): {_reason(exc.message)}"
    if isinstance(exc, ex.MissingParameter):
        name = _param_name(exc.param)
        return f"{name} = (not given): required by '{cmd}'"
    if isinstance(exc, ex.BadParameter):
        param = exc.param
        name = _param_name(param)
        given = _given_value(argv, getattr(param, "opts", ()) or ()) if param else None
        reason = exc.message
        import re

        # click starts with the value it converted ('x' is not ..., 1e9 as 1000000000.0)
        reason = re.sub(r"^(?:'[^']*'|\S+) (?=(?:is|does|are)\b)", "", reason)
        shown = _fmt(given) if given is not None else "(value)"
        return f"{name} = {shown}: {_reason(reason)}"
    no_such = getattr(ex, "NoSuchCommand", None)  # click >= 8.2; older: the message
    if (no_such is not None and isinstance(exc, no_such)) or (
            "No such command" in exc.format_message()):
        word = _first_word(argv)
        return (f"command = {_fmt(word)}: no such command (run 'dctvib --help' for the "
                "list)")
    text = exc.format_message()
    if text.startswith("Got unexpected extra argument"):
        extra = text.split("(", 1)[-1].rstrip(")")
        return f"argument = {_fmt(extra)}: unexpected (options take --NAME VALUE)"
    return f"usage = {_fmt(cmd)}: {_reason(text)}"


def _first_word(argv: list[str]) -> str:
    return next((a for a in argv if not a.startswith("-")), argv[0] if argv else "")


def _param_name(param) -> str:
    if param is None:
        return "option"
    opts = getattr(param, "opts", None) or []
    longest = max(opts, key=len) if opts else getattr(param, "name", "option")
    return str(longest)


def _reason(text: str) -> str:
    text = " ".join(str(text).split()).rstrip(".")
    return text[:1].lower() + text[1:] if text[:2] != text[:2].upper() else text


def _os_message(exc: OSError) -> str:
    from ..errors import _fmt

    why = exc.strerror or type(exc).__name__
    if exc.filename:
        return f"file = {_fmt(str(exc.filename))}: {why}"
    return f"system = {_fmt(type(exc).__name__)}: {why}"


class _LineTracker:
    """Standard error as a command sees it, remembering whether the last text written
    left a line open (a progress bar's ``\\r``), so that the error line starts a line of
    its own. Everything else is the wrapped stream's."""

    def __init__(self, stream):
        self.stream = stream
        self.open_line = False

    def write(self, text):  # noqa: D102 - file protocol
        n = self.stream.write(text)
        if text:
            self.open_line = not str(text).endswith("\n")
        return n

    def __getattr__(self, name):
        return getattr(self.stream, name)


def _fail(message: str) -> None:
    line = " ".join(str(message).split())
    try:
        if getattr(sys.stderr, "open_line", False):
            sys.stderr.write("\n")  # end the progress line the error interrupted
        sys.stderr.write(f"dctvib: error: {line}\n")
        sys.stderr.flush()
    except (OSError, ValueError):  # standard error closed: the exit status still says it
        pass


def run() -> None:
    """Console-script wrapper: exit with :func:`main`'s status (:func:`_exit`). A Ctrl-C
    while pydantic builds a validator waits for it to finish (:mod:`.interrupts`)."""
    try:
        from .interrupts import hold_interrupts_in_pydantic

        with hold_interrupts_in_pydantic():
            code = main()
    except KeyboardInterrupt:  # Ctrl-C between the import and main's own handler
        _fail("interrupt = 'Ctrl-C': stopped by the user")
        code = 2
    _exit(code)


def _exit(code: int) -> None:
    """End the process with status ``code`` once the command is done, skipping the
    interpreter's teardown of its modules and objects: 0.6-0.7 s after ``dctvib
    reproduce`` (measured 2026-12-17), nothing that is still to be written. Standard
    output and error are flushed and the ``atexit`` handlers run first (logging, coverage,
    multiprocessing, dask); with a thread still running that is not a daemon (the
    interpreter would wait for it) the ordinary exit is taken."""
    import atexit
    import os
    import threading

    if any(t is not threading.main_thread() and not t.daemon
           for t in threading.enumerate()):
        sys.exit(code)
    code = _flushed(int(code))
    atexit._run_exitfuncs()
    os._exit(_flushed(code))  # and what a handler printed


def _flushed(code: int) -> int:
    """Flush standard output and error; ``code``, or 120 (as the interpreter's own exit)
    if output could not be written (a full disk); a reader that went away (broken pipe),
    or a stream closed or replaced by None, changes nothing."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except BrokenPipeError:
            pass
        except OSError:
            code = code or 120
        except (ValueError, AttributeError):
            pass
    return code
