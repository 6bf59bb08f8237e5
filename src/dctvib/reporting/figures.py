"""How the report draws and saves its figures: the style they are built in, the PNG
writer, and the checks after a save that lay a figure out again if it needs it.

Measured on the report (2026-12-17, one process, about 25-30 s of work on the 2-core
machine): ``tight_layout`` cost 4.8 s (the sections now use fixed margins,
:func:`dctvib.plotting.layout.fixed_margins`), placing each title above the offset text
of its y axis 1.7 s (:data:`STYLE` fixes the titles instead), and matplotlib 3.11's
per-glyph text 3.5 s (:func:`dctvib.plotting.agg_text.text_canvas`). What those
shortcuts could get wrong with other parameters or labels is checked on the drawing and
repaired: :func:`write_figure`.
"""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

__all__ = ["DPI", "STYLE", "crowded", "reaches_edge", "report_style", "title_clashes",
           "write_figure"]

#: Resolution of the report's figures, dots per inch.
DPI = 110

#: matplotlib settings the report's figures are built under: each title at the top of
#: its panel (``axes.titley`` 1.0) instead of placed by matplotlib above the y axis's
#: offset text at every draw (which measures the whole y axis once more);
#: :func:`write_figure` moves a title that overlaps that text.
STYLE = {"axes.titley": 1.0}


@contextmanager
def report_style():
    """Build figures within the block in :data:`STYLE` (``matplotlib.rc_context``)."""
    import matplotlib

    with matplotlib.rc_context(STYLE):
        yield


def write_figure(fig, path: Path) -> None:
    """Save ``fig`` as a PNG at :data:`DPI`, plain text drawn a string at a time
    (:func:`dctvib.plotting.agg_text.text_canvas`) and ticks made as copies of each axis's
    first (:func:`dctvib.plotting.tick_clones.cloned_ticks`), then repair what the drawing shows,
    saving again after each repair (at most three saves more):

    - a title that overlaps its y axis's offset text (:func:`title_clashes`) is raised
      above it;
    - if a title, axis label or legend lies outside the canvas or over another panel or its
      labels (:func:`crowded`), or anything drawn reaches the image's outermost pixels
      (:func:`reaches_edge`), the figure is laid out with ``tight_layout`` (once).

    What is not checked: tick labels that reach into a neighbouring panel that has no axis
    label or title there (measuring them costs what ``tight_layout`` cost);
    ``tests/test_report_layout.py`` checks the report's own figures for that.
    """
    from ..plotting.agg_text import text_canvas
    from ..plotting.tick_clones import cloned_ticks

    canvas = text_canvas(fig)
    drawn: dict = {}

    def check(event) -> None:  # on every draw, with the renderer that drew (DPI)
        drawn["clashes"] = title_clashes(fig, event.renderer)
        drawn["crowded"] = crowded(fig, event.renderer)

    cid = canvas.mpl_connect("draw_event", check)
    try:
        with cloned_ticks(fig):
            _write(fig, path)
            laid_out = False
            for _ in range(3):
                if drawn.get("clashes"):
                    for ax, y in drawn["clashes"]:
                        ax.title.set_y(y)
                elif not laid_out and (drawn.get("crowded") or reaches_edge(fig)):
                    fig.tight_layout()
                    fig.set_layout_engine(None)  # else each later save draws twice
                    laid_out = True
                else:
                    break
                _write(fig, path)
    finally:
        canvas.mpl_disconnect(cid)


def _write(fig, path: Path) -> None:
    # zlib level 1: 8 % less time than the default 6 for 6 % larger files (measured
    # 2026-12-17 on the robustness, forced-response and transient figures); the figure's
    # own background whatever a user's matplotlibrc says (reaches_edge compares with it)
    fig.savefig(path, dpi=DPI, facecolor="auto", transparent=False,
                pil_kwargs={"compress_level": 1})


def title_clashes(fig, renderer) -> list:
    """``(axes, y)`` for every panel of ``fig`` whose (centre) title overlaps the offset
    text of its y axis (a multiplier such as ``1e-5`` above the panel's left edge) as drawn
    by ``renderer``; ``y``: the title's height (axes fraction) that clears it, as
    matplotlib places it when the title is not fixed. Left and right titles, twin axes and
    tick labels above a panel, which matplotlib's own placement also avoids, do not occur
    in the report and are not looked at."""
    out = []
    for ax in fig.axes:
        title, offset = ax.title, ax.yaxis.offsetText
        if not (title.get_visible() and title.get_text() and offset.get_visible()
                and offset.get_text()):
            continue
        tb = title.get_window_extent(renderer)
        ob = offset.get_window_extent(renderer)
        if tb.overlaps(ob):
            out.append((ax, float(ax.transAxes.inverted().transform((0.0, ob.y1))[1])))
    return out


def _labels(ax, renderer) -> list:
    """Boxes (display units) of a panel's title, axis labels and legend, as drawn."""
    boxes = [t.get_window_extent(renderer)
             for t in (ax.title, ax.xaxis.label, ax.yaxis.label)
             if t.get_visible() and t.get_text()]
    legend = ax.get_legend()
    if legend is not None and legend.get_visible():
        boxes.append(legend.get_window_extent(renderer))
    return boxes


def crowded(fig, renderer) -> bool:
    """Whether, as drawn by ``renderer``, a panel's title, axis label or legend, a figure
    legend or the figure's title lies (partly) outside the canvas, or a panel's title,
    axis label or legend overlaps another panel or that panel's title, labels or legend."""
    import numpy as np

    owned = [(i, b) for i, ax in enumerate(fig.axes) for b in _labels(ax, renderer)]
    extra = [leg.get_window_extent(renderer) for leg in fig.legends if leg.get_visible()]
    suptitle = getattr(fig, "_suptitle", None)
    if suptitle is not None and suptitle.get_visible() and suptitle.get_text():
        extra.append(suptitle.get_window_extent(renderer))
    boxes = np.array([b.extents for _, b in owned] + [b.extents for b in extra]
                     ).reshape(-1, 4)  # x0, y0, x1, y1 (display units)
    c = fig.bbox.extents
    if np.any((boxes[:, :2] < c[:2] - 0.5) | (boxes[:, 2:] > c[2:] + 0.5)):
        return True
    if not owned:
        return False
    owner = np.array([i for i, _ in owned])
    labels = boxes[:len(owned)]
    panels = np.array([ax.get_window_extent(renderer).extents for ax in fig.axes])

    def overlap(a, b):  # (n, 4) against (m, 4): (n, m), strictly overlapping
        return ((a[:, None, 0] < b[None, :, 2]) & (b[None, :, 0] < a[:, None, 2])
                & (a[:, None, 1] < b[None, :, 3]) & (b[None, :, 1] < a[:, None, 3]))

    other_panel = owner[:, None] != np.arange(len(fig.axes))[None, :]
    other_label = owner[:, None] != owner[None, :]
    return bool(np.any(overlap(labels, panels) & other_panel)
                or np.any(overlap(labels, labels) & other_label))


def reaches_edge(fig) -> bool:
    """Whether the image ``fig`` last drew on its Agg canvas (by ``savefig``) has a pixel on
    its outermost rows or columns that is not the figure's background colour: drawn
    content the canvas cut off (a figure that fits keeps its margins all round). What grows
    out of a panel (longer tick labels pushing the axis label out, a wider legend beside
    it) crosses the edge and is caught; something drawn wholly outside the canvas is not."""
    import numpy as np
    from matplotlib.colors import to_rgba

    image = np.asarray(fig.canvas.buffer_rgba())
    background = np.round(np.asarray(to_rgba(fig.get_facecolor())) * 255).astype(np.uint8)
    edge = np.concatenate([image[0], image[-1], image[:, 0], image[:, -1]])
    return bool(np.any(edge != background))
