"""The lecture and reading editions in a real browser (headless Debian Chromium, Playwright).

Builds both editions as their commands do (`course.py slides`, `course.py book`) and opens
every chapter of each from file://: its mathematics typeset by MathJax (no raw TeX left in the
text), every image loaded, no console error, no request to another host; the slides advance
and show their fragments; the book has its navigation, search, glossary, live links and the
assignments without solutions. Then a chapter with a widget is presented with RISE in
JupyterLab from its first slide to its last, its widgets moved on their slides. Screenshots go
to tests/browser-artifacts/.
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
from robotlab.course import manifests
from robotlab_tools import ROOT
from robotlab_tools.editions import slides
from robotlab_tools.testing.browser import (
    chromium,
    lab_server,
    open_and_run,
    require_chromium,
    slider,
)

ARTIFACTS = ROOT / "tests" / "browser-artifacts"
CHAPTERS = slides.chapters()
ASSIGNMENTS = [assignment.name for assignment in manifests.assignments()]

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


def test_book_and_slides_list_the_units_in_the_manifests_order(watched, book_dir, slides_dir):
    """The book's navigation: the chapters in their manifests' order, then the assignments in
    their chapters' order; the slides' index: each chapter by its number and title."""
    watched.open(book_dir / f"{CHAPTERS[1].stem}.html")
    nav = watched.page.locator("nav.bd-docs-nav a")
    pages = [Path(nav.nth(i).get_attribute("href")).stem for i in range(nav.count())]
    units = [p.stem for p in CHAPTERS[2:]] + ASSIGNMENTS  # the root and this page aside
    assert [p for p in pages if p in units] == units, pages
    index = (slides_dir / "index.html").read_text(encoding="utf-8")
    labels = [c.label for c in manifests.chapters()]
    assert re.findall(r'\.slides\.html">([^<]*)</a>', index) == labels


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


# The projection copy of teach that the test adds after the chapter's own: a lecturer's options.
PROJECTED = 'widgets.teach(arm, q=np.radians([20, 50, -40, 0, 60]) + [0, 0, 0, 3, 0], ' \
            'fit="arm", scale=1.6)'
JOINTS = ("θ1 [°]", "θ2 [°]", "θ3 [°]", "d4 [m]", "θ5 [°]")

# What jupyterlab-rise 0.43.1's own page logs whatever it shows (measured on chapter 00, which has
# no widget, with no Lab extension loaded at all): the optional stylesheets it looks for beside the
# notebook (rise.css, NAME.css; the server answers 404), and a recursion in the design tokens of
# its toolkit's web components (RISE's page sets no JupyterLab theme). Any other console error,
# failed request or request to another host fails the test.
RISE_OWN_ERRORS = (
    re.compile(r"(Refused to apply style from '|failed: )http://127\.0\.0\.1:\d+/files/"
               r"(rise|02-forward-kinematics)\.css"),
    re.compile(r"RangeError: Maximum call stack size exceeded @ .*/static/rise/\d+\.bundle\.js$"),
)

# Where the slideshow is: the index of the present slide (subslides counted as slides, in order),
# how many slides there are, and the fragments of the present one, shown and in all.
WHERE = """() => {
  const leaves = [...document.querySelectorAll('.reveal .slides section')]
    .filter(s => !s.querySelector('section'));
  const i = leaves.findIndex(s => s.classList.contains('present'));
  return [i, leaves.length, leaves[i].querySelectorAll('.fragment.visible').length,
          leaves[i].querySelectorAll('.fragment').length];
}"""


def presented_chapter(nb, teach: int):
    """The chapter as the test presents it: every cell decided (undecided cells take the default)
    and, after teach's slide, a slide with the projection copy of the widget as a fragment."""
    nb = slides.with_decisions(nb)
    after = next((i for i in range(teach + 1, len(nb.cells))
                  if slides.decision(nb.cells[i]) in slides.STARTS), len(nb.cells))
    nb.cells[after:after] = [
        nbformat.v4.new_markdown_cell("## On the projector", metadata={
            "slideshow": {"slide_type": "slide"}}),
        nbformat.v4.new_code_cell(PROJECTED, metadata={"slideshow": {"slide_type": "fragment"}})]
    return nb


def test_rise_presents_a_chapter_with_live_widgets(browser_context, tmp_path):
    """Chapter 02 presented with RISE as a lecturer does: run in JupyterLab, then RISE's slideshow
    from the first slide, stepped through with Space to the end, every slide and fragment in turn.
    On teach's slide a dragged joint slider moves the drawn arm and the tool position follows FK;
    the projection copy (scale=1.6, fit="arm") is drawn 1.6 times as large, its sliders' labels
    too, fits the screen and moves too. No console error but RISE's own (RISE_OWN_ERRORS)."""
    chapter = "02-forward-kinematics.ipynb"
    with lab_server(tmp_path) as url:
        # Without its twin: the server's jupytext would otherwise refuse a notebook newer than it.
        path = tmp_path / "notebooks" / chapter
        original = nbformat.read(path, as_version=4)
        nb = presented_chapter(original, teach_cell(original))
        nbformat.write(nb, path)
        path.with_suffix(".md").unlink()
        outline = slides.outline(nb)
        lab = browser_context.new_page()
        lab.set_default_navigation_timeout(120_000)  # Lab loads slowly on a busy machine
        try:
            open_and_run(lab, url, chapter)
            lab.evaluate("() => { window.jupyterapp.shell.currentWidget.content"
                         ".activeCellIndex = 0; }")
            with browser_context.expect_page() as opened:
                lab.evaluate("() => window.jupyterapp.commands.execute('RISE:slideshow')")
            show = opened.value
            errors = watch_errors(show)
            try:
                assert f"/rise/{chapter}" in show.url
                show.locator(".reveal section.present").last.wait_for(timeout=90_000)
                sizes = present_to_the_end(show, outline)  # (picture width, label font size)
                assert sizes["projected"][0] == pytest.approx(1.6 * sizes["teach"][0], abs=2)
                assert sizes["projected"][1] == pytest.approx(1.6 * sizes["teach"][1], abs=1)
                unexpected = [e for e in errors
                              if not any(p.search(e) for p in RISE_OWN_ERRORS)]
                assert not unexpected, f"console errors in the slideshow: {unexpected}"
            finally:
                show.close()
        finally:
            lab.close()


def watch_errors(page) -> list[str]:
    """The page's console errors (with where they come from), failures and foreign requests."""
    errors: list[str] = []
    page.on("console", lambda m: m.type == "error" and errors.append(
        f"{m.text} @ {m.location.get('url', '')}"))
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("requestfailed", lambda r: errors.append(f"failed: {r.url}"))
    page.on("request", lambda r: r.url.startswith(("http://127.0.0.1", "data:", "blob:"))
            or errors.append(f"request to another host: {r.url}"))
    return errors


# The code of the present slide's code cells, None for a cell in a fragment not shown yet.
SHOWN_CODE = """() => {
  const slide = [...document.querySelectorAll('.reveal .slides section.present')]
    .find(s => !s.querySelector('section'));
  return [...slide.querySelectorAll('.jp-CodeCell')].map(cell => {
    const fragment = cell.closest('.fragment');
    return fragment && !fragment.classList.contains('visible') ? null
      : cell.querySelector('.jp-InputArea-editor').innerText.trim();
  });
}"""


def widget_kind(code: str | None) -> str | None:
    if code == PROJECTED:
        return "projected"
    return "teach" if code and "widgets.teach(" in code else None


def present_to_the_end(show, outline) -> dict[str, float]:
    """Step through the slideshow with Space from the first slide to the last fragment of the
    last one, checking each step against the chapter's outline; move each widget once shown.
    Returns the picture width and a slider label's font size of each widget (teach's and the
    projection copy's)."""
    where = show.evaluate(WHERE)
    assert where == [0, len(outline), 0, outline[0].fragments], where
    widths: dict[str, float] = {}
    while True:
        index, _, shown, fragments = where
        assert fragments == outline[index].fragments, f"slide {index}: {where}"
        if shown == 0:
            show.screenshot(path=str(ARTIFACTS / f"editions-rise-02-slide-{index:02d}.png"))
        present = show.locator(".reveal section.present").last
        for k, code in enumerate(show.evaluate(SHOWN_CODE)):
            kind = widget_kind(code)
            if kind and kind not in widths:
                widths[kind] = move_a_joint(show, present.locator(".jp-CodeCell").nth(k),
                                            f"{index:02d}-{kind}")
        if index == len(outline) - 1 and shown == fragments:
            break
        show.keyboard.press("Space")
        # Reveal marks a fragment shown a moment after the key: the last slide's projection
        # copy was once read as not shown yet (1 clean-clone CI run in 4)
        show.wait_for_timeout(200)
        step = show.evaluate(WHERE)
        assert step == [index, len(outline), shown + 1, fragments] if shown < fragments \
            else step[:3] == [index + 1, len(outline), 0], f"Space from {where} went to {step}"
        where = step
    show.keyboard.press("Space")  # the end: nothing after the last slide
    assert show.evaluate(WHERE) == where
    assert set(widths) == {"teach", "projected"}, f"widgets moved: {sorted(widths)}"
    return widths


def move_a_joint(show, cell, name: str) -> float:
    """Drag theta1's slider of the widget in ``cell``: the readout changes, the picture is
    redrawn and the tool position shown is FK of the joints shown. The picture must fit the
    screen; returns its width on the page."""
    ARTIFACTS.mkdir(exist_ok=True)
    picture = cell.locator("img.widget-image").first
    expect(picture).to_be_visible(timeout=60_000)
    box = picture.bounding_box()
    screen = show.viewport_size
    assert box["x"] >= 0 and box["y"] >= 0 and box["x"] + box["width"] <= screen["width"] \
        and box["y"] + box["height"] <= screen["height"], f"{name}: {box} off {screen}"
    before = picture.screenshot(path=str(ARTIFACTS / f"editions-rise-02-{name}-before.png"))
    theta1 = slider(cell, JOINTS[0])
    start = theta1.locator(".widget-readout").inner_text()
    handle = theta1.locator(".noUi-handle").bounding_box()
    x, y = handle["x"] + handle["width"] / 2, handle["y"] + handle["height"] / 2
    show.mouse.move(x, y)
    show.mouse.down()
    show.mouse.move(x + 25, y, steps=5)
    show.mouse.up()
    expect(theta1.locator(".widget-readout")).not_to_have_text(start, timeout=30_000)
    shown = [float(slider(cell, j).locator(".widget-readout").inner_text().replace("−", "-"))
             for j in JOINTS]
    q = np.radians(shown)
    q[3] = shown[3]
    expect(cell.locator(".tool-x").first).to_have_text(
        f"{rl.report_arm().fk(q)[0, 3]:.4f}", timeout=60_000)
    show.wait_for_timeout(500)  # the new picture came with the numbers; let it be painted
    after = picture.screenshot(path=str(ARTIFACTS / f"editions-rise-02-{name}-after.png"))
    assert after != before, f"{name}: the drawn arm did not move"
    label = theta1.locator(".widget-label").first
    return box["width"], label.evaluate("e => parseFloat(getComputedStyle(e).fontSize)")


def test_rise_is_installed_and_enabled():
    result = subprocess.run([sys.executable, "-m", "jupyter", "labextension", "list"],
                            capture_output=True, text=True)
    assert re.search(r"jupyterlab-rise v\S+ .*enabled", result.stdout + result.stderr)

