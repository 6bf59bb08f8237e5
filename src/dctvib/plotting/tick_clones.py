"""Ticks made by copying a tick instead of constructing each one anew.

Matplotlib builds every tick of an axis the first time it is drawn: a ``Tick`` of three
``Line2D`` (two tick marks, a grid line) and two ``Text`` (labels), each reading its
defaults from ``rcParams``, then copies the first tick's properties onto it
(``Axis._copy_tick_props``; ``Line2D.update_from`` deep-copies the marker). The report's
112 panels need about 2 300 ticks. Measured on the whole report in one process
(2026-12-17, single runs, PNG files byte for byte the same either way): making the ticks
took 2.9 s with matplotlib's 2 036 new ticks and 0.8 s with this module (304 made by
matplotlib, the rest copies), and the whole report 27.1 s against 22.4 s (the fewer
objects also leave less for the garbage collector).

Within :func:`cloned_ticks`, when an axis needs more ticks, the first new one is made as
matplotlib makes it (a new tick given the first tick's properties) and the others of that
call are copies of it (:func:`clone_tick`: it and each part copied, with their own
callbacks, font properties, sticky edges, path effects and label box; transforms, markers
and paths, which matplotlib replaces rather than changes, shared until the tick is
positioned). Every new tick thus starts as matplotlib's would, and
``tests/test_tick_clones.py`` checks that figures drawn either way are the same PNG, pixel
for pixel, on every figure of the report and on panels built to differ (log scales,
shared and twin axes, tick parameters, grids, fixed and styled labels). Axes of other
kinds (polar, 3-D, custom projections) and a matplotlib without the internals used keep
matplotlib's ticks.
"""

from __future__ import annotations

import copy
from contextlib import contextmanager

__all__ = ["clone_tick", "cloned_ticks", "supported"]

#: The parts of a ``matplotlib.axis.Tick``.
_PARTS = ("tick1line", "tick2line", "gridline", "label1", "label2")


def supported() -> bool:
    """Whether this matplotlib has the internals :func:`cloned_ticks` calls
    (``Axis._get_tick``, ``Axis._copy_tick_props``, the tick locations, ``Tick``'s
    ``update_position``); a tick built of other parts than :data:`_PARTS` is caught when it
    is copied (:func:`_copy_artist` raises and the axis makes it as matplotlib does)."""
    import matplotlib.axis as maxis

    return (all(hasattr(maxis.Axis, n) for n in
                ("_get_tick", "_copy_tick_props", "get_majorticklocs", "get_minorticklocs"))
            and all(hasattr(c, "update_position") for c in (maxis.XTick, maxis.YTick)))


def _copy_artist(artist):
    """A shallow copy of ``artist`` (a tick or one of its ``Line2D`` or ``Text`` parts)
    with its own mutable state (callbacks, path effects, sticky edges, font properties, a
    label box) and the stale callback that ``copy.copy`` drops.

    Raises
    ------
    AttributeError
        If matplotlib keeps that state under other names (the caller falls back).
    """
    import matplotlib.cbook as cbook
    import matplotlib.text as mtext

    new = copy.copy(artist)
    new.stale_callback = artist.stale_callback  # copy.copy drops it (Artist.__getstate__)
    new._callbacks = cbook.CallbackRegistry(signals=["pchanged"])
    new._path_effects = list(artist._path_effects)
    sticky = artist._sticky_edges  # None until asked for
    if sticky is not None:
        new._sticky_edges = type(sticky)(list(sticky.x), list(sticky.y))
    if isinstance(artist, mtext.Text):  # set_fontsize and friends change it in place
        new._fontproperties = artist._fontproperties.copy()
        if artist._bbox_patch is not None:  # changed in place when drawn
            new._bbox_patch = copy.copy(artist._bbox_patch)
            new._bbox_patch._callbacks = cbook.CallbackRegistry(signals=["pchanged"])
    return new


def clone_tick(tick):
    """A new tick with the properties of ``tick`` (a ``matplotlib.axis.Tick``), it and
    its parts copied by :func:`_copy_artist`; the axis positions and labels it before it
    is drawn.

    Raises
    ------
    AttributeError
        If this matplotlib's ticks are built otherwise.
    """
    new = _copy_artist(tick)
    for name in _PARTS:
        setattr(new, name, _copy_artist(getattr(tick, name)))
    return new


class _ClonedTicks:
    """Mixin for an ``XAxis`` or ``YAxis``: of the ticks one call adds, the first is made as
    matplotlib makes it and the others are clones of it."""

    def get_major_ticks(self, numticks=None):  # noqa: D102 - matplotlib's, faster
        if numticks is None:
            numticks = len(self.get_majorticklocs())
        return self._cloned(self.majorTicks, numticks, True)

    def get_minor_ticks(self, numticks=None):  # noqa: D102 - matplotlib's, faster
        if numticks is None:
            numticks = len(self.get_minorticklocs())
        return self._cloned(self.minorTicks, numticks, False)

    def _cloned(self, ticks: list, numticks: int, major: bool) -> list:
        """``ticks`` (the axis's own list) grown to ``numticks``: the first new tick made
        as matplotlib makes it (a new tick given the first tick's properties), the others
        clones of that one (matplotlib's way for each if cloning fails)."""
        if not ticks and numticks:
            ticks.append(self._get_tick(major=major))
        model = None
        while len(ticks) < numticks:
            if model is not None:
                try:
                    ticks.append(clone_tick(model))
                    continue
                except AttributeError:  # ticks built otherwise: as matplotlib makes them
                    pass
            tick = self._get_tick(major=major)
            self._copy_tick_props(ticks[0], tick)
            ticks.append(tick)
            model = tick if model is None else model
        return ticks[:numticks]


_CLASSES: dict[type, type] = {}


def _fast_class(cls: type) -> type:
    if cls not in _CLASSES:
        _CLASSES[cls] = type(f"Cloned{cls.__name__}", (_ClonedTicks, cls), {})
    return _CLASSES[cls]


@contextmanager
def cloned_ticks(fig):
    """Within the block, the plain x and y axes of ``fig``'s panels (exactly
    ``matplotlib.axis.XAxis`` or ``YAxis``, with ticks of exactly ``XTick`` or ``YTick``)
    make their ticks by :func:`clone_tick`; their classes are restored on leaving it.
    Without :func:`supported` internals, nothing changes."""
    import matplotlib.axis as maxis

    swapped = []
    if supported():
        plain = {maxis.XAxis: maxis.XTick, maxis.YAxis: maxis.YTick}
        for ax in fig.axes:
            for axis in (getattr(ax, "xaxis", None), getattr(ax, "yaxis", None)):
                cls = type(axis)
                if cls in plain and getattr(axis, "_tick_class", None) is plain[cls]:
                    axis.__class__ = _fast_class(cls)
                    swapped.append((axis, cls))
    try:
        yield
    finally:
        for axis, cls in swapped:
            axis.__class__ = cls
