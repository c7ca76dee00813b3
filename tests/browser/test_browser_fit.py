"""The pad and the explorer follow the notebook's width; projector mode enlarges the widgets' text.

Writes a notebook that shows ``ll.sketch()``, ``ll.sketch(projector=True)``,
``ll.explore(projector=True)`` and, under ``%matplotlib widget``, ``ll.explore()`` on ipympl's
canvas; opens it in JupyterLab with the file browser open (see jupyterlab_page.py) and checks:

* at 1280 x 720 the pad's canvas and its controls are side by side and both wholly in view;
  in a 1600 x 1000 window the canvas is wider, and the explorer's ipympl canvas is as wide as
  its output (both measured in the page);
* a stroke drawn after that resize lands under the mouse: every point the kernel got, put
  back through the figure's transform, lies within 1.5 px of a point the mouse went through;
* in projector mode the widgets' text (buttons, slider readouts, labels, status lines) is
  larger than in normal mode, and at 1280 x 720 no element's text in the projector's pad and
  explorer is wider than its box, and the projector's pad, canvas and controls, is all in view.

Screenshots (in tmp_path, and in ``$LINKAGE_LAB_SCREENSHOTS`` when set): ``fit_720_pad.png``,
``fit_1600_pad.png``, ``fit_1600_pad_drawn.png``, ``fit_1600_explorer_ipympl.png``,
``projector_mode_720_pad.png`` and ``projector_mode_720_explorer.png``.
"""

from __future__ import annotations

import json
import math
import re

import nbformat
import pytest
from jupyterlab_page import (
    CHROMIUM,
    CHROMIUM_ARGS,
    CUT_TEXT,
    IN_KERNEL,
    drag,
    error_outputs,
    open_notebook,
    require_browser,
    run_all_cells,
    save_screenshot,
)

#: One notebook per test (a notebook reopened gets the kernel it had, with %matplotlib widget on).
NOTEBOOKS = ("fit_in_the_browser.ipynb", "projector_mode_in_the_browser.ipynb")
READY = "all four are ready"
NOTEBOOK_RUN_S = 240
SYNTHESIS_S = 300
SMALL, LARGE = {"width": 1280, "height": 720}, {"width": 1600, "height": 1000}
#: How far (px) a point the kernel got may lie from the mouse's path.
LANDING_PX = 1.5
#: The font size (px) of every visible widget text in an output, keyed by the kind of element.
FONT_SIZES = """(root) => {
    const sizes = {};
    for (const [kind, selector] of [['button', 'button'], ['readout', '.widget-readout'],
                                    ['label', '.widget-label, label'], ['html', '.widget-html-content']]) {
        sizes[kind] = [...root.querySelectorAll(selector)]
            .filter(el => el.offsetParent !== null && el.textContent.trim())
            .map(el => parseFloat(getComputedStyle(el).fontSize));
    }
    return sizes;
}"""


def _notebook():
    cells = [nbformat.v4.new_code_cell("import linkage_lab as ll\n\npad = ll.sketch()\npad"),
             nbformat.v4.new_code_cell("big = ll.sketch(projector=True)\nbig"),
             nbformat.v4.new_code_cell("ex = ll.explore(projector=True)\nex"),
             nbformat.v4.new_code_cell("%matplotlib widget\nwide = ll.explore()\nwide"),
             nbformat.v4.new_code_cell(f"print({READY!r}, pad.backend, wide.backend)")]
    return nbformat.v4.new_notebook(cells=cells, metadata={"kernelspec": {
        "name": "python3", "display_name": "Python 3", "language": "python"}})


def _run_notebook(browser, jupyterlab, name):
    """Write the notebook as ``name``, open it at 1280 x 720 with the file browser open, run it; the page."""
    nbformat.write(_notebook(), jupyterlab["root"] / name)
    page = browser.new_page(viewport=SMALL)
    open_notebook(page, jupyterlab, name)
    page.evaluate("() => window.jupyterapp.commands.execute('filebrowser:activate')")
    run_all_cells(page)
    page.get_by_text(f"{READY} ipympl ipympl").wait_for(timeout=NOTEBOOK_RUN_S * 1000)
    return page


def _in_kernel(page, code):
    return page.evaluate(IN_KERNEL, code)


def _follow_size(page, name):
    """The size the canvas of ``name`` (a pad or explorer in the kernel) was last given, or None."""
    return json.loads(_in_kernel(page, f"import json; print(json.dumps({name}.follow.size))"))


def _wait_for_size(page, name, canvas, differs_from=None, timeout_s=30):
    """Wait until the kernel has resized ``name``'s canvas (to other than ``differs_from``) and the page shows it."""
    for _ in range(timeout_s * 4):
        size = _follow_size(page, name)
        if size and size != differs_from and abs(canvas.bounding_box()["width"] - size[0]) <= 1:
            return size
        page.wait_for_timeout(250)
    pytest.fail(f"{name}'s canvas never took the notebook's width (last size {size}, "
                f"on the page {canvas.bounding_box()})")


def _arc(box):
    """An open arc of 31 points inside the pad's axes, page pixels."""
    cx, cy, r = box["x"] + 0.55 * box["width"], box["y"] + 0.55 * box["height"], 0.25 * box["width"]
    return [(cx + r * math.cos(a), cy - r * math.sin(a)) for a in (0.2 + 2.8 * k / 30 for k in range(31))]


def _outputs(page):
    pads = page.locator(".jp-OutputArea-output", has=page.locator(".jupyter-matplotlib-canvas-div"))
    return pads.nth(0), pads.nth(1), pads.nth(2)


def test_the_canvases_follow_the_notebooks_width_and_the_mouse_lands_where_it_points(request, tmp_path):
    require_browser()
    from playwright.sync_api import sync_playwright

    request.getfixturevalue("warm_synthesis")
    jupyterlab = request.getfixturevalue("jupyterlab")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = _run_notebook(browser, jupyterlab, NOTEBOOKS[0])
            pad, _, wide = _outputs(page)
            canvas = pad.locator(".jupyter-matplotlib-canvas-div").first
            controls = pad.locator(".widget-vbox", has=page.get_by_role("button", name="undo")).last
            small = _wait_for_size(page, "pad", canvas)
            pad.evaluate("el => el.scrollIntoView({block: 'start'})")
            page.wait_for_timeout(800)
            save_screenshot(page, tmp_path, "fit_720_pad.png")
            box, column = canvas.bounding_box(), controls.bounding_box()
            assert page.locator(".jp-FileBrowser").first.is_visible()
            assert column["x"] >= box["x"] + box["width"] - 1, f"the controls are not beside the canvas: {column}"
            for name, b in (("canvas", box), ("controls", column)):
                assert b["y"] >= 0 and b["y"] + b["height"] <= SMALL["height"], f"the pad's {name} is not in view: {b}"
                assert b["x"] + b["width"] <= SMALL["width"], f"the pad's {name} is cut on the right: {b}"

            page.set_viewport_size(LARGE)
            large = _wait_for_size(page, "pad", canvas, differs_from=small)
            assert large[0] > small[0] + 50, f"the canvas did not widen with the window: {small} -> {large}"
            pad.evaluate("el => el.scrollIntoView({block: 'start'})")
            page.wait_for_timeout(800)
            save_screenshot(page, tmp_path, "fit_1600_pad.png")

            box = canvas.bounding_box()
            mouse = _arc(box)
            drag(page, mouse)
            pad.get_by_text(re.compile(r"closed curve of \d+ points|cannot|open")).first.wait_for(
                timeout=SYNTHESIS_S * 1000)
            landed = json.loads(_in_kernel(page, (
                "import json, numpy as np\nz = pad.state.strokes[-1].points\nf = pad.view.figure\n"
                "xy = pad.view.ax.transData.transform(np.column_stack([z.real, z.imag]))\n"
                "print(json.dumps((xy / f.canvas.device_pixel_ratio).tolist() + "
                "[[f.bbox.height / f.canvas.device_pixel_ratio]]))")))
            height = landed.pop()[0]
            page_points = [(box["x"] + x, box["y"] + height - y) for x, y in landed]
            miss = max(min(math.dist(q, m) for m in mouse) for q in page_points)
            page.wait_for_timeout(1000)
            save_screenshot(page, tmp_path, "fit_1600_pad_drawn.png")
            assert len(page_points) >= 20 and miss <= LANDING_PX, \
                f"a point of the stroke landed {miss:.1f} px from the mouse's path ({len(page_points)} points)"

            wide_canvas = wide.locator(".jupyter-matplotlib-canvas-div").first
            wide_size = _wait_for_size(page, "wide", wide_canvas)
            wide.scroll_into_view_if_needed()
            page.wait_for_timeout(800)
            save_screenshot(page, tmp_path, "fit_1600_explorer_ipympl.png")
            output_width = wide.evaluate("el => el.getBoundingClientRect().width")
            assert abs(wide_size[0] - output_width) <= 24, \
                f"the explorer's canvas is {wide_size[0]} px wide in an output {output_width:.0f} px wide"
            errors = error_outputs(page)
            assert not errors, f"error output in the notebook: {errors}"
        except Exception:
            save_screenshot(page, tmp_path, "fit_failure.png")
            print(f"screenshot of the failure in {tmp_path}; the server log:\n{jupyterlab['log'].read_text()[-3000:]}")
            raise
        finally:
            browser.close()
    print(f"pad canvas {small} px at 1280 x 720, {large} at 1600 x 1000; the stroke's points within {miss:.2f} px "
          f"of the mouse; the explorer's ipympl canvas {wide_size} in an output {output_width:.0f} px wide")


def test_projector_mode_enlarges_the_widgets_text_and_cuts_none(request, tmp_path):
    require_browser()
    from playwright.sync_api import sync_playwright

    jupyterlab = request.getfixturevalue("jupyterlab")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = _run_notebook(browser, jupyterlab, NOTEBOOKS[1])
            pad, big, _ = _outputs(page)
            explorer = page.locator(".jp-OutputArea-output", has=page.locator("img.widget-image")).first
            _wait_for_size(page, "big", big.locator(".jupyter-matplotlib-canvas-div").first)
            normal, projector = pad.evaluate(FONT_SIZES), big.evaluate(FONT_SIZES)
            for kind in ("button", "label", "html"):
                assert normal[kind] and projector[kind], f"no {kind} found: {normal}, {projector}"
                assert min(projector[kind]) > max(normal[kind]), \
                    f"the projector's {kind} text is not larger: {projector[kind]} against {normal[kind]}"
            readouts = explorer.evaluate(FONT_SIZES)["readout"]
            assert readouts and min(readouts) > max(normal["label"]), f"the explorer's readouts: {readouts}"
            for name, output in (("pad", big), ("explorer", explorer)):
                output.evaluate("el => el.scrollIntoView({block: 'start'})")
                page.wait_for_timeout(800)
                save_screenshot(page, tmp_path, f"projector_mode_720_{name}.png")
                cut = output.evaluate(CUT_TEXT)
                assert not cut, f"text cut in the projector's {name} at 1280 x 720: {cut}"
                if name == "pad":
                    column = big.locator(".widget-vbox", has=page.get_by_role("button", name="undo")).last
                    for part in (big.locator(".jupyter-matplotlib-canvas-div").first, column):
                        b = part.bounding_box()
                        assert b["y"] >= 0 and b["y"] + b["height"] <= SMALL["height"], f"not all in view: {b}"
            errors = error_outputs(page)
            assert not errors, f"error output in the notebook: {errors}"
        except Exception:
            save_screenshot(page, tmp_path, "projector_mode_failure.png")
            print(f"screenshot of the failure in {tmp_path}; the server log:\n{jupyterlab['log'].read_text()[-3000:]}")
            raise
        finally:
            browser.close()
    print(f"widget text, normal -> projector: buttons {max(normal['button'])} -> {min(projector['button'])} px, "
          f"labels {max(normal['label'])} -> {min(projector['label'])} px; explorer readouts {min(readouts)} px")
