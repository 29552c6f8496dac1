"""Bring notebooks up to date from their text twins and re-execute them in place, each in a
fresh kernel, top to bottom.

    python -m robotlab_tools.authoring.execute [NOTEBOOK|TWIN ...]   (default: every paired
                                                                    notebook)

A chapter notebook (notebooks/) takes its cells from its MyST twin (``.md``), runs, and is
written with its outputs, as nbval will compare them. An assignment source (course/source/)
takes its cells from its twin and is written without running: it is a solved notebook that
nbgrader releases and grades, committed without outputs. Either way the twin is written
back as jupytext writes it, and the notebook without widget state or timing metadata (see
``twins.without_volatile``), so a re-run with unchanged code changes nothing.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import jupytext
import nbformat
from nbclient import NotebookClient

from robotlab_tools.authoring import twins


def run(nb, folder: Path) -> None:
    """Execute ``nb`` in a fresh kernel whose working directory is ``folder``."""
    NotebookClient(nb, timeout=600, kernel_name="python3", record_timing=False,
                   resources={"metadata": {"path": str(folder)}}).execute()


def execute(path: Path) -> float:
    """Update the notebook of ``path`` (a notebook or its twin) from its twin, run it unless it
    is an assignment source, write both files; the seconds it took to run."""
    notebook = twins.notebook_path(path)
    nb = twins.updated_from_twin(notebook)
    start = time.perf_counter()
    if not twins.is_assignment_source(notebook):
        run(nb, notebook.parent)
    seconds = time.perf_counter() - start
    nbformat.write(twins.without_volatile(nb), notebook)
    jupytext.write(nb, twins.twin_path(notebook), fmt=twins.TWIN_FORMAT)
    return seconds


def main(args: list[str]) -> None:
    paths = [Path(a).resolve() for a in args] or twins.paired_notebooks()
    for path in paths:
        seconds = execute(path)
        print(f"{twins.notebook_path(path).name}: {seconds:.1f} s, "
              f"{twins.notebook_path(path).stat().st_size / 1e3:.0f} kB", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
