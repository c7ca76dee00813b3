"""What the real-browser tests share: JupyterLab on loopback, Debian's Chromium, playwright.

The fixtures in ``conftest.py`` start one JupyterLab server (127.0.0.1, a token, its own
settings) for the session; each test copies the notebook it opens into the server's folder
(the committed notebooks are never touched), opens it in headless Chromium and runs all
cells. The functions here do the steps every test takes.

The tests need ``/usr/bin/chromium`` (``.ci/install_browser.sh``), ``playwright`` and
``jupyterlab`` (environment.txt). Without them a test is skipped, unless the environment
variable ``CI`` is set: in CI it must run, so it fails instead.

When the environment variable ``LINKAGE_LAB_SCREENSHOTS`` names a folder, every screenshot a
test takes is also saved there (they are always in the test's tmp_path).
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import shutil
import socket
import urllib.request
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
VIEWPORT = {"width": 1400, "height": 1000}
#: JupyterLab user settings for the tests: no news or update checks (no network, no pop-ups),
#: every cell kept in the page (windowing off), so that outputs can be inspected, and the
#: notebook's own kernel started without asking.
LAB_SETTINGS = {
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {"fetchNews": "false",
                                                                        "checkForUpdates": False},
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none",
                                                                    "autoStartDefaultKernel": True},
}
#: Where screenshots are kept besides tmp_path.
SCREENSHOTS_VARIABLE = "LINKAGE_LAB_SCREENSHOTS"


def in_ci():
    """Whether the environment variable ``CI`` is set to something true."""
    return os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")


def missing_requirements():
    """What a browser test needs and this machine lacks, in words."""
    missing = []
    if not os.access(CHROMIUM, os.X_OK):
        missing.append(f"Debian's chromium at {CHROMIUM} (install it with .ci/install_browser.sh)")
    for module, how in (("playwright", "playwright's Python package (pip install -r environment.txt)"),
                        ("jupyterlab", "jupyterlab (pip install -r environment.txt)")):
        if importlib.util.find_spec(module) is None:
            missing.append(how)
    return missing


def require_browser():
    """Skip without chromium or playwright; but in CI fail: there the tests must run."""
    missing = missing_requirements()
    if missing:
        message = "the real-browser test needs " + " and ".join(missing)
        if in_ci():
            pytest.fail(message + ". CI is set, so this test must run rather than be skipped.", pytrace=False)
        pytest.skip(message)


def free_port():
    """A TCP port on 127.0.0.1 that nothing listens on."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def api(base, token, path, method="GET"):
    """One call of the Jupyter server's REST API; the JSON answer."""
    request = urllib.request.Request(f"{base}{path}", method=method,
                                     headers={"Authorization": f"token {token}"})
    with urllib.request.urlopen(request, timeout=5) as response:
        body = response.read()
    return json.loads(body) if body else None


def save_screenshot(page, tmp_path, name, *, element=None):
    """A screenshot of the page (or of one element) in tmp_path, and in $LINKAGE_LAB_SCREENSHOTS if set."""
    path = tmp_path / name
    (element or page).screenshot(path=str(path))
    keep = os.environ.get(SCREENSHOTS_VARIABLE)
    if keep:
        Path(keep).mkdir(parents=True, exist_ok=True)
        shutil.copy(path, Path(keep) / name)
    return path


#: Every element of an output whose text is cut: [description, text, scrollWidth, clientWidth].
CUT_TEXT = """(root) => {
    const cut = [];
    for (const el of root.querySelectorAll('.widget-readout, button, .widget-label, label, .widget-html-content')) {
        if (el.offsetParent === null || !el.textContent.trim()) continue;
        if (el.scrollWidth > el.clientWidth + 1) cut.push([el.className, el.textContent.trim(), el.scrollWidth,
                                                          el.clientWidth]);
    }
    return cut;
}"""
#: Run code in the notebook's kernel; resolves to what it printed.
IN_KERNEL = """(code) => new Promise((resolve, reject) => {
    const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
    const future = kernel.requestExecute({code});
    let out = '';
    future.onIOPub = (msg) => {
        if (msg.header.msg_type === 'stream') out += msg.content.text;
        if (msg.header.msg_type === 'error') reject(msg.content.evalue);
    };
    future.done.then(() => resolve(out));
})"""


#: True once the notebook in front has a kernel that is connected and idle (the server exposes
#: the JupyterLab application as ``window.jupyterapp``). Cells run before that may never run.
KERNEL_READY = """() => {
    const panel = window.jupyterapp && window.jupyterapp.shell.currentWidget;
    const context = panel && panel.sessionContext;
    const kernel = context && context.session && context.session.kernel;
    return Boolean(kernel) && kernel.connectionStatus === 'connected' && kernel.status === 'idle';
}"""


def open_notebook(page, jupyterlab, name, timeout_s=120):
    """Open notebook ``name`` of the server's folder in a fresh workspace; wait for its cells and its kernel."""
    page.goto(f"{jupyterlab['base']}/lab/tree/{name}?reset&token={jupyterlab['token']}")
    page.locator(".jp-NotebookPanel .jp-Cell").first.wait_for(timeout=90_000)
    accept_kernel_dialog(page)
    page.wait_for_function(KERNEL_READY, timeout=timeout_s * 1000)


def accept_kernel_dialog(page, wait_ms=3000):
    """If JupyterLab asks which kernel to start, take the notebook's own (the default button)."""
    dialog = page.locator(".jp-Dialog", has_text="Select Kernel")
    try:
        dialog.wait_for(timeout=wait_ms)
    except Exception:
        return
    dialog.locator(".jp-Dialog-button.jp-mod-accept").click()
    dialog.wait_for(state="detached", timeout=10_000)


def run_all_cells(page):
    """Run > Run All Cells."""
    page.locator(".lm-MenuBar-item", has_text=re.compile(r"^Run$")).click()
    page.locator(".lm-Menu-itemLabel", has_text=re.compile(r"^Run All Cells$")).click()


def error_outputs(page):
    """Every output of the notebook that shows a traceback or an error, and widgets that failed."""
    stderr = page.locator('.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]')
    errors = [text for text in stderr.all_text_contents() if "Traceback" in text or "Error" in text]
    errors += [text for text in page.locator(".jp-OutputArea-output").all_text_contents()
               if re.search(r"\bTraceback\b|Error\b", text)]
    if page.get_by_text("Error displaying widget").count():
        errors.append("Error displaying widget")
    return errors


def drag(page, points, pause_ms=25):
    """Press the mouse at the first of ``points`` (page pixels), move through the others, release at the last."""
    page.mouse.move(*points[0])
    page.mouse.down()
    for x, y in points[1:]:
        page.mouse.move(x, y)
        page.wait_for_timeout(pause_ms)
    page.mouse.up()
