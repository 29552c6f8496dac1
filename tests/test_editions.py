"""The lecture and reading editions in a real browser (headless Debian Chromium, Playwright).

Builds both editions as their commands do (`course.py slides`, `course.py book`) and opens
every chapter of each from file://: its mathematics typeset by MathJax (no raw TeX left in the
text), every image loaded, no console error, no request to another host; the slides advance
and show their fragments; the book has its navigation, search, glossary, live links and the
assignments without solutions. Then one chapter with a widget is presented with RISE in
JupyterLab and a slider of its widget moved. Screenshots go to tests/browser-artifacts/.
Skips where no Chromium is installed, except under CI (CI=true), where it must run.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import nbformat
import numpy as np
import pytest

import robotlab as rl
from robotlab_tools import slides
from robotlab_tools.jupyter_browser import (
    chromium,
    lab_server,
    open_and_run,
    require_chromium,
    slider,
)

ROOT = Path(__file__).resolve().parent.parent

ARTIFACTS = ROOT / "tests" / "browser-artifacts"
CHAPTERS = slides.chapters()
ASSIGNMENTS = sorted(p.name for p in (ROOT / "course" / "source").iterdir() if p.is_dir())

playwright_api = require_chromium()
expect = playwright_api.expect

# Text of the page outside code, MathJax's output and hidden speaker notes: raw TeX left there
# means MathJax did not typeset it.
VISIBLE_TEXT = """() => {
  const skip = 'pre, code, script, style, textarea, mjx-container, .highlight, aside.notes';
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  const parts = [];
  while (walker.nextNode()) {
    const node = walker.currentNode;
    if (!node.parentElement.closest(skip)) parts.push(node.textContent);
  }
  return parts.join(' ');
}"""
RAW_TEX = re.compile(r"\$|\\[()\[\]]|\\(begin|frac|theta|displaystyle|left|right|mathrm|cdot)\b")


def has_math(path: Path) -> bool:
    """Whether the notebook has anything for MathJax: $ or \\( in Markdown, or LaTeX output."""
    nb = nbformat.read(path, as_version=4)
    return any(("$" in c.source or "\\(" in c.source) if c.cell_type == "markdown" else
               any("text/latex" in o.get("data", {}) for o in c.get("outputs", []))
               for c in nb.cells)


def build(command: str, out: Path) -> Path:
    result = subprocess.run([sys.executable, str(ROOT / "course.py"), command, str(out)],
                            capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 0, f"course.py {command} failed:\n{result.stdout}\n" \
                                   f"{result.stderr}"
    return out


@pytest.fixture(scope="module")
def slides_dir(tmp_path_factory):
    return build("slides", tmp_path_factory.mktemp("editions") / "slides")


@pytest.fixture(scope="module")
def book_dir(tmp_path_factory):
    return build("book", tmp_path_factory.mktemp("editions") / "book")


@pytest.fixture(scope="module")
def browser_context(tmp_path_factory):
    with chromium(tmp_path_factory.mktemp("chromium-profile")) as context:
        yield context


class Watched:
    """A page whose console errors and requests are recorded."""

    def __init__(self, context):
        self.page = context.new_page()
        self.errors: list[str] = []
        self.requests: list[str] = []
        self.page.on("console", lambda m: m.type == "error" and self.errors.append(m.text))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.on("requestfailed", lambda r: self.errors.append(f"failed: {r.url}"))
        self.page.on("request", lambda r: self.requests.append(r.url))

    def open(self, path: Path) -> None:
        self.page.goto(path.as_uri(), wait_until="load")
        if self.page.locator("script[src*=mathjax]").count():  # Sphinx adds it where needed
            self.page.wait_for_function("() => window.MathJax && MathJax.startup"
                                        " && MathJax.startup.promise", timeout=30_000)
            self.page.evaluate("() => MathJax.startup.promise")

    def check(self, name: str, math: bool) -> None:
        """Typeset mathematics, loaded images, no console error, nothing from another host."""
        page = self.page
        raw = RAW_TEX.findall(page.evaluate(VISIBLE_TEXT))
        assert not raw, f"{name}: raw TeX left in the text: {raw[:5]}"
        if math:
            assert page.locator("mjx-container").count() > 0, f"{name}: no typeset mathematics"
        broken = page.evaluate("() => Array.from(document.images).filter(i => !i.complete ||"
                               " i.naturalWidth === 0).map(i => i.src.slice(0, 80))")
        assert not broken, f"{name}: images that did not load: {broken}"
        assert not self.errors, f"{name}: console errors: {self.errors}"
        foreign = [u for u in self.requests if not u.startswith(("file://", "data:", "blob:",
                                                                  "about:"))]
        assert not foreign, f"{name}: requests to other hosts: {foreign}"

    def screenshot(self, name: str) -> None:
        ARTIFACTS.mkdir(exist_ok=True)
        self.page.screenshot(path=str(ARTIFACTS / f"{name}.png"))


@pytest.fixture
def watched(browser_context):
    watched = Watched(browser_context)
    yield watched
    watched.page.close()


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_slides_render_and_advance(watched, slides_dir, chapter):
    watched.open(slides_dir / f"{chapter.stem}.slides.html")
    page = watched.page
    shown = slides.outline(nbformat.read(chapter, as_version=4))
    assert page.evaluate("() => Reveal.getTotalSlides()") == len(shown)
    watched.screenshot(f"editions-slides-{chapter.stem}")
    watched.check(f"{chapter.stem} slides", has_math(chapter))
    where = "() => JSON.stringify(Reveal.getIndices())"
    if len(shown) > 1:  # the next slide: a key press advances
        before = page.evaluate(where)
        page.keyboard.press("ArrowDown" if shown[1].kind == "subslide" else "ArrowRight")
        assert page.evaluate(where) != before
    first = next((i for i, s in enumerate(shown) if s.fragments), None)
    if first is not None:  # go to the first slide with fragments, all hidden (coming back to
        # a slide shows its fragments), and step through one
        page.evaluate(f"() => {{ const i = Reveal.getIndices(Reveal.getSlides()[{first}]);"
                      " Reveal.slide(i.h, i.v); Reveal.navigateFragment(-1); }")
        visible = "() => Reveal.getCurrentSlide().querySelectorAll('.fragment.visible').length"
        assert page.evaluate(visible) == 0
        page.keyboard.press("Space")
        assert page.evaluate(visible) == 1
        watched.screenshot(f"editions-slides-{chapter.stem}-fragment")


def test_slides_carry_speaker_notes(slides_dir):
    html = (slides_dir / "00-start-here.slides.html").read_text(encoding="utf-8")
    assert '<aside class="notes">' in html and "Ask the class" in html


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_book_chapter_renders(watched, book_dir, chapter):
    watched.open(book_dir / f"{chapter.stem}.html")
    page = watched.page
    watched.screenshot(f"editions-book-{chapter.stem}")
    watched.check(f"{chapter.stem} in the book", has_math(chapter))
    nav = page.locator("nav.bd-docs-nav a")  # every chapter and assignment in the navigation
    hrefs = [nav.nth(i).get_attribute("href") for i in range(nav.count())]
    for other in CHAPTERS:  # the page itself is linked as "#"
        assert other == chapter or any(h.endswith(f"{other.stem}.html") for h in hrefs), \
            f"{chapter.stem}: no link to {other.stem}"
    live = page.locator("a", has_text="open this chapter in JupyterLab")
    assert live.get_attribute("href") == f"http://localhost:8888/lab/tree/{chapter.name}"


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_book_assignments_have_no_solutions(watched, book_dir, assignment):
    watched.open(book_dir / "assignments" / f"{assignment}.html")
    watched.check(f"assignment {assignment}", math=False)
    text = watched.page.locator("article").inner_text()
    assert "YOUR CODE HERE" in text
    for marker in ("BEGIN SOLUTION", "END SOLUTION", "BEGIN HIDDEN TESTS"):
        assert marker not in text


def test_book_search_and_glossary(watched, book_dir):
    watched.open(book_dir / "glossary.html")
    watched.check("glossary", math=False)
    expect(watched.page.locator("table td", has_text="odwrotne zadanie kinematyki")) \
        .to_have_count(1)
    watched.page.goto((book_dir / "search.html").as_uri() + "?q=Jacobian")
    results = watched.page.locator("#search-results li")
    expect(results.first).to_be_visible(timeout=30_000)
    assert results.count() >= 2
    watched.screenshot("editions-book-search")


def teach_cell(nb) -> int:
    return next(i for i, c in enumerate(nb.cells) if "widgets.teach(" in c.source)


# jupyterlab-rise 0.43.1 (the latest) is a separate app built on JupyterLab 4.3's packages; the
# widget manager of ipywidgets 8.1.9 (jupyterlab_widgets 3.0.17, built for Lab 4.6) needs the
# shared module @jupyterlab/console, which that app does not provide, so its widgets fall back
# to their stored picture (upstream: jupyterlab-contrib/rise issues 119 and 126).
RISE_WIDGETS_BROKEN = "@jupyterlab/console doesn't exist in shared scope"


def test_rise_slideshow_of_a_chapter_with_a_widget(browser_context, tmp_path):
    """02 in JupyterLab, run, then RISE's slideshow command on the teach slide: the slide shows,
    its cell runs on Lab's kernel, and (where RISE can host ipywidgets) a slider moves the arm."""
    chapter = "02-forward-kinematics.ipynb"
    with lab_server(tmp_path) as url:
        # The chapter as slides (cells without a decision take the default), without its
        # twin: the server's jupytext would otherwise refuse a notebook newer than its twin.
        path = tmp_path / "notebooks" / chapter
        nb = slides.with_decisions(nbformat.read(path, as_version=4))
        nbformat.write(nb, path)
        path.with_suffix(".md").unlink()
        lab = browser_context.new_page()
        lab.set_default_navigation_timeout(120_000)  # Lab loads slowly on a busy machine
        try:
            open_and_run(lab, url, chapter)
            lab.evaluate(f"() => {{ window.jupyterapp.shell.currentWidget.content"
                         f".activeCellIndex = {teach_cell(nb)}; }}")
            with browser_context.expect_page() as opened:
                lab.evaluate("() => window.jupyterapp.commands.execute('RISE:slideshow')")
            show = opened.value
            errors: list[str] = []
            show.on("console", lambda m: m.type == "error" and errors.append(m.text))
            try:
                assert f"/rise/{chapter}" in show.url
                present = show.locator(".reveal section.present")
                cell = present.locator(".jp-CodeCell.jp-mod-active")
                expect(cell).to_contain_text("widgets.teach(", timeout=90_000)
                prompt = cell.locator(".jp-InputPrompt")
                before = prompt.inner_text()
                prompt.click()
                show.keyboard.press("Control+Enter")  # run it on Lab's kernel, stay on the slide
                expect(prompt).not_to_have_text(before, timeout=60_000)
                expect(cell.locator(".jp-OutputArea-output img, .widget-hslider").first) \
                    .to_be_visible(timeout=60_000)
                move_teach_slider(show, present, errors)
            finally:
                ARTIFACTS.mkdir(exist_ok=True)
                show.screenshot(path=str(ARTIFACTS / "editions-rise-02-teach.png"))
                show.close()
        finally:
            lab.close()


def move_teach_slider(show, present, errors: list[str]) -> None:
    """Drag teach's theta1 slider in the slideshow; the tool position shown follows FK."""
    sliders = present.locator(".widget-hslider")
    try:
        sliders.first.wait_for(timeout=30_000)
    except playwright_api.TimeoutError:
        if any(RISE_WIDGETS_BROKEN in e for e in errors):
            pytest.xfail("jupyterlab-rise 0.43.1 cannot host the widget manager of "
                         "ipywidgets 8.1.9 (jupyterlab-contrib/rise#126): the slide shows "
                         "the widget's stored picture")
        raise
    theta1 = slider(present, "θ1 [°]")
    expect(theta1.locator(".widget-readout")).to_have_text("20", timeout=60_000)
    box = theta1.locator(".noUi-handle").bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    show.mouse.move(x, y)
    show.mouse.down()
    show.mouse.move(x + 15, y, steps=5)
    show.mouse.up()
    value = float(theta1.locator(".widget-readout").inner_text().replace("−", "-"))
    assert value != 20
    q = np.radians([value, 50, -40, 0, 60])
    q[3] = 3.0
    expect(present.locator(".tool-x").first).to_have_text(
        f"{rl.report_arm().fk(q)[0, 3]:.4f}", timeout=60_000)


def test_rise_is_installed_and_enabled():
    result = subprocess.run([sys.executable, "-m", "jupyter", "labextension", "list"],
                            capture_output=True, text=True)
    assert re.search(r"jupyterlab-rise v\S+ .*enabled", result.stdout + result.stderr)

