#!/usr/bin/env python3
"""The course's commands. Needs only Python 3.11+; creates ./.venv from environment.txt.

    python3 course.py lab        open the course: JupyterLab on notebooks/
    python3 course.py test       run every test: ruff, unit tests, doctests, notebooks (nbval)
    python3 course.py test --fast   the author's loop: the unit and content tiers only
    python3 course.py execute [NOTEBOOK|TWIN ...]  update notebooks from their text twins
                                 (.md) and re-execute them in a fresh kernel (authors)
    python3 course.py units [--write]   check every chapter and assignment against its
                                 manifest, list what is left to write (--write: robotlab's
                                 variants.json from the assignments' manifests)
    python3 course.py new-chapter NN name "Title"     a new chapter with all its parts
    python3 course.py new-assignment name --chapter NN   a new assignment with all its parts
    python3 course.py bench      run the benchmarks and print their table
    python3 course.py bench-hub  measure the class hub: 30 servers, grading (root only)
    python3 course.py slides [--check [NOTEBOOK ...]]  every chapter as offline reveal.js
                                 slides in build/slides/ (--check: each chapter's slides)
    python3 course.py book [OUT]  the course as a static site in build/book/ (offline)
    python3 course.py validate [NOTEBOOK ...] check graded exercises as the grader will
                                 (default: notebooks/assignments/, the student edition's)
    python3 course.py student-edition [OUT]   build the student edition (instructors)
    python3 course.py autograde [--trust-submissions] SUBMISSIONS   grade a folder of
                                 submissions (instructors; in a sandbox, which needs root)
    python3 course.py solutions [OUT]         the worked solutions, for after the deadline
    python3 course.py hub [COMMAND]   the class hub (as root): serve (default), install,
                                 accounts ROSTER, release A, grade A (hub --help)

The student edition has only lab and validate; the others need the developers' repository.

Extra arguments go to the tool: ``course.py test -k fk``, ``course.py lab --port 8890``,
``course.py execute notebooks/02-forward-kinematics.ipynb``.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import time
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
BIN = VENV / ("Scripts" if os.name == "nt" else "bin")
PYTHON = BIN / ("python.exe" if os.name == "nt" else "python")
STAMP = VENV / ".robotlab-environment"
ENV_FILES = ("environment.txt", "pyproject.toml", "hub/requirements.txt")
HUB = ROOT / "hub"
# The editions' tools, installed on first use of `slides` or `book`: reveal.js and MathJax from
# npm (robotlab_tools/editions/assets/package-lock.json), the book's Sphinx stack in its own
# venv.
EDITIONS = ROOT / "robotlab_tools" / "editions" / "assets"
BOOK_VENV = ROOT / ".venv-book"
BOOK_REQUIREMENTS = ROOT / "requirements-book.txt"


def environment_hash(files=ENV_FILES) -> str:
    digest = hashlib.sha256()
    for name in files:
        if (ROOT / name).exists():  # the student edition has no hub/
            digest.update((ROOT / name).read_bytes())
    return digest.hexdigest()


def ensure_environment() -> None:
    """Create .venv and install environment.txt, unless it is already installed as is."""
    if sys.version_info < (3, 11):  # noqa: UP036 - this script may be run by an old Python
        sys.exit(f"robotlab needs Python 3.11 or newer; this is {sys.version.split()[0]}. "
                 "Run this script with python3.11 (or newer).")
    wanted = environment_hash()
    if STAMP.exists() and STAMP.read_text() == wanted and PYTHON.exists():
        return
    if not PYTHON.exists():
        print(f"Creating the course environment in {VENV} ...", flush=True)
        create_venv()
    print("Installing environment.txt (a few minutes on a fresh machine) ...", flush=True)
    run([PYTHON, "-m", "pip", "install", "--quiet", "--upgrade", "pip"])
    hub = ["-r", HUB / "requirements.txt"] if (HUB / "requirements.txt").exists() else []
    run([PYTHON, "-m", "pip", "install", "--quiet", "-r", ROOT / "environment.txt", *hub])
    STAMP.write_text(wanted)


def create_venv(where: Path | None = None) -> None:
    """``python3 -m venv .venv`` (or ``where``) with pip; a clear message where the system lacks
    ensurepip."""
    where = where or VENV  # looked up when called (the tests point VENV elsewhere)
    try:
        venv.create(where, with_pip=True)
    except (subprocess.CalledProcessError, OSError) as error:
        shutil.rmtree(where, ignore_errors=True)  # a half-made venv would fail the next run
        sys.exit(f"Could not create {where} ({error}).\nThis Python cannot make virtual "
                 "environments with pip. On Debian or Ubuntu: sudo apt install python3-venv "
                 "(or python3.X-venv for your version), then run this command again.")


def ensure_npm(folder: Path, what: str) -> None:
    """``npm ci`` in ``folder`` (the packages its package-lock.json pins, ``what`` for the
    messages), unless already installed from that lock file."""
    stamp = folder / "node_modules" / ".robotlab-installed"
    lock = folder / "package-lock.json"
    wanted = environment_hash([lock.relative_to(ROOT)])
    if stamp.exists() and stamp.read_text() == wanted:
        return
    npm = shutil.which("npm")
    if npm is None:
        sys.exit(f"This command needs {what} from npm, and this machine has no npm. "
                 "On Debian or Ubuntu: sudo apt install npm; then run this again.")
    print(f"Installing {what} ({lock.relative_to(ROOT)}) ...", flush=True)
    run([npm, "ci", "--no-audit", "--no-fund", "--loglevel=error", "--prefix", folder])
    stamp.write_text(wanted)


def ensure_npm_assets() -> None:
    """reveal.js and MathJax for the slides and the book, in
    robotlab_tools/editions/assets/node_modules."""
    ensure_npm(EDITIONS, "reveal.js and MathJax")


def ensure_book_environment() -> None:
    """.venv-book with requirements-book.txt (the book's Sphinx stack), unless installed."""
    python = BOOK_VENV / PYTHON.relative_to(VENV)
    stamp = BOOK_VENV / ".robotlab-environment"
    wanted = environment_hash([BOOK_REQUIREMENTS.name])
    if stamp.exists() and stamp.read_text() == wanted and python.exists():
        return
    if not python.exists():
        print(f"Creating the book's environment in {BOOK_VENV} ...", flush=True)
        create_venv(BOOK_VENV)
    print("Installing requirements-book.txt (about a minute) ...", flush=True)
    run([python, "-m", "pip", "install", "--quiet", "-r", BOOK_REQUIREMENTS])
    stamp.write_text(wanted)


def run(command: list, **kwargs) -> None:
    result = subprocess.run([str(c) for c in command], cwd=ROOT, **kwargs)
    if result.returncode:
        sys.exit(result.returncode)


def tool_env() -> dict:
    env = dict(os.environ, PYTHONHASHSEED="0", JUPYTER_PLATFORM_DIRS="1",
               PYDEVD_DISABLE_FILE_VALIDATION="1")
    env["PATH"] = f"{BIN}{os.pathsep}{env.get('PATH', '')}"
    return env


def lab_env() -> dict:
    """The tools' environment plus the course's server settings (jupyter-config/)."""
    env = tool_env()
    env["JUPYTER_CONFIG_PATH"] = os.pathsep.join(
        p for p in (str(ROOT / "jupyter-config"), env.get("JUPYTER_CONFIG_PATH")) if p)
    return env


def lab(args: list[str]) -> None:
    # Jupyter refuses to start as root unless told; in a container root is the only user.
    as_root = ["--allow-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []
    run([PYTHON, "-m", "jupyter", "lab", "--notebook-dir", ROOT / "notebooks", *as_root,
         *args], env=lab_env())


# The class hub's end-to-end test starts 30 JupyterLab servers at once: on a 2-core machine it
# runs on its own, after the rest, so that its load cannot push other tests' kernels past the
# grader's time limits.
ALONE = "tests/system/test_hub.py"


def test(args: list[str]) -> None:
    """ruff, then pytest: everything (the hub's test alone, last), or ``--fast``: the unit and
    content tiers (no browser, sandbox, hub, editions or Octave), with the time it took."""
    run([PYTHON, "-m", "ruff", "check", "."], env=tool_env())
    if args[:1] == ["--fast"]:
        started = time.monotonic()
        run([PYTHON, "-m", "pytest", "-m", "not system", *args[1:]], env=tool_env())
        print(f"course.py test --fast: the unit and content tiers passed in "
              f"{time.monotonic() - started:.0f} s", flush=True)
        return
    if args:
        run([PYTHON, "-m", "pytest", *args], env=tool_env())
        return
    run([PYTHON, "-m", "pytest", f"--ignore={ALONE}"], env=tool_env())
    run([PYTHON, "-m", "pytest", ALONE], env=tool_env())


def tool(module: str):
    """A command of robotlab_tools (``module`` its dotted path in that package)."""
    def run_tool(args: list[str]) -> None:
        run([PYTHON, "-m", f"robotlab_tools.{module}", *args], env=tool_env())
    return run_tool


def bench(args: list[str]) -> None:
    run([PYTHON, ROOT / "benchmarks" / "run.py", *args], env=tool_env())


def slides(args: list[str]) -> None:
    if args[:1] != ["--check"]:
        ensure_npm_assets()
    tool("editions.slides")(args)


def book(args: list[str]) -> None:
    ensure_npm_assets()
    ensure_book_environment()
    tool("editions.book")(args)


def bench_hub(args: list[str]) -> None:
    ensure_proxy()
    run([PYTHON, ROOT / "benchmarks" / "hub.py", *args], env=tool_env())


def ensure_proxy() -> None:
    """configurable-http-proxy for the class hub, in hub/node_modules."""
    ensure_npm(HUB, "configurable-http-proxy")


def hub(args: list[str]) -> None:
    ensure_proxy()
    tool("hub.server")(args)


def scaffold(kind: str):
    """``new-chapter`` or ``new-assignment``: robotlab_tools.authoring.scaffold's ``kind``."""
    def run_scaffold(args: list[str]) -> None:
        tool("authoring.scaffold")([kind, *args])
    return run_scaffold


COMMANDS = {"lab": lab, "test": test, "execute": tool("authoring.execute"), "bench": bench,
            "units": tool("authoring.units"), "new-chapter": scaffold("chapter"),
            "new-assignment": scaffold("assignment"),
            "validate": tool("grading.validate"), "slides": slides, "book": book,
            "student-edition": tool("editions.student"), "autograde": tool("grading.autograde"),
            "solutions": tool("grading.solutions"), "bench-hub": bench_hub, "hub": hub}
# What each command needs besides robotlab (the student edition: notebooks, validate.py).
NEEDS = {"lab": "notebooks", "test": "tests", "execute": "robotlab_tools/authoring/execute.py",
         "units": "robotlab_tools/authoring/units.py",
         "new-chapter": "robotlab_tools/authoring/scaffold.py",
         "new-assignment": "robotlab_tools/authoring/scaffold.py",
         "bench": "benchmarks/run.py", "validate": "robotlab_tools/grading/validate.py",
         "slides": "robotlab_tools/editions/slides.py",
         "book": "robotlab_tools/editions/book.py",
         "student-edition": "course/source", "autograde": "course/source",
         "solutions": "course/source", "bench-hub": "benchmarks/hub.py", "hub": "hub"}


def main() -> None:
    if len(sys.argv) < 2 or sys.argv[1] not in COMMANDS:
        sys.exit(__doc__)
    command = sys.argv[1]
    if not (ROOT / NEEDS[command]).exists():
        sys.exit(f"`course.py {command}` needs {NEEDS[command]}, which is in the developers' "
                 "repository, not here (the student edition).\nHere: `python3 course.py lab` "
                 "opens the course, `python3 course.py validate` checks your assignments.")
    ensure_environment()
    COMMANDS[command](sys.argv[2:])


if __name__ == "__main__":
    main()
