"""Ctrl-C while the command line starts: held until the import under way has finished.

Python turns SIGINT into a ``KeyboardInterrupt`` raised at whatever Python code runs at
that moment. During start-up that is mostly an import, and some imports run Python code
called from compiled code that does not expect the exception: pydantic-core, building a
model's validator while its module is imported, panics ("Error building schema
validator: KeyboardInterrupt") and prints a Rust backtrace instead of dctvib's one line
(seen with pydantic 2.5, the lower bound, in a CI run of 2026-12-17).
:func:`hold_interrupts_in_imports` installs a SIGINT handler in place of Python's own
(only if Python's own is installed) that raises the ``KeyboardInterrupt`` at once, as
Python's does, unless the interrupted code is inside an import or inside pydantic. Then
the interrupt is held, and a timer looks again every 20 ms; it is raised as soon as that
code has returned. Only the console script installs it (:func:`dctvib.cli.main.run`), in
the main thread, and the previous handlers are restored when it returns.
"""

from __future__ import annotations

import contextlib
import sys

__all__ = ["hold_interrupts_in_imports"]

#: Seconds between two looks at whether the held interrupt can be raised.
RETRY_S = 0.02
_IMPORT_FILES = ("<frozen importlib._bootstrap", "<frozen importlib._bootstrap_external")
_HELD_PACKAGES = ("pydantic", "pydantic_core")


def _held_frames(frame) -> int:
    """Frames of ``frame``'s stack in which an interrupt must wait: the import machinery's
    and pydantic's (a model's validator is built by compiled code calling Python)."""
    n = 0
    while frame is not None:
        name = frame.f_globals.get("__name__", "")
        if (frame.f_code.co_filename.startswith(_IMPORT_FILES)
                or name.split(".", 1)[0] in _HELD_PACKAGES):
            n += 1
        frame = frame.f_back
    return n


@contextlib.contextmanager
def hold_interrupts_in_imports():
    """Within the block, a SIGINT raises ``KeyboardInterrupt`` where Python would, except
    within an import or pydantic's code: there it is held and raised when that code has
    returned (looked at every :data:`RETRY_S` s by a SIGALRM timer, armed only while an
    interrupt is held). Frames of that kind already on the stack when the block starts
    (dctvib run from an import) do not count. Outside the main thread it does nothing."""
    import signal
    import threading

    if (threading.current_thread() is not threading.main_thread()
            or signal.getsignal(signal.SIGINT) is not signal.default_int_handler):
        yield  # another thread, or SIGINT ignored or handled by someone else: left so
        return
    baseline = _held_frames(sys._getframe())

    def _must_wait(frame) -> bool:
        return _held_frames(frame) > baseline

    def _retry(signum, frame):
        if _must_wait(frame):
            signal.setitimer(signal.ITIMER_REAL, RETRY_S)
            return
        raise KeyboardInterrupt

    def _on_sigint(signum, frame):
        if _must_wait(frame):
            signal.signal(signal.SIGALRM, _retry)
            signal.setitimer(signal.ITIMER_REAL, RETRY_S)
            return
        raise KeyboardInterrupt

    old_int = signal.signal(signal.SIGINT, _on_sigint)
    old_alrm = signal.getsignal(signal.SIGALRM)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old_alrm if old_alrm is not None else signal.SIG_DFL)
        signal.signal(signal.SIGINT, old_int if old_int is not None else signal.SIG_DFL)
