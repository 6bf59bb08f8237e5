"""The report's figure layout: fixed margins in inches (``plotting.layout``), the writer's
re-layout of a figure that reaches its edge, and, over the whole default report, fixed
margins that are nowhere tighter than ``tight_layout`` would make them."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from dctvib.plotting.layout import fixed_margins  # noqa: E402
from dctvib.reporting import figures as F  # noqa: E402
from dctvib.reporting import parallel as P  # noqa: E402
from dctvib.reporting.document import Figure, Section  # noqa: E402


def _margins_in(fig) -> dict[str, float]:
    """The figure's margins and gaps between panels, in inches."""
    w, h = fig.get_size_inches()
    sp = fig.subplotpars
    nrows, ncols = fig.axes[0].get_subplotspec().get_gridspec().get_geometry()
    panel_w = (sp.right - sp.left) * w / (ncols + sp.wspace * (ncols - 1))
    panel_h = (sp.top - sp.bottom) * h / (nrows + sp.hspace * (nrows - 1))
    return {"left": sp.left * w, "right": (1 - sp.right) * w, "bottom": sp.bottom * h,
            "top": (1 - sp.top) * h, "wspace": sp.wspace * panel_w if ncols > 1 else 0.0,
            "hspace": sp.hspace * panel_h if nrows > 1 else 0.0}


def test_fixed_margins_put_the_panels_where_the_inches_say():
    """Panels' edges in inches, from the axes' positions: left 0.8, gaps 0.5 and 0.3,
    right 0.2 on a 10 x 6 in figure of 2 x 3 panels."""
    fig, axes = plt.subplots(2, 3, figsize=(10, 6))
    try:
        fixed_margins(fig, left=0.8, right=0.2, bottom=0.6, top=0.4, wspace=0.5, hspace=0.3)
        pos = np.array([[a.get_position().bounds for a in row] for row in axes])
        x0, y0, dx, dy = (pos[..., k] for k in range(4))
        x0, dx, y0, dy = x0 * 10, dx * 10, y0 * 6, dy * 6
        assert np.allclose(x0[:, 0], 0.8) and np.allclose(x0[:, 2] + dx[:, 2], 10 - 0.2)
        assert np.allclose(y0[1], 0.6) and np.allclose(y0[0] + dy[0], 6 - 0.4)
        assert np.allclose(x0[:, 1] - (x0[:, 0] + dx[:, 0]), 0.5)
        assert np.allclose(y0[0] - (y0[1] + dy[1]), 0.3)
        assert np.allclose(dx, (10 - 0.8 - 0.2 - 2 * 0.5) / 3)  # equal panels
        assert _margins_in(fig) == pytest.approx(
            {"left": 0.8, "right": 0.2, "bottom": 0.6, "top": 0.4, "wspace": 0.5,
             "hspace": 0.3})
    finally:
        plt.close(fig)


@pytest.mark.parametrize("kwargs, field", [
    ({"left": -0.1}, "left"), ({"top": float("nan")}, "top"),
    ({"wspace": float("inf")}, "wspace"), ({"left": 6.0, "right": 5.0}, "leave no room"),
])
def test_fixed_margins_refuse_impossible_lengths(kwargs, field):
    fig, _ = plt.subplots(1, 2, figsize=(10, 4))
    try:
        args = {"left": 0.5, "right": 0.5, "bottom": 0.5, "top": 0.5, "wspace": 0.5} | kwargs
        with pytest.raises(ValueError, match=field):
            fixed_margins(fig, **args)
    finally:
        plt.close(fig)


def _labelled(left_in: float):
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1], [0, 1000])
    ax.set_ylabel("a long y label, N m")
    fixed_margins(fig, left=left_in, right=0.1, bottom=0.4, top=0.1)
    return fig


def test_a_figure_that_reaches_its_edge_is_laid_out_again(tmp_path):
    """Too little room on the left (0.3 in for tick labels and a y label): the image the
    writer saves has nothing on its outermost pixels, because it laid the figure out again
    (its left margin grew); a figure that fits is saved as laid out."""
    from PIL import Image

    cut, fits = _labelled(0.3), _labelled(0.9)
    cut.savefig(tmp_path / "plain.png", dpi=F.DPI)  # as laid out: cut off
    assert F.reaches_edge(cut)
    with Image.open(tmp_path / "plain.png") as im:  # the check reads what was saved
        assert np.array_equal(np.asarray(im.convert("RGBA")),
                              np.asarray(cut.canvas.buffer_rgba()))
    before = fits.subplotpars.left
    sec = Section("s", "S")
    sec.figures += [Figure("cut", "", cut), Figure("fits", "", fits)]
    P.write_section(sec, tmp_path)
    with Image.open(tmp_path / "cut.png") as im:
        a = np.asarray(im.convert("RGB"))
    edge = np.concatenate([a[0], a[-1], a[:, 0], a[:, -1]])
    assert np.all(edge == 255)
    assert cut.subplotpars.left > 0.3 / 3 + 0.05  # re-laid out: room for the labels
    assert fits.subplotpars.left == before


def _offset_titled(title: str):
    """A panel built in the report's style whose y axis shows an offset text (1e-6)."""
    with F.report_style():
        fig, ax = plt.subplots(figsize=(4, 3))
        ax.plot([0, 1], [0, 3e-6])
        ax.set_title(title)
    fixed_margins(fig, left=0.8, right=0.2, bottom=0.5, top=0.8)
    return fig, ax


def _boxes(fig, ax):
    """The title's and the y offset text's boxes as drawn (on an Agg canvas of its own:
    the writer closes the figures it saved)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    r = canvas.get_renderer()
    return ax.title.get_window_extent(r), ax.yaxis.offsetText.get_window_extent(r)


def test_a_fixed_title_over_the_offset_text_is_raised(tmp_path):
    """In the report's style a title sits at the top of its panel whatever the y axis shows;
    one as wide as the panel then overlaps the offset text (1e-6) and the writer raises it
    above; a short title clear of it stays where it is."""
    wide, ax = _offset_titled("a title as wide as the whole panel, N m")
    title, offset = _boxes(wide, ax)
    assert ax.title.get_position()[1] == 1.0 and ax.yaxis.offsetText.get_text()
    assert title.overlaps(offset)  # the clash the writer repairs
    short, ax2 = _offset_titled("p2p")
    assert not _boxes(short, ax2)[0].overlaps(_boxes(short, ax2)[1])
    sec = Section("s", "S")
    sec.figures += [Figure("wide", "", wide), Figure("short", "", short)]
    P.write_section(sec, tmp_path)
    assert ax.title.get_position()[1] > 1.0
    title, offset = _boxes(wide, ax)
    assert not title.overlaps(offset) and title.y0 >= offset.y1 - 1e-6
    assert ax2.title.get_position()[1] == 1.0


def test_a_raised_title_that_leaves_the_canvas_is_laid_out_again(tmp_path):
    """0.15 in above the panel: the title raised over the offset text goes off the top of
    the canvas (wholly: no pixel of it on the edge) and the writer lays the figure out
    with tight_layout, which brings it back inside."""
    with F.report_style():
        fig, ax = plt.subplots(figsize=(4, 3))
        ax.plot([0, 1], [0, 3e-6])
        ax.set_title("a title as wide as the whole panel, N m")
    fixed_margins(fig, left=0.8, right=0.2, bottom=0.5, top=0.15)
    sec = Section("s", "S")
    sec.figures.append(Figure("raised", "", fig))
    P.write_section(sec, tmp_path)
    title, offset = _boxes(fig, ax)
    assert not title.overlaps(offset)
    assert title.y1 <= fig.bbox.y1 and fig.subplotpars.top < 1 - 0.15 / 3


def test_a_label_over_the_next_panel_is_laid_out_again(tmp_path):
    """A 0.3 in gap between two panels and a right panel whose y label and six-digit tick
    labels need more: the label lands on the left panel (the image's edge is untouched),
    the writer sees it and lays the figure out with tight_layout."""
    fig, axes = plt.subplots(1, 2, figsize=(8, 3))
    axes[1].plot([0, 1], [123456, 654321])
    axes[1].set_ylabel("torque (N m)")
    fixed_margins(fig, left=0.8, right=0.2, bottom=0.5, top=0.3, wspace=0.3)
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    assert F.crowded(fig, canvas.get_renderer()) and not F.reaches_edge(fig)
    before = _margins_in(fig)["wspace"]
    sec = Section("s", "S")
    sec.figures.append(Figure("crowded", "", fig))
    P.write_section(sec, tmp_path)
    assert _margins_in(fig)["wspace"] > before + 0.3
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    assert not F.crowded(fig, canvas.get_renderer())


def test_outside_the_report_style_titles_are_placed_by_matplotlib():
    """The style holds only within its block: the same wide title made after it is placed
    above the offset text by matplotlib itself."""
    with F.report_style():
        pass
    fig, ax = plt.subplots(figsize=(4, 3))
    try:
        ax.plot([0, 1], [0, 3e-6])
        ax.set_title("a title as wide as the whole panel, N m")
        fixed_margins(fig, left=0.8, right=0.2, bottom=0.5, top=0.8)
        title, offset = _boxes(fig, ax)
        assert not title.overlaps(offset)
    finally:
        plt.close(fig)


@pytest.mark.slow
def test_the_reports_fixed_margins_are_no_tighter_than_tight_layout(tmp_path, monkeypatch):
    """Every figure of the default report (all sections, one process): its fixed margins
    and gaps are at least ``tight_layout``'s (1.08 font sizes of padding round every
    label, tick labels included, so nothing overlaps a neighbour either), to 0.01 in, and
    the writer found nothing to repair (no title over an offset text, no label outside the
    canvas or over another panel, nothing on the image's edge)."""
    from dctvib.reporting.builder import build_report

    original = P.write_section
    seen, tight_where, relaid = [], [], []

    def checking(sec, folder):
        for f in sec.figures:
            fig = f.figure
            fixed = fig.subplotpars
            kept = {k: getattr(fixed, k) for k in
                    ("left", "right", "bottom", "top", "wspace", "hspace")}
            mine = _margins_in(fig)
            fig.tight_layout()
            tight = _margins_in(fig)
            fig.subplots_adjust(**kept)
            seen.append(f.name)
            short = {k: round(tight[k] - mine[k], 3) for k in mine
                     if mine[k] < tight[k] - 0.01}
            if short:
                tight_where.append((f.name, short))
        return original(sec, folder)

    def recording(check):
        def wrapped(fig, *args):
            out = check(fig, *args)
            if out:
                relaid.append((check.__name__, fig.axes[0].get_title()
                               or fig.axes[0].get_ylabel()))
            return out
        return wrapped

    monkeypatch.setattr(P, "write_section", checking)
    for name in ("reaches_edge", "crowded", "title_clashes"):
        monkeypatch.setattr(F, name, recording(getattr(F, name)))
    build_report(tmp_path / "report", workers=1)
    assert len(seen) >= 25
    assert not tight_where, f"fixed margins tighter than tight_layout (in): {tight_where}"
    assert not relaid, f"figures the writer had to repair (check, figure): {relaid}"
