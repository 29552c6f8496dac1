"""Grade a folder of submissions (instructors): scores with notes, course/grades.csv, feedback.

    python -m robotlab_tools.grading.autograde [--trust-submissions] SUBMISSIONS

SUBMISSIONS/<student>/<assignment>/<assignment>.ipynb (or <student>/<assignment>.ipynb). Each
submission's code runs in the sandbox (:mod:`robotlab_tools.grading.sandbox`) and its graded
checks in the grader's own process (:mod:`robotlab_tools.grading.executor`). Without the sandbox
(not root, no sandbox account) grading refuses unless told ``--trust-submissions``.
"""

from __future__ import annotations

import contextlib
import json
import shutil
import sys
import tempfile
import warnings
from datetime import datetime
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

from . import sandbox
from .course_folder import COURSE, assignments, generate, nbgrader
from .executor import NOTES_ENV, TRUST_ENV
from .kernel import copy_regular_files

if TYPE_CHECKING:
    from nbformat import NotebookNode

MAX_NOTEBOOK_BYTES = 20 << 20


class Grade(NamedTuple):
    """One submission's result; ``note`` says what was unusual (a renamed file, why it was not
    graded, a limit it hit), empty otherwise."""

    score: float
    max_score: float
    note: str = ""


def submitted_notebook(folder: Path, assignment: str,
                       course: Path = COURSE) -> tuple[NotebookNode | None, str]:
    """The notebook to grade in a submission folder and a note, or (None, why not).

    The notebook should be ``<assignment>.ipynb``; a single notebook of another name (a
    download renamed "inverse-kinematics (1).ipynb") is graded in its place. Copies of a graded
    cell (a student duplicated a cell to try something) would make nbgrader fail on the whole
    notebook: the copies are kept, and run, as ordinary cells; so are cells whose grading
    marks are not the assignment's. Each such repair is in the note. A symbolic link is never
    followed (it could point at any file the grader can read).
    """
    import nbformat

    expected = folder / f"{assignment}.ipynb"
    found = sorted(folder.glob("*.ipynb"))
    notes = []
    if expected.exists():
        path = expected
    elif len(found) == 1:
        path = found[0]
        notes.append(f"graded {path.name!r} as {expected.name}")
    elif not found:
        return None, f"not graded: no notebook in the folder (expected {expected.name})"
    else:
        names = ", ".join(repr(p.name) for p in found)
        return None, f"not graded: {len(found)} notebooks ({names}), none named {expected.name}"
    if path.is_symlink() or not path.is_file():
        return None, f"not graded: {path.name} is a symbolic link or no file"
    if path.stat().st_size > MAX_NOTEBOOK_BYTES:
        return None, f"not graded: {path.name} is larger than {MAX_NOTEBOOK_BYTES >> 20} MiB"
    try:
        with warnings.catch_warnings():  # duplicate cell ids are repaired, quietly
            warnings.simplefilter("ignore")
            nb = nbformat.read(path, as_version=4)
            nbformat.validate(nb)
    except Exception as error:  # any unreadable file is reported, not raised
        reason = str(error).strip().splitlines()[0][:120]
        return None, f"not graded: {path.name} is not a readable notebook ({reason})"
    marks = source_marks(course, assignment)
    seen, copies, foreign = set(), [], []
    for cell in nb.cells:
        meta = cell.metadata.get("nbgrader", {})
        grade_id = meta.get("grade_id") if isinstance(meta, dict) else meta
        if not isinstance(meta, dict) or not isinstance(grade_id, str | None):
            del cell.metadata["nbgrader"]  # marks of no shape nbgrader knows: none at all
            foreign.append(repr(grade_id)[:40])
        elif grade_id in seen:
            del cell.metadata["nbgrader"]
            copies.append(grade_id)
        elif grade_id and marks.get(grade_id) != cell_marks(cell):
            del cell.metadata["nbgrader"]
            foreign.append(str(grade_id))
        elif grade_id:
            seen.add(grade_id)
    if copies:
        notes.append(f"copies of cell {', '.join(dict.fromkeys(copies))} run as ordinary cells")
    if foreign:
        notes.append(f"cells marked {', '.join(foreign)} are not the assignment's: run as "
                     "ordinary cells")
    return nb, "; ".join(notes)


def cell_marks(cell) -> tuple:
    meta = cell.metadata.get("nbgrader", {})
    return (cell.cell_type, bool(meta.get("solution")), bool(meta.get("grade")),
            bool(meta.get("locked")))


def source_marks(course: Path, assignment: str) -> dict[str, tuple]:
    """grade_id: (cell type, solution, grade, locked) of the source notebook's cells."""
    import nbformat

    nb = nbformat.read(course / "source" / assignment / f"{assignment}.ipynb", as_version=4)
    return {c.metadata["nbgrader"]["grade_id"]: cell_marks(c) for c in nb.cells
            if c.metadata.get("nbgrader", {}).get("grade_id")}


def find_submissions(submissions: Path,
                     known: list[str]) -> tuple[list[tuple[str, str, Path]], list[str]]:
    """(student, assignment, folder) for every submission under ``submissions``, and a line
    for everything else found there.

    A submission is SUBMISSIONS/<student>/<assignment>/ or, as students also hand in,
    SUBMISSIONS/<student>/<assignment>.ipynb (then the folder is the student's own).

    >>> find_submissions(Path("no/such/folder"), ["statics"])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    SystemExit: no submissions in no/such/folder: expected .../<student>/<assignment>/...
    """
    found, skipped = [], []
    for student_dir in sorted(p for p in submissions.glob("*") if not p.name.startswith(".")):
        student = student_dir.name
        if student_dir.is_symlink():
            skipped.append(f"{student}: a symbolic link, not a student's folder")
            continue
        if not student_dir.is_dir():
            skipped.append(f"{student}: a file, not a student's folder")
            continue
        for entry in sorted(p for p in student_dir.iterdir() if not p.name.startswith(".")):
            if entry.is_symlink():
                skipped.append(f"{student}/{entry.name}: a symbolic link, not followed")
            elif entry.is_dir() and entry.name in known:
                found.append((student, entry.name, entry))
            elif entry.suffix == ".ipynb" and entry.stem in known:
                if not (student_dir / entry.stem).is_dir():
                    found.append((student, entry.stem, student_dir))
            elif entry.is_dir() or entry.suffix == ".ipynb":
                skipped.append(f"{student}/{entry.name}: not one of the assignments "
                               f"({', '.join(known)})")
    if not found and not skipped:
        sys.exit(f"no submissions in {submissions}: expected "
                 f"{submissions}/<student>/<assignment>/<assignment>.ipynb")
    return found, skipped


def autograde(submissions: Path, course: Path = COURSE, release: bool = True,
              trust: bool = False) -> dict[tuple[str, str], Grade]:
    """Grade every <student>/<assignment>/ folder of ``submissions``; return a
    :class:`Grade` per (student, assignment). A submission that cannot be graded (no notebook,
    an unreadable file, nbgrader failing on it) scores 0 with a note saying why, and the rest
    of the class is graded as usual. ``release=False``: the assignments are already generated.
    ``trust``: grade without the sandbox where it cannot be had (otherwise: refuse).
    """
    import nbformat
    from nbgrader.api import Gradebook, MissingEntry

    sandbox.ensure_account()
    reason = sandbox.unavailable_reason()
    if reason and not trust:
        sys.exit(f"refusing to grade untrusted submissions: {reason}.\nGrade as root (the "
                 f"sandbox account {sandbox.ACCOUNT} is then created), or, only for "
                 "submissions you trust, pass --trust-submissions.")
    if release:
        generate(course)
    found, skipped = find_submissions(submissions, assignments(course))
    for message in skipped:
        print(f"skipped: {message}", file=sys.stderr)
    notes: dict[tuple[str, str], str] = {}
    submitted: set[tuple[str, str]] = set()
    for student, assignment, folder in found:
        for stage in ("submitted", "autograded", "feedback"):  # nothing left of an earlier run
            shutil.rmtree(course / stage / student / assignment, ignore_errors=True)
        try:
            nb, notes[(student, assignment)] = submitted_notebook(folder, assignment, course)
        except Exception as error:  # whatever a notebook holds costs only its own grade
            nb, notes[(student, assignment)] = None, (f"not graded: the notebook could not be "
                                                      f"read ({type(error).__name__})")
        if nb is None:
            continue
        target = course / "submitted" / student / assignment
        if folder.name == assignment:  # the files beside the notebook go with it
            with tempfile.TemporaryDirectory() as files:
                copy_regular_files(folder, Path(files) / "copy")
                shutil.copytree(Path(files) / "copy", target,
                                ignore=shutil.ignore_patterns("*.ipynb", ".*"))
        target.mkdir(parents=True, exist_ok=True)
        nbformat.write(nb, target / f"{assignment}.ipynb")
        if not (target / "timestamp.txt").exists():
            (target / "timestamp.txt").write_text(datetime.now().strftime("%Y-%m-%d %H:%M:%S"))
        submitted.add((student, assignment))
    with tempfile.TemporaryDirectory() as limits_notes:
        env = {NOTES_ENV: limits_notes, **({TRUST_ENV: "1"} if trust else {})}
        for assignment in sorted({a for _, a in submitted}):
            # nbgrader grades every student it can and fails at the end if one failed: go on.
            run = nbgrader(course, "autograde", assignment, "--create", "--force", check=False,
                           env=env)
            (course / f"autograde-{assignment}.log").write_text(run.stdout + run.stderr)
        if submitted:  # one nbgrader run for every assignment's feedback
            nbgrader(course, "generate_feedback", "*", "--force", check=False)
        for student, assignment in submitted:
            path = Path(limits_notes, assignment, f"{student}.json")
            with contextlib.suppress(OSError, ValueError):
                extra = "; ".join(json.loads(path.read_text()))
                if extra:
                    notes[(student, assignment)] = "; ".join(
                        n for n in (notes[(student, assignment)], extra) if n)
    grades = {}
    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gradebook:
        for (student, assignment), note in notes.items():
            gradebook.update_or_create_student(student)
            max_score = gradebook.find_assignment(assignment).max_score
            done = (course / "autograded" / student / assignment / f"{assignment}.ipynb").exists()
            if (student, assignment) in submitted and done:
                entry = gradebook.find_submission(assignment, student)
                grades[(student, assignment)] = Grade(entry.score, entry.max_score, note)
                continue
            if (student, assignment) in submitted:
                note = (f"not graded: nbgrader failed on it (course/autograde-{assignment}.log)"
                        + (f"; {note}" if note else ""))
            with contextlib.suppress(MissingEntry):  # a stale score of an earlier run
                gradebook.remove_submission(assignment, student)
            grades[(student, assignment)] = Grade(0.0, max_score, note)
    nbgrader(course, "export", "--to", str(course / "grades.csv"))
    return grades


def main(args: list[str]) -> None:
    trust = "--trust-submissions" in args
    args = [a for a in args if a != "--trust-submissions"]
    if len(args) != 1:
        sys.exit(__doc__)
    grades = autograde(Path(args[0]).resolve(), trust=trust)
    print(f"{'student':20} {'assignment':22} score")
    for (student, assignment), grade in sorted(grades.items()):
        print(f"{student:20} {assignment:22} {grade.score:g} / {grade.max_score:g}"
              + (f"   ({grade.note})" if grade.note else ""))
    print(f"grades: {COURSE / 'grades.csv'}; feedback: {COURSE / 'feedback'}")


if __name__ == "__main__":
    main(sys.argv[1:])
