"""The chapters as slides: their structure, for authors, and offline reveal.js HTML.

    python -m robotlab_tools.editions.slides [OUT]            every chapter -> OUT (build/slides)
    python -m robotlab_tools.editions.slides --check [NB ...] each chapter's slides, its
                                                        undecided cells

A cell's decision is its ``slideshow.slide_type`` metadata (Jupyter's, read by RISE and by
nbconvert): ``slide``, ``subslide``, ``fragment``, ``-`` (continue), ``skip`` or ``notes``. A cell
without one is shown as if a heading started a slide and anything else continued it, and
``--check`` lists it (exit status 1), so an author can decide.

>>> import nbformat.v4 as v4
>>> nb = v4.new_notebook(cells=[v4.new_markdown_cell("# Title"), v4.new_code_cell("x = 1"),
...                             v4.new_markdown_cell("More", metadata=_decided("fragment"))])
>>> [(s.title, s.fragments, s.undecided) for s in outline(nb)]
[('Title', 1, [0, 1])]
"""

from __future__ import annotations

import copy
import html
import re
import shutil
import sys
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

from robotlab.course import manifests
from robotlab_tools import ROOT

EDITIONS = Path(__file__).resolve().parent / "assets"
NODE_MODULES = EDITIONS / "node_modules"
TEMPLATES = EDITIONS / "templates"
SLIDE_TYPES = ("slide", "subslide", "fragment", "-", "skip", "notes")
STARTS = ("slide", "subslide")
# What the slides load, copied beside them: reveal.js's core, theme and speaker notes; MathJax's
# TeX-to-HTML component (every TeX extension built in, nothing loaded on demand) and its fonts;
# Font Awesome 4 (the animations' buttons).
ASSETS = {
    "reveal.js/dist": NODE_MODULES / "reveal.js" / "dist",
    "reveal.js/plugin/notes": NODE_MODULES / "reveal.js" / "plugin" / "notes",
    "mathjax/tex-chtml-full.js": NODE_MODULES / "mathjax" / "es5" / "tex-chtml-full.js",
    "mathjax/output/chtml/fonts/woff-v2":
        NODE_MODULES / "mathjax" / "es5" / "output" / "chtml" / "fonts" / "woff-v2",
    "font-awesome/css": NODE_MODULES / "font-awesome" / "css",
    "font-awesome/fonts": NODE_MODULES / "font-awesome" / "fonts",
}
# matplotlib's animations (to_jshtml) link Font Awesome 4 from a CDN for their buttons.
FONT_AWESOME_CDN = re.compile(
    r"https?://maxcdn\.bootstrapcdn\.com/font-awesome/[\d.]+/css/(font-awesome(\.min)?\.css)")


def local_font_awesome(html: str, folder: str) -> str:
    """``html`` with Font Awesome's stylesheet taken from ``folder`` instead of its CDN.

    >>> local_font_awesome('<link href="https://maxcdn.bootstrapcdn.com/font-awesome/4.4.0/'
    ...                    'css/font-awesome.min.css">', "assets/font-awesome")
    '<link href="assets/font-awesome/css/font-awesome.min.css">'
    """
    return FONT_AWESOME_CDN.sub(lambda m: f"{folder}/css/{m.group(1)}", html)


def _decided(slide_type: str) -> dict:
    return {"slideshow": {"slide_type": slide_type}}


def decision(cell) -> str | None:
    """The cell's slide type, or None where the author has not chosen one."""
    return cell.get("metadata", {}).get("slideshow", {}).get("slide_type")


def default_decision(cell) -> str:
    """What an undecided cell is shown as: a Markdown heading starts a slide, the rest follows."""
    heading = cell.cell_type == "markdown" and cell.source.lstrip().startswith("#")
    return "slide" if heading else "-"


def with_decisions(nb):
    """A copy of ``nb`` in which every cell has a slide type (the default where it had none)."""
    nb = copy.deepcopy(nb)
    for cell in nb.cells:
        if decision(cell) is None:
            cell.metadata["slideshow"] = {"slide_type": default_decision(cell)}
    return nb


@dataclass
class Slide:
    """One slide or subslide of a chapter: its title, cells, fragments and what is shown."""

    kind: str
    title: str
    cells: list[int] = field(default_factory=list)
    fragments: int = 0
    notes: int = 0
    skipped: int = 0
    lines: int = 0  # a rough height: shown source and text output lines, 12 a picture
    undecided: list[int] = field(default_factory=list)


def shown_lines(cell, slide_type: str) -> int:
    """A rough count of the lines a cell takes on screen."""
    if slide_type in ("skip", "notes"):
        return 0
    lines = len(cell.source.splitlines())
    for output in cell.get("outputs", []):
        data = output.get("data", {})
        if "image/png" in data or ("text/html" in data and "<img" in data["text/html"]):
            lines += 12
        else:
            lines += len(str(output.get("text", data.get("text/plain", ""))).splitlines())
    return lines


def title_of(cell) -> str:
    first = cell.source.strip().splitlines()[0] if cell.source.strip() else ""
    return first.lstrip("#").strip()[:60]


def outline(nb) -> list[Slide]:
    """The slides of ``nb`` as they will be shown (undecided cells take the default)."""
    slides: list[Slide] = []
    for index, cell in enumerate(nb.cells):
        chosen = decision(cell)
        slide_type = chosen or default_decision(cell)
        if slide_type not in SLIDE_TYPES:
            raise ValueError(f"cell {index}: slide_type {slide_type!r} is not one of "
                             f"{', '.join(SLIDE_TYPES)}")
        if slide_type in STARTS or not slides:
            slides.append(Slide(kind="slide" if not slides else slide_type,
                                title=title_of(cell)))
        slide = slides[-1]
        slide.cells.append(index)
        slide.fragments += slide_type == "fragment"
        slide.notes += slide_type == "notes"
        slide.skipped += slide_type == "skip"
        slide.lines += shown_lines(cell, slide_type)
        if chosen is None:
            slide.undecided.append(index)
    return slides


def report(path: Path, tall: int = 30) -> tuple[str, int]:
    """A chapter's slide structure as text, and how many of its cells are undecided."""
    nb = nbformat.read(path, as_version=4)
    slides = outline(nb)
    undecided = [i for s in slides for i in s.undecided]
    total = lambda name: sum(getattr(s, name) for s in slides)  # noqa: E731
    lines = [f"{path.name}: {sum(s.kind == 'slide' for s in slides)} slides, "
             f"{sum(s.kind == 'subslide' for s in slides)} subslides, {total('fragments')} "
             f"fragments, {total('notes')} notes, {total('skipped')} cells skipped; "
             + (f"{len(undecided)} of {len(nb.cells)} cells undecided" if undecided
                else "every cell decided")]
    for number, s in enumerate(slides, 1):
        flag = f"  (about {s.lines} lines: split it, or move text to notes)" if s.lines > tall \
            else ""
        lines.append(f"  {number:3d} {s.kind:8s} cells {s.cells[0]:>3d}-{s.cells[-1]:<3d} "
                     f"{s.title!r}{flag}")
    for i in undecided:
        cell = nb.cells[i]
        lines.append(f"  cell {i} ({cell.cell_type}) has no slide_type, shown as "
                     f"{default_decision(cell)!r}: {title_of(cell)!r}")
    return "\n".join(lines), len(undecided)


def chapters() -> list[Path]:
    """Every chapter's notebook, in the order of the chapters' manifests."""
    return [chapter.notebook for chapter in manifests.chapters(ROOT)]


def copy_assets(out: Path) -> None:
    """Copy reveal.js and MathJax (installed by course.py from robotlab_tools/editions/assets/)
    beside the slides."""
    missing = [str(source) for source in ASSETS.values() if not source.exists()]
    if missing:
        raise SystemExit(f"missing {', '.join(missing)}: run `python3 course.py slides`, which "
                         "installs robotlab_tools/editions/assets/package-lock.json with npm")
    for name, source in ASSETS.items():
        target = out / "assets" / name
        target.parent.mkdir(parents=True, exist_ok=True)
        if source.is_dir():
            shutil.copytree(source, target, dirs_exist_ok=True,
                            ignore=shutil.ignore_patterns("*.map", "*.esm.js"))
        else:
            shutil.copy2(source, target)


def slides_html(path: Path) -> str:
    """The chapter of ``path`` as one reveal.js page that loads only ``assets/`` beside it;
    links to other chapters go to their slides."""
    from nbconvert import SlidesExporter

    exporter = SlidesExporter(extra_template_basedirs=[str(TEMPLATES)],
                              template_name="robotlab-slides",
                              reveal_url_prefix="assets/reveal.js", reveal_theme="white",
                              reveal_scroll=True)  # white: its fonts are in reveal.js
    nb = with_decisions(nbformat.read(path, as_version=4))
    html, _ = exporter.from_notebook_node(nb, resources={"metadata": {"name": path.stem}})
    html = local_font_awesome(html, "assets/font-awesome")
    return re.sub(r'href="([\w.-]+)\.ipynb', r'href="\1.slides.html', html)


def index_html(paths: list[Path]) -> str:
    """The slides' contents page: each chapter's label (its number and title)."""
    labels = {chapter.name: chapter.label for chapter in manifests.chapters(ROOT)}
    items = "\n".join(f'<li><a href="{p.stem}.slides.html">'
                      f'{html.escape(labels.get(p.stem, p.stem))}</a></li>' for p in paths)
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>robotlab slides</title></head>\n<body><h1>robotlab: the chapters as slides"
            "</h1>\n<p>Arrow keys or space advance; <kbd>S</kbd> opens the speaker notes, "
            "<kbd>F</kbd> full screen, <kbd>Esc</kbd> the overview.</p>\n"
            f"<ul>\n{items}\n</ul></body></html>\n")


def build(out: Path, paths: list[Path] | None = None) -> list[Path]:
    """Write every chapter's slides (and an index) into ``out``; the files written."""
    paths = paths or chapters()
    out.mkdir(parents=True, exist_ok=True)
    copy_assets(out)
    written = []
    for path in paths:
        target = out / f"{path.stem}.slides.html"
        target.write_text(slides_html(path), encoding="utf-8")
        written.append(target)
    (out / "index.html").write_text(index_html(paths), encoding="utf-8")
    return written


def main(args: list[str]) -> int:
    if args and args[0] == "--check":
        undecided = 0
        for path in [Path(a) for a in args[1:]] or chapters():
            text, count = report(path)
            print(text)
            undecided += count
        return 1 if undecided else 0
    out = Path(args[0]).resolve() if args else ROOT / "build" / "slides"
    for target in build(out):
        print(f"{target.relative_to(out.parent)}: {target.stat().st_size / 1e3:.0f} kB",
              flush=True)
    print(f"open {out / 'index.html'} in a browser (works offline, from any folder it is "
          "copied to)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
