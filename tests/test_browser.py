"""In a real browser: a Jupyter server on 127.0.0.1, headless Chromium driven by Playwright.

Opens chapter notebooks in JupyterLab (and the FK notebook in Notebook 7 too), runs them,
moves a joint slider of ``teach`` and the target of the IK explorer, and checks that the drawn
arm and the displayed numbers changed to the values robotlab's FK and IK give. Screenshots go
to ``tests/browser-artifacts/`` (on failure too). Skips where no Chromium is installed, except
under CI (CI=true), where it must run.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from servers import free_port, wait_until_serving

import robotlab as rl

ROOT = Path(__file__).resolve().parent.parent
ARTIFACTS = ROOT / "tests" / "browser-artifacts"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync"]
TOKEN = "robotlab-browser-test"

if CHROMIUM is None:
    if os.environ.get("CI"):
        pytest.fail("CI needs Chromium for the browser tests (apt-get install chromium)",
                    pytrace=False)
    pytest.skip("no Chromium on this machine: the browser tests are skipped (they run in CI)",
                allow_module_level=True)

playwright_api = pytest.importorskip("playwright.sync_api")
expect = playwright_api.expect


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """A JupyterLab server on a copy of the notebooks; yields its base URL."""
    work = tmp_path_factory.mktemp("lab")
    shutil.copytree(ROOT / "notebooks", work / "notebooks")
    settings = work / "settings" / "@jupyterlab" / "apputils-extension"
    settings.mkdir(parents=True)
    (settings / "notification.jupyterlab-settings").write_text(
        json.dumps({"fetchNews": "false", "checkForUpdates": False}))
    notebook_settings = work / "settings" / "@jupyterlab" / "notebook-extension"
    notebook_settings.mkdir(parents=True)  # every cell in the DOM, not only those in view
    (notebook_settings / "tracker.jupyterlab-settings").write_text(
        json.dumps({"windowingMode": "none"}))
    port = free_port()
    env = dict(os.environ, JUPYTERLAB_SETTINGS_DIR=str(work / "settings"),
               JUPYTERLAB_WORKSPACES_DIR=str(work / "workspaces"), JUPYTER_PLATFORM_DIRS="1")
    server = subprocess.Popen(
        [sys.executable, "-m", "jupyter", "lab", "--no-browser", "--allow-root",
         f"--port={port}", "--ip=127.0.0.1", f"--IdentityProvider.token={TOKEN}",
         f"--ServerApp.root_dir={work / 'notebooks'}", "--expose-app-in-browser",
         "--JupyterNotebookApp.expose_app_in_browser=True"],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    try:
        wait_until_serving(f"{url}/api/status?token={TOKEN}", server)
    except AssertionError:
        server.terminate()
        raise
    yield url
    server.terminate()
    server.wait(timeout=20)


@pytest.fixture(scope="module")
def browser_context(tmp_path_factory):
    profile = tmp_path_factory.mktemp("chromium-profile")
    with playwright_api.sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            str(profile), executable_path=CHROMIUM, headless=True, args=CHROMIUM_FLAGS,
            viewport={"width": 1400, "height": 1000})
        yield context
        context.close()


@pytest.fixture
def page(browser_context, request):
    page = browser_context.new_page()
    yield page
    ARTIFACTS.mkdir(exist_ok=True)
    failed = getattr(request.node, "rep_call", None) is not None and request.node.rep_call.failed
    page.screenshot(path=str(ARTIFACTS / f"{request.node.name}{'-FAILED' if failed else ''}.png"))
    page.close()


FRONTENDS = {"jupyterlab": "lab/tree", "notebook7": "notebooks"}


def open_and_run(page, lab: str, notebook: str, frontend: str = "jupyterlab"):
    """Open a notebook in JupyterLab or Notebook 7, run all cells (the command resolves when
    they have run)."""
    page.goto(f"{lab}/{FRONTENDS[frontend]}/{notebook}?token={TOKEN}")
    current = "window.jupyterapp.shell.currentWidget"
    page.wait_for_function(
        f"(path) => window.jupyterapp && {current} && {current}.context"
        f" && {current}.context.path === path && {current}.sessionContext.session"
        f" && {current}.sessionContext.session.kernel"
        f" && {current}.sessionContext.session.kernel.status === 'idle'",
        arg=notebook, timeout=90_000)
    ran = page.evaluate("async () => await window.jupyterapp.commands.execute("
                        "'notebook:run-all-cells')")
    assert ran is not False, f"{notebook}: a cell failed when run in the browser"
    page.wait_for_function(f"() => {current}.sessionContext.session.kernel.status === 'idle'",
                           timeout=180_000)
    return page.locator(".jp-NotebookPanel:visible")


def slider(panel, label: str):
    row = panel.locator(".widget-hslider", has=panel.page.locator(".widget-label",
                                                                  has_text=label)).first
    row.scroll_into_view_if_needed()
    return row


def drag(row, dx: float) -> float:
    """Drag the slider's handle dx pixels with the mouse; return the slider's new value."""
    box = row.locator(".noUi-handle").bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    row.page.mouse.move(x, y)
    row.page.mouse.down()
    row.page.mouse.move(x + dx, y, steps=5)
    row.page.mouse.up()
    return float(row.locator(".widget-readout").inner_text().replace("−", "-"))


def press(row, key: str, times: int):
    handle = row.locator(".noUi-handle")
    handle.focus()
    for _ in range(times):
        handle.press(key)


@pytest.mark.parametrize("frontend", sorted(FRONTENDS))
def test_teach_slider_moves_the_arm(page, lab, frontend):
    panel = open_and_run(page, lab, "02-forward-kinematics.ipynb", frontend)
    theta1 = slider(panel, "θ1 [°]")
    assert theta1.locator(".widget-readout").inner_text().strip() == "20"
    image = panel.locator(".widget-image").first
    before = image.get_attribute("src")
    # With the mouse, as a lecturer would (Notebook 7 keeps arrow keys for itself).
    value = drag(theta1, 15)
    assert value != 20
    q = np.array([np.radians(value), np.radians(50), np.radians(-40), 3.0, np.radians(60)])
    x, y = rl.report_arm().fk(q)[:2, 3]
    # expect() re-queries the locator until it matches: the HTML widget replaces its content
    # on every update, so a handle to the span taken now could go stale before the kernel
    # answers (it did on a loaded CI machine).
    expect(panel.locator(".tool-x").first).to_have_text(f"{x:.4f}", timeout=60_000)
    expect(panel.locator(".tool-y").first).to_have_text(f"{y:.4f}")
    expect(panel.locator(".drawn-xy").first).to_have_text(f"({x:.4f}, {y:.4f})")
    expect(image).not_to_have_attribute("src", before)  # the drawing was redrawn


def test_ik_explorer_follows_the_target(page, lab):
    panel = open_and_run(page, lab, "04-inverse-kinematics.ipynb")
    x_slider = slider(panel, "x [m]")
    press(x_slider, "ArrowRight", 5)  # 0.1 m a step: 5.0 -> 5.5
    arm = rl.report_arm()
    expected = [np.degrees(arm.ik_frame3(5.5, 9.0, np.radians(30), b)) for b in (1, -1)]
    text = "<br>".join(f"branch {b:+d}: θ = ({', '.join(f'{v:.2f}' for v in q)})°"
                       for b, q in zip((1, -1), expected, strict=True))
    expect(panel.locator(".ik-solutions").first).to_have_text(text.replace("<br>", ""),
                                                              timeout=60_000)
    press(x_slider, "End", 1)  # the far end of the slider: out of reach
    unreachable = panel.locator(".ik-unreachable").first
    expect(unreachable).to_be_visible(timeout=60_000)
    expect(unreachable.locator("xpath=..")).to_contain_text("from the base")
