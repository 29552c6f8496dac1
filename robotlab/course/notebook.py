"""What every chapter notebook starts with: the usual imports, the course's print options and
figure style, and the links to the previous chapter, the contents and the next chapter.

The first code cell of chapter NN is::

    from robotlab.course.notebook import *

    chapter(NN)

which makes ``np``, ``sp``, ``plt``, ``HTML``, ``rl`` and robotlab's ``plotting``,
``printing`` (symbolic results in the course notation), ``quiz`` (check-yourself questions),
``tr`` (trajectory), ``ik``, ``statics``, ``freebody``, ``errata`` (the audit of the report),
``report_code``, ``report_figures`` and ``widgets`` available. The navigation and the contents
table are made from the chapters' manifests (``notebooks/NN-name.toml``, read by
:mod:`robotlab.course.manifests`). ``chapter(2)`` shows (as links in JupyterLab):

>>> Navigation(2)
← 01 The Denavit-Hartenberg notation | contents | 03 Joint trajectories →
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from IPython.display import HTML

import robotlab as rl
from robotlab.algorithms import ik, statics
from robotlab.algorithms import trajectory as tr
from robotlab.course import errata, manifests, printing, quiz, report_code, report_figures
from robotlab.drawing import freebody, plotting, widgets

__all__ = ["HTML", "chapter", "contents", "errata", "freebody", "ik", "np", "plotting", "plt",
           "printing", "quiz", "report_code", "report_figures", "rl", "sp", "statics", "tr",
           "widgets"]


# matplotlib settings for every figure of a chapter (a cell's own plt.subplots too): the one
# place for the course's figure style. robotlab.drawing.plotting styles its axes explicitly (grid,
# labels, aspect), so scripts and tests draw the same pictures without it.
FIGURE_STYLE = {"figure.constrained_layout.use": True,
                "axes.prop_cycle": plt.cycler(color=plotting.PALETTE)}


class Navigation:
    """Links to the previous chapter, the contents (chapter 00) and the next chapter; shown as
    Markdown in JupyterLab, as one line of text elsewhere."""

    def __init__(self, index: int, chapters: tuple[manifests.Chapter, ...] | None = None):
        self.chapters = chapters or manifests.chapters()
        self.previous = self.chapters[index - 1] if index > 0 else None
        self.next = self.chapters[index + 1] if index + 1 < len(self.chapters) else None

    def _line(self, name) -> str:
        parts = [f"← {name(self.previous)}"] if self.previous else []
        parts.append(name(self.chapters[0], "contents"))
        return " | ".join(parts + ([f"{name(self.next)} →"] if self.next else []))

    def _repr_markdown_(self) -> str:
        return self._line(manifests.Chapter.link)

    def __repr__(self) -> str:
        return self._line(lambda chapter, text=None: text or chapter.label)


class Contents:
    """The chapter map: report sections, topic and a link for every chapter."""

    def __init__(self):
        self.chapters = manifests.chapters()

    def _repr_markdown_(self) -> str:
        rows = [f"| {c.report} | {c.topic} | {c.link()} |" for c in self.chapters]
        return "\n".join(["| report | topic | notebook |", "|---|---|---|", *rows])

    def __repr__(self) -> str:
        return "\n".join(f"{c.label} (report {c.report})" for c in self.chapters)


def chapter(number: int) -> Navigation:
    """Set up chapter ``number`` (print options, figure style); returns its navigation links."""
    chapters = manifests.chapters()
    this = manifests.chapter(number)  # a clear error for a chapter that does not exist
    rl.configure()
    plt.rcParams.update(FIGURE_STYLE)
    return Navigation(chapters.index(this), chapters)


def contents() -> Contents:
    """The table of chapters (for the start page).

    >>> print(repr(contents()).splitlines()[1])
    01 The Denavit-Hartenberg notation (report 2.1–2.2, Figure 1, Table 1)
    """
    return Contents()
