"""Every notebook agrees with its text twin, holds no widget state and stays small; a twin
edited on its own makes the check fail with a message naming the notebook and the cell."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from robotlab.course import manifests
from robotlab_tools import ROOT
from robotlab_tools.authoring import twins

NOTEBOOKS = twins.paired_notebooks()
MAX_BYTES = 500_000
IDS = [str(p.relative_to(ROOT)) for p in NOTEBOOKS]


def test_every_chapter_and_assignment_source_is_paired():
    """The paired notebooks are the units' (their manifests), and every one of those is paired."""
    chapters = [p for p in NOTEBOOKS if p.parent == twins.CHAPTERS and p.name[:2].isdigit()]
    assert chapters == [c.notebook for c in manifests.chapters()]
    sources = sorted(p for p in NOTEBOOKS if twins.is_assignment_source(p))
    assert sources == sorted(a.notebook for a in manifests.assignments())
    for folder in (twins.CHAPTERS, twins.SOURCES):
        assert 'formats = "ipynb,md:myst"' in (folder / "jupytext.toml").read_text()


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=IDS)
def test_notebook_agrees_with_its_twin(notebook):
    problems = twins.disagreements(notebook)
    assert not problems, ("notebook and text twin disagree (edit the .md twin, then run "
                          "`python3 course.py execute NOTEBOOK`):\n" + "\n".join(problems))


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=IDS)
def test_notebook_is_committed_without_widget_state_and_small(notebook):
    if not notebook.exists():
        pytest.skip("only its twin exists (the twin test says so)")
    nb = json.loads(notebook.read_text(encoding="utf-8"))
    if "widgets" in nb["metadata"]:
        pytest.fail(f"{notebook.name} holds widget state: re-execute it (course.py execute)")
    size = notebook.stat().st_size
    assert size <= MAX_BYTES, f"{notebook.name} is {size / 1e3:.0f} kB (> 500 kB): re-execute it"


@pytest.fixture
def pair(tmp_path):
    """A copy of notebook 00 and its twin, to desynchronise."""
    notebook = twins.CHAPTERS / "00-start-here.ipynb"
    for path in (notebook, twins.twin_path(notebook)):
        shutil.copy2(path, tmp_path / path.name)
    return tmp_path / notebook.name


def edit_twin(notebook: Path, old: str, new: str) -> None:
    twin = twins.twin_path(notebook)
    text = twin.read_text(encoding="utf-8")
    assert old in text
    twin.write_text(text.replace(old, new, 1), encoding="utf-8")


def test_a_cell_edited_on_one_side_is_named(pair):
    assert twins.disagreements(pair) == []
    edit_twin(pair, "arm = rl.report_arm()", "arm = robotlab_lib = rl.report_arm()")
    (problem,) = twins.disagreements(pair)
    index = next(i for i, c in enumerate(twins.updated_from_twin(pair).cells)
                 if "robotlab_lib" in c.source)
    assert f"00-start-here.ipynb: cell {index} " in problem
    assert "differs in source" in problem
    assert "00-start-here.md" in problem


def test_a_cell_added_to_the_twin_is_named(pair):
    cells = len(json.loads(pair.read_text(encoding="utf-8"))["cells"])
    twin = twins.twin_path(pair)
    twin.write_text(twin.read_text(encoding="utf-8") + "\n+++\n\nA new closing remark.\n",
                    encoding="utf-8")
    problems = twins.disagreements(pair)
    assert problems[-1].endswith("('A new closing remark.') is only in 00-start-here.md")
    assert f"{cells} cells in the notebook, {cells + 1} in 00-start-here.md" in problems[-1]


def test_a_missing_twin_or_notebook_is_named(pair):
    twins.twin_path(pair).unlink()
    (problem,) = twins.disagreements(pair)
    assert "no text twin 00-start-here.md" in problem
    pair.rename(twins.twin_path(pair))  # any file will do: only its existence matters
    (problem,) = twins.disagreements(pair)
    assert "00-start-here.ipynb: only its text twin 00-start-here.md exists" in problem


def test_update_takes_the_twins_cells_and_keeps_unchanged_outputs(pair):
    import nbformat

    before = nbformat.read(pair, as_version=4)
    edit_twin(pair, "arm = rl.report_arm()", "arm = rl.report_arm()  # the library")
    after = twins.updated_from_twin(pair)
    assert len(after.cells) == len(before.cells)
    changed = [i for i, (a, b) in enumerate(zip(before.cells, after.cells, strict=True))
               if a.source != b.source]
    assert len(changed) == 1 and "# the library" in after.cells[changed[0]].source
    for a, b in zip(before.cells, after.cells, strict=True):
        if a.cell_type == "code" and a.source == b.source:
            assert a.outputs == b.outputs and a.execution_count == b.execution_count


def animation_notebook(html: str):
    from nbformat.v4 import new_code_cell, new_notebook, new_output

    output = new_output("execute_result", data={"text/html": html, "text/plain": "<HTML>"},
                        execution_count=1)
    return new_notebook(cells=[new_code_cell("HTML(...)", outputs=[output])],
                        metadata={"widgets": {"state": {}}})


def test_committed_animations_are_the_same_on_every_run():
    import numpy as np

    import robotlab as rl
    from robotlab.drawing import plotting

    arm = rl.planar_2r(L1=2, L2=1)
    t = np.linspace(0, 1, 5)
    Q = np.c_[t, -t]
    runs = [plotting.animate(arm, t, Q, frames=2).to_jshtml() for _ in range(2)]
    assert runs[0] != runs[1]  # matplotlib's random element ids
    committed = [twins.without_volatile(animation_notebook(html)) for html in runs]
    outputs = [nb.cells[0].outputs for nb in committed]
    assert outputs[0] == outputs[1]
    assert "widgets" not in committed[0].metadata
    html = outputs[0][0].data["text/html"]
    assert html.count("data:image/png;base64,") == 2


def test_compact_images_are_the_same_picture():
    import base64
    import io

    import matplotlib.pyplot as plt
    import numpy as np
    from PIL import Image

    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1, 2], [0, 1, 0], label="a line")
    ax.legend()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    original = base64.b64encode(buffer.getvalue()).decode()
    compact = twins.compact_png(original)
    assert len(compact) < len(original)
    assert twins.compact_png(compact) == compact  # already compact: kept

    def pixels(encoded):
        image = Image.open(io.BytesIO(base64.b64decode(encoded))).convert("RGBA")
        return np.asarray(image, dtype=float)

    difference = np.abs(pixels(compact) - pixels(original))
    assert difference.shape[:2] == (200, 300)
    assert difference.max() <= 4  # of 255: the eye cannot tell
