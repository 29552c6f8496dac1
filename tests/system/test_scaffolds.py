"""`course.py new-chapter` and `new-assignment`, in a copy of the repository: the units they
make pass every unit check and the content tests of what they touched (twins, questions,
navigation, outputs, the assignment's solution and wrong answers in every variant, strict
nbval of the new chapter and of the start page whose contents table grew), and fail only the
check that lists what is left to write, each line marked in the new unit's own files."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from robotlab_tools import ROOT
from robotlab_tools.authoring import units

CHAPTER, NAME, TITLE = "07", "dynamics", "Dynamics"


def run(copy: Path, *args: str, timeout: int = 900) -> subprocess.CompletedProcess:
    """``python args`` in the copy, importing the copy's robotlab and tools."""
    env = dict(os.environ, PYTHONPATH=str(copy), PYTHONHASHSEED="0", JUPYTER_PLATFORM_DIRS="1")
    return subprocess.run([sys.executable, *args], cwd=copy, env=env, capture_output=True,
                          text=True, timeout=timeout)


@pytest.fixture(scope="module")
def scaffolded(tmp_path_factory) -> Path:
    """The repository's files (those git knows or would add) copied, then a chapter and its
    assignment scaffolded there."""
    copy = tmp_path_factory.mktemp("scaffold") / "robotlab"
    listed = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT,
                            capture_output=True, text=True, check=True).stdout
    for name in filter(None, listed.split("\0")):
        if (ROOT / name).is_file():
            (copy / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, copy / name)
    for args in (("chapter", CHAPTER, NAME, TITLE), ("assignment", NAME, "--chapter", CHAPTER)):
        made = run(copy, "-m", "robotlab_tools.authoring.scaffold", *args)
        assert made.returncode == 0, made.stdout + made.stderr
        assert "Still to write" in made.stdout, made.stdout
    return copy


def test_the_scaffolds_make_every_part_of_a_unit(scaffolded):
    for part in (f"notebooks/{CHAPTER}-{NAME}.md", f"notebooks/{CHAPTER}-{NAME}.ipynb",
                 f"notebooks/{CHAPTER}-{NAME}.toml", f"robotlab/course/questions/ch{CHAPTER}.py",
                 f"course/source/{NAME}/{NAME}.md", f"course/source/{NAME}/{NAME}.ipynb",
                 f"course/source/{NAME}/assignment.toml", f"course/source/{NAME}/answers.py"):
        assert (scaffolded / part).is_file(), part
    assert f"## {CHAPTER} {TITLE}\n" in (scaffolded / "notebooks/figures.md").read_text()
    assert f"| `{NAME}` | {CHAPTER} |" in (scaffolded / "README.md").read_text()
    assert f'"{NAME}-predict": [' in (scaffolded / units.VARIANTS_FILE).read_text()


def test_the_unit_checks_pass_and_list_only_what_is_left_to_write(scaffolded):
    checked = run(scaffolded, "-m", "robotlab_tools.authoring.units")
    assert checked.returncode == 1, checked.stdout + checked.stderr
    assert "Problems" not in checked.stdout, checked.stdout
    assert f"chapter {CHAPTER} {TITLE}: questions 2, figures 1" in checked.stdout
    assert f"assignment {NAME} (chapter {CHAPTER}): tasks 3" in checked.stdout
    left = checked.stdout.split("Still to write", 1)[1].splitlines()[1:]
    files = {line.split(":", 1)[0] for line in left if line}
    assert files == {f"notebooks/{CHAPTER}-{NAME}.md", f"notebooks/{CHAPTER}-{NAME}.toml",
                     "notebooks/figures.md", f"robotlab/course/questions/ch{CHAPTER}.py",
                     f"course/source/{NAME}/{NAME}.md", f"course/source/{NAME}/assignment.toml",
                     f"course/source/{NAME}/answers.py", "README.md"}
    assert all(units.TO_WRITE in line for line in left if line)


def test_the_content_tests_fail_only_on_what_is_left_to_write(scaffolded):
    tested = run(scaffolded, "-m", "pytest", "-n", "0", "-q",
                 "tests/content/test_units.py", "tests/content/test_twins.py",
                 "tests/content/test_quiz.py", "tests/content/test_notebook.py",
                 "tests/content/test_chapter_outputs.py", "tests/content/test_exercises.py",
                 f"notebooks/{CHAPTER}-{NAME}.ipynb", "notebooks/00-start-here.ipynb",
                 "notebooks/figures.ipynb", timeout=1800)
    summary = tested.stdout.strip().splitlines()
    failed = [line for line in summary if line.startswith("FAILED")]
    assert [line.split(" ")[1] for line in failed] == [
        "tests/content/test_units.py::test_nothing_is_left_to_write"], tested.stdout[-5000:]
    assert f"notebooks/{CHAPTER}-{NAME}.md:" in tested.stdout  # the lines to write, named
    assert "1 failed" in summary[-1], summary[-1]
