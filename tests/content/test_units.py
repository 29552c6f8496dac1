"""Every chapter and assignment is a whole unit that agrees with its manifest
(robotlab_tools.authoring.units), nothing a scaffold marked is left to write, and each way a
unit can lack a part or disagree with its manifest is caught, in a copy of the course, with a
line that says where and what."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest

from robotlab.course import manifests
from robotlab_tools import ROOT
from robotlab_tools.authoring import units

FK = "forward-kinematics"


def test_every_unit_is_complete():
    problems = units.problems()
    assert not problems, ("units that lack a part or disagree with their manifests (`python3 "
                          "course.py units` lists them too):\n" + "\n".join(problems))


def test_nothing_is_left_to_write():
    left = units.to_write()
    assert not left, (f"lines still marked {units.TO_WRITE} by a scaffold: write what each "
                      "asks for, then remove the mark:\n" + "\n".join(left))


@pytest.fixture
def course(tmp_path) -> Path:
    """A copy of the course's units: the chapters, the assignments' sources, the questions,
    the variants file and the README."""
    skip = shutil.ignore_patterns("__pycache__", ".ipynb_checkpoints")
    for folder in ("notebooks", "course/source", "robotlab/course/questions"):
        shutil.copytree(ROOT / folder, tmp_path / folder, ignore=skip)
    for name in (units.VARIANTS_FILE, "README.md"):
        shutil.copy2(ROOT / name, tmp_path / name)
    return tmp_path


def edit(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert old in text, f"{old!r} is not in {path}"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")


def chapter_problems(root: Path, number: int) -> list[str]:
    return units.chapter_problems(manifests.chapter(number, root), root)


def assignment_problems(root: Path, name: str) -> list[str]:
    return units.assignment_problems(manifests.assignment(name, root), root,
                                     manifests.chapters(root))


def test_a_question_the_manifest_lists_but_the_chapter_does_not_ask(course):
    edit(course / "notebooks/02-forward-kinematics.toml", '"02.4"]', '"02.4", "02.5"]')
    assert chapter_problems(course, 2) == [
        "notebooks/02-forward-kinematics.md: its manifest lists '02.5', which it does not ask",
        "notebooks/02-forward-kinematics.md asks '02.5' with no answer cell "
        "`quiz.answer(\"02.5\", None)` after it",
        "robotlab/course/questions/ch02.py: its manifest lists '02.5', which it does not "
        "define"]


def test_a_question_asked_that_the_manifest_does_not_list_or_lists_out_of_order(course):
    manifest = course / "notebooks/02-forward-kinematics.toml"
    edit(manifest, '"02.1", "02.2", ', '"02.2", "02.1", ')
    assert chapter_problems(course, 2) == [
        "notebooks/02-forward-kinematics.md asks ['02.1', '02.2', '02.3', '02.4'], in another "
        "order than its manifest lists them, ['02.2', '02.1', '02.3', '02.4']"]
    edit(manifest, ', "02.4"]', "]")
    assert "notebooks/02-forward-kinematics.md asks '02.4', which its manifest does not list" \
        in chapter_problems(course, 2)


def test_a_missing_questions_module(course):
    (course / "robotlab/course/questions/ch06.py").unlink()
    assert chapter_problems(course, 6) == [
        "robotlab/course/questions/ch06.py is missing: the module that defines chapter 06's "
        "questions ['06.1', '06.2', '06.3']"]


def test_a_figure_id_without_a_figure(course):
    edit(course / "notebooks/02-forward-kinematics.toml", '[[figures]]\nid = "workspace"',
         '[[figures]]\nid = "ghost"\ntitle = "a figure"\ncaption = "that is not there"\n\n'
         '[[figures]]\nid = "workspace"')
    assert chapter_problems(course, 2) == [
        "notebooks/02-forward-kinematics.md: its manifest lists 'ghost', which it does not "
        "mark (no code cell has `figure: ID` in its metadata)"]


def change_figure_cell(course: Path, figure: str, change) -> int:
    """Apply ``change`` to the cell of chapter 02's notebook that draws ``figure``; its
    number."""
    notebook = course / "notebooks/02-forward-kinematics.ipynb"
    nb = json.loads(notebook.read_text(encoding="utf-8"))
    (number, cell), = [(n, c) for n, c in enumerate(nb["cells"])
                       if c["metadata"].get("figure") == figure]
    change(cell)
    notebook.write_text(json.dumps(nb), encoding="utf-8")
    return number


def test_a_figure_cell_without_its_picture(course):
    number = change_figure_cell(course, "workspace", lambda cell: cell.update(outputs=[]))
    assert chapter_problems(course, 2) == [
        f"notebooks/02-forward-kinematics.ipynb: figure 'workspace' (cell {number}) stores no "
        "picture: run `python3 course.py execute notebooks/02-forward-kinematics.md`"]


def test_a_picture_that_is_no_figure_of_the_manifest(course):
    """A plot added without listing it: its cell carries no figure id."""
    number = change_figure_cell(course, "workspace", lambda cell: cell["metadata"].pop("figure"))
    edit(course / "notebooks/02-forward-kinematics.md", "figure: workspace\n", "")
    manifest = course / "notebooks/02-forward-kinematics.toml"
    text = manifest.read_text(encoding="utf-8")
    start = text.index('[[figures]]\nid = "workspace"')
    manifest.write_text(text[:start] + text[text.index("[[figures]]", start + 1):])
    assert chapter_problems(course, 2) == [
        f"notebooks/02-forward-kinematics.ipynb: cell {number} ('low, high = [-np.pi, -np.pi, "
        "-np.pi, 0, -np.pi], [np.pi, np.pi, np.pi, 5, np.pi]') stores a picture that is not a "
        "figure of notebooks/02-forward-kinematics.toml: list it there ([[figures]] id, title, "
        "caption) and mark the cell with `figure: ID` in its metadata"]


def test_a_figure_marked_in_the_twin_only(course):
    change_figure_cell(course, "workspace", lambda cell: cell["metadata"].pop("figure"))
    assert chapter_problems(course, 2) == [
        "notebooks/02-forward-kinematics.ipynb marks other figures than its twin: run "
        "`python3 course.py execute notebooks/02-forward-kinematics.md`"]


def test_a_gallery_that_disagrees_with_the_manifests(course):
    gallery = course / "notebooks/figures.md"
    edit(gallery, "| the workspace | 20,000 random", "| the workspace | 10,000 random")
    (problem,) = units.gallery_problems(manifests.chapters(course), course)
    assert problem.startswith("notebooks/figures.md: section '## 02 Forward kinematics' "
                              "differs from notebooks/02-forward-kinematics.toml at row 3: the "
                              "gallery has 'the workspace | 10,000 random tool positions")


def test_a_task_whose_points_disagree_with_the_sources_metadata(course):
    edit(course / f"course/source/{FK}/assignment.toml", "id = 'closed-form'\npoints = 3",
         "id = 'closed-form'\npoints = 4")
    assert assignment_problems(course, FK) == [
        f"course/source/{FK}/{FK}.md: task 'closed-form' has 3 points in the source's nbgrader "
        f"metadata (cell 'test-closed-form'), 4 in course/source/{FK}/assignment.toml",
        f"course/source/{FK}/{FK}.md: the heading of task 2 should start '## Task 2 (4 points)', "
        "as its manifest says"]


def test_a_name_the_task_asks_for_that_its_cells_do_not_define_or_check(course):
    edit(course / f"course/source/{FK}/assignment.toml", "names = ['tool_xy']",
         "names = ['tool_yx']")
    assert assignment_problems(course, FK) == [
        f"course/source/{FK}/{FK}.md: task 'closed-form' asks for 'tool_yx', which its answer "
        "cell does not define",
        f"course/source/{FK}/{FK}.md: task 'closed-form' asks for 'tool_yx', which its test "
        "cell 'test-closed-form' never checks",
        f"course/source/{FK}/assignment.toml: wrong answer 1 of task 'closed-form' does not "
        "define 'tool_yx' (it would fail as a NameError, not get a hint)"]


def test_a_graded_cell_the_manifest_does_not_list(course):
    manifest = course / f"course/source/{FK}/assignment.toml"
    text = manifest.read_text(encoding="utf-8")
    start = text.index("[[tasks]]\nid = 'explain-singular'")
    manifest.write_text(text[:start] + text[text.index("[variants", start):])
    problems = assignment_problems(course, FK)
    assert problems[0] == (f"course/source/{FK}/{FK}.md grades the cell 'explain-singular', "
                           "which its manifest does not list")
    assert f"course/source/{FK}/{FK}.md has 5 '## Task' headings for 4 tasks" in problems


def test_variants_the_source_uses_and_the_manifest_lacks(course):
    manifest = course / f"course/source/{FK}/assignment.toml"
    text = manifest.read_text(encoding="utf-8")
    manifest.write_text(text[:text.index("[variants.fk-singular]")])
    assert assignment_problems(course, FK) == [
        f"course/source/{FK}/{FK}.md uses the variant 'fk-singular', which its manifest does "
        "not list",
        f"course/source/{FK}/{FK}.md: a hashed check uses 'fk-singular', which is no variant "
        "of its manifest"]
    assert units.problems(course)[-1] == (
        "robotlab/course/variants.json is not what the assignments' manifests say: run "
        "`python3 course.py units --write`")


def test_a_hashed_check_that_rounds_otherwise_or_lacks_its_answer(course):
    manifest = course / f"course/source/{FK}/assignment.toml"
    edit(manifest, "answer = 'tool_position'\ndecimals = 2",
         "answer = 'tool_place'\ndecimals = 3")
    assert assignment_problems(course, FK) == [
        f"course/source/{FK}/{FK}.md: the hashed check of 'fk-predict' rounds to 2 decimals, "
        "its manifest says 3",
        f"course/source/{FK}/answers.py defines no function 'tool_place' (named by "
        f"course/source/{FK}/assignment.toml for 'fk-predict')"]


def test_a_variant_changed_in_its_manifest_only(course):
    edit(course / f"course/source/{FK}/assignment.toml", "[90, 2, 0],", "[90, 2.5, 0],")
    assert units.problems(course) == [
        "robotlab/course/variants.json is not what the assignments' manifests say: run "
        "`python3 course.py units --write`"]
    units.write_variants(course)
    assert units.problems(course) == []
    written = json.loads((course / units.VARIANTS_FILE).read_text())["variants"]
    assert written["fk-predict"][0] == [90, 2.5, 0]


def test_a_unit_without_its_manifest(course):
    (course / "notebooks/06-statics.toml").unlink()
    (course / "course/source/statics/assignment.toml").unlink()
    problems = units.problems(course)
    assert "notebooks/06-statics.md has no manifest 06-statics.toml (`python3 course.py " \
           "new-chapter` makes a chapter with all its parts)" in problems
    assert "course/source/statics/ has no assignment.toml (`python3 course.py new-assignment` " \
           "makes an assignment with all its parts)" in problems
    assert "course/source/ik-trajectory/assignment.toml: chapter '06' does not exist" \
        not in problems  # chapter 06's assignment is statics, whose manifest is gone


def test_a_manifest_without_a_field_or_with_a_wrong_type(course):
    manifest = course / "notebooks/02-forward-kinematics.toml"
    edit(manifest, 'title = "Forward kinematics"\n', "")
    assert units.problems(course)[0] == "notebooks/02-forward-kinematics.toml: 'title' is missing"
    with pytest.raises(manifests.ManifestError, match="'title' is missing"):
        manifests.chapters(course)
    edit(course / f"course/source/{FK}/assignment.toml", "points = 3", "points = 'three'")
    with pytest.raises(manifests.ManifestError, match="'points' must be a whole number, got"):
        manifests.assignments(course)


def test_what_is_left_to_write_is_listed_by_file_and_line(course):
    before = units.to_write(course)
    twin = course / "notebooks/02-forward-kinematics.md"
    edit(twin, "## Key takeaways\n", f"## Key takeaways\n\n{units.TO_WRITE} one more.\n")
    number = twin.read_text(encoding="utf-8").splitlines().index(f"{units.TO_WRITE} one more.")
    assert [line for line in units.to_write(course) if line not in before] == [
        f"notebooks/02-forward-kinematics.md:{number + 1}: {units.TO_WRITE} one more."]


def test_the_variants_a_student_gets_are_the_manifests():
    from robotlab.course import exercises as ex

    assert list(ex.VARIANTS) == [v.name for a in manifests.assignments() for v in a.variants]
    for assignment in manifests.assignments():
        for variant in assignment.variants:
            assert ex.VARIANTS[variant.name] == list(variant.values)
    with pytest.raises(ValueError, match=r"no assignment 'nope': the assignments are \["):
        manifests.assignment("nope")


@pytest.mark.parametrize(("make", "message"), [
    (lambda s: s.new_chapter("02", "more-kinematics", "More"),
     "not made: chapter 02 exists (02-forward-kinematics)"),
    (lambda s: s.new_chapter("7", "dynamics", "Dynamics"),
     "not made: the chapter number must have two digits, like 07 (got '7')"),
    (lambda s: s.new_chapter("07", "Dynamics", "Dynamics"),
     "not made: the name must be lowercase words joined by '-', like dynamics (got 'Dynamics')"),
    (lambda s: s.new_assignment("statics", "06"), "not made: course/source/statics exists"),
    (lambda s: s.new_assignment("dynamics", "42"),
     "not made: no chapter 42: the chapters are [0, 1, 2"),
])
def test_the_scaffolds_refuse_what_exists_or_is_misnamed_before_writing(make, message):
    """(Making a whole unit is tests/system/test_scaffolds.py, in a copy of the repository.)"""
    from robotlab_tools.authoring import scaffold

    before = sorted(p for p in ROOT.glob("notebooks/*") if p.is_file())
    with pytest.raises(SystemExit, match="^" + re.escape(message)):
        make(scaffold)
    assert sorted(p for p in ROOT.glob("notebooks/*") if p.is_file()) == before
