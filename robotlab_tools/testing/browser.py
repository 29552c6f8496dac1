"""A Jupyter server on 127.0.0.1 and headless Chromium driven by Playwright, for the browser
tests (tests/system/test_browser.py) and the browser latency benchmark (benchmarks/run.py
--browser).

    with lab_server(tmp) as url, chromium(tmp / "profile") as context:
        page = context.new_page()
        panel = open_and_run(page, url, "02-forward-kinematics.ipynb")

The server works on a copy of notebooks/ in ``tmp``, with the course's server settings
(jupyter-config/, as `course.py lab`) and its own Lab settings (no news, every cell in the DOM)
and workspaces, so nothing of the user's JupyterLab is read or changed.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path

from robotlab_tools import ROOT

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync"]
TOKEN = "robotlab-browser"
FRONTENDS = {"jupyterlab": "lab/tree", "notebook7": "notebooks"}
SETTINGS = {  # JupyterLab settings of the server: no news popup; every cell in the DOM
    "apputils-extension/notification": {"fetchNews": "false", "checkForUpdates": False},
    "notebook-extension/tracker": {"windowingMode": "none"},
}


def require_chromium():
    """For a browser test module: Playwright's sync API, or the module skipped where no Chromium
    is installed; under CI (CI=true) a missing Chromium fails instead."""
    import pytest

    if CHROMIUM is None:
        if os.environ.get("CI"):
            pytest.fail("CI needs Chromium for the browser tests (apt-get install chromium)",
                        pytrace=False)
        pytest.skip("no Chromium on this machine: the browser tests are skipped (they run in "
                    "CI)", allow_module_level=True)
    return pytest.importorskip("playwright.sync_api")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_until_serving(url: str, server: subprocess.Popen, timeout: float = 90) -> None:
    """Poll ``url`` until it answers; raise if the server exits or ``timeout`` seconds pass."""
    deadline = time.monotonic() + timeout
    while True:
        if server.poll() is not None:
            errors = server.stderr.read()[-2000:] if server.stderr else ""
            raise AssertionError(f"the server exited with status {server.returncode}\n{errors}")
        try:
            urllib.request.urlopen(url, timeout=1)
            return
        except OSError:
            if time.monotonic() > deadline:
                raise AssertionError(f"no answer from {url} within {timeout:.0f} s") from None
            time.sleep(0.3)


@contextlib.contextmanager
def lab_server(work: Path, folder: Path | None = None) -> Iterator[str]:
    """JupyterLab on a copy of notebooks/ in ``work`` (or on ``folder``, started in it: e.g. a
    course folder, for nbgrader's formgrader); yields its base URL."""
    if folder is None:
        folder = work / "notebooks"
        shutil.copytree(ROOT / "notebooks", folder)
    for name, values in SETTINGS.items():
        path = work / "settings" / "@jupyterlab" / f"{name}.jupyterlab-settings"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(values))
    port = free_port()
    env = dict(os.environ, JUPYTERLAB_SETTINGS_DIR=str(work / "settings"),
               JUPYTERLAB_WORKSPACES_DIR=str(work / "workspaces"), JUPYTER_PLATFORM_DIRS="1",
               JUPYTER_CONFIG_PATH=str(ROOT / "jupyter-config"))  # as `course.py lab` does
    server = subprocess.Popen(
        [sys.executable, "-m", "jupyter", "lab", "--no-browser", "--allow-root",
         f"--port={port}", "--ip=127.0.0.1", f"--IdentityProvider.token={TOKEN}",
         f"--ServerApp.root_dir={folder}", "--expose-app-in-browser",
         "--JupyterNotebookApp.expose_app_in_browser=True"],
        cwd=folder, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    try:
        wait_until_serving(f"{url}/api/status?token={TOKEN}", server)
        yield url
    finally:
        server.terminate()
        server.wait(timeout=20)


@contextlib.contextmanager
def chromium(profile: Path, width: int = 1400, height: int = 1000):
    """A headless Debian Chromium (Playwright's own browsers are never downloaded)."""
    from playwright.sync_api import sync_playwright

    if CHROMIUM is None:
        raise RuntimeError("no Chromium on this machine (apt-get install chromium)")
    with sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            str(profile), executable_path=CHROMIUM, headless=True, args=CHROMIUM_FLAGS,
            viewport={"width": width, "height": height})
        try:
            yield context
        finally:
            context.close()


def open_and_run(page, url: str, notebook: str, frontend: str = "jupyterlab"):
    """Open a notebook in JupyterLab or Notebook 7 and run all its cells; return its panel."""
    page.goto(f"{url}/{FRONTENDS[frontend]}/{notebook}?token={TOKEN}")
    current = "window.jupyterapp.shell.currentWidget"
    page.wait_for_function(
        f"(path) => window.jupyterapp && {current} && {current}.context"
        f" && {current}.context.path === path && {current}.sessionContext.session"
        f" && {current}.sessionContext.session.kernel"
        f" && {current}.sessionContext.session.kernel.status === 'idle'",
        arg=notebook, timeout=90_000)
    # The command resolves when the cells have run; False if one of them failed.
    ran = page.evaluate("async () => await window.jupyterapp.commands.execute("
                        "'notebook:run-all-cells')")
    assert ran is not False, f"{notebook}: a cell failed when run in the browser"
    page.wait_for_function(f"() => {current}.sessionContext.session.kernel.status === 'idle'",
                           timeout=180_000)
    return page.locator(".jp-NotebookPanel:visible")


def slider(panel, label: str):
    """The ipywidgets slider row whose label contains ``label``, scrolled into view."""
    row = panel.locator(".widget-hslider", has=panel.page.locator(".widget-label",
                                                                  has_text=label)).first
    row.scroll_into_view_if_needed()
    return row
