"""The drawing pad in a real browser: JupyterLab, headless Chromium, a mouse.

Writes a two-cell notebook that calls ``ll.sketch()`` (with pyplot's default backend: the pad
makes its own ipympl canvas), opens it in JupyterLab (see jupyterlab_page.py), runs all cells,
draws an ellipse-like stroke of 40 mouse moves on the ipympl canvas with playwright's mouse,
waits for the synthesis, and checks that the error and the linkage are shown, that the canvas
changed, that Play turns the crank, and that no cell printed an error.

Screenshots (in tmp_path, and in ``$LINKAGE_LAB_SCREENSHOTS`` when set): ``sketch_before_draw.png``,
``sketch_draw_result.png`` (after the synthesis) and ``sketch_draw_playing.png``.
"""

from __future__ import annotations

import math
import re
import time

import nbformat
from jupyterlab_page import (
    CHROMIUM,
    CHROMIUM_ARGS,
    VIEWPORT,
    drag,
    error_outputs,
    open_notebook,
    require_browser,
    run_all_cells,
    save_screenshot,
)

NOTEBOOK = "sketch_in_the_browser.ipynb"
READY = "the pad is ready"
NOTEBOOK_RUN_S = 240          # the first kernel start on a loaded machine
SYNTHESIS_S = 300             # a synthesis on a loaded CI machine, reduced numpy kernels
MOVES = 40
#: The pad's axes in its figure (SketchFigure): centre and a radius that stay inside it, as
#: fractions of the canvas's width and height from its top left corner.
CENTRE = (0.53, 0.5)
RADII = (0.2, 0.13)


def _notebook():
    cells = [nbformat.v4.new_code_cell("import linkage_lab as ll\n\npad = ll.sketch()\npad"),
             nbformat.v4.new_code_cell(f"print({READY!r}, pad.backend)")]
    return nbformat.v4.new_notebook(cells=cells, metadata={"kernelspec": {
        "name": "python3", "display_name": "Python 3", "language": "python"}})


def _stroke(box):
    """An ellipse-like stroke of MOVES + 1 points (a wobble on it, as a hand draws), page pixels."""
    cx, cy = box["x"] + CENTRE[0] * box["width"], box["y"] + CENTRE[1] * box["height"]
    rx, ry = RADII[0] * box["width"], RADII[1] * box["width"]
    angles = [2 * math.pi * k / MOVES for k in range(MOVES + 1)]
    return [(cx + rx * math.cos(a) + 4 * math.sin(3 * a), cy + ry * math.sin(a)) for a in angles]


def test_a_curve_drawn_with_the_mouse_gets_its_linkage(request, tmp_path):
    require_browser()                     # before any fixture starts a server
    from playwright.sync_api import sync_playwright

    warm = request.getfixturevalue("warm_synthesis")
    jupyterlab = request.getfixturevalue("jupyterlab")
    nbformat.write(_notebook(), jupyterlab["root"] / NOTEBOOK)
    page_errors = []
    started = time.monotonic()
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport=VIEWPORT)
            page.on("pageerror", lambda error: page_errors.append(str(error)))
            open_notebook(page, jupyterlab, NOTEBOOK)
            run_all_cells(page)
            page.get_by_text(f"{READY} ipympl").wait_for(timeout=NOTEBOOK_RUN_S * 1000)
            pad = page.locator(".jp-OutputArea-output", has=page.locator(".jupyter-matplotlib-canvas-div")).first
            canvas = pad.locator(".jupyter-matplotlib-canvas-div").first
            canvas.wait_for(timeout=60_000)
            status = pad.get_by_text(re.compile("press, drag and release"))
            status.wait_for(timeout=30_000)
            canvas.scroll_into_view_if_needed()
            page.wait_for_timeout(1000)             # the first picture of the figure
            before = canvas.screenshot()
            save_screenshot(page, tmp_path, "sketch_before_draw.png")

            points = _stroke(canvas.bounding_box())
            drag(page, points)

            error_text = pad.get_by_text(re.compile(r"closed curve of \d+ points: RMS error \d+\.\d+% "))
            error_text.wait_for(timeout=SYNTHESIS_S * 1000)
            n_points = int(re.search(r"of (\d+) points", error_text.text_content()).group(1))
            assert MOVES * 3 // 4 <= n_points <= MOVES + 2, f"{n_points} points reached the kernel for {MOVES} moves"
            relative = float(re.search(r"RMS error (\d+\.\d+)%", error_text.text_content()).group(1))
            assert relative < 10, f"an ellipse drawn with the mouse was fitted with a {relative}% error"
            linkage = pad.get_by_text(re.compile(r"O2 \(.*\), O4 \(.*\); r2 \d.* branch [+-]1"))
            linkage.wait_for(timeout=10_000)
            page.wait_for_timeout(1500)             # the canvas's redraw after the synthesis
            drawn = canvas.screenshot()
            assert drawn != before
            save_screenshot(page, tmp_path, "sketch_draw_result.png")

            # Play turns the crank: the canvas keeps changing
            pad.locator(".widget-play button:visible").first.click()
            page.wait_for_timeout(2500)
            playing = canvas.screenshot()
            save_screenshot(page, tmp_path, "sketch_draw_playing.png")
            pad.locator(".widget-play button:visible").last.click()          # stop
            assert playing != drawn

            errors = error_outputs(page)
            assert not errors, f"error output in the notebook: {errors}"
        except Exception:
            save_screenshot(page, tmp_path, "sketch_failure.png")
            print(f"screenshot of the failure in {tmp_path}; the server log:\n{jupyterlab['log'].read_text()[-3000:]}")
            raise
        finally:
            browser.close()
    print(f"browser part: {time.monotonic() - started:.1f} s (synthesis warm-up before it: {warm:.1f} s); "
          f"screenshots in {tmp_path}")
    widget_errors = [e for e in page_errors if "widget" in e.lower() or "matplotlib" in e.lower()]
    assert not widget_errors, f"JavaScript errors from the widgets: {widget_errors}"
