"""The explorer and the drawing pad as a class sees them: JupyterLab in Chromium at 1400 x 1000 and 1280 x 720.

Writes a notebook that shows ``ll.explore()`` and ``ll.sketch(mode="partial")``, opens it in
JupyterLab with the file browser open (see jupyterlab_page.py), runs all cells and checks, at
each window size:

* every slider readout, button and label of the explorer and of the pad shows its whole text
  (no element's text is wider than its box: ``scrollWidth <= clientWidth``);
* the explorer's picture is as wide as the notebook lets it be, and its text at least 14 px
  on screen (the figure's 12-point text is 16.7 px in its PNG, scaled by the picture's width);
* the "fine" toggle narrows the sliders so that a pixel of drag is at most 0.02 crank lengths;
* an open arc drawn with the mouse in partial mode still covers at least a third of the pad's
  width after its synthesis (the view stays on the stroke), and the pad's controls, their
  messages grown longer, are still all in view.

Screenshots (in tmp_path, and in ``$LINKAGE_LAB_SCREENSHOTS`` when set): ``projector_<size>_explorer.png``,
``projector_<size>_pad.png`` and ``projector_<size>_pad_drawn.png``, ``<size>`` being 1400 or 720.
"""

from __future__ import annotations

import math
import re
import time

import nbformat
import pytest
from jupyterlab_page import (
    CHROMIUM,
    CHROMIUM_ARGS,
    CUT_TEXT,
    IN_KERNEL,
    VIEWPORT,
    drag,
    error_outputs,
    open_notebook,
    require_browser,
    run_all_cells,
    save_screenshot,
)

NOTEBOOK = "projector_in_the_browser.ipynb"
READY = "both are ready"
NOTEBOOK_RUN_S = 240
SYNTHESIS_S = 300
#: The explorer's figure text (12 points at 100 dpi, px in its PNG) and the least it may be on screen.
FIGURE_TEXT_PX, LEAST_TEXT_PX = 12 / 72 * 100, 14.0
#: Where the pad's axes lie in its canvas (SketchFigure: a square in the figure's 0.13-0.98 x
#: 0.11-0.89 box), as fractions of the canvas from its top left corner: the arc is drawn inside.
ARC_CENTRE, ARC_RADIUS, MOVES = (0.55, 0.6), 0.25, 30
SIZES = {"1400": VIEWPORT, "720": {"width": 1280, "height": 720}}

def _notebook():
    cells = [nbformat.v4.new_code_cell("import linkage_lab as ll\n\nex = ll.explore()\nex"),
             nbformat.v4.new_code_cell('pad = ll.sketch(mode="partial")\npad'),
             nbformat.v4.new_code_cell(f"print({READY!r}, pad.backend)")]
    return nbformat.v4.new_notebook(cells=cells, metadata={"kernelspec": {
        "name": "python3", "display_name": "Python 3", "language": "python"}})


def _arc(box):
    """An open arc (an arch) of MOVES + 1 points, page pixels."""
    cx, cy = box["x"] + ARC_CENTRE[0] * box["width"], box["y"] + ARC_CENTRE[1] * box["height"]
    r = ARC_RADIUS * box["width"]
    angles = [0.2 + 2.8 * k / MOVES for k in range(MOVES + 1)]
    return [(cx + r * math.cos(a), cy - r * math.sin(a) + 3 * math.sin(4 * a)) for a in angles]


@pytest.mark.parametrize("size", list(SIZES))
def test_everything_reads_in_full_and_the_stroke_keeps_its_size(request, tmp_path, size):
    require_browser()
    from playwright.sync_api import sync_playwright

    request.getfixturevalue("warm_synthesis")
    jupyterlab = request.getfixturevalue("jupyterlab")
    nbformat.write(_notebook(), jupyterlab["root"] / NOTEBOOK)
    started = time.monotonic()
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport=SIZES[size])
            open_notebook(page, jupyterlab, NOTEBOOK)
            page.evaluate("() => window.jupyterapp.commands.execute('filebrowser:activate')")
            run_all_cells(page)
            page.get_by_text(f"{READY} ipympl").wait_for(timeout=NOTEBOOK_RUN_S * 1000)
            explorer = page.locator(".jp-OutputArea-output", has=page.locator("img.widget-image")).first
            figure = explorer.locator("img.widget-image").first
            figure.wait_for(timeout=60_000)
            explorer.scroll_into_view_if_needed()
            page.wait_for_timeout(1000)
            assert page.locator(".jp-FileBrowser").first.is_visible()
            save_screenshot(page, tmp_path, f"projector_{size}_explorer.png")
            cut = explorer.evaluate(CUT_TEXT)
            assert not cut, f"text cut in the explorer at {size}: {cut}"
            scale = figure.evaluate("img => img.clientWidth / img.naturalWidth")
            text_px = FIGURE_TEXT_PX * scale
            assert text_px >= LEAST_TEXT_PX, f"the explorer's text is {text_px:.1f} px on screen"

            track = explorer.locator(".widget-slider", has=page.locator("label", has_text="r1 ground"))
            width = track.locator(".noUi-target").first.evaluate("el => el.clientWidth")
            coarse = 14.9 / width
            explorer.get_by_role("button", name=re.compile("fine")).click()
            page.wait_for_function("""(root) => {
                const r = [...root.querySelectorAll('.widget-slider')].find(s => s.textContent.includes('r1 ground'));
                return r && r.querySelector('.noUi-handle').getAttribute('aria-valuemin') !== '0.1';
            }""", arg=explorer.element_handle(), timeout=30_000)
            fine = 1.0 / width
            assert fine <= 0.02, f"fine mode: {fine:.4f} crank lengths a pixel"

            pad = page.locator(".jp-OutputArea-output", has=page.locator(".jupyter-matplotlib-canvas-div")).first
            canvas = pad.locator(".jupyter-matplotlib-canvas-div").first
            canvas.scroll_into_view_if_needed()
            page.wait_for_timeout(1000)
            cut = pad.evaluate(CUT_TEXT)
            assert not cut, f"text cut in the pad at {size}: {cut}"
            box = canvas.bounding_box()
            save_screenshot(page, tmp_path, f"projector_{size}_pad.png")
            assert box["y"] >= 0 and box["y"] + box["height"] <= SIZES[size]["height"], "the pad is not all in view"

            points = _arc(box)
            drag(page, points)
            pad.get_by_text(re.compile(r"open path of \d+ points: RMS error")).wait_for(timeout=SYNTHESIS_S * 1000)
            page.wait_for_timeout(1500)
            save_screenshot(page, tmp_path, f"projector_{size}_pad_drawn.png")
            column = pad.locator(".widget-vbox", has=page.get_by_role("button", name="undo")).last.bounding_box()
            assert column["y"] >= 0 and column["y"] + column["height"] <= SIZES[size]["height"], \
                f"the pad's controls are not all in view after the synthesis: {column}"
            share = float(page.evaluate(IN_KERNEL, (
                "import numpy as np\nax = pad.view.ax\nz = pad.state.current.points\n"
                "x = ax.transData.transform(np.column_stack([z.real, z.imag]))[:, 0]\n"
                "print(np.ptp(x) / ax.bbox.width)")))
            assert share >= 1 / 3, f"the drawn arc covers {share:.0%} of the pad's width after the synthesis"
            errors = error_outputs(page)
            assert not errors, f"error output in the notebook: {errors}"
        except Exception:
            save_screenshot(page, tmp_path, f"projector_{size}_failure.png")
            print(f"screenshot of the failure in {tmp_path}; the server log:\n{jupyterlab['log'].read_text()[-3000:]}")
            raise
        finally:
            browser.close()
    print(f"{size}: explorer text {text_px:.1f} px on screen (picture at {scale:.2f} of its PNG); r1 slider "
          f"{width} px: {coarse:.3f} a pixel, fine {fine:.4f}; arc {share:.0%} of the pad's width; "
          f"{time.monotonic() - started:.0f} s")
