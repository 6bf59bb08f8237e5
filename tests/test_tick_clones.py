"""Ticks made as copies of an axis's first tick (``plotting.tick_clones``): the same
picture, pixel for pixel, as matplotlib's own ticks on panels built to tell them apart and
on every figure of the report; ticks independent of each other; matplotlib's ticks where
copying does not apply."""

from __future__ import annotations

import pickle

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import dctvib.plotting.tick_clones as TC  # noqa: E402
from dctvib.plotting.tick_clones import clone_tick, cloned_ticks, supported  # noqa: E402


def test_this_matplotlib_is_supported():
    """Else every comparison below would compare matplotlib with itself."""
    assert supported()


def _panels() -> Figure:
    """Panels whose ticks differ in every way a tick can: scales (log with minor ticks,
    symlog, inverted), shared and twin axes, tick parameters (direction, length, width,
    colours, label size and rotation, pad, both sides), grids, fixed ticks with styled
    labels, an offset text, many ticks."""
    fig = Figure(figsize=(9, 7))
    axes = fig.subplots(3, 3)
    x = np.linspace(1.0, 1000.0, 50)
    a = axes[0, 0]
    a.loglog(x, x ** 1.5)
    a.minorticks_on()
    a.grid(True, which="both", alpha=0.4)
    b = axes[0, 1]
    b.plot(x, np.sin(x / 50) * 1e-5 + 3e-3)  # an offset text on y
    b.set_xscale("symlog")
    b.invert_xaxis()
    c = axes[0, 2]
    c.plot(x, x)
    c.tick_params(direction="inout", length=7, width=2, colors="C3", labelsize=6,
                  labelrotation=35, pad=6, top=True, right=True, labeltop=True)
    d = axes[1, 0]
    d.plot(x, -x)
    d.set_xticks([1, 200, 450, 999], ["one", "two hundred", "450", "end"], rotation=90,
                 fontsize=7, color="C2")
    e = axes[1, 1]
    e.plot(x, x)
    e.twinx().semilogy(x, x ** 3, color="C1")
    f = axes[1, 2]
    f.plot(np.arange(300), np.arange(300) % 17)
    f.set_xticks(np.arange(0, 300, 7))  # many ticks
    f.tick_params(axis="x", labelsize=4, labelrotation=90)
    g = axes[2, 0]
    g.bar(["gear 1", "gear 2", "gear 3"], [3, 1, 2])  # categorical
    g.grid(True, axis="y", linestyle=":", color="0.5")
    h = axes[2, 1]
    h.plot(x, x)
    h.sharex(axes[2, 2])
    h.yaxis.tick_right()
    axes[2, 2].plot(x, np.log(x))
    axes[2, 2].minorticks_on()
    axes[2, 2].tick_params(which="minor", length=4, color="C4")
    fig.subplots_adjust(wspace=0.6, hspace=0.6)
    return fig


def _drawn(fig: Figure, cloned: bool, fallbacks: bool = False, most: bool = True
           ) -> np.ndarray:
    """The drawing of ``fig``; ``cloned``: with cloned ticks, checking that most new ticks
    were clones (matplotlib's way of making a tick, a new one given the first's
    properties, once per axis and call; ``most=False``: some), or none with
    ``fallbacks``."""
    import matplotlib.axis as maxis

    canvas = FigureCanvasAgg(fig)
    if cloned:
        own, clone = maxis.Axis._copy_tick_props, TC.clone_tick
        made, cloned_ = [], []

        def counted(self, src, dest):
            made.append(dest)
            return own(self, src, dest)

        def counted_clone(tick):
            out = clone(tick)
            cloned_.append(out)
            return out

        maxis.Axis._copy_tick_props = counted
        TC.clone_tick = counted_clone
        try:
            with cloned_ticks(fig):
                assert any(type(ax.xaxis).__name__.startswith("Cloned") for ax in fig.axes)
                canvas.draw()
        finally:
            maxis.Axis._copy_tick_props = own
            TC.clone_tick = clone
        if fallbacks:
            assert made and not cloned_
        elif most:
            assert len(cloned_) > 3 * len(made), (len(cloned_), len(made))
        else:
            assert cloned_, "no tick was cloned"
    else:
        canvas.draw()
    return np.asarray(canvas.buffer_rgba()).copy()


def test_panels_built_to_differ_are_drawn_the_same_pixel_for_pixel():
    ours, theirs = _drawn(_panels(), True), _drawn(_panels(), False)
    assert ours.shape == theirs.shape
    assert np.array_equal(ours, theirs), f"{int((ours != theirs).any(-1).sum())} pixels differ"


def test_a_second_draw_after_new_limits_is_the_same_too():
    """More ticks wanted at the second draw (wider limits): cloned from a drawn first tick."""
    images = []
    for cloned in (True, False):
        fig = _panels()
        _drawn(fig, cloned)
        for ax in fig.axes:
            x0, x1 = ax.get_xlim()
            ax.set_xlim(x0, x1 + 3 * (x1 - x0))
        images.append(_drawn(fig, cloned, most=False))
    assert np.array_equal(*images)


def test_the_axis_classes_are_restored_after_the_block():
    fig = _panels()
    before = [(type(ax.xaxis), type(ax.yaxis)) for ax in fig.axes]
    with cloned_ticks(fig):
        pass
    assert [(type(ax.xaxis), type(ax.yaxis)) for ax in fig.axes] == before
    with pytest.raises(RuntimeError), cloned_ticks(fig):
        raise RuntimeError("a failed save")
    assert [(type(ax.xaxis), type(ax.yaxis)) for ax in fig.axes] == before


def test_a_clone_is_independent_of_the_tick_it_copies():
    fig = Figure()
    ax = fig.subplots()
    first = ax.xaxis.majorTicks[0]
    other = clone_tick(first)
    other.label1.set_fontsize(23)
    other.tick1line.set_markersize(11)
    other.label1.set_text("mine")
    other.label1.sticky_edges.x.append(1.0)
    seen = []
    other.label1.add_callback(lambda artist: seen.append(artist))
    first.label1.set_color("C1")  # fires first's callbacks, not other's
    assert first.label1.get_fontsize() != 23
    assert first.tick1line.get_markersize() != 11
    assert first.label1.get_text() != "mine"
    assert first.label1.sticky_edges.x == []
    assert seen == []
    for name in TC._PARTS:
        assert getattr(other, name) is not getattr(first, name)


def test_a_clone_has_its_own_label_box_and_tells_its_axes_when_it_changes():
    fig = Figure()
    ax = fig.subplots()
    first = ax.xaxis.majorTicks[0]
    first.label1.set_backgroundcolor("C2")  # a label box (FancyBboxPatch)
    other = clone_tick(first)
    other.label1.set_backgroundcolor("C3")
    assert other.label1.get_bbox_patch() is not first.label1.get_bbox_patch()
    assert first.label1.get_bbox_patch().get_facecolor() != \
        other.label1.get_bbox_patch().get_facecolor()
    assert other.stale_callback is first.stale_callback is not None
    ax.stale = False
    other.stale = True  # a changed tick marks its axes for redrawing, as matplotlib's
    assert ax.stale


def test_labels_styled_one_by_one_then_more_ticks_are_drawn_as_matplotlib_draws_them():
    """Per-label settings that matplotlib does not copy to new ticks (a label box, the
    rotation mode) set on the ticks there are, then wider limits: the new ticks start
    as matplotlib's would."""
    from matplotlib.ticker import MultipleLocator

    images = []
    for cloned in (True, False):
        fig = Figure(figsize=(4, 3))
        ax = fig.subplots()
        ax.plot([0, 10], [0, 1])
        FigureCanvasAgg(fig).draw()
        for lab in ax.get_xticklabels():
            lab.set_bbox({"facecolor": "C1", "alpha": 0.5})
            lab.set_rotation(30)
            lab.set_rotation_mode("anchor")
        ax.set_xlim(0, 60)
        ax.xaxis.set_major_locator(MultipleLocator(2))  # 31 ticks: 25 new ones
        images.append(_drawn(fig, cloned))
    assert np.array_equal(*images)


def test_ticks_built_otherwise_are_made_as_matplotlib_makes_them(monkeypatch):
    def refuse(tick):
        raise AttributeError("no _sticky_edges here")

    monkeypatch.setattr(TC, "clone_tick", refuse)
    assert np.array_equal(_drawn(_panels(), True, fallbacks=True), _drawn(_panels(), False))


def test_other_kinds_of_axes_keep_matplotlibs_ticks():
    fig = Figure()
    polar = fig.add_subplot(1, 2, 1, projection="polar")
    plain = fig.add_subplot(1, 2, 2)
    kinds = type(polar.xaxis), type(polar.yaxis)
    with cloned_ticks(fig):
        assert (type(polar.xaxis), type(polar.yaxis)) == kinds
        assert type(plain.xaxis).__name__ == "ClonedXAxis"


def test_an_unsupported_matplotlib_changes_nothing(monkeypatch):
    monkeypatch.setattr(TC, "supported", lambda: False)
    fig = _panels()
    with cloned_ticks(fig):
        assert not any(type(ax.xaxis).__name__.startswith("Cloned") for ax in fig.axes)


@pytest.mark.slow
def test_every_report_figure_is_the_same_with_matplotlibs_own_ticks(tmp_path, monkeypatch):
    """The default report (one process): each figure as written (cloned ticks, the PNG
    read back) against a copy of it (pickled before the save) drawn with matplotlib's
    ticks on the same canvas for text, pixel for pixel."""
    import matplotlib.pyplot as plt
    from PIL import Image

    import dctvib.reporting.parallel as P
    from dctvib.plotting.agg_text import text_canvas
    from dctvib.reporting import figures as F
    from dctvib.reporting.builder import build_report

    original = P.write_section
    differing, compared = [], []

    def comparing(sec, folder):
        pairs = [(f.name, pickle.loads(pickle.dumps(f.figure))) for f in sec.figures]
        out = original(sec, folder)
        for name, twin in pairs:
            ours = np.asarray(Image.open(folder / f"{name}.png").convert("RGBA"))
            text_canvas(twin)  # the report's canvas for text, matplotlib's ticks
            F._write(twin, tmp_path / f"{name}-own.png")
            theirs = np.asarray(Image.open(tmp_path / f"{name}-own.png").convert("RGBA"))
            plt.close(twin)
            compared.append(name)
            if ours.shape != theirs.shape or not np.array_equal(ours, theirs):
                differing.append(name)
        return out

    monkeypatch.setattr(P, "write_section", comparing)
    build_report(tmp_path / "report", workers=1)
    assert len(compared) >= 25
    assert not differing, f"figures drawn differently with cloned ticks: {differing}"
