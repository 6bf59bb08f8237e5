"""An Agg canvas that draws plain text one string at a time, as matplotlib did up to 3.10.

Matplotlib 3.11 draws text glyph by glyph from Python (``RendererAgg``'s
``_draw_text_glyphs_and_boxes``: a FreeType render, a transform and a blit per glyph). For
the report's figures, thousands of short labels, that made saving them about a third
slower: 400 labels took 1.15 s with matplotlib 3.11.2 against 0.29 s with 3.10.9, and the
report's figures 13.1 s against 9.5 s of about 30 s of work (one process, measured
2026-12-17). :func:`text_canvas` gives a figure a canvas whose renderer lays out and
draws each plain string that runs along or across the page (0 or 90 degrees, as every
label of the report does) into one bitmap with FreeType (``FT2Font.set_text`` and
``draw_glyphs_to_bitmap``, the path of matplotlib <= 3.10), which places every glyph
within a pixel of the per-glyph path (``tests/test_agg_text.py``). Text at other angles,
mathematical text, text with OpenType features or a language set, any string the
one-string calls refuse, and any matplotlib without the per-glyph path (or without the
one-string calls) are drawn by matplotlib's own renderer.

Every such renderer of a process shares the sizes and bitmaps of the plain strings it has
measured and drawn, and one parser of mathematical text with its layouts: matplotlib keeps
them per renderer, that is per figure, and the report's 26 figures measure and draw the
same tick labels again and again (608 distinct strings in about 1 000 measurements and
1 600 drawings: in one process the drawing of plain strings took 0.7 s with the shared
bitmaps against 1.2 s without, their measuring 0.8 s against 0.9-1.0 s, most of it
mathematical text; measured 2026-12-17, the PNG files byte for byte the same).
"""

from __future__ import annotations

import functools
import math

__all__ = ["text_canvas", "one_string_text"]


def one_string_text() -> bool:
    """Whether :func:`text_canvas` draws plain text itself: matplotlib draws it per glyph
    (>= 3.11) and FreeType's one-string calls are there."""
    from matplotlib.backends.backend_agg import RendererAgg
    from matplotlib.ft2font import FT2Font

    return (hasattr(RendererAgg, "_draw_text_glyphs_and_boxes")
            and all(hasattr(FT2Font, n) for n in
                    ("set_text", "draw_glyphs_to_bitmap", "get_image", "get_bitmap_offset",
                     "get_descent")))


def text_canvas(fig):
    """Attach to ``fig`` an Agg canvas drawing plain text one string at a time (see the
    module) and return it; with a matplotlib that has no per-glyph path, a plain
    ``FigureCanvasAgg``. ``fig.savefig`` then draws with it, and after a save
    ``fig.canvas.buffer_rgba()`` holds the image saved."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not one_string_text():
        return FigureCanvasAgg(fig)
    try:
        canvas_class = _canvas_class()
    except (ImportError, AttributeError):  # a matplotlib whose Agg internals moved
        return FigureCanvasAgg(fig)
    return canvas_class(fig)


@functools.cache
def _canvas_class() -> type:
    """The canvas class (and its renderer's), defined once matplotlib is imported."""
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg, get_hinting_flag

    class OneStringTextRenderer(RendererAgg):
        """``RendererAgg`` drawing plain text as one bitmap per string; the sizes and
        bitmaps of plain strings and the layouts of mathematical text shared by every
        such renderer of the process (:func:`_font_state`)."""

        def __init__(self, width, height, dpi):
            super().__init__(width, height, dpi)
            # one parser for every such renderer: its layouts cached across figures
            self.mathtext_parser = _shared_parser(self.mathtext_parser)

        def get_text_width_height_descent(self, s, prop, ismath):
            if ismath:
                return super().get_text_width_height_descent(s, prop, ismath)
            key = (s, prop.copy(), self.dpi, _font_state())
            size = _SIZES.get(key)
            if size is None:
                size = super().get_text_width_height_descent(s, prop, ismath)
                _remember(_SIZES, key, size)
            return size

        def draw_text(self, gc, x, y, s, prop, angle, ismath=False, mtext=None):
            if (ismath or angle % 90.0 != 0.0 or (angle // 90.0) % 4 not in (0.0, 1.0)
                    or (mtext is not None and (
                        getattr(mtext, "get_fontfeatures", lambda: None)() is not None
                        or getattr(mtext, "get_language", lambda: None)() is not None))):
                return super().draw_text(gc, x, y, s, prop, angle, ismath, mtext)
            key = (s, prop.copy(), self.dpi, _font_state(), bool(gc.get_antialiased()))
            drawn = _BITMAPS.get(key)
            if drawn is None:
                try:
                    font = self._prepare_font(prop)
                    # angle 0 here: draw_text_image rotates the bitmap (in raster space)
                    font.set_text(s, 0, flags=get_hinting_flag())
                    font.draw_glyphs_to_bitmap(antialiased=gc.get_antialiased())
                    image = np.array(font.get_image())  # a copy: the font's is reused
                    d = font.get_descent() / 64.0  # the descent, turned with the text
                    xo, yo = font.get_bitmap_offset()
                except (TypeError, ValueError, RuntimeError):  # nothing drawn yet
                    return super().draw_text(gc, x, y, s, prop, angle, ismath, mtext)
                drawn = (image, d, xo, yo)
                _remember(_BITMAPS, key, drawn)
            image, d, xo, yo = drawn
            x = round(x + xo / 64.0 + d * math.sin(math.radians(angle)))
            y = round(y + yo / 64.0 + d * math.cos(math.radians(angle)))
            self._renderer.draw_text_image(image, x, y + 1, angle, gc)

    class OneStringTextCanvas(FigureCanvasAgg):
        """``FigureCanvasAgg`` whose renderer is :class:`OneStringTextRenderer`."""

        def get_renderer(self):  # as FigureCanvasAgg's (matplotlib >= 3.11)
            w, h = self.get_width_height(physical=True)
            key = w, h, self.figure.dpi
            if self._lastKey != key or not isinstance(getattr(self, "renderer", None),
                                                      OneStringTextRenderer):
                self.renderer = OneStringTextRenderer(w, h, self.figure.dpi)
                self._lastKey = key
            return self.renderer

    return OneStringTextCanvas


#: Plain strings measured and drawn (each figure has its own renderer, and matplotlib's
#: cache of sizes is per renderer; the report's tick labels repeat across figures):
#: ``(string, font properties, dpi, font state) -> (width, height, descent)`` and
#: ``(..., antialiased) -> (bitmap, descent, x offset, y offset)``, at most
#: :data:`_CACHED` entries each.
_SIZES: dict = {}
_BITMAPS: dict = {}
_CACHED = 4096


def _remember(cache: dict, key, value) -> None:
    if len(cache) >= _CACHED:
        cache.clear()
    cache[key] = value


#: rcParams that choose the font files for a generic family name such as "sans-serif"
#: (a FontProperties keeps the name; matplotlib resolves it when it draws).
_FAMILY_KEYS = ("font.family", "font.serif", "font.sans-serif", "font.cursive",
                "font.fantasy", "font.monospace")


def _font_state() -> tuple:
    """What else a string's size and bitmap depend on: matplotlib's hinting flag, hinting
    and kerning factors, the font files each generic family stands for (rcParams), and the
    fonts it knows (the font manager and its list, which ``addfont`` extends)."""
    import matplotlib
    from matplotlib import font_manager
    from matplotlib.backends.backend_agg import get_hinting_flag

    fm = font_manager.fontManager
    rc = matplotlib.rcParams  # dict.get: no warning for a deprecated key, None once removed
    families = tuple(tuple(dict.get(rc, k) or ()) for k in _FAMILY_KEYS)
    return (get_hinting_flag(), dict.get(rc, "text.hinting_factor"),
            dict.get(rc, "text.kerning_factor"), families, id(fm), len(fm.ttflist))


#: The first mathematical-text parser of each kind (matplotlib's Agg renderer uses an
#: "agg" parser up to 3.10 and a "path" one from 3.11) and ``mathtext.*`` rcParams.
_PARSERS: dict = {}


def _shared_parser(parser):
    """The parser of ``parser``'s kind that every renderer of :func:`text_canvas` made
    under the same ``mathtext.*`` rcParams uses (its cache of layouts, keyed by string,
    dpi and font, then serves every such figure; the rcParams, which that cache does not
    see, choose another parser); ``parser`` itself if its kind is not known."""
    import matplotlib

    kind = getattr(parser, "_output_type", None)
    if kind is None:
        return parser
    rc = matplotlib.rcParams
    math_rc = tuple(sorted((k, repr(dict.get(rc, k))) for k in rc if k.startswith("mathtext.")))
    if len(_PARSERS) >= 64:
        _PARSERS.clear()
    return _PARSERS.setdefault((type(parser), kind, math_rc), parser)
