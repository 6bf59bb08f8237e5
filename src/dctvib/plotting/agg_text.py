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
        """``RendererAgg`` drawing plain text as one bitmap per string."""

        def draw_text(self, gc, x, y, s, prop, angle, ismath=False, mtext=None):
            if (ismath or angle % 90.0 != 0.0 or (angle // 90.0) % 4 not in (0.0, 1.0)
                    or (mtext is not None and (
                        getattr(mtext, "get_fontfeatures", lambda: None)() is not None
                        or getattr(mtext, "get_language", lambda: None)() is not None))):
                return super().draw_text(gc, x, y, s, prop, angle, ismath, mtext)
            try:
                font = self._prepare_font(prop)
                # angle 0 here: draw_text_image rotates the bitmap (in raster space)
                font.set_text(s, 0, flags=get_hinting_flag())
                font.draw_glyphs_to_bitmap(antialiased=gc.get_antialiased())
                image = np.asarray(font.get_image())
                d = font.get_descent() / 64.0  # the descent, turned with the text
                xo, yo = font.get_bitmap_offset()
            except (TypeError, ValueError, RuntimeError):  # nothing drawn yet
                return super().draw_text(gc, x, y, s, prop, angle, ismath, mtext)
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
