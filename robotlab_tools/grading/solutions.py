"""The worked solutions of every assignment, to release after the deadline.

    python -m robotlab_tools.grading.solutions [OUT]   (default build/solutions/<assignment>/)

nbgrader's generate_solution: the solutions and the visible checks, no hidden tests (they are
the next class's) and no mark scheme; executed for the student id ``SOLUTIONS_ID``.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from .course_folder import COURSE, ROOT, assignments, generate, nbgrader

# The student id the worked solutions are executed for (their code works for any id).
SOLUTIONS_ID = "worked-example"
# Lines of the generated solutions that are only noise for a reader.
NOISE = ("### BEGIN SOLUTION", "### END SOLUTION", "YOUR ANSWER HERE")


def solutions(out: Path, course: Path = COURSE, release: bool = True) -> Path:
    """Write the worked solutions in ``out/<assignment>/<assignment>.ipynb``.
    ``release=False``: the assignments are already generated (the gradebook knows them)."""
    import nbformat

    if release:
        generate(course)
    for name in assignments(course):
        nbgrader(course, "generate_solution", name, "--force",
                 env={"ROBOTLAB_STUDENT_ID": SOLUTIONS_ID})
    if out.exists():
        shutil.rmtree(out)
    shutil.copytree(course / "solution", out, ignore=shutil.ignore_patterns(".*"))
    for path in out.rglob("*.ipynb"):
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            lines = [line for line in cell.source.splitlines() if line.strip() not in NOISE]
            cell.source = "\n".join(lines).strip("\n")
        nbformat.write(nb, path)
    return out


def main(args: list[str]) -> None:
    out = Path(args[0]) if args else ROOT / "build" / "solutions"
    print(f"worked solutions in {solutions(out.resolve())}")


if __name__ == "__main__":
    main(sys.argv[1:])
