"""Progress of long runs on standard error: a tqdm bar on a terminal, a plain periodic line
otherwise (logs, pipes, CI), nothing with ``quiet``.

Each report carries the work done, the total, the elapsed time and an estimate of the
time left (linear in the work done). The plain line is printed every ``interval``
seconds (``DCTVIB_PROGRESS_INTERVAL`` in the environment, default 10 s), the first one
after one interval (a run shorter than that prints nothing), and once at the end if any
was printed, e.g.::

    dctvib: sweep-speed: 312/550 rad/s (57%), 6.1 s elapsed, about 4.6 s left (H = 128)

Results never depend on it; only standard error is written.
"""

from __future__ import annotations

import os
import sys
import time

__all__ = ["Progress"]

_DEFAULT_INTERVAL_S = 10.0


def _interval() -> float:
    try:
        return max(0.0, float(os.environ.get("DCTVIB_PROGRESS_INTERVAL", _DEFAULT_INTERVAL_S)))
    except ValueError:
        return _DEFAULT_INTERVAL_S


def _fmt(x: float) -> str:
    return f"{x:.4g}" if x != int(x) else f"{int(x)}"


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
        ``DCTVIB_PROGRESS_INTERVAL`` or 10 s; 0: every update).
    """

    def __init__(self, desc: str, total: float | None = None, unit: str = "it", *,
                 quiet: bool = False, stream=None, interval: float | None = None):
        self.desc, self.total, self.unit, self.quiet = desc, total, unit, quiet
        self.stream = stream if stream is not None else sys.stderr
        self.done = 0.0
        self.note = ""
        self._t0 = time.perf_counter()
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

            self._bar = tqdm(total=total, unit=unit, desc=desc, file=self.stream,
                             leave=False, dynamic_ncols=True)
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
        if self._bar is not None:
            if total is not None and self._bar.total != self.total:
                self._bar.total = self.total
            self._bar.n = int(self.done) if self.done == int(self.done) else self.done
            if note:
                self._bar.set_postfix_str(note, refresh=False)
            self._bar.refresh()
            return
        now = time.perf_counter()
        if now - self._last >= self._interval:
            self._last = now
            self._printed = True
            self._line(now)
            self._shown = (self.done, self.note)

    def _line(self, now: float) -> None:
        elapsed = now - self._t0
        parts = [f"dctvib: {self.desc}: "]
        if self.total:
            frac = min(max(self.done / self.total, 0.0), 1.0)
            parts.append(f"{_fmt(self.done)}/{_fmt(self.total)} {self.unit} "
                         f"({100 * frac:.0f}%), {elapsed:.1f} s elapsed")
            if 0 < frac < 1:
                parts.append(f", about {elapsed * (1 - frac) / frac:.1f} s left")
        else:
            parts.append(f"{_fmt(self.done)} {self.unit}, {elapsed:.1f} s elapsed")
        if self.note:
            parts.append(f" ({self.note})")
        print("".join(parts), file=self.stream, flush=True)

    def close(self, failed: bool = False) -> None:
        """End the report: close the bar, or print the final plain line (not on failure)."""
        if self.quiet:
            return
        if self._bar is not None:
            self._bar.close()
            self._bar = None
        elif self._plain:
            self._plain = False
            if self._printed and not failed and self._shown != (self.done, self.note):
                self._line(time.perf_counter())
