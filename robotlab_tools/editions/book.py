"""The course as a static textbook site, built from the committed notebooks and their stored
outputs (nothing is re-executed) with Jupyter Book 1 (Sphinx, myst-nb; installed by course.py in
.venv-book from requirements-book.txt).

    python -m robotlab_tools.editions.book [OUT]       build/book by default; open OUT/index.html

The pages come from the student edition (robotlab_tools.editions.student), so the assignments
appear as released, without solutions or hidden tests: every chapter in the order of the
chapters' manifests (notebooks/NN-name.toml), any other notebook of notebooks/ (a references
page, a figure gallery) after them, the assignments in the order of their chapters, and a
glossary page made of every Markdown cell whose heading says "Glossary". Each
chapter starts with a link that opens it in a running JupyterLab (``--lab-url``). MathJax is
served from the site itself: no page loads anything from another host.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import yaml

from robotlab.course import manifests
from robotlab_tools import ROOT

from .slides import EDITIONS, NODE_MODULES, local_font_awesome
from .student import student_edition

SPHINX_BUILD = ROOT / ".venv-book" / "bin" / "sphinx-build"
LAB_URL = "http://localhost:8888/lab/tree/"  # where `python3 course.py lab` serves notebooks/
MATHJAX = NODE_MODULES / "mathjax" / "es5"


def live_link(name: str, lab_url: str):
    """The Markdown cell that opens chapter ``name`` in JupyterLab (the live version)."""
    return nbformat.v4.new_markdown_cell(
        f"> **Live version:** [open this chapter in JupyterLab]({lab_url}{name}) to run it and "
        "move its widgets (start JupyterLab first: `python3 course.py lab` in the course "
        "folder). This page shows the stored outputs.",
        metadata={"tags": ["live-link"]})


def glossary(notebooks: list[Path]) -> str | None:
    """A glossary page from the chapters' Markdown cells whose first heading names a glossary
    (None if there is none).

    >>> import tempfile, nbformat.v4 as v4
    >>> path = Path(tempfile.mkdtemp()) / "00-a.ipynb"
    >>> nbformat.write(v4.new_notebook(cells=[v4.new_markdown_cell("## Glossary\\n|a|b|")]),
    ...                path)
    >>> print(glossary([path]))
    # Glossary
    <BLANKLINE>
    *From [00-a](00-a.ipynb):*
    <BLANKLINE>
    |a|b|
    <BLANKLINE>
    """
    parts = []
    for path in notebooks:
        for cell in nbformat.read(path, as_version=4).cells:
            first, _, rest = cell.source.strip().partition("\n")
            if cell.cell_type == "markdown" and first.startswith("#") and \
                    "glossary" in first.lower():
                parts.append(f"*From [{path.stem}]({path.name}):*\n\n{rest.strip()}\n")
    return "# Glossary\n\n" + "\n".join(parts) if parts else None


def stage(edition: Path, src: Path, lab_url: str) -> str:
    """Write the book's sources into ``src`` (the edition's notebooks, pages, _toc.yml,
    conf.py); the name of its first page."""
    notebooks = sorted((edition / "notebooks").glob("*.ipynb"))
    chapters = [c.notebook for c in manifests.chapters(edition)]
    if not chapters:
        raise SystemExit(f"no chapters (manifests NN-name.toml) in {edition / 'notebooks'}")
    others = [p for p in notebooks if p not in chapters]
    for path in notebooks:
        nb = nbformat.read(path, as_version=4)
        if path in chapters:
            nb.cells.insert(1, live_link(path.name, lab_url))
        for output in (o for c in nb.cells for o in c.get("outputs", [])):
            if "text/html" in output.get("data", {}):
                output.data["text/html"] = local_font_awesome(output.data["text/html"],
                                                              "_static/font-awesome")
        nbformat.write(nb, src / path.name)
    (src / "assignments").mkdir()
    released = edition / "notebooks" / "assignments"
    assignments = [released / a.name / a.notebook.name for a in manifests.assignments(ROOT)]
    missing = [str(p) for p in assignments if not p.exists()]
    if missing:
        raise SystemExit(f"the student edition lacks the released {', '.join(missing)}")
    for path in assignments:
        shutil.copy2(path, src / "assignments" / path.name)
    back = [p.stem for p in others]
    text = glossary(chapters)
    if text:
        (src / "glossary.md").write_text(text, encoding="utf-8")
        back.append("glossary")
    toc = {"format": "jb-book", "root": chapters[0].stem, "parts": [
        {"caption": "Chapters", "numbered": False,
         "chapters": [{"file": p.stem} for p in chapters[1:]]},
        {"caption": "Assignments (work on them in JupyterLab)",
         "chapters": [{"file": f"assignments/{p.stem}"} for p in assignments]},
        *([{"caption": "Reference", "chapters": [{"file": f} for f in back]}] if back else []),
    ]}
    (src / "_toc.yml").write_text(yaml.safe_dump(toc, sort_keys=False), encoding="utf-8")
    shutil.copy2(EDITIONS / "book-conf.py", src / "conf.py")
    for folder in ("css", "fonts"):
        shutil.copytree(NODE_MODULES / "font-awesome" / folder,
                        src / "_static" / "font-awesome" / folder)
    static = src / "_static" / "mathjax"
    (static / "output" / "chtml" / "fonts").mkdir(parents=True)
    shutil.copy2(MATHJAX / "tex-chtml-full.js", static)
    shutil.copytree(MATHJAX / "output" / "chtml" / "fonts" / "woff-v2",
                    static / "output" / "chtml" / "fonts" / "woff-v2")
    return chapters[0].stem


def build(out: Path, lab_url: str = LAB_URL, edition: Path | None = None) -> Path:
    """Build the book into ``out`` (its index.html) from the student edition ``edition``
    (built afresh if None); return ``out``."""
    if not SPHINX_BUILD.exists():
        raise SystemExit(f"{SPHINX_BUILD} is missing: `python3 course.py book` installs it")
    work = out.parent / f"{out.name}-work"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    edition = edition or student_edition(work / "student-edition")
    src = work / "src"
    src.mkdir()
    first = stage(edition, src, lab_url)
    html = work / "html"
    result = subprocess.run([str(SPHINX_BUILD), "-b", "html", "-q", str(src), str(html)],
                            capture_output=True, text=True)
    if result.returncode:
        raise SystemExit(f"sphinx-build failed:\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}")
    shutil.rmtree(out, ignore_errors=True)
    shutil.move(html, out)
    (out / "index.html").write_text(  # the site opens on its first chapter
        f'<!DOCTYPE html><meta charset="utf-8"><meta http-equiv="refresh" '
        f'content="0; url={first}.html"><a href="{first}.html">{first}</a>\n')
    if result.stderr.strip():
        print(f"sphinx-build warnings:\n{result.stderr.strip()}", file=sys.stderr)
    shutil.rmtree(work)
    return out


def main(args: list[str]) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", nargs="?", type=Path, default=ROOT / "build" / "book")
    parser.add_argument("--edition", type=Path,
                        help="an already built student edition (default: build one)")
    parser.add_argument("--lab-url", default=LAB_URL,
                        help="where the live chapters are served (default: %(default)s)")
    options = parser.parse_args(args)
    out = build(options.out.resolve(), options.lab_url, options.edition)
    size = sum(p.stat().st_size for p in out.rglob("*") if p.is_file())
    print(f"{out}: {len(list(out.glob('**/*.html')))} pages, {size / 1e6:.1f} MB; "
          f"open {out / 'index.html'} in a browser (works offline)")


if __name__ == "__main__":
    main(sys.argv[1:])
