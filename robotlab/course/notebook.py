"""What every chapter notebook starts with: the usual imports, the course's print options and
figure style, and the links to the previous chapter, the contents and the next chapter.

The first code cell of chapter NN is::

    from robotlab.course.notebook import *

    chapter(NN)

which makes ``np``, ``sp``, ``plt``, ``HTML``, ``rl`` and robotlab's ``plotting``,
``printing`` (symbolic results in the course notation), ``quiz`` (check-yourself questions),
``tr`` (trajectory), ``ik``, ``statics``, ``freebody``, ``errata`` (the audit of the report),
``report_code``, ``report_figures`` and ``widgets`` available. The chapters are listed once,
in :data:`CHAPTERS`; the navigation and the contents table are made from it.
``chapter(2)`` shows (as links in JupyterLab):

>>> Navigation(2)
← 01 The Denavit-Hartenberg notation | contents | 03 Joint trajectories →
"""

from __future__ import annotations

from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from IPython.display import HTML

import robotlab as rl
from robotlab.algorithms import ik, statics
from robotlab.algorithms import trajectory as tr
from robotlab.course import errata, printing, quiz, report_code, report_figures
from robotlab.drawing import freebody, plotting, widgets

__all__ = ["HTML", "chapter", "contents", "errata", "freebody", "ik", "np", "plotting", "plt",
           "printing", "quiz", "report_code", "report_figures", "rl", "sp", "statics", "tr",
           "widgets"]


@dataclass(frozen=True)
class Chapter:
    """One chapter notebook: ``notebooks/<name>.ipynb``, its title, the report's sections it
    follows and what it covers (the contents table's columns)."""

    name: str
    title: str
    report: str
    topic: str

    @property
    def number(self) -> str:
        return self.name[:2]

    @property
    def label(self) -> str:
        return f"{self.number} {self.title}"

    def link(self, text: str | None = None) -> str:
        """A Markdown link to the chapter's notebook."""
        return f"[{text or self.label}]({self.name}.ipynb)"


CHAPTERS = (
    Chapter("00-start-here", "Start here", "1 (1.1–1.3)",
            "what forward kinematics, inverse kinematics and statics are"),
    Chapter("01-dh-notation", "The Denavit-Hartenberg notation", "2.1–2.2, Figure 1, Table 1",
            "the arm and its Denavit-Hartenberg table"),
    Chapter("02-forward-kinematics", "Forward kinematics", "2.3",
            "link matrices, the numeric example, symbolic forward kinematics; beyond the report: "
            "the Jacobian and the singular configurations"),
    Chapter("03-joint-trajectories", "Joint trajectories", "2.3–2.4, Figures 2–4",
            "the joint program over 25 s, the tool path, the postures"),
    Chapter("04-inverse-kinematics", "Inverse kinematics to frame 3", "3.1–3.2",
            "inverse kinematics to frame 3, derived; the errata of chapters 2–3"),
    Chapter("05-ik-trajectory", "The IK trajectory", "3.3, Figures 5–6",
            "the rectangle path, its joint angles, the round trip; the whole arm"),
    Chapter("06-statics", "Static analysis", "4",
            "static analysis from the tool to the base; the errata of chapter 4"),
)

# matplotlib settings for every figure of a chapter (a cell's own plt.subplots too): the one
# place for the course's figure style. robotlab.drawing.plotting styles its axes explicitly (grid,
# labels, aspect), so scripts and tests draw the same pictures without it.
FIGURE_STYLE = {"figure.constrained_layout.use": True,
                "axes.prop_cycle": plt.cycler(color=plotting.PALETTE)}


class Navigation:
    """Links to the previous chapter, the contents (chapter 00) and the next chapter; shown as
    Markdown in JupyterLab, as one line of text elsewhere."""

    def __init__(self, index: int):
        self.previous = CHAPTERS[index - 1] if index > 0 else None
        self.next = CHAPTERS[index + 1] if index + 1 < len(CHAPTERS) else None

    def _line(self, name) -> str:
        parts = [f"← {name(self.previous)}"] if self.previous else []
        parts.append(name(CHAPTERS[0], "contents"))
        return " | ".join(parts + ([f"{name(self.next)} →"] if self.next else []))

    def _repr_markdown_(self) -> str:
        return self._line(Chapter.link)

    def __repr__(self) -> str:
        return self._line(lambda chapter, text=None: text or chapter.label)


class Contents:
    """The chapter map: report sections, topic and a link for every chapter."""

    def _repr_markdown_(self) -> str:
        rows = [f"| {c.report} | {c.topic} | {c.link()} |" for c in CHAPTERS]
        return "\n".join(["| report | topic | notebook |", "|---|---|---|", *rows])

    def __repr__(self) -> str:
        return "\n".join(f"{c.label} (report {c.report})" for c in CHAPTERS)


def chapter(number: int) -> Navigation:
    """Set up chapter ``number`` (print options, figure style); returns its navigation links."""
    numbers = [int(c.number) for c in CHAPTERS]
    if number not in numbers:
        raise ValueError(f"no chapter {number!r}: the chapters are {numbers}")
    rl.configure()
    plt.rcParams.update(FIGURE_STYLE)
    return Navigation(numbers.index(number))


def contents() -> Contents:
    """The table of chapters (for the start page).

    >>> print(repr(contents()).splitlines()[1])
    01 The Denavit-Hartenberg notation (report 2.1–2.2, Figure 1, Table 1)
    """
    return Contents()
