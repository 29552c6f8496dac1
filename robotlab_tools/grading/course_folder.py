"""The nbgrader course folder (``course/``) and running nbgrader in it."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from robotlab_tools import ROOT

COURSE = ROOT / "course"


def assignments(course: Path = COURSE) -> list[str]:
    return sorted(p.name for p in (course / "source").iterdir() if p.is_dir())


def nbgrader(course: Path, *args: str, check: bool = True,
             env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """Run an nbgrader command in the course folder; with ``check``, stop if it fails."""
    # nbgrader runs the `alembic` command of its own environment to set up the gradebook.
    path = f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"
    result = subprocess.run([sys.executable, "-m", "nbgrader", *args], cwd=course,
                            capture_output=True, text=True,
                            env=dict(os.environ, PATH=path, **(env or {})))
    if check and result.returncode:
        sys.exit(f"nbgrader {' '.join(args)} failed:\n{result.stdout}\n{result.stderr}")
    return result


def generate(course: Path = COURSE) -> None:
    """Release every assignment: solutions replaced by stubs, hidden tests removed."""
    for name in assignments(course):
        nbgrader(course, "generate_assignment", name, "--force")
