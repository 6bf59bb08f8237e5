"""What every result's ``.plot()`` returns: the :class:`matplotlib.figure.Figure` it drew
on (one type across results; the axes are ``fig.axes``). No matplotlib here: the plotting
functions (:mod:`dctvib.plotting`) are imported by each ``plot`` when it is called."""

from __future__ import annotations

import functools

__all__ = ["figure_of", "returns_figure"]


def figure_of(drawn):
    """The figure of what a plotting function returned: a Figure, an Axes, or a
    sequence, array or mapping of Axes (the first one's figure)."""
    if hasattr(drawn, "savefig"):
        return drawn
    fig = getattr(drawn, "figure", None)
    if fig is not None:
        return fig
    if isinstance(drawn, dict):
        drawn = list(drawn.values())
    if hasattr(drawn, "ravel"):
        drawn = drawn.ravel().tolist()
    for item in drawn if isinstance(drawn, list | tuple) else ():
        try:
            return figure_of(item)
        except TypeError:
            continue
    raise TypeError(f"no matplotlib figure in {type(drawn).__name__}")


def returns_figure(plot):
    """Decorate a result's ``plot`` method so that it returns the Figure it drew on."""

    @functools.wraps(plot)
    def wrapper(*args, **kwargs):
        return figure_of(plot(*args, **kwargs))

    wrapper.__doc__ = ((plot.__doc__ or "").rstrip() + "\n\n        Returns the "
                       ":class:`matplotlib.figure.Figure` drawn on (its axes: ``fig.axes``).")
    return wrapper
