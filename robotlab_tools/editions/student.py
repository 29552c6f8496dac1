"""The student edition: the chapter notebooks, the released assignments, robotlab, the
students' README and their two commands; no solution, no hidden test.

    python -m robotlab_tools.editions.student [OUT]   (default build/student-edition)
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

from robotlab_tools.grading.course_folder import COURSE, ROOT, generate

FORBIDDEN = ("BEGIN SOLUTION", "END SOLUTION", "BEGIN HIDDEN TESTS", "END HIDDEN TESTS",
             "BEGIN MARK SCHEME", "**Rubric**")
# nbgrader's JupyterLab parts for instructors (and for an exchange this course does not use),
# off in the student edition; its Validate button stays.
INSTRUCTOR_PLUGINS = ("@jupyter/nbgrader:formgrader", "@jupyter/nbgrader:create-assignment",
                      "@jupyter/nbgrader:course-list", "@jupyter/nbgrader:assignment-list",
                      "@jupyter/nbgrader:menu")
# Of robotlab_tools, what students need: `course.py validate`.
STUDENT_TOOLS = ("__init__.py", "grading/__init__.py", "grading/validate.py")


def student_edition(out: Path, course: Path = COURSE, release: bool = True) -> Path:
    """Build the student edition in ``out`` and check it holds no solution or hidden test.
    ``release=False`` reuses the assignments already in ``course/release``."""
    if release:
        generate(course)
    if out.exists():
        shutil.rmtree(out)
    ignore = shutil.ignore_patterns("__pycache__", ".ipynb_checkpoints", "*.egg-info")
    # The chapters without their text twins and pairing (authors' files): students read and
    # run the notebooks.
    shutil.copytree(ROOT / "notebooks", out / "notebooks", ignore=shutil.ignore_patterns(
        "__pycache__", ".ipynb_checkpoints", "*.md", "jupytext.toml"))
    # Under notebooks/, so that `course.py lab` (JupyterLab on notebooks/) shows them.
    shutil.copytree(course / "release", out / "notebooks" / "assignments", ignore=ignore)
    shutil.copytree(ROOT / "robotlab", out / "robotlab", ignore=ignore)
    shutil.copytree(ROOT / "jupyter-config", out / "jupyter-config", ignore=ignore)
    labconfig = out / "jupyter-config" / "labconfig"
    labconfig.mkdir()
    (labconfig / "page_config.json").write_text(json.dumps(
        {"disabledExtensions": dict.fromkeys(INSTRUCTOR_PLUGINS, True)}, indent=2))
    for name in STUDENT_TOOLS:
        (out / "robotlab_tools" / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / "robotlab_tools" / name, out / "robotlab_tools" / name)
    for name in ("pyproject.toml", "environment.txt", "course.py"):
        shutil.copy2(ROOT / name, out / name)
    shutil.copy2(course / "README-students.md", out / "README.md")
    leaks = [f"{path.relative_to(out)}: {marker}"
             for path in out.rglob("*") if path.is_file() for marker in FORBIDDEN
             if marker in path.read_text(encoding="utf-8", errors="ignore")]
    if leaks:
        sys.exit("the student edition would leak solutions or hidden tests:\n" + "\n".join(leaks))
    return out


def main(args: list[str]) -> None:
    out = Path(args[0]) if args else ROOT / "build" / "student-edition"
    print(f"student edition in {student_edition(out.resolve())}")


if __name__ == "__main__":
    main(sys.argv[1:])
