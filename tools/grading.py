"""Instructor commands for the graded exercises (nbgrader course in ``course/``).

    python tools/grading.py student-edition [OUT]   build the student edition (default
                                                    build/student-edition): chapter notebooks,
                                                    released assignments in notebooks/assignments,
                                                    robotlab, a README for students; no solutions
    python tools/grading.py autograde SUBMISSIONS   grade SUBMISSIONS/<student>/<assignment>/,
                                                    print the scores, write course/grades.csv
                                                    and feedback in course/feedback/
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from datetime import datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COURSE = ROOT / "course"
FORBIDDEN = ("BEGIN SOLUTION", "END SOLUTION", "BEGIN HIDDEN TESTS", "END HIDDEN TESTS")


def assignments(course: Path = COURSE) -> list[str]:
    return sorted(p.name for p in (course / "source").iterdir() if p.is_dir())


def nbgrader(course: Path, *args: str) -> subprocess.CompletedProcess:
    # nbgrader runs the `alembic` command of its own environment to set up the gradebook.
    path = f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"
    result = subprocess.run([sys.executable, "-m", "nbgrader", *args], cwd=course,
                            capture_output=True, text=True, env=dict(os.environ, PATH=path))
    if result.returncode:
        sys.exit(f"nbgrader {' '.join(args)} failed:\n{result.stdout}\n{result.stderr}")
    return result


def generate(course: Path = COURSE) -> None:
    """Release every assignment: solutions replaced by stubs, hidden tests removed."""
    for name in assignments(course):
        nbgrader(course, "generate_assignment", name, "--force")


def student_edition(out: Path, course: Path = COURSE, release: bool = True) -> Path:
    """Build the student edition in ``out`` and check it holds no solution or hidden test.
    ``release=False`` reuses the assignments already in ``course/release``."""
    if release:
        generate(course)
    if out.exists():
        shutil.rmtree(out)
    ignore = shutil.ignore_patterns("__pycache__", ".ipynb_checkpoints", "*.egg-info")
    shutil.copytree(ROOT / "notebooks", out / "notebooks", ignore=ignore)
    # Under notebooks/, so that `course.py lab` (JupyterLab on notebooks/) shows them.
    shutil.copytree(course / "release", out / "notebooks" / "assignments", ignore=ignore)
    shutil.copytree(ROOT / "robotlab", out / "robotlab", ignore=ignore)
    shutil.copytree(ROOT / "jupyter-config", out / "jupyter-config", ignore=ignore)
    (out / "tools").mkdir()
    shutil.copy2(ROOT / "tools" / "validate.py", out / "tools" / "validate.py")
    for name in ("pyproject.toml", "environment.txt", "course.py"):
        shutil.copy2(ROOT / name, out / name)
    shutil.copy2(course / "README-students.md", out / "README.md")
    leaks = [f"{path.relative_to(out)}: {marker}"
             for path in out.rglob("*.ipynb") for marker in FORBIDDEN
             if marker in path.read_text(encoding="utf-8")]
    if leaks:
        sys.exit("the student edition would leak solutions or hidden tests:\n" + "\n".join(leaks))
    return out


def autograde(submissions: Path, course: Path = COURSE,
              release: bool = True) -> dict[tuple[str, str], tuple[float, float]]:
    """Grade every <student>/<assignment>/ folder of ``submissions``; return (score, max) per
    (student, assignment). ``release=False``: the assignments are already generated."""
    from nbgrader.api import Gradebook

    if release:
        generate(course)
    graded = set()
    for folder in sorted(p for p in submissions.glob("*/*") if p.is_dir()):
        student, assignment = folder.parent.name, folder.name
        if assignment not in assignments(course):
            sys.exit(f"{folder}: no assignment named {assignment!r} "
                     f"(assignments: {', '.join(assignments(course))})")
        target = course / "submitted" / student / assignment
        if target.exists():
            shutil.rmtree(target)
        shutil.copytree(folder, target)
        if not (target / "timestamp.txt").exists():
            (target / "timestamp.txt").write_text(datetime.now().strftime("%Y-%m-%d %H:%M:%S"))
        graded.add(assignment)
    for assignment in sorted(graded):
        nbgrader(course, "autograde", assignment, "--create", "--force")
        nbgrader(course, "generate_feedback", assignment, "--force")
    nbgrader(course, "export", "--to", str(course / "grades.csv"))
    scores = {}
    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gradebook:
        for assignment in sorted(graded):
            for submission in gradebook.assignment_submissions(assignment):
                scores[(submission.student_id, assignment)] = (submission.score,
                                                               submission.max_score)
    return scores


def main(args: list[str]) -> None:
    if not args or args[0] not in ("student-edition", "autograde"):
        sys.exit(__doc__)
    if args[0] == "student-edition":
        out = Path(args[1]) if len(args) > 1 else ROOT / "build" / "student-edition"
        print(f"student edition in {student_edition(out.resolve())}")
        return
    if len(args) < 2:
        sys.exit("autograde needs the folder of submissions: SUBMISSIONS/<student>/<assignment>/")
    scores = autograde(Path(args[1]).resolve())
    print(f"{'student':20} {'assignment':22} score")
    for (student, assignment), (score, max_score) in sorted(scores.items()):
        print(f"{student:20} {assignment:22} {score:g} / {max_score:g}")
    print(f"grades: {COURSE / 'grades.csv'}; feedback: {COURSE / 'feedback'}")


if __name__ == "__main__":
    main(sys.argv[1:])
