"""The HTML report in a real headless browser (Chromium): no horizontal overflow at a
1280 px viewport, no element sticking out of the page, no broken image.

Chromium is the Debian package (/usr/bin/chromium); the test skips without it unless
``DCTVIB_REQUIRE_BROWSER=1`` (CI), where a missing browser is a failure. By default it
builds a small report (a few sections); with ``DCTVIB_BROWSER_REPORT=DIR`` it checks the
full report in DIR instead (CI runs it after ``dctvib reproduce``).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

CHROMIUM = os.environ.get("DCTVIB_CHROMIUM", "/usr/bin/chromium")
REQUIRE = os.environ.get("DCTVIB_REQUIRE_BROWSER") == "1"
VIEWPORT = {"width": 1280, "height": 900}
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]

#: Elements whose right edge passes the viewport and that no scrolling box contains.
OVERFLOW_JS = """() => {
  const vw = document.documentElement.clientWidth;
  const bad = [];
  for (const el of document.body.querySelectorAll('*')) {
    const r = el.getBoundingClientRect();
    if (r.width === 0 && r.height === 0) continue;
    if (r.right <= vw + 1 && r.left >= -1) continue;
    let clipped = false;
    for (let p = el.parentElement; p && p !== document.body; p = p.parentElement) {
      const ox = getComputedStyle(p).overflowX;
      if (ox === 'auto' || ox === 'scroll' || ox === 'hidden' || ox === 'clip') {
        const pr = p.getBoundingClientRect();
        if (pr.right <= vw + 1 && pr.left >= -1) { clipped = true; break; }
      }
    }
    if (!clipped) bad.push(el.tagName + (el.id ? '#' + el.id : '') + ' right=' +
                           Math.round(r.right) + ' ' + (el.textContent || '').slice(0, 60));
  }
  return {scrollWidth: document.documentElement.scrollWidth, clientWidth: vw,
          bad: bad.slice(0, 20), nbad: bad.length};
}"""

#: Tables that scroll in their box (``.table-wrap``, 1 100 px): caption and widths.
SCROLLED_JS = ("() => Array.from(document.querySelectorAll('.table-wrap'))"
               ".filter(w => w.scrollWidth > w.clientWidth + 1)"
               ".map(w => (w.querySelector('caption') || w).textContent.slice(0, 80)"
               " + ': ' + w.scrollWidth + ' px in ' + w.clientWidth)")

IMAGES_JS = """() => Array.from(document.images).map(i => ({src: i.getAttribute('src'),
  complete: i.complete, width: i.naturalWidth}))"""


def _browser():
    if not Path(CHROMIUM).exists():
        if REQUIRE:
            pytest.fail(f"DCTVIB_REQUIRE_BROWSER=1 but {CHROMIUM} is missing")
        pytest.skip(f"{CHROMIUM} missing (apt-get install chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        if REQUIRE:
            pytest.fail("DCTVIB_REQUIRE_BROWSER=1 but the playwright package is missing")
        pytest.skip("playwright not installed (pip install '.[test]')")
    return sync_playwright


@pytest.fixture(scope="module")
def report_dir(tmp_path_factory) -> Path:
    full = os.environ.get("DCTVIB_BROWSER_REPORT")
    if full:
        path = Path(full)
        assert (path / "index.html").is_file(), f"no report in {path}"
        return path
    from dctvib.reporting.builder import build_report
    from dctvib.reporting.sections import free_vibration, parameters

    out = tmp_path_factory.mktemp("browser") / "report"
    # two fast sections with a wide table (Table 1 comparison, 12 columns), a long one
    # (the parameters, collapsed), figures with legends and the verdict summary on top;
    # and tables as wide as the engagement section's (20 columns of long headers, 1 610 px
    # before they wrapped) and the per-set verdicts (43 columns)
    build_report(out, sections=[parameters.build, free_vibration.build, _wide_section])
    return out


def _wide_section(ctx):
    import numpy as np
    import pandas as pd

    from dctvib.reporting.document import Section, Table

    rng = np.random.default_rng(1)
    sec = Section("wide", "Wide tables")
    names = ["premature_unblock_probability", "clash_probability", "sync_time_p95_s",
             "friction_work_mean_j", "dog_contact_slip_mean_rad_s", "second_bump_force_n",
             "specific_sync_friction_work_j_mm2", "peak_specific_friction_power_w_mm2"]
    wide = pd.DataFrame({"model": ["single", "dual"] * 4, "engine": ["inline4"] * 8,
                         **{f"{n}_{k}" if k else n: rng.uniform(0, 1e3, 8)
                            for k in range(3) for n in names[:6]}})
    sec.tables.append(Table("wide_engagement", "An engagement-like table", wide))
    sec.tables.append(Table("very_wide", "A table of 43 columns", pd.DataFrame(
        {f"finding_{k}_metric_rad_s": rng.normal(size=30) for k in range(43)})))
    return sec


def _check(page, url: str) -> tuple[dict, list]:
    page.goto(url, wait_until="load")
    page.wait_for_function("() => Array.from(document.images).every(i => i.complete)")
    return page.evaluate(OVERFLOW_JS), page.evaluate(IMAGES_JS)


@pytest.mark.slow
def test_report_has_no_overflow_and_no_broken_image(report_dir):
    sync_playwright = _browser()
    url = (report_dir / "index.html").resolve().as_uri()
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            page = browser.new_page(viewport=VIEWPORT)
            layout, images = _check(page, url)
            assert images, "the report shows no image"
            broken = [i["src"] for i in images if not i["complete"] or i["width"] == 0]
            assert not broken, f"images that did not load: {broken}"
            assert layout["scrollWidth"] <= layout["clientWidth"], layout
            assert layout["nbad"] == 0, layout["bad"]
            # opened, the collapsed long tables must not overflow either
            n_details = page.evaluate(
                "() => { const d = document.querySelectorAll('details');"
                " d.forEach(x => x.open = true); return d.length; }")
            opened = page.evaluate(OVERFLOW_JS)
            assert opened["scrollWidth"] <= opened["clientWidth"], opened
            assert opened["nbad"] == 0, opened["bad"]
            # every verdict of the summary table links to a finding on the page
            missing = page.evaluate(
                "() => Array.from(document.querySelectorAll('table.verdicts a'))"
                ".map(a => a.getAttribute('href').slice(1))"
                ".filter(id => !document.getElementById(id))")
            assert not missing, missing
            # each finding once: a restatement of another section's finding is not listed
            assert page.evaluate(
                "() => document.querySelectorAll('table.verdicts tbody tr').length") == \
                page.evaluate("() => document.querySelectorAll('.finding:not(.restated)')"
                              ".length")
            # no table hides columns behind a scroll in its 1 100 px box (issue 24 item 12)
            scrolled = page.evaluate(SCROLLED_JS)
            assert not scrolled, scrolled
            if not os.environ.get("DCTVIB_BROWSER_REPORT"):
                assert n_details >= 1  # the 40-row parameter table is collapsed
        finally:
            browser.close()


def test_browser_check_catches_an_overflowing_page(tmp_path):
    """The check itself fails on a page wider than the viewport and on a missing image
    (else the test above could not fail)."""
    sync_playwright = _browser()
    page_html = ('<html><body><table><tr>' + '<td>wide cell content</td>' * 80
                 + '</tr></table><img src="missing.png"></body></html>')
    f = tmp_path / "bad.html"
    f.write_text(page_html, encoding="utf-8")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            page = browser.new_page(viewport=VIEWPORT)
            layout, images = _check(page, f.as_uri())
        finally:
            browser.close()
    assert layout["scrollWidth"] > layout["clientWidth"] and layout["nbad"] > 0
    assert images and images[0]["width"] == 0


def _cut_pixels(path: Path) -> int:
    """Pixels on a PNG's outermost rows and columns that are not the white background:
    drawn content that reaches the edge is content the canvas cut off (a figure that fits
    keeps the layout's padding all round)."""
    import numpy as np
    from PIL import Image

    with Image.open(path) as im:
        a = np.asarray(im.convert("RGB"))
    edge = np.concatenate([a[0], a[-1], a[:, 0], a[:, -1]])
    return int(np.sum(np.any(edge != 255, axis=1)))


def test_no_figure_is_cut_off_at_its_edge(report_dir):
    """The report saves figures at their own size (not cropped to the drawn contents), so
    a label or legend outside the canvas would be cut: none reaches a PNG's edge."""
    pngs = sorted(report_dir.glob("*.png"))
    assert pngs
    cut = {p.name: n for p in pngs if (n := _cut_pixels(p))}
    assert not cut, f"figures whose drawing reaches the edge (pixels): {cut}"


def test_edge_check_catches_a_figure_cut_off(tmp_path):
    """The check above fails for a figure whose y label lies left of the canvas, saved as
    it is laid out, and passes once the figure is laid out to fit (the report's writer
    does that, ``tests/test_report_layout.py``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dctvib.reporting.figures import DPI

    for fit in (False, True):
        fig, ax = plt.subplots(figsize=(3, 2))
        ax.plot([0, 1], [0, 1])
        ax.set_ylabel("a long y label, N m")
        if fit:
            fig.tight_layout()
        else:  # tick labels and y label left of x = 0
            ax.set_position([0.0, 0.2, 0.95, 0.7])
        fig.savefig(tmp_path / f"{fit}.png", dpi=DPI)
        plt.close(fig)
    assert _cut_pixels(tmp_path / "False.png") > 20
    assert _cut_pixels(tmp_path / "True.png") == 0
