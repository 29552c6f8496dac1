"""The chapters' first cell: the navigation made from the chapters' manifests, the set-up."""

import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest

from robotlab.course import manifests, notebook
from robotlab_tools import ROOT

NOTEBOOKS = ROOT / "notebooks"
CHAPTERS = manifests.chapters()


def first_heading(path: Path) -> str:
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    source = "".join(next(c for c in cells if c["cell_type"] == "markdown")["source"])
    return source.splitlines()[0]


def test_the_chapter_list_is_the_notebooks_folder():
    names = [c.name for c in CHAPTERS]
    assert names == sorted(p.stem for p in NOTEBOOKS.glob("[0-9][0-9]-*.ipynb"))
    for chapter in CHAPTERS:  # each title is the one its notebook opens with
        assert chapter.title.lower() in first_heading(NOTEBOOKS / f"{chapter.name}.ipynb").lower()


def test_navigation_links_previous_contents_and_next():
    middle = notebook.Navigation(3)
    assert middle._repr_markdown_() == (
        "← [02 Forward kinematics](02-forward-kinematics.ipynb) | [contents](00-start-here.ipynb)"
        " | [04 Inverse kinematics to frame 3](04-inverse-kinematics.ipynb) →")
    assert repr(middle) == ("← 02 Forward kinematics | contents | "
                            "04 Inverse kinematics to frame 3 →")
    assert repr(notebook.Navigation(0)).startswith("contents | 01 ")
    last = len(CHAPTERS) - 1  # the last chapter links back, not on
    assert repr(notebook.Navigation(last)) == f"← {CHAPTERS[last - 1].label} | contents"
    with pytest.raises(ValueError, match=r"no chapter 99: the chapters are \[0, 1, 2"):
        notebook.chapter(99)


def test_chapter_sets_print_options_and_figure_style():
    saved_print, saved_rc = np.get_printoptions(), plt.rcParams.copy()
    try:
        np.set_printoptions(precision=8)
        assert repr(notebook.chapter(2)).startswith("← 01 ")
        assert np.get_printoptions()["precision"] == 4
        assert plt.rcParams["figure.constrained_layout.use"]
    finally:
        np.set_printoptions(**saved_print)
        plt.rcParams.update(saved_rc)


def test_contents_lists_every_chapter_with_a_link():
    table = notebook.contents()._repr_markdown_().splitlines()
    assert table[0] == "| report | topic | notebook |"
    assert len(table) == 2 + len(CHAPTERS)
    assert table[3].endswith("[01 The Denavit-Hartenberg notation](01-dh-notation.ipynb) |")


def test_the_star_import_gives_the_usual_names():
    namespace = {}
    exec("from robotlab.course.notebook import *", namespace)  # what a first cell does
    assert {"np", "sp", "plt", "rl", "plotting", "tr", "widgets", "chapter"} <= set(namespace)
    assert namespace["tr"].tool_speed and namespace["rl"].report_arm


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda c: c.name)
def test_every_chapter_starts_with_the_one_line_set_up(chapter):
    cells = json.loads((NOTEBOOKS / f"{chapter.name}.ipynb").read_text(encoding="utf-8"))["cells"]
    first = "".join(next(c for c in cells if c["cell_type"] == "code")["source"])
    assert first.startswith("from robotlab.course.notebook import *\n")
    assert f"chapter({int(chapter.number)})" in first
