"""Ctrl-C while pydantic builds or runs a validator: held until pydantic has returned.

Python turns SIGINT into a ``KeyboardInterrupt`` raised in whatever Python code runs at
that moment. pydantic-core builds a model's validator (when the model's module is
imported) in compiled code that calls back into Python, and does not expect the
exception there: it panics ("Error building schema validator: KeyboardInterrupt") and
prints a Rust backtrace instead of dctvib's one line (seen with pydantic 2.5, the lower
bound, in a CI run of 2026-12-17, a Ctrl-C during ``dctvib modal``'s start-up).

:class:`hold_interrupts_in_pydantic` installs, in place of Python's own handler, one
that raises the ``KeyboardInterrupt`` at once, as Python's does, unless a frame of the
``pydantic`` or ``pydantic_core`` packages is on the interrupted stack. Then the
interrupt is held, a SIGALRM timer looks again every :data:`RETRY_S` seconds, and it is
raised as soon as pydantic has returned: a model's validator is built in milliseconds.
An interrupt still held when the block ends is raised then, never lost. Only the console
script installs it (:func:`dctvib.cli.main.run`), in the main thread.
"""

from __future__ import annotations

import sys

__all__ = ["RETRY_S", "hold_interrupts_in_pydantic"]

#: Seconds between two looks at whether a held interrupt can be raised.
RETRY_S = 0.02
_HELD_PACKAGES = ("pydantic", "pydantic_core")


def _held_frames(frame) -> int:
    """Frames of ``frame``'s stack in which an interrupt must wait: pydantic's."""
    n = 0
    while frame is not None:
        name = frame.f_globals.get("__name__")
        if isinstance(name, str) and name.split(".", 1)[0] in _HELD_PACKAGES:
            n += 1
        frame = frame.f_back
    return n


class hold_interrupts_in_pydantic:
    """Within the block, a SIGINT raises ``KeyboardInterrupt`` where Python would, except
    within pydantic's code: there it is held, and raised when pydantic has returned
    (looked at every :data:`RETRY_S` s by a SIGALRM timer, armed only while an interrupt
    is held), or when the block ends without an exception. Frames of pydantic already on
    the stack when the block starts do not count. It does nothing outside the main thread,
    when SIGINT is not Python's own handler (ignored, or the caller's), or when SIGALRM or
    the real-time timer is the caller's."""

    def __enter__(self):
        import signal
        import threading

        self._active = (threading.current_thread() is threading.main_thread()
                        and signal.getsignal(signal.SIGINT) is signal.default_int_handler
                        and signal.getsignal(signal.SIGALRM) == signal.SIG_DFL
                        and signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0))
        if not self._active:
            return self
        self._signal = signal
        self._baseline = _held_frames(sys._getframe(1))
        self._held = self._armed = self._closing = False
        try:
            signal.signal(signal.SIGALRM, self._on_alarm)
            signal.signal(signal.SIGINT, self._on_sigint)
        except BaseException:  # a Ctrl-C between the two: both as they were
            self._active = False
            signal.signal(signal.SIGALRM, signal.SIG_DFL)
            signal.signal(signal.SIGINT, signal.default_int_handler)
            raise
        return self

    def _must_wait(self, frame) -> bool:
        # in __exit__ (a signal handled as it starts, before _closing is set): noted, and
        # raised at its end
        return (self._closing or (frame is not None and frame.f_code is _EXIT_CODE)
                or _held_frames(frame) > self._baseline)

    def _arm(self) -> None:
        self._armed = True
        self._signal.setitimer(self._signal.ITIMER_REAL, RETRY_S)

    def _raise(self):
        if self._armed:
            self._armed = False
            self._signal.setitimer(self._signal.ITIMER_REAL, 0)
        self._held = False
        raise KeyboardInterrupt

    def _on_sigint(self, signum, frame):
        if self._must_wait(frame):
            self._held = True
            if not self._closing and not self._armed:
                self._arm()
            return
        self._raise()  # also a second Ctrl-C: one KeyboardInterrupt, the timer stopped

    def _on_alarm(self, signum, frame):
        self._armed = False
        if not self._held or self._closing:
            return
        if self._must_wait(frame):
            self._arm()
            return
        self._raise()

    def __exit__(self, exc_type, exc, tb):
        if not self._active:
            return False
        signal = self._signal
        self._closing = True  # from here a signal is only noted, never raised
        try:
            if self._armed:
                self._armed = False
                signal.setitimer(signal.ITIMER_REAL, 0)
        finally:
            try:
                signal.signal(signal.SIGALRM, signal.SIG_DFL)
            finally:
                signal.signal(signal.SIGINT, signal.default_int_handler)
        if self._held and exc_type is None:
            raise KeyboardInterrupt
        return False


_EXIT_CODE = hold_interrupts_in_pydantic.__exit__.__code__
