"""The report's Agg canvas that draws plain text a string at a time
(``plotting.agg_text``): the same picture as matplotlib's own per-glyph text, to a pixel;
mathematical text drawn by matplotlib itself; a plain canvas where matplotlib has no
per-glyph path."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from dctvib.plotting.agg_text import one_string_text, text_canvas  # noqa: E402

PER_GLYPH = pytest.mark.skipif(not one_string_text(),
                               reason="this matplotlib draws text a string at a time")


def _figure(math: bool = False) -> Figure:
    fig = Figure(figsize=(5, 3.5))
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1000], label="linear, p2p")
    ax.set_title("single lay-shaft: element 4, gear 4")
    ax.set_xlabel("engine speed (rad/s)")
    ax.set_ylabel("angle of element 4 (rad)")  # turned by 90 deg
    ax.text(0.5, 300, "at 30 deg", rotation=30)
    ax.legend()
    if math:
        ax.set_yscale("log")  # tick labels as mathematical text: 10^{1} ...
        ax.set_ylim(1, 1000)
    fig.subplots_adjust(left=0.18, bottom=0.15)
    return fig


def _image(fig, canvas_class) -> np.ndarray:
    canvas = canvas_class(fig)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].mean(axis=-1)


def _within_one_pixel(a: np.ndarray, b: np.ndarray) -> bool:
    """Every dark pixel of ``a`` (grey < 64 of 255) has a pixel of ``b`` that is not light
    (< 192) at most one pixel away: the same glyphs in the same places, anti-aliased
    differently (the turned y label most: one bitmap turned against glyphs turned one by
    one)."""
    da, db = a < 64, b < 192
    grown = db.copy()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            grown |= np.roll(np.roll(db, dy, axis=0), dx, axis=1)
    return bool(np.all(grown[da]))


@PER_GLYPH
def test_plain_text_lands_within_a_pixel_of_matplotlibs_own():
    fig = _figure()
    mine = _image(fig, lambda f: text_canvas(f))
    theirs = _image(fig, FigureCanvasAgg)
    assert mine.shape == theirs.shape
    assert _within_one_pixel(mine, theirs) and _within_one_pixel(theirs, mine)
    changed = np.abs(mine - theirs) > 0
    assert 0 < changed.mean() < 0.05  # drawn differently (sub-pixel), only where text is
    # ink in the same amount: the same glyphs, not a blank or doubled text
    assert abs((mine < 128).sum() - (theirs < 128).sum()) < 0.05 * (theirs < 128).sum()


@PER_GLYPH
def test_mathematical_text_is_matplotlibs_own():
    """Log-axis tick labels (10^k, mathematical text) and nothing else changed: outside
    the plain labels' rows the two images are equal."""
    fig = _figure(math=True)
    for t in (fig.axes[0].title, fig.axes[0].xaxis.label, fig.axes[0].yaxis.label,
              *fig.axes[0].texts, fig.axes[0].get_legend()):
        t.set_visible(False)
    fig.axes[0].xaxis.set_ticklabels([])  # keep only the y axis's mathematical labels
    mine = _image(fig, lambda f: text_canvas(f))
    theirs = _image(fig, FigureCanvasAgg)
    assert np.array_equal(mine, theirs)
    assert (theirs < 128).sum() > 100  # there was text to draw


@PER_GLYPH
def test_text_at_other_angles_is_matplotlibs_own():
    fig = Figure(figsize=(3, 3))
    for k, angle in enumerate((30, 180, 270, -45)):
        fig.text(0.2 + 0.15 * k, 0.5, "turned, N m", rotation=angle)
    mine = _image(fig, lambda f: text_canvas(f))
    theirs = _image(fig, FigureCanvasAgg)
    assert np.array_equal(mine, theirs) and (theirs < 128).sum() > 100


@PER_GLYPH
def test_the_image_saved_is_the_one_on_the_canvas(tmp_path):
    from PIL import Image

    fig = _figure()
    canvas = text_canvas(fig)
    fig.savefig(tmp_path / "f.png", dpi=110)
    assert fig.canvas is canvas
    with Image.open(tmp_path / "f.png") as im:
        assert np.array_equal(np.asarray(im.convert("RGBA")), np.asarray(canvas.buffer_rgba()))


def test_without_a_per_glyph_path_the_canvas_is_matplotlibs(monkeypatch):
    import dctvib.plotting.agg_text as A

    monkeypatch.setattr(A, "one_string_text", lambda: False)
    assert type(A.text_canvas(_figure())) is FigureCanvasAgg


@PER_GLYPH
def test_sizes_and_bitmaps_are_shared_across_figures_and_change_with_the_font(monkeypatch):
    """A second figure with the same strings is drawn from the shared caches, to the same
    image as without them; a changed font size, hinting or antialiasing is a new
    entry, not a stale bitmap."""
    import matplotlib as mpl

    import dctvib.plotting.agg_text as A

    monkeypatch.setattr(A, "_SIZES", {})
    monkeypatch.setattr(A, "_BITMAPS", {})
    first = _image(_figure(), lambda f: text_canvas(f))
    entries = len(A._SIZES), len(A._BITMAPS)
    assert min(entries) > 5
    again = _image(_figure(), lambda f: text_canvas(f))
    assert (len(A._SIZES), len(A._BITMAPS)) == entries  # all from the caches
    assert np.array_equal(first, again)
    A._SIZES.clear()
    A._BITMAPS.clear()
    assert np.array_equal(_image(_figure(), lambda f: text_canvas(f)), first)  # uncached
    changed = ({"font.size": 13}, {"text.hinting": "no_hinting"}, {"text.antialiased": False},
               {"font.sans-serif": ["DejaVu Serif"]})
    for rc in changed:  # each after a default drawing filled the caches
        A._SIZES.clear()
        A._BITMAPS.clear()
        default = _image(_figure(), lambda f: text_canvas(f))
        with mpl.rc_context(rc):
            cached = _image(_figure(), lambda f: text_canvas(f))
            A._SIZES.clear()
            A._BITMAPS.clear()
            fresh = _image(_figure(), lambda f: text_canvas(f))
        assert np.array_equal(cached, fresh), rc  # not the default drawing's bitmaps
        assert not np.array_equal(fresh, default), rc  # the setting shows


@PER_GLYPH
def test_mathematical_text_layouts_are_shared_by_the_renderers():
    """One parser for the figures made under the same mathtext settings; another (and the
    same picture as matplotlib's own renderer draws) under other settings."""
    import matplotlib as mpl

    def math_figure():
        fig = Figure(figsize=(2, 1))
        fig.text(0.1, 0.4, "$x_1 + y$", fontsize=14)
        return fig

    ra = text_canvas(_figure(math=True)).get_renderer()
    rb = text_canvas(_figure(math=True)).get_renderer()
    assert ra is not rb and ra.mathtext_parser is rb.mathtext_parser
    _image(math_figure(), lambda f: text_canvas(f))  # its layout cached by the parser
    with mpl.rc_context({"mathtext.default": "regular"}):
        assert text_canvas(_figure()).get_renderer().mathtext_parser is not ra.mathtext_parser
        mine = _image(math_figure(), lambda f: text_canvas(f))
        theirs = _image(math_figure(), FigureCanvasAgg)
    assert np.array_equal(mine, theirs)
    assert not np.array_equal(mine, _image(math_figure(), FigureCanvasAgg))
