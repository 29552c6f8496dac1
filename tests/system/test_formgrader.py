"""The instructor's manual grading in a real browser: nbgrader's formgrader in JupyterLab
(headless Chromium driven by Playwright, as tests/system/test_browser.py).

A class's forward-kinematics submissions are autograded through the sandbox; then the
instructor opens JupyterLab in the course folder, Nbgrader -> Formgrader, Manual Grading, the
assignment, the notebook and a submission, reads the student's written answer beside the
model answer and rubric (the grader's notes: in formgrader only, never in the student's copy
or feedback), gives a score and a comment; the gradebook (nbgrader's API) then holds the
automatic points plus the hand-given ones, and the student's feedback shows the comment.
Screenshots go to ``tests/browser-artifacts/formgrader-*.png``.
"""

from __future__ import annotations

import re
import time
from pathlib import Path

import nbformat
import pytest

from robotlab_tools.grading import autograde
from robotlab_tools.grading.course_folder import nbgrader
from robotlab_tools.grading.feedback import GRADER_NOTES
from robotlab_tools.testing.browser import TOKEN, chromium, lab_server, require_chromium
from tests.system.graded_course import ROOT, answer_cells, released_course, submission, task_points

playwright_api = require_chromium()
expect = playwright_api.expect
ARTIFACTS = ROOT / "tests" / "browser-artifacts"
NAME = "forward-kinematics"
WRITTEN = "explain-singular"  # the hand-graded task 5
STUDENT = "ewa"
# The student's own explanation, with markup that must show as text, never run.
ANSWER = ("At q = 0 every revolute axis lies on one line through the base, so no joint moves "
          "the tool along that line. <script>window.pwned = true</script>")
SCORE, COMMENT = 2, "Right reason; say who carries the force along X0 (the structure)."


@pytest.fixture(scope="module")
def course(tmp_path_factory) -> Path:
    """A released course with two autograded submissions: ``STUDENT``'s (every automatic
    task solved, the written answer their own) and a blank one."""
    course = released_course(tmp_path_factory, only=NAME)
    folder = tmp_path_factory.mktemp("submissions")
    solved = submission(course, NAME, "source")
    answer_cells(solved)[WRITTEN].source = ANSWER
    for student, nb in ((STUDENT, solved), ("blank", submission(course, NAME, "release"))):
        (folder / student / NAME).mkdir(parents=True)
        nbformat.write(nb, folder / student / NAME / f"{NAME}.ipynb")
    grades = autograde.autograde(folder, course, release=False)
    auto = sum(p for p, how in task_points(course, NAME).values() if how == "auto")
    assert grades[(STUDENT, NAME)].score == auto  # the written answer waits for the instructor
    return course


def snap(page, step: str) -> None:
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / f"formgrader-{step}.png"))


def gradebook_entry(course: Path):
    """(the submission's total, the written answer's manual score and comment), read with
    nbgrader's gradebook API."""
    from nbgrader.api import Gradebook

    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gradebook:
        total = gradebook.find_submission(NAME, STUDENT).score
        grade = gradebook.find_grade(WRITTEN, NAME, NAME, STUDENT)
        comment = gradebook.find_comment(WRITTEN, NAME, NAME, STUDENT)
        return total, grade.manual_score, comment.manual_comment


def test_instructor_grades_a_written_answer_in_formgrader(course, tmp_path):
    points = task_points(course, NAME)
    auto = sum(p for p, how in points.values() if how == "auto")
    assert gradebook_entry(course)[:2] == (auto, None)  # not graded by hand yet
    with lab_server(tmp_path, folder=course) as url, chromium(tmp_path / "profile") as context:
        page = context.new_page()
        try:
            page.goto(f"{url}/lab?token={TOKEN}")
            page.locator(".lm-MenuBar-item", has_text="Nbgrader").click()
            page.get_by_role("menuitem", name="Formgrader", exact=True).click()
            frame = page.frame_locator("iframe").first
            frame.get_by_role("link", name="Manual Grading").click()
            frame.locator("table a", has_text=NAME).first.click()  # the assignment
            frame.locator("table a", has_text=NAME).first.click()  # its notebook
            waiting = frame.locator("tr", has=frame.locator(".needs-manual-grade .glyphicon-ok"))
            expect(waiting).to_have_count(1)  # the blank written answer scored 0 as it is
            snap(page, "submissions")
            waiting.locator("a.name-hidden").click()  # "Submission #N": names hidden
            answer = frame.locator(".nbgrader_cell", has=frame.locator(f"#{WRITTEN}"))
            expect(answer).to_contain_text("every revolute axis lies on one line",
                                           timeout=30_000)
            expect(answer).to_contain_text("<script>")  # shown as text, not run
            notes = frame.locator(".text_cell_render", has_text=GRADER_NOTES)
            expect(notes).to_contain_text("Model answer.")
            expect(notes).to_contain_text("Rubric")
            expect(answer.locator(".score").first).to_have_attribute("id", WRITTEN)
            assert f"/ {points[WRITTEN][0]:.1f}" in answer.inner_text()
            answer.locator(f"#{WRITTEN}").fill(str(SCORE))
            answer.locator(f"#{WRITTEN}").press("Tab")
            answer.locator(f"#{WRITTEN}-comment").fill(COMMENT)
            answer.locator(f"#{WRITTEN}-comment").press("Tab")
            deadline = time.monotonic() + 30
            while gradebook_entry(course)[1:] != (SCORE, COMMENT):
                assert time.monotonic() < deadline, gradebook_entry(course)
                time.sleep(0.3)
            snap(page, "graded")
            assert not page.evaluate("() => Boolean(window.pwned)")
            assert not frame.locator("body").evaluate("() => Boolean(window.pwned)")
        except Exception:
            snap(page, "FAILED")
            raise
    assert gradebook_entry(course) == (auto + SCORE, SCORE, COMMENT)
    # The student's feedback: the score and the comment, not the grader's notes.
    nbgrader(course, "generate_feedback", NAME, "--force")
    html = (course / "feedback" / STUDENT / NAME / f"{NAME}.html").read_text()
    assert COMMENT in html
    assert re.search(rf"Score: {auto + SCORE:g}(\.0)? / {sum(p for p, _ in points.values()):g}",
                     html), html[:400]
    assert GRADER_NOTES not in html and "Rubric" not in html
