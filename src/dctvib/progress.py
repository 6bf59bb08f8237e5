"""Progress of long runs on standard error: a tqdm bar on a terminal, a plain periodic line
otherwise (logs, pipes, CI; never a carriage return), nothing with ``quiet``.

Each report carries the work done, the total, the elapsed time and an estimate of the
time left. The work is in the caller's unit and may be weighted (``dctvib reproduce``
counts each section by its measured cost, :data:`dctvib.reporting.parallel.COST_S`, not
one each: a count made its first estimate 5 times the run time). The estimate is linear
in the work done, ``elapsed * (total - done) / done``, and is shown only once at least
:data:`MIN_FRACTION` of the total is done (before that it is start-up: imports, compiled
kernels loading). The bar and the plain line show the same estimate. The plain line is
printed every ``interval`` seconds (``DCTVIB_PROGRESS_INTERVAL`` in the environment,
default 5 s), the first one after one interval (a run shorter than that prints nothing),
and once at the end if any was printed, e.g.::

    dctvib: sweep-speed: 312/550 rad/s (57%), 6.1 s elapsed, about 4.6 s left (H = 128)

Results never depend on it; only standard error is written. Every command that can run
past about 2 s reports through this class and takes ``--quiet``
(:func:`dctvib.cli.quiet.quiet_option`).
"""

from __future__ import annotations

import os
import sys
import time

__all__ = ["Progress", "MIN_FRACTION", "estimate_left"]

_DEFAULT_INTERVAL_S = 5.0

#: Fraction of the work done before the time left is estimated.
MIN_FRACTION = 0.05


def _interval() -> float:
    try:
        return max(0.0, float(os.environ.get("DCTVIB_PROGRESS_INTERVAL", _DEFAULT_INTERVAL_S)))
    except ValueError:
        return _DEFAULT_INTERVAL_S


def _fmt(x: float) -> str:
    return f"{x:.4g}" if x != int(x) else f"{int(x)}"


def estimate_left(elapsed: float, done: float, total: float | None) -> float | None:
    """Seconds left, ``elapsed * (total - done) / done`` (s), or None while less than
    :data:`MIN_FRACTION` of ``total`` is done, without a total, or once it is all done."""
    if not total or done <= 0 or done >= total or done < MIN_FRACTION * total:
        return None
    return elapsed * (total - done) / done


class Progress:
    """Progress reporter (a context manager).

    Parameters
    ----------
    desc : str
        What runs (``"sweep-speed"``, ``"sweep"``, ...).
    total : float, optional
        Work to do, in ``unit`` (may be set later with :meth:`update`).
    unit : str
        Unit of the work (``"chunk"``, ``"rad/s"``, ``"s"``, ``"section"``).
    quiet : bool
        Report nothing.
    stream : file, optional
        Default ``sys.stderr``.
    interval : float, optional
        Seconds between plain lines and before the first (default
        ``DCTVIB_PROGRESS_INTERVAL`` or 5 s; 0: every update).
    clock : callable, optional
        Seconds now (default :func:`time.perf_counter`; scripted in tests).
    show : callable, optional
        ``show(done, total)`` -> the text of the work done (default ``"done/total unit"``;
        ``dctvib reproduce`` shows sections while it counts seconds of work).
    """

    def __init__(self, desc: str, total: float | None = None, unit: str = "it", *,
                 quiet: bool = False, stream=None, interval: float | None = None,
                 clock=None, show=None):
        self.desc, self.total, self.unit, self.quiet = desc, total, unit, quiet
        self.stream = stream if stream is not None else sys.stderr
        self.done = 0.0
        self.note = ""
        self._clock = clock or time.perf_counter
        self._show = show
        self._t0 = self._clock()
        self._last = self._t0
        self._printed = False
        self._shown = None
        self._bar = None
        self._plain = False
        self._interval = _interval() if interval is None else float(interval)
        if quiet:
            return
        isatty = getattr(self.stream, "isatty", lambda: False)()
        if isatty:
            from tqdm import tqdm

            # tqdm's own rate and remaining time are replaced by this class's estimate
            self._bar = tqdm(total=total, unit=unit, desc=desc, file=self.stream,
                             leave=False, dynamic_ncols=True)
            self._show_on_bar(self._t0)
        else:
            self._plain = True

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        self.close(failed=exc[0] is not None)

    def __call__(self, done: float, total: float | None = None, note: str = "") -> None:
        """Alias of :meth:`update` (usable as a ``progress(done, total)`` callback)."""
        self.update(done, total, note)

    def update(self, done: float, total: float | None = None, note: str = "") -> None:
        """Set the work done (absolute, not an increment), optionally the total and a note
        (e.g. the harmonics in use)."""
        if total is not None:
            self.total = float(total)
        self.done = float(done)
        if note:
            self.note = note
        if self.quiet:
            return
        now = self._clock()
        if self._bar is not None:
            if total is not None and self._bar.total != self.total:
                self._bar.total = self.total
            self._bar.n = int(self.done) if self.done == int(self.done) else self.done
            self._show_on_bar(now)
            return
        if now - self._last >= self._interval:
            self._last = now
            self._printed = True
            self._line(now)
            self._shown = (self.done, self.note)

    def _show_on_bar(self, now: float) -> None:
        """The bar with this class's text after it (not tqdm's own rate and estimate)."""
        text = self._text(now).replace("{", "{{").replace("}", "}}")
        self._bar.bar_format = ("{desc}: {percentage:3.0f}%|{bar}| " if self.total else
                                "{desc}: ") + text
        self._bar.refresh()

    def left(self) -> float | None:
        """The estimate of the seconds left now (:func:`estimate_left`), or None."""
        return estimate_left(self._clock() - self._t0, self.done, self.total)

    def _text(self, now: float) -> str:
        """``done/total unit (pct%), E s elapsed, about L s left (note)``."""
        elapsed = now - self._t0
        if self._show is not None:
            work = self._show(self.done, self.total)
        elif self.total:
            work = f"{_fmt(self.done)}/{_fmt(self.total)} {self.unit}"
        else:
            work = f"{_fmt(self.done)} {self.unit}"
        parts = [work]
        if self.total:
            frac = min(max(self.done / self.total, 0.0), 1.0)
            parts.append(f" ({100 * frac:.0f}%)")
        parts.append(f", {elapsed:.1f} s elapsed")
        left = estimate_left(elapsed, self.done, self.total)
        if left is not None:
            parts.append(f", about {left:.0f} s left" if left >= 10 else
                         f", about {left:.1f} s left")
        if self.note:
            parts.append(f" ({self.note})")
        return "".join(parts)

    def _line(self, now: float) -> None:
        print(f"dctvib: {self.desc}: {self._text(now)}", file=self.stream, flush=True)

    def close(self, failed: bool = False) -> None:
        """End the report: close (and clear) the bar, or print the final plain line (not
        on failure). Safe to call twice; a command's error line printed after it starts
        on a line of its own."""
        if self.quiet:
            return
        if self._bar is not None:
            self._bar.close()
            self._bar = None
        elif self._plain:
            self._plain = False
            if self._printed and not failed and self._shown != (self.done, self.note):
                self._line(self._clock())
