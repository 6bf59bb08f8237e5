"""Issue 24 item 13: the Campbell how-to's figure. Its legend sat outside the axes and was
cut off by a plain ``savefig`` (the how-to's); the mode labels crowded near 0 Hz, on top
of each other and of the order lines. The figure is drawn as the how-to does and every
text is checked against the canvas and against each other."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from dctvib import powertrain  # noqa: E402
from dctvib.linear.campbell import campbell  # noqa: E402


def _boxes(fig):
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    ax = fig.axes[0]
    labels = [t for t in ax.texts if t.get_text().startswith("mode ")]
    return r, ax, labels, ax.get_legend().get_window_extent(r)


@pytest.mark.parametrize("model", ["single", "dual"])
def test_howto_figure_keeps_legend_and_mode_labels_inside_and_apart(model):
    pt = powertrain(model, gear=4, vehicle="grounded")
    result = campbell(pt.system, "inline4", np.linspace(50.0, 600.0, 100), torque=100.0)
    fig = result.plot()
    try:
        r, ax, labels, legend = _boxes(fig)
        canvas = fig.bbox
        assert len(labels) >= 3
        for box in [legend, *(t.get_window_extent(r) for t in labels),
                    ax.title.get_window_extent(r)]:
            assert canvas.x0 <= box.x0 and box.x1 <= canvas.x1, (box, canvas)
            assert canvas.y0 <= box.y0 and box.y1 <= canvas.y1, (box, canvas)
        ext = [t.get_window_extent(r) for t in labels]
        for i in range(len(ext)):
            assert not ext[i].overlaps(legend), labels[i].get_text()
            for j in range(i + 1, len(ext)):
                assert not ext[i].overlaps(ext[j]), (labels[i].get_text(),
                                                    labels[j].get_text())
        # each label sits inside the panel, beside its mode's dashed line or above it
        axbox = ax.get_window_extent(r)
        for t, box in zip(labels, ext, strict=True):
            f = float(t.get_text().split(": ")[1].split()[0])
            y_line = ax.transData.transform((0.0, f))[1]
            assert axbox.x0 <= box.x0 and box.x1 <= axbox.x1 + 1
            assert box.y0 >= y_line - 1
    finally:
        plt.close(fig)


def test_labels_of_close_modes_are_moved_apart():
    from dctvib.plotting.campbell import _spread

    assert _spread([2.0, 5.0, 33.0, 36.0, 268.0], 20.0) == [2.0, 22.0, 42.0, 62.0, 268.0]
