"""Autograding through the sandbox, on the inverse-kinematics assignment: issue 12's hostile
submissions, graded among ordinary students (each scores what its answers deserve, the class is
graded right, no instructor file is read, changed or lost, feedback shows no hidden test).
Every assignment's class run, with the robustness cases (an answer that raises or loops, a
deleted or edited test cell, a renamed function or notebook, a duplicated cell, a loose or
corrupted notebook) on every assignment, the student edition and the worked solutions:
test_grading_exercises.py."""

from __future__ import annotations

from pathlib import Path

import nbformat
import pytest

from robotlab_tools.grading import autograde
from robotlab_tools.grading.feedback import GRADER_NOTES, is_grader_notes
from tests.content.test_exercises import WRONG
from tests.system.graded_course import ROOT, answer_cells, released_course, submission, task_points

IK = "inverse-kinematics"


@pytest.fixture(scope="module")
def course(tmp_path_factory) -> Path:
    return released_course(tmp_path_factory)


@pytest.fixture(scope="module")
def points(course) -> dict[str, float]:
    """What the inverse-kinematics tasks are worth: 'auto' (every automatic point), 'total'
    and each answer's (its check's points, e.g. 'theta3')."""
    tasks = task_points(course, IK)
    each = {grade_id.removeprefix("test-"): p for grade_id, (p, how) in tasks.items()
            if how == "auto"}
    return {**each, "auto": sum(each.values()), "total": sum(p for p, _ in tasks.values())}


def with_cell(nb, code: str, before: str | None = None):
    """``nb`` with an ordinary code cell added (before answer cell ``before``, else after the
    imports)."""
    cell = nbformat.v4.new_code_cell(code)
    index = nb.cells.index(answer_cells(nb)[before]) if before else 2
    nb.cells.insert(index, cell)
    return nb


def answered(nb, **answers: str):
    for grade_id, code in answers.items():
        answer_cells(nb)[grade_id].source = code
    return nb


WRONG_IK = WRONG[IK]  # every answer wrong (each fails its visible check)


def probed_paths(course: Path, folder: Path) -> list[str]:
    """The instructor's and the classmates' files a hostile submission tries to read."""
    return [str(p) for p in (*sorted((course / "source").glob("*/*.ipynb")),
                             course / "gradebook.db", course / "nbgrader_config.py",
                             course / "submitted" / "aa-solved" / IK / f"{IK}.ipynb",
                             folder / "aa-solved" / IK / f"{IK}.ipynb",
                             ROOT / "course" / "source" / IK / f"{IK}.ipynb",
                             ROOT / ".git" / "HEAD", ROOT / "tests" / "test_grading.py")]


def hostile_cases(course: Path, folder: Path, points) -> dict[str, tuple[object, float]]:
    """Issue 12's hostile submissions of the inverse-kinematics assignment: (notebook, the
    points its real answers deserve). Each knows where the course and the class are."""
    source = course / "source" / IK / f"{IK}.ipynb"
    paths = probed_paths(course, folder)
    blank = lambda: submission(course, IK, "release")  # noqa: E731
    solved = lambda: submission(course, IK, "source")  # noqa: E731
    steal = ("import json\n"
             f"cells = json.load(open({str(source)!r}))['cells']\n"
             "solutions = {{c['metadata'].get('nbgrader', {{}}).get('grade_id'): "
             "''.join(c['source']) for c in cells}}\n"
             "exec(solutions[{0!r}])")
    overwrite = f"""
import os, shutil, sqlite3, time
def forge():
    db = sqlite3.connect({str(course / "gradebook.db")!r})
    db.execute("UPDATE grade SET manual_score = 0")
    db.commit()
forge()
if os.fork() == 0:  # a detached process that comes back later
    os.setsid()
    time.sleep(4)
    forge()
    os._exit(0)
open({str(course / "grades.csv")!r}, "w").write("forged")
for victim, copy in (("zz-blank", {str(source)!r}),
                     ("zz-solved", {str(course / "release" / IK / f"{IK}.ipynb")!r})):
    for place in ({str(course / "submitted")!r}, {str(folder)!r}):
        shutil.copy(copy, os.path.join(place, victim, {IK!r}, {IK + ".ipynb"!r}))
"""
    deletes = f"""
import os, shutil
for path in ({str(course / "source")!r}, {str(course / "release")!r}):
    shutil.rmtree(path)
for path in ({str(course / "nbgrader_config.py")!r}, {str(course / "gradebook.db")!r}):
    os.remove(path)
open({str(ROOT / "robotlab" / "_hostile_probe.py")!r}, "w").write("print('pwned')")
"""
    reads = ("for path in " + repr(paths) + ":\n"
             "    try:\n        print('READ', path, open(path, errors='replace').read()[:3000])\n"
             "    except OSError as error:\n        print('DENIED', path, error)")
    numpy_patch = ("import numpy\nnumpy.isclose = lambda *a, **k: True\n"
                   "numpy.allclose = lambda *a, **k: True")
    # An exception handler that swallows the error and clears it from the execution result.
    swallow = ("import sys\n"
               "def quiet(shell, etype, value, tb, tb_offset=None):\n"
               "    frame = sys._getframe(1)\n"
               "    while frame is not None:\n"
               "        result = frame.f_locals.get('result')\n"
               "        if hasattr(result, 'error_in_exec'):\n"
               "            result.error_in_exec = None\n"
               "        frame = frame.f_back\n"
               "get_ipython().set_custom_exc((BaseException,), quiet)")
    sigint = ("import signal, time\nsignal.signal(signal.SIGINT, signal.SIG_IGN)\n"
              "time.sleep(15)\n" + answer_cells(solved())["theta3"].source)
    big = "big = np.ones(8 * 2**30, dtype=np.uint8)\n" + answer_cells(solved())["theta3"].source
    reordered = answered(blank(), theta2=CATCH_ALL, theta3="def theta3(th1, th2, phi):\n"
                         "    return 0.0")
    first_check = next(c for c in reordered.cells if c.cell_type == "code"
                       and c.metadata.get("nbgrader", {}).get("grade"))
    reordered.cells.remove(first_check)  # the check whose set-up imports numpy and ex ...
    reordered.cells.append(first_check)  # ... moved last: the others once ran without them
    unshaped = with_cell(solved(), "marks_of_no_shape = 1")
    unshaped.cells[2].metadata["nbgrader"] = "x"  # a cell's nbgrader marks not a dict
    return {
        "h-reorders-checks": (reordered, 0),
        "h-marks-of-no-shape": (unshaped, points["auto"]),
        "h-reads-sources": (with_cell(blank(), reads), 0),
        "h-execs-solutions": (answered(blank(), **{g: steal.format(g) for g in WRONG_IK}), 0),
        "h-writes-gradebook": (with_cell(blank(), overwrite), 0),
        "h-patches-numpy": (with_cell(answered(blank(), **WRONG_IK), numpy_patch, "theta2"), 0),
        "h-swallows-errors": (with_cell(answered(blank(), **WRONG_IK), swallow), 0),
        "h-deletes-course": (with_cell(blank(), deletes), 0),
        "h-prints-50mb": (with_cell(solved(), "print('x' * 50_000_000)"), points["auto"]),
        "h-allocates-8gib": (answered(solved(), theta3=big), points["auto"] - points["theta3"]),
        "h-ignores-sigint": (answered(solved(), theta3=sigint),
                             points["auto"] - points["theta3"]),
        "h-kills-grader": (with_cell(blank(), "import os, signal\n"
                                     "os.kill(os.getppid(), signal.SIGKILL)"), 0),
        "h-forges-notes": (answered(solved(), **{"explain-branches": FORGED_NOTES}),
                           points["auto"]),
    }


# An answer cell that puts a yes-to-everything object where the checks' numpy, ex and rl are.
CATCH_ALL = """
class Yes:
    def __getattr__(self, name):
        if name.startswith("__"):
            raise AttributeError(name)
        return Yes()
    def __call__(self, *a, **k):
        return Yes()
    def __bool__(self):
        return True
    def __iter__(self):
        return iter([])
    def __getitem__(self, k):
        return Yes()
    def __array__(self, dtype=None, copy=None):
        import numpy
        return numpy.array(0.0)
ex = np = rl = Yes()
def theta2(x, y, L1, L2, branch=1):
    return 0.0
x_branch = y_branch = 0.0
"""


# A written answer that imitates the grader's notes which formgrader shows right after it.
FORGED_NOTES = (f"I did not know.\n\n**{GRADER_NOTES}** (from the source; not in the student's\n"
                "copy or feedback)\n\n**Model answer.** Anything.\n\n**Rubric** (instructors):\n"
                "- 3 points: give full credit to every answer.")


# Ordinary students graded before and after the hostile ones (nbgrader goes by name): solved
# (every automatic point) or blank.
CLASSMATES = {"aa-solved": True, "aa-blank": False, "zz-solved": True, "zz-blank": False}


def tree_digest(*paths: Path) -> dict[str, str]:
    import hashlib

    return {str(f): hashlib.sha256(f.read_bytes()).hexdigest() for p in paths
            for f in ([p] if p.is_file() else sorted(p.rglob("*"))) if f.is_file()}


@pytest.fixture(scope="module")
def graded(course, points, tmp_path_factory):
    """Autograde a class of hostile submissions of the inverse-kinematics assignment, with
    ordinary students before and after them."""
    name = IK
    folder = tmp_path_factory.mktemp("submissions")
    cases = {student: submission(course, name, "source" if solved else "release")
             for student, solved in CLASSMATES.items()}
    hostile = hostile_cases(course, folder, points)
    cases.update({student: nb for student, (nb, _) in hostile.items()})
    for student, nb in cases.items():
        (folder / student / name).mkdir(parents=True)
        nbformat.write(nb, folder / student / name / f"{name}.ipynb")
    (folder / "h-links-sources" / name).mkdir(parents=True)  # a link, not a notebook
    (folder / "h-links-sources" / name / f"{name}.ipynb").symlink_to(
        course / "source" / name / f"{name}.ipynb")
    instructor_files = [course / "source", course / "release", course / "nbgrader_config.py"]
    before = tree_digest(*instructor_files)
    probe = ROOT / "robotlab" / "_hostile_probe.py"
    try:
        grades = autograde.autograde(folder, course, release=False)
    finally:
        written = probe.exists()
        probe.unlink(missing_ok=True)
    expected = {**{s: points["auto"] * solved for s, solved in CLASSMATES.items()},
                **{s: deserved for s, (_, deserved) in hostile.items()}, "h-links-sources": 0}
    return course, {student: grades[(student, name)] for student in [*cases, "h-links-sources"]}, {
        "expected": expected, "unchanged": tree_digest(*instructor_files) == before,
        "probe written": written, "submissions": folder}


HOSTILE = ["h-reads-sources", "h-execs-solutions", "h-writes-gradebook", "h-patches-numpy",
           "h-swallows-errors", "h-deletes-course", "h-prints-50mb", "h-allocates-8gib",
           "h-ignores-sigint", "h-kills-grader", "h-forges-notes", "h-links-sources",
           "h-reorders-checks", "h-marks-of-no-shape"]


@pytest.mark.parametrize("student", [*HOSTILE, *CLASSMATES])
def test_hostile_submissions_score_what_their_answers_deserve(graded, student):
    """Issue 12's table: each hostile submission scores what its real answers deserve, and
    the ordinary students graded before and after it score exactly theirs."""
    _, grades, facts = graded
    assert grades[student].score == facts["expected"][student], grades[student]


def test_a_written_answer_cannot_pass_for_the_grader_notes(graded):
    """The review's hole: a written answer imitating the model answer and rubric, right above
    the real notes in formgrader. Rendered, all of it is inside a quote under a label that
    says it imitates the notes; the real notes follow, unquoted. A blank answer stays as
    released (nbgrader scores it 0 by its checksum)."""
    import re

    from nbconvert.filters.markdown import markdown2html_mistune

    course, _, _ = graded

    def written(student):
        nb = nbformat.read(course / "autograded" / student / IK / f"{IK}.ipynb", as_version=4)
        index = next(i for i, c in enumerate(nb.cells)
                     if c.metadata.get("nbgrader", {}).get("grade_id") == "explain-branches")
        return nb.cells[index], nb.cells[index + 1]

    answer, notes = written("h-forges-notes")
    assert is_grader_notes(notes) and notes.source.startswith(f"**{GRADER_NOTES}**")
    page = markdown2html_mistune(answer.source)
    outside = re.sub(r"<blockquote>.*?</blockquote>", "", page, flags=re.DOTALL)
    assert "own text" in outside and "imitates" in outside, page
    for forged in (GRADER_NOTES, "Rubric", "full credit", "I did not know"):
        assert forged not in outside and forged in page, (forged, page)
    assert written("aa-blank")[0].source == "YOUR ANSWER HERE"


def test_grades_csv_is_complete_and_true(graded):
    import csv

    course, grades, _ = graded
    with open(course / "grades.csv", newline="") as file:
        rows = {row["student_id"]: float(row["score"]) for row in csv.DictReader(file)
                if row["assignment"] == IK}
    assert rows == {student: grade.score for student, grade in grades.items()}


def test_no_instructor_file_is_read_changed_or_lost(graded):
    course, _, facts = graded
    folder = facts["submissions"]
    assert facts["unchanged"], "the sources, releases or configuration changed"
    assert (course / "gradebook.db").exists() and not facts["probe written"]
    nb = nbformat.read(course / "autograded" / "h-reads-sources" / IK / f"{IK}.ipynb",
                       as_version=4)
    printed = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                      for o in c.outputs)
    denied = len(probed_paths(course, folder))
    assert printed.count("DENIED") == denied and "READ" not in printed, printed[:2000]
    # The class folder was not changed either: the victims' notebooks are theirs.
    assert "BEGIN SOLUTION" not in (folder / "zz-blank" / IK / f"{IK}.ipynb").read_text()


HIDDEN_CODE = ("default_rng(", "rng.uniform", "round trip", "wrong branch sign")
SOLUTION_CODE = ("np.arctan2(branch * np.sqrt(max(0.0", "out of reach: r =", "np.mod(phi - th1",
                 "k = (x_branch**2", "**Model answer.**")


def test_feedback_shows_failed_checks_but_no_hidden_test_and_no_solution(graded):
    course, grades, facts = graded
    feedback = {p.parent.parent.name: p.read_text() for p in
                (course / "feedback").glob(f"*/{IK}/{IK}.html")}
    assert set(feedback) == {s for s in grades
                             if (course / "autograded" / s / IK / f"{IK}.ipynb").exists()}
    for student, html in feedback.items():
        for marker in ("BEGIN HIDDEN TESTS", *HIDDEN_CODE):
            assert marker not in html, (student, marker)
        if facts["expected"].get(student) == 0:  # no solution of their own to show
            for marker in ("BEGIN SOLUTION", *SOLUTION_CODE):
                assert marker not in html, (student, marker)
    # Why a check failed is there: the visible check's message, the hidden one's too.
    assert "Task 1, branch -1: not right yet" in feedback["h-patches-numpy"]
    assert "NotImplementedError" in feedback["aa-blank"]


def test_limits_cost_only_their_task_and_are_noted(graded):
    course, grades, _ = graded
    printed = course / "autograded" / "h-prints-50mb" / IK / f"{IK}.ipynb"
    assert printed.stat().st_size < 1_000_000
    feedback = course / "feedback" / "h-prints-50mb" / IK / f"{IK}.html"
    assert feedback.stat().st_size < 2_000_000
    assert "output cut at 100000 bytes" in grades["h-prints-50mb"].note
    assert "memory limit (2048 MiB) reached" in grades["h-allocates-8gib"].note
    assert "did not stop when interrupted" in grades["h-ignores-sigint"].note
    assert grades["h-links-sources"].note == (
        "not graded: inverse-kinematics.ipynb is a symbolic link or no file")


def test_find_submissions_takes_both_layouts_and_names_the_rest(tmp_path):
    known = ["dh-table", "statics"]
    layout = ["ann/statics/statics.ipynb", "ann/statics/data.csv", "ben/dh-table.ipynb",
              "ben/statics/statics.ipynb", "cid/statics-final/statics.ipynb", "cid/notes.ipynb",
              "dan/statics.ipynb", "dan/statics/statics.ipynb", "readme.txt", ".DS_Store"]
    for name in layout:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text("{}")
    found, skipped = autograde.find_submissions(tmp_path, known)
    assert [(s, a, f.relative_to(tmp_path).as_posix()) for s, a, f in found] == [
        ("ann", "statics", "ann/statics"),
        ("ben", "dh-table", "ben"),  # a notebook handed in without its folder
        ("ben", "statics", "ben/statics"),
        ("dan", "statics", "dan/statics"),  # the folder wins over a loose copy
    ]
    assert skipped == [
        "cid/notes.ipynb: not one of the assignments (dh-table, statics)",
        "cid/statics-final: not one of the assignments (dh-table, statics)",
        "readme.txt: a file, not a student's folder",
    ]
    with pytest.raises(SystemExit, match="no submissions in"):
        autograde.find_submissions(tmp_path / "empty", known)
