"""Fixed figure margins in inches, the cheap alternative to ``Figure.tight_layout``.

``tight_layout`` measures every tick label of every panel before the figure is drawn, and
the draw measures them again: in the report it cost 4.8 s of about 27 s of work (25
figures, one process, measured 2026-12-17). A figure whose layout is known in advance is
laid out here instead, at no cost; the report's writer lays out again with
``tight_layout`` a figure whose labels still do not fit (:mod:`dctvib.reporting.figures`).
"""

from __future__ import annotations

import numbers

__all__ = ["fixed_margins"]


def fixed_margins(fig, *, left: float, right: float, bottom: float, top: float,
                  wspace: float = 0.0, hspace: float = 0.0):
    """Place ``fig``'s grid of panels with the given margins, all in inches.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure whose axes share one grid (``plt.subplots``).
    left, right, bottom, top : float
        Space between each edge of the figure and the outermost panels (tick labels, axis
        labels, titles and legends outside the panels go there), in.
    wspace, hspace : float
        Gap between neighbouring columns / rows of panels, in.

    Returns
    -------
    matplotlib.figure.Figure
        ``fig``, laid out: ``subplots_adjust`` with the fractions
        ``left / W``, ``1 - right / W``, ``bottom / H``, ``1 - top / H`` and
        ``wspace / w``, ``hspace / h`` (``W x H`` the figure, ``w x h`` one panel, in).
    """
    values = {"left": left, "right": right, "bottom": bottom, "top": top,
              "wspace": wspace, "hspace": hspace}
    for name, v in values.items():
        if (isinstance(v, bool) or not isinstance(v, numbers.Real)
                or not 0.0 <= float(v) < float("inf")):
            raise ValueError(f"{name} = {v!r}: a margin is a finite length >= 0, in")
    width, height = (float(x) for x in fig.get_size_inches())
    nrows, ncols = 1, 1
    if fig.axes:
        spec = fig.axes[0].get_subplotspec()
        if spec is None:
            raise ValueError("fig: its first axes are not on a grid of subplots (add_axes); "
                             "fixed_margins places a grid")
        nrows, ncols = spec.get_topmost_subplotspec().get_gridspec().get_geometry()
    panel_w = (width - left - right - (ncols - 1) * wspace) / ncols
    panel_h = (height - bottom - top - (nrows - 1) * hspace) / nrows
    if panel_w <= 0.0 or panel_h <= 0.0:
        raise ValueError(f"margins {values} in leave no room for the {nrows} x {ncols} "
                         f"panels of a {width:g} x {height:g} in figure")
    fig.subplots_adjust(left=left / width, right=1.0 - right / width,
                        bottom=bottom / height, top=1.0 - top / height,
                        wspace=wspace / panel_w, hspace=hspace / panel_h)
    return fig
