"""What the grading tests share: a released copy of the course folder and the graded cells of
its notebooks."""

from __future__ import annotations

import shutil
from pathlib import Path

import nbformat

from robotlab_tools import ROOT
from robotlab_tools.grading import course_folder


def released_course(tmp_path_factory, only: str | None = None) -> Path:
    """A copy of the course folder with every assignment released (or only the one named)."""
    copy = tmp_path_factory.mktemp("course") / "course"
    shutil.copytree(ROOT / "course", copy, ignore=shutil.ignore_patterns(
        "release", "solution", "submitted", "autograded", "feedback", "gradebook.db",
        "grades.csv"))
    if only:
        course_folder.nbgrader(copy, "generate_assignment", only, "--force")
    else:
        course_folder.generate(copy)
    return copy


def answer_cells(nb):
    return {c.metadata["nbgrader"]["grade_id"]: c for c in nb.cells
            if c.metadata.get("nbgrader", {}).get("solution")}


def graded_cells(nb):
    return {c.metadata["nbgrader"]["grade_id"]: c for c in nb.cells
            if c.metadata.get("nbgrader", {}).get("grade")}


def submission(course: Path, name: str, kind: str):
    """A solved ('source') or blank ('release') notebook of an assignment."""
    return nbformat.read(course / kind / name / f"{name}.ipynb", as_version=4)


def task_points(course: Path, name: str) -> dict[str, tuple[float, str]]:
    """Each graded cell of an assignment's source: grade id -> (points, 'auto' or 'manual')."""
    return {grade_id: (cell.metadata["nbgrader"]["points"],
                       "auto" if cell.cell_type == "code" else "manual")
            for grade_id, cell in graded_cells(submission(course, name, "source")).items()}
