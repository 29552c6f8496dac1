"""In a real browser: a Jupyter server on 127.0.0.1, headless Chromium driven by Playwright.

Opens chapter notebooks in JupyterLab (and the FK notebook in Notebook 7 too), runs them,
moves a joint slider of ``teach`` and the target of the IK explorer, and checks that the drawn
arm and the displayed numbers changed to the values robotlab's FK and IK give. Screenshots go
to ``tests/browser-artifacts/`` (on failure too). Skips where no Chromium is installed, except
under CI (CI=true), where it must run.
"""

from __future__ import annotations

import numpy as np
import pytest

import robotlab as rl
from robotlab.algorithms import trajectory as tr
from robotlab_tools import ROOT
from robotlab_tools.testing.browser import (
    chromium,
    lab_server,
    open_and_run,
    require_chromium,
    slider,
)

ARTIFACTS = ROOT / "tests" / "browser-artifacts"

playwright_api = require_chromium()
expect = playwright_api.expect
FRONTENDS = ("jupyterlab", "notebook7")


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """A JupyterLab server on a copy of the notebooks; yields its base URL."""
    with lab_server(tmp_path_factory.mktemp("lab")) as url:
        yield url


@pytest.fixture(scope="module")
def browser_context(tmp_path_factory):
    with chromium(tmp_path_factory.mktemp("chromium-profile")) as context:
        yield context


@pytest.fixture
def page(browser_context, request):
    page = browser_context.new_page()
    yield page
    ARTIFACTS.mkdir(exist_ok=True)
    failed = getattr(request.node, "rep_call", None) is not None and request.node.rep_call.failed
    page.screenshot(path=str(ARTIFACTS / f"{request.node.name}{'-FAILED' if failed else ''}.png"))
    page.close()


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


@pytest.mark.parametrize("frontend", FRONTENDS)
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
    expected = [np.degrees(rl.ik_frame3(arm, 5.5, 9.0, np.radians(30), b)) for b in (1, -1)]
    text = "<br>".join(f"branch {b:+d}: θ = ({', '.join(f'{v:.2f}' for v in q)})°"
                       for b, q in zip((1, -1), expected, strict=True))
    expect(panel.locator(".ik-solutions").first).to_have_text(text.replace("<br>", ""),
                                                              timeout=60_000)
    press(x_slider, "End", 1)  # the far end of the slider: out of reach
    unreachable = panel.locator(".ik-unreachable").first
    expect(unreachable).to_be_visible(timeout=60_000)
    expect(unreachable.locator("xpath=..")).to_contain_text("from the base")


def test_statics_explorer_follows_the_force(page, lab):
    panel = open_and_run(page, lab, "06-statics.ipynb")
    press(slider(panel, "fx [N]"), "ArrowRight", 4)  # 0.5 N a step: fx 0 -> 2
    arm = rl.report_arm()
    q = np.array([np.radians(20), np.radians(40), np.radians(-30), 3.0, np.radians(50)])

    def shown(loads):
        return ", ".join(f"l{i + 1} = {v + 0.0:.3f}" for i, v in enumerate(loads))

    loads = panel.locator(".joint-loads").first
    expect(loads).to_have_text(shown(rl.joint_loads(arm, q, [2, 10, 0], frame="base")),
                               timeout=60_000)
    panel.locator(".widget-toggle-buttons button", has_text="tool").first.click()
    expect(loads).to_have_text(shown(rl.joint_loads(arm, q, [2, 10, 0], frame="tool")),
                               timeout=60_000)


def test_player_plays_the_program(page, lab):
    panel = open_and_run(page, lab, "03-joint-trajectories.ipynb")
    play = panel.locator(".widget-play").first
    play.scroll_into_view_if_needed()
    sample = panel.locator(".widget-hslider", has=page.locator(".widget-label",
                                                               has_text="sample")).first
    readout = sample.locator(".widget-readout")
    toggle = play.locator("button").first  # play; while playing, the same button pauses
    toggle.click()
    expect(readout).not_to_have_text("0", timeout=60_000)
    toggle.click()
    i = int(readout.inner_text())  # the last sample played (the Play widget runs in the page)
    assert i > 0
    t = tr.report_times()
    x, y = rl.report_arm().fk(tr.report_program().positions(t)[i])[:2, 3] + 0.0
    expect(panel.locator(".player-time").first).to_have_text(f"{t[i]:.2f}", timeout=60_000)
    expect(panel.locator(".player-tool").first).to_have_text(f"({x:.4f}, {y:.4f})")
