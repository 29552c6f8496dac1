"""What the instructor sees beside a graded answer, and what the student's feedback shows.

``GraderNotes`` is one of nbgrader's ``Autograde.autograde_preprocessors``: after each written
answer graded by hand it puts the source's model answer and rubric (the answer cell's solution
region, which the student's copy replaces) in a cell of its own, so that formgrader shows them
where the instructor grades.

``HideChecks`` is one of nbgrader's ``GenerateFeedback.preprocessors``: it drops those notes;
in each graded test cell it keeps the visible part (what the student's own copy shows) and
drops the hidden tests; of the outputs it keeps only the error's name and message (a traceback
would quote the hidden lines) and drops anything the check printed.
"""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
from nbformat.v4 import new_markdown_cell, new_output
from nbgrader.preprocessors import NbGraderPreprocessor

from .executor import GRADER_NOTES, is_test, shown_outputs

HIDDEN = re.compile(r"^[ \t]*### BEGIN HIDDEN TESTS.*?^[ \t]*### END HIDDEN TESTS[^\n]*\n?",
                    re.MULTILINE | re.DOTALL)
ANSI = re.compile(r"\x1b\[[0-9;]*m")
SOLUTION = re.compile(r"^[ \t]*### BEGIN SOLUTION[^\n]*\n(.*?)^[ \t]*### END SOLUTION",
                      re.MULTILINE | re.DOTALL)
NOTES_MARK = {"robotlab": {"grader_notes": True}}  # cell metadata of the notes


def is_written_answer(cell) -> bool:
    """An answer graded by hand: a markdown cell that is both an answer and graded."""
    meta = cell.metadata.get("nbgrader", {})
    return cell.cell_type == "markdown" and bool(meta.get("grade")) and bool(meta.get("solution"))


def is_grader_notes(cell) -> bool:
    return cell.metadata.get("robotlab", {}).get("grader_notes") is True


def grader_notes(source_cell):
    """The notes cell for a written answer's source cell (its solution region).

    >>> cell = nbformat.v4.new_markdown_cell("### BEGIN SOLUTION\\n**Rubric** ...\\n"
    ...                                      "### END SOLUTION")
    >>> print(grader_notes(cell).source)
    **For the grader: the model answer and the rubric** (from the source; not in the student's
    copy or feedback)
    <BLANKLINE>
    **Rubric** ...
    """
    found = SOLUTION.search(source_cell.source)
    text = found.group(1).strip() if found else source_cell.source
    return new_markdown_cell(f"**{GRADER_NOTES}** (from the source; not in the student's\n"
                             f"copy or feedback)\n\n{text}", metadata=NOTES_MARK)


class GraderNotes(NbGraderPreprocessor):
    """Put the source's model answer and rubric after each written answer (autograde)."""

    def preprocess(self, nb, resources):
        from nbgrader.coursedir import CourseDirectory

        info = resources["nbgrader"]
        course = CourseDirectory(config=self.config)
        path = Path(course.format_path(course.source_directory, ".", info["assignment"]),
                    f"{info['notebook']}.ipynb")
        sources = {c.metadata["nbgrader"]["grade_id"]: c
                   for c in nbformat.read(path, as_version=4).cells if is_written_answer(c)}
        cells = []
        for cell in nb.cells:
            if is_grader_notes(cell):  # a submission's cell marked as notes: a forgery, dropped
                continue
            cells.append(cell)
            grade_id = cell.metadata.get("nbgrader", {}).get("grade_id")
            if is_written_answer(cell) and grade_id in sources:
                cells.append(grader_notes(sources[grade_id]))
        nb.cells = cells
        return nb, resources


def visible_part(code: str) -> str:
    """A test cell as released: without its hidden tests.

    >>> visible_part("assert a\\n### BEGIN HIDDEN TESTS\\nassert b\\n### END HIDDEN TESTS\\n")
    'assert a\\n'
    """
    return HIDDEN.sub("", code)


class HideChecks(NbGraderPreprocessor):
    def preprocess(self, nb, resources):
        nb.cells = [cell for cell in nb.cells if not is_grader_notes(cell)]
        return super().preprocess(nb, resources)

    def preprocess_cell(self, cell, resources, index):
        if not is_test(cell):
            if cell.cell_type == "code":  # already so when graded here; kept so in any case
                cell.outputs = shown_outputs(cell.get("outputs", []))
            return cell, resources
        visible, hidden = HIDDEN.subn("", cell.source)
        cell.source = visible.rstrip() + ("\n# ... and hidden checks" if hidden else "")
        errors = [o for o in cell.get("outputs", []) if o.output_type == "error"]
        cell.outputs = [new_output("error", ename=e.ename, evalue=ANSI.sub("", e.evalue)[:2000],
                                   traceback=[f"{e.ename}: {ANSI.sub('', e.evalue)[:2000]}"])
                        for e in errors]
        return cell, resources
