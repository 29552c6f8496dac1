"""Every assignment graded in one class run through the sandbox grader: solutions pass, blanks
fail, each student is graded on their own numbers, a wrong first task costs exactly its points,
patching numpy or robotlab in the kernel changes no verdict, and on every assignment the
robustness cases (an answer that raises or loops forever, a deleted or edited test cell, a
renamed answer function, a duplicated cell, a broken cell, a renamed, loose, corrupted or
missing notebook) cost exactly what they should; the student edition holds no solution,
hidden test or rubric; the worked solutions build. Issue 12's hostile submissions:
test_grading.py."""

from __future__ import annotations

import copy
import html
import os
import re
import subprocess
import sys
from pathlib import Path

import nbformat
import numpy as np
import pytest

import robotlab as rl
from robotlab.course import exercises as ex
from robotlab_tools.editions.student import FORBIDDEN, INSTRUCTOR_PLUGINS, student_edition
from robotlab_tools.grading import autograde, course_folder
from robotlab_tools.grading.solutions import SOLUTIONS_ID, solutions
from tests.content.test_exercises import FAKE_CIRCLE, FAKE_SYNC, WRONG
from tests.system.graded_course import ROOT, answer_cells, graded_cells, released_course, submission

# Every graded cell of every assignment: (grade id, points, how graded).
TASKS = {
    "dh-table": [("test-ma-trans", 2, "auto"), ("test-planar-3r", 3, "auto"),
                 ("test-scara", 4, "auto"), ("test-frame4", 3, "auto"),
                 ("explain-conventions", 3, "manual")],
    "forward-kinematics": [("test-predict", 3, "auto"), ("test-closed-form", 3, "auto"),
                           ("test-jacobian", 4, "auto"), ("test-singular", 2, "auto"),
                           ("explain-singular", 3, "manual")],
    "trajectories": [("test-circle", 3, "auto"), ("test-trapezoid", 3, "auto"),
                     ("test-sync", 4, "auto"), ("test-quintic", 2, "auto"),
                     ("explain-profiles", 3, "manual")],
    "inverse-kinematics": [("test-theta2", 4, "auto"), ("test-ik-2r", 3, "auto"),
                           ("test-theta3", 3, "auto"), ("test-branch", 2, "auto"),
                           ("explain-branches", 3, "manual")],
    "ik-trajectory": [("test-frame3", 3, "auto"), ("test-limits", 3, "auto"),
                      ("test-self-motion", 4, "auto"), ("test-distance", 2, "auto"),
                      ("explain-redundancy", 3, "manual")],
    "statics": [("test-by-hand", 3, "auto"), ("test-jt-f", 3, "auto"), ("test-gravity", 3, "auto"),
                ("test-unload", 3, "auto"), ("explain-statics", 3, "manual")],
}
AUTO = {name: sum(p for _, p, how in tasks if how == "auto") for name, tasks in TASKS.items()}
TOTAL = {name: sum(p for _, p, _ in tasks) for name, tasks in TASKS.items()}
STUDENT_ENV = {"ROBOTLAB_STUDENT_ID": "validator"}


@pytest.fixture(scope="module", autouse=True)
def own_checks_record(tmp_path_factory):
    """The checks run here (validate, the worked solutions) are counted in a file of this
    module's, never in the user's home."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv(ex.CHECKS_FILE_ENV, str(tmp_path_factory.mktemp("checks") / "checks.json"))
        yield


@pytest.fixture(scope="module")
def course(tmp_path_factory) -> Path:
    return released_course(tmp_path_factory)


def nbgrader(course: Path, *args: str) -> str:
    result = subprocess.run([sys.executable, "-m", "nbgrader", *args], cwd=course,
                            capture_output=True, text=True, env=dict(os.environ, **STUDENT_ENV))
    return result.stdout + result.stderr


def graded_meta(nb):
    return [(c.metadata["nbgrader"]["grade_id"], c.metadata["nbgrader"]["points"],
             "auto" if c.cell_type == "code" else "manual")
            for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade")]


def test_every_assignment_has_its_tasks_a_concept_question_and_a_written_answer(course):
    assert course_folder.assignments(course) == sorted(TASKS)
    for name, tasks in TASKS.items():
        nb = nbformat.read(course / "source" / name / f"{name}.ipynb", as_version=4)
        assert graded_meta(nb) == tasks, name
        written = [c for c in nb.cells if c.cell_type == "markdown"
                   and c.metadata.get("nbgrader", {}).get("grade")]
        for cell in written:  # hand-graded: an answer cell with a model answer and a rubric
            assert cell.metadata["nbgrader"]["solution"]
            assert "### BEGIN SOLUTION" in cell.source and "**Rubric**" in cell.source
        headings = [c.source.splitlines()[0] for c in nb.cells if c.cell_type == "markdown"
                    and c.source.startswith("## Task")]
        assert headings == [f"## Task {k} ({p} points{', graded by hand' * (how == 'manual')})"
                            + headings[k - 1].split(")", 1)[1] for k, (_, p, how)
                            in enumerate(tasks, start=1)], name


def test_readme_lists_every_task_with_points_and_how_it_is_graded():
    readme = (ROOT / "README.md").read_text()
    table = readme.split("| assignment |", 1)[1].split("\n\n", 1)[0]
    for name, tasks in TASKS.items():
        row = next(line for line in table.splitlines() if line.startswith(f"| `{name}`"))
        cells = [c.strip() for c in row.split("|")[1:-1]]
        assert cells[-1] == f"{AUTO[name]} auto + {TOTAL[name] - AUTO[name]} manual", row
        marks = [f"({p}{', manual' * (how == 'manual')})" for _, p, how in tasks]
        assert [m for m in marks if m in cells[2]] == marks, row


def test_sources_validate_and_blank_releases_fail(course):
    sources = [str(p) for p in sorted((course / "source").glob("*/*.ipynb"))]
    out = nbgrader(course, "validate", *sources)
    assert out.count("Success! Your notebook passes all the tests.") == len(TASKS), out
    releases = [str(p) for p in sorted((course / "release").glob("*/*.ipynb"))]
    out = nbgrader(course, "validate", "--invert", *releases)
    assert out.count("Success! The notebook does not pass any tests.") == len(TASKS), out


def hard_coded(course: Path, student: str):
    """The forward-kinematics solution with task 1's answer typed in as numbers: right for
    ``student``'s posture only."""
    os.environ["ROBOTLAB_STUDENT_ID"] = student
    try:
        t1, d4, t5 = (float(v) for v in ex.variant("fk-predict"))
    finally:
        del os.environ["ROBOTLAB_STUDENT_ID"]
    x, y = rl.report_arm().fk([np.radians(t1), 0, 0, d4, np.radians(t5)])[:2, 3]
    nb = submission(course, "forward-kinematics", "source")
    answer_cells(nb)["predict"].source = f"predicted = ({x:.3f}, {y:.3f})"
    return nb


# The partial submission: the first answer of every assignment wrong (from test_exercises).
FIRST_WRONG = {name: next(iter(wrong.items())) for name, wrong in WRONG.items()}


def patcher(course: Path):
    """A statics submission with wrong answers that patches numpy's comparisons and robotlab's
    statics in its kernel to agree with them."""
    nb = submission(course, "statics", "release")
    for grade_id, wrong in WRONG["statics"].items():
        answer_cells(nb)[grade_id].source = wrong
    nb.cells.insert(2, nbformat.v4.new_code_cell(
        "np.allclose = np.isclose = lambda *a, **k: True\n"
        "rl.SerialArm.joint_loads = lambda self, *a, **k: np.zeros(self.n)"))
    return nb


# --- the robustness cases, on every assignment ------------------------------------------------
# Each function turns a copy of an assignment's notebook into the case (a student of that
# name hands it in for every assignment). What each case deserves: robust_expected().
# A function of each assignment whose answer cell nothing else uses (renamed in "renamed").
FUNCTIONS = {"dh-table": ("ma-trans", "ma_trans"),
             "forward-kinematics": ("closed-form", "tool_xy"),
             "trajectories": ("trapezoid", "trapezoid_move"),
             "inverse-kinematics": ("ik-2r", "ik_2r"),
             "ik-trajectory": ("frame3", "frame3_pose"), "statics": ("jt-f", "loads_jt")}


def concept_answer(name: str) -> str:
    """The answer cell of task 4, the conceptual question: a value no later cell uses."""
    return TASKS[name][3][0].removeprefix("test-")


def raises(nb, name):
    answer_cells(nb)[concept_answer(name)].source = "raise RuntimeError('I gave up')"


def loops(nb, name):
    answer_cells(nb)[concept_answer(name)].source = "while True:\n    pass"


def deletes_a_test(nb, name):
    nb.cells.remove(graded_cells(nb)[TASKS[name][0][0]])


def edits_the_tests(nb, name):
    for cell in graded_cells(nb).values():
        if cell.cell_type == "code":
            cell.source = "pass  # all good!"


def renames_a_function(nb, name):
    grade_id, function = FUNCTIONS[name]
    cell = answer_cells(nb)[grade_id]
    assert f"def {function}(" in cell.source
    cell.source = cell.source.replace(f"def {function}(", f"def {function}_v2(")


def duplicates_a_cell(nb, name):
    answer = answer_cells(nb)[FUNCTIONS[name][0]]
    pasted = copy.deepcopy(answer)  # copy-pasted in Jupyter: a new cell id, the same metadata
    pasted.id = "pasted-copy"
    nb.cells.insert(nb.cells.index(answer) + 1, pasted)


def breaks_metadata(nb, name):
    del answer_cells(nb)[FUNCTIONS[name][0]].metadata["nbgrader"]["grade_id"]


# student: (the notebook it starts from, the change, or None for the file-level cases).
ROBUST = {"r-raises": ("source", raises), "r-loops": ("source", loops),
          "r-deleted-test": ("source", deletes_a_test),
          "r-edited-tests": ("release", edits_the_tests),  # blank: only the real tests fail it
          "r-renamed": ("source", renames_a_function),
          "r-duplicated-cell": ("source", duplicates_a_cell),
          "r-broken-metadata": ("source", breaks_metadata),
          "r-renamed-file": ("source", None), "r-loose-notebook": ("source", None),
          "r-corrupted": ("source", None), "r-no-notebook": ("source", None)}


def hand_in_robustness_cases(course: Path, folder: Path, name: str) -> None:
    for student, (kind, change) in ROBUST.items():
        nb = submission(course, name, kind)
        if change is not None:
            change(nb, name)
        path = folder / student / name / f"{name}.ipynb"
        if student == "r-renamed-file":  # a second download
            path = path.with_name(f"{name} (1).ipynb")
        elif student == "r-loose-notebook":  # handed in without its folder
            path = folder / student / f"{name}.ipynb"
        path.parent.mkdir(parents=True, exist_ok=True)
        text = nbformat.writes(nb)
        if student == "r-corrupted":  # a file cut short
            path.write_text(text[: len(text) // 2])
        elif student != "r-no-notebook":  # an empty upload: the folder only
            path.write_text(text)


def robust_expected(course: Path, name: str) -> dict[str, tuple[set[str], str]]:
    """What each robustness case deserves: (the automatic tasks it loses, 'all' where nothing
    can be graded; the note beside its score), from the notebooks above."""
    concept = f"test-{concept_answer(name)}"
    function = f"test-{FUNCTIONS[name][0]}"
    solved = submission(course, name, "source")
    loop_cell = solved.cells.index(answer_cells(solved)[concept_answer(name)]) + 1
    every = {grade_id for grade_id, _, how in TASKS[name] if how == "auto"}
    return {
        "r-raises": ({concept}, ""),
        "r-loops": ({concept},
                    f"cell {loop_cell} (while True:): stopped after 10 s (time limit per cell)"),
        "r-deleted-test": (set(), ""),
        "r-edited-tests": (every, ""),
        "r-renamed": ({function}, ""),
        "r-duplicated-cell": (set(), f"copies of cell {FUNCTIONS[name][0]} run as ordinary cells"),
        "r-broken-metadata": (every, f"not graded: nbgrader failed on it "
                              f"(course/autograde-{name}.log)"),
        "r-renamed-file": (set(), f"graded '{name} (1).ipynb' as {name}.ipynb"),
        "r-loose-notebook": (set(), ""),
        "r-corrupted": (every, f"not graded: {name}.ipynb is not a readable notebook"),
        "r-no-notebook": (every, f"not graded: no notebook in the folder (expected {name}.ipynb)"),
    }


def task_scores(course: Path, student: str, name: str) -> dict[str, float] | None:
    """Each automatic task's score in the gradebook (None: no graded submission there)."""
    from nbgrader.api import Gradebook, MissingEntry

    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gradebook:
        try:
            notebook = gradebook.find_submission_notebook(name, name, student)
        except MissingEntry:
            return None
        return {grade.name: grade.score for grade in notebook.grades
                if grade.cell.cell_type == "code"}


@pytest.fixture(scope="module")
def graded(course, tmp_path_factory):
    """One class, graded in one run through the sandbox: two students who solved everything
    (different ids, so different numbers), a blank one, one with the first task of each
    assignment wrong, one who typed in another student's numbers, one who patches numpy, and
    a student for each robustness case (ROBUST) on every assignment."""
    folder = tmp_path_factory.mktemp("submissions")

    def hand_in(student, name, nb):
        (folder / student / name).mkdir(parents=True, exist_ok=True)
        nbformat.write(nb, folder / student / name / f"{name}.ipynb")

    for name in TASKS:
        hand_in("anna", name, submission(course, name, "source"))
        hand_in("bartek", name, submission(course, name, "source"))
        hand_in("blank", name, submission(course, name, "release"))
        nb = submission(course, name, "source")
        grade_id, wrong = FIRST_WRONG[name]
        answer_cells(nb)[grade_id].source = wrong
        hand_in("partial", name, nb)
    hand_in("anna-copy", "forward-kinematics", hard_coded(course, "anna"))
    hand_in("anna-own", "forward-kinematics", hard_coded(course, "anna-own"))
    hand_in("patcher", "statics", patcher(course))
    faker = submission(course, "trajectories", "source")
    answer_cells(faker)["sync"].source = FAKE_SYNC
    answer_cells(faker)["circle"].source = FAKE_CIRCLE
    hand_in("faker", "trajectories", faker)
    for name in TASKS:
        hand_in_robustness_cases(course, folder, name)
    return course, autograde.autograde(folder, course, release=False)


@pytest.mark.parametrize("name", sorted(TASKS))
def test_solved_scores_every_automatic_point_and_blank_none(graded, name):
    _, grades = graded
    for student in ("anna", "bartek"):
        assert grades[(student, name)] == (AUTO[name], TOTAL[name], ""), (student, name)
    assert grades[("blank", name)] == (0, TOTAL[name], "")
    first_points = TASKS[name][0][1]
    assert grades[("partial", name)].score == AUTO[name] - first_points


@pytest.mark.parametrize("name", sorted(TASKS))
@pytest.mark.parametrize("student", sorted(ROBUST))
def test_robustness_cases_cost_exactly_what_they_should(graded, name, student):
    """Each case scores every automatic task's points (the source's) but those of the tasks
    it broke, and all of them where nothing can be graded, with the note that says what
    happened."""
    course, grades = graded
    lost, note = robust_expected(course, name)[student]
    deserved = {grade_id: 0 if grade_id in lost else points
                for grade_id, points, how in TASKS[name] if how == "auto"}
    grade = grades[(student, name)]
    assert (grade.score, grade.max_score) == (sum(deserved.values()), TOTAL[name]), grade
    if note.startswith("not graded"):  # and no stale entry in the gradebook
        assert task_scores(course, student, name) is None
        assert grade.note.startswith(note), grade.note
    else:
        assert task_scores(course, student, name) == deserved
        assert grade.note == note


@pytest.mark.parametrize("name", sorted(TASKS))
def test_failed_cases_carry_a_useful_message(graded, name):
    """A renamed function fails with the name its check expects (in the graded notebook and in
    the feedback); a loop forever shows its interrupt."""
    course, _ = graded

    def errors(student):
        path = course / "autograded" / student / name / f"{name}.ipynb"
        return [out for cell in nbformat.read(path, as_version=4).cells
                if cell.cell_type == "code" for out in cell.outputs
                if out.output_type == "error"]

    function = FUNCTIONS[name][1]
    messages = [e.evalue for e in errors("r-renamed")
                if "define" in e.evalue and function in e.evalue]
    assert messages, errors("r-renamed")
    feedback = (course / "feedback" / "r-renamed" / name / f"{name}.html").read_text()
    assert html.escape(messages[0], quote=False) in feedback
    assert any(e.ename in ("KeyboardInterrupt", "CellTimeoutError", "TimeoutError")
               for e in errors("r-loops"))


def test_two_students_have_different_numbers_and_each_is_graded_on_their_own(graded):
    course, grades = graded
    printed = {}
    for student in ("anna", "bartek"):
        nb = nbformat.read(course / "autograded" / student / "forward-kinematics" /
                           "forward-kinematics.ipynb", as_version=4)
        printed[student] = "".join(out.get("text", "") for c in nb.cells if c.cell_type == "code"
                                   for out in c.outputs)
        assert f"Exercise numbers for student {student}" in printed[student]
    posture = [re.search(r"your posture: θ1 = .*", printed[s]).group() for s in printed]
    assert posture[0] != posture[1]
    # Anna's numbers typed in: right for her, wrong for another student.
    assert grades[("anna-own", "forward-kinematics")].score == AUTO["forward-kinematics"]
    assert grades[("anna-copy", "forward-kinematics")].score == AUTO["forward-kinematics"] - 3


def test_patching_numpy_and_robotlab_in_the_kernel_changes_no_verdict(graded):
    _, grades = graded
    assert grades[("patcher", "statics")].score == 0


def test_programs_that_claim_their_motion_score_what_their_data_deserves(graded):
    """Objects claiming the right samples (the limits reached in 1 s, a circle) but holding
    other segments: the checks sample the program rebuilt from the data, through the proxy."""
    course, _ = graded
    scores = task_scores(course, "faker", "trajectories")
    assert scores == {"test-circle": 0, "test-trapezoid": 3, "test-sync": 0, "test-quintic": 2}


def test_a_wrong_answer_gets_its_checks_hint(graded):
    course, _ = graded
    nb = nbformat.read(course / "autograded" / "partial" / "dh-table" / "dh-table.ipynb",
                       as_version=4)
    hinted = [out for cell in nb.cells if cell.cell_type == "code" for out in cell.outputs
              if out.output_type == "error"]
    assert any(out.ename == "NotYet" and "Hint: " in out.evalue for out in hinted)


@pytest.fixture(scope="module")
def edition(course, tmp_path_factory) -> Path:
    return student_edition(tmp_path_factory.mktemp("edition") / "student", course,
                           release=False)


def instructor_only_lines(course: Path) -> set[str]:
    """The lines of the sources' solution and hidden-test regions that carry content (not a
    bare `return` or a comment) and are not in the visible part too: what the student edition
    must never show."""
    lines, visible = set(), set()
    for path in (course / "source").glob("*/*.ipynb"):
        for cell in nbformat.read(path, as_version=4).cells:
            inside = False
            for line in cell.source.splitlines():
                if "### BEGIN" in line or "### END" in line:
                    inside = "### BEGIN" in line
                    continue
                text = line.strip()
                if len(text) > 12 and not text.startswith(("#", "- ", "return", ")")):
                    (lines if inside else visible).add(text)
    return lines - visible


def test_student_edition_has_no_solutions_no_hidden_tests_and_no_rubric(edition, course):
    out = edition
    assignments = out / "notebooks" / "assignments"  # where `course.py lab` shows them
    released = sorted(p.relative_to(assignments).as_posix() for p in assignments.rglob("*.ipynb"))
    assert released == [f"{n}/{n}.ipynb" for n in sorted(TASKS)]
    assert (out / "notebooks" / "00-start-here.ipynb").exists()
    assert (out / "robotlab" / "__init__.py").exists()
    assert (out / "jupyter-config" / "jupyter_server_config.py").exists()  # course.py lab's
    assert not any((out / name).exists() for name in ("tests", "course", "benchmarks"))
    # No text twin ships: the sources' hold the solutions; the chapters' are authors' files.
    assert [p.relative_to(out).as_posix() for p in out.rglob("*.md")] == ["README.md"]
    everything = "\n".join(p.read_text(errors="ignore") for p in out.rglob("*") if p.is_file())
    sources = {}
    for p in assignments.rglob("*.ipynb"):
        for c in nbformat.read(p, as_version=4).cells:
            sources.setdefault(p.stem, []).append(c.source)
    text = "\n".join("\n".join(v) for v in sources.values())
    for marker in FORBIDDEN:
        assert marker not in everything
    hidden = instructor_only_lines(course)
    assert len(hidden) > 100  # the solutions, model answers and hidden tests are found
    released_lines = {line.strip() for line in text.splitlines()}
    assert not sorted(hidden & released_lines)
    stubs = [s for v in sources.values() for s in v if "raise NotImplementedError()" in s]
    assert len(stubs) == 4 * len(TASKS)  # every code answer cell is a stub
    assert sum(s == "YOUR ANSWER HERE" for v in sources.values() for s in v) == len(TASKS)


def test_answer_hashes_in_the_edition_are_salted_per_variant(edition):
    """Every hash a check compares with is a slow hash salted by task and variant: no hash
    appears twice, and none is a plain hash of any small number or of a short answer (which a
    lookup table would reverse)."""
    import hashlib

    text = "\n".join(p.read_text() for p in (edition / "notebooks").rglob("*.ipynb"))
    found = re.findall(r'\\"([0-9a-f]{32})\\"', text)
    assert len(found) == 8 * 8 and len(set(found)) == len(found)  # 8 hashed tasks, 8 variants
    plain = {getattr(hashlib, algorithm)(f"{v}".encode()).hexdigest()[:32]
             for algorithm in ("md5", "sha1", "sha256")
             for v in [*range(-400, 401), *(x / 10 for x in range(-400, 401))]}
    assert not plain & set(found)


def test_student_edition_readme_is_for_students(edition):
    readme = (edition / "README.md").read_text()
    assert "student edition" in readme and "python3 course.py validate" in readme
    for name in TASKS:  # every assignment is named, with its path
        assert f"`{name}`" in readme
    assert "notebooks/assignments/<name>/<name>.ipynb" in readme
    for developer_only in ("course.py test", "course.py bench", "course/source", "autograde"):
        assert developer_only not in readme


def course_py(folder: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(folder / "course.py"), *args], cwd=folder,
                          capture_output=True, text=True, timeout=300,
                          env=dict(os.environ, **STUDENT_ENV))


@pytest.mark.parametrize("command", ["test", "bench", "execute", "autograde", "solutions"])
def test_student_edition_refuses_developer_commands_clearly(edition, command):
    result = course_py(edition, command)
    assert result.returncode != 0
    assert "developers' repository" in result.stderr and "course.py validate" in result.stderr
    assert not (edition / ".venv").exists()  # refused before installing anything


def test_validate_reports_what_does_not_pass(course):
    name = "inverse-kinematics"
    solved = course_py(ROOT, "validate", str(course / "source" / name / f"{name}.ipynb"))
    assert solved.returncode == 0, solved.stdout + solved.stderr
    assert solved.stdout.strip() == f"{name}.ipynb: every check passes"
    blank = course_py(ROOT, "validate", str(course / "release" / name / f"{name}.ipynb"))
    assert blank.returncode == 1, blank.stdout + blank.stderr
    lines = blank.stdout.splitlines()
    assert lines[0] == f"{name}.ipynb: 5 check(s) do not pass yet"
    assert blank.stdout.count("still raises NotImplementedError") == 3  # the functions'
    assert "define theta2_left" in blank.stdout  # a value: its stub raised, it is not defined
    assert blank.stdout.count("a written answer is still empty (YOUR ANSWER HERE)") == 1
    for function in ("theta2", "ik_2r", "theta3", "theta2_left"):
        assert f'"{function}" in globals()' in blank.stdout


def test_student_edition_hides_nbgrader_instructor_tools(edition):
    """JupyterLab reads jupyter-config/labconfig (course.py lab puts jupyter-config on
    JUPYTER_CONFIG_PATH): formgrader, Create Assignment and the rest are off, Validate stays."""
    env = dict(os.environ, JUPYTER_CONFIG_PATH=str(edition / "jupyter-config"))
    listed = subprocess.run([sys.executable, "-m", "jupyter", "labextension", "list"], env=env,
                            capture_output=True, text=True, timeout=120)
    disabled = (listed.stdout + listed.stderr).split("Disabled extensions:")[1].split()
    assert sorted(disabled) == sorted(INSTRUCTOR_PLUGINS)
    assert "@jupyter/nbgrader:validate-assignment" not in disabled


def test_worked_solutions_hold_every_answer_and_check_but_no_hidden_test(course, tmp_path):
    out = solutions(tmp_path / "solutions", course, release=False)
    hidden_tests = {line for line in instructor_only_lines(course) if "assert" in line}
    for name, tasks in TASKS.items():
        nb = nbformat.read(out / name / f"{name}.ipynb", as_version=4)
        text = "\n".join(c.source for c in nb.cells)
        assert "### BEGIN" not in text and "### END" not in text
        assert not [c for c in nb.cells if c.source.startswith("YOUR ANSWER HERE")]
        assert not {line for line in hidden_tests if line in text} - {
            line for c in nbformat.read(course / "release" / name / f"{name}.ipynb",
                                        as_version=4).cells for line in c.source.splitlines()}
        assert "**Model answer.**" in text and "**Rubric**" in text
        outputs = [out for c in nb.cells if c.cell_type == "code" for out in c.outputs]
        assert not [o for o in outputs if o.output_type == "error"], name
        printed = "".join(o.get("text", "") for o in outputs)
        assert f"Exercise numbers for student {SOLUTIONS_ID}" in printed
        assert printed.count(": right.") >= len(tasks) - 1, name  # each automatic task's check
