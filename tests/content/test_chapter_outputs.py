"""What a reader of the chapters sees: results explained, never a bare check. No stored output
is a boolean or a tuple/dict of booleans, no figure title prints a check, and no symbolic
matrix is printed by sympy wider than the page (robotlab.course.printing names long entries)."""

import json
import re

import pytest

from robotlab.course import manifests
from robotlab_tools import ROOT

NOTEBOOKS = ROOT / "notebooks"
CHAPTERS = manifests.chapters()
BOOLEANS = re.compile(r"^[\s\[\](){},:'\"\w.-]*\b(True|False)\b[\s\[\](){},:'\"\w.-]*$")
WORDS = re.compile(r"[A-Za-z]{3,}")
PAGE = 90  # characters of a printed line


def outputs(chapter):
    cells = json.loads((NOTEBOOKS / f"{chapter.name}.ipynb").read_text(encoding="utf-8"))["cells"]
    for number, cell in enumerate(cells):
        for output in cell.get("outputs", []):
            yield number, cell, output


def plain(output) -> str:
    text = output.get("text") or output.get("data", {}).get("text/plain", "")
    return "".join(text) if isinstance(text, list) else text


def is_bare_check(text: str) -> bool:
    """True/False alone, or in a tuple, list or dict with nothing but names and numbers."""
    words = {w for w in WORDS.findall(text)} - {"True", "False"}
    return bool(BOOLEANS.match(text.strip())) and len(words) <= len(text) // 40


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda c: c.number)
def test_no_output_is_a_bare_boolean(chapter):
    bare = [(n, plain(o)[:60]) for n, _, o in outputs(chapter) if is_bare_check(plain(o))]
    assert not bare, f"{chapter.name}: cells print bare checks (move them to tests/): {bare}"


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda c: c.number)
def test_no_figure_title_prints_a_check(chapter):
    cells = json.loads((NOTEBOOKS / f"{chapter.name}.ipynb").read_text(encoding="utf-8"))["cells"]
    titles = [line for c in cells if c["cell_type"] == "code"
              for line in "".join(c["source"]).splitlines() if "title" in line]
    checks = [t for t in titles if re.search(r"\b(True|False)\b|==|allclose|isclose", t)]
    assert not checks, f"{chapter.name}: figure titles that print a check: {checks}"


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda c: c.number)
def test_no_symbolic_matrix_is_wider_than_the_page(chapter):
    wide = []
    for n, _, output in outputs(chapter):
        latex = output.get("data", {}).get("text/latex", "")
        latex = "".join(latex) if isinstance(latex, list) else latex
        if r"\begin{matrix}" in latex:  # sympy's own matrix printing
            rows = re.sub(r"\\[A-Za-z]+|[{}]", "", latex).split(r"\\")
            if max(len(r) for r in rows) > PAGE:
                wide.append(n)
    assert not wide, f"{chapter.name}: cells {wide} print a matrix wider than the page " \
                     "(show it with robotlab.course.printing.matrix)"


def test_the_bare_check_detector():
    assert is_bare_check("True") and is_bare_check("(True, False)")
    assert is_bare_check("{'T10': True, 'T21': True}")
    assert not is_bare_check("l1 = 1160.4 N·m if the lengths are metres")
    assert not is_bare_check("array([0., 1.])")
