"""Check graded exercise notebooks the way the autograder will: run each in a fresh kernel and
report, for every check cell, whether it passes (nbgrader's validator, short output).

    python -m robotlab_tools.grading.validate [NOTEBOOK ...]   (default: every
                  notebooks/assignments/*/*.ipynb, the student edition's assignments)

Exit status 0 when every check of every notebook passes, 1 otherwise.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from robotlab_tools import ROOT

ASSIGNMENTS = ROOT / "notebooks" / "assignments"
ANSI = re.compile(r"\x1b\[[0-9;]*m")
TEXT_STUB = "YOUR ANSWER HERE"  # an unanswered written answer (course/nbgrader_config.py)
WRITTEN_EMPTY = f"a written answer is still empty ({TEXT_STUB}); your instructor grades it"


def reason(error: str) -> str:
    """The last line of a traceback: the exception and the check's message."""
    lines = [line.strip() for line in ANSI.sub("", error).splitlines() if line.strip()]
    last = lines[-1] if lines else "(no message)"
    if last.startswith("NotImplementedError"):
        return "not answered yet: an answer cell above still raises NotImplementedError"
    return last


def problems(path: Path) -> list[str]:
    """One line per check that does not pass (empty: all pass)."""
    from nbgrader.validator import Validator

    results = Validator().validate(str(path))
    lines = [f"changed cell type: {c['source'].splitlines()[0]}"
             for c in results.get("type_changed", [])]
    lines += [f"a read-only cell was edited: {c['source'].splitlines()[0]}"
              for c in results.get("changed", [])]
    lines += [WRITTEN_EMPTY if c["source"].strip() == TEXT_STUB
              else f"{c['source'].splitlines()[0]}\n      -> {reason(c['raw_error'])}"
              for c in results.get("failed", [])]
    return lines


def main(args: list[str]) -> int:
    paths = [Path(a) for a in args] or sorted(ASSIGNMENTS.glob("*/*.ipynb"))
    if not paths:
        sys.exit("no notebooks to check: name them, e.g. "
                 "python3 course.py validate course/source/statics/statics.ipynb")
    status = 0
    for path in paths:
        if not path.is_file():
            sys.exit(f"{path}: no such notebook")
        found = problems(path.resolve())
        status |= bool(found)
        print(f"{path.name}: " + (f"{len(found)} check(s) do not pass yet" if found
                                  else "every check passes"), flush=True)
        for line in found:
            print(f"  - {line}")
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
