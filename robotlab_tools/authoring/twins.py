"""Notebooks and their text twins: every chapter notebook and assignment source has a MyST
Markdown twin beside it (``02-forward-kinematics.ipynb`` and ``02-forward-kinematics.md``,
paired by the ``jupytext.toml`` of its folder). Authors edit the twin; the ``.ipynb`` keeps
the outputs. This module finds the pairs, says where a pair disagrees, and brings a notebook
up to date from its twin.

>>> twin_path(Path("notebooks/02-forward-kinematics.ipynb")).name
'02-forward-kinematics.md'
"""

from __future__ import annotations

import base64
import hashlib
import io
import re
from pathlib import Path
from typing import TYPE_CHECKING

from robotlab_tools import ROOT

if TYPE_CHECKING:
    from nbformat import NotebookNode

CHAPTERS = ROOT / "notebooks"
SOURCES = ROOT / "course" / "source"
TWIN_FORMAT = "md:myst"
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
# A PNG embedded in HTML (the frames of an animation), its base64 broken by "\" line endings.
EMBEDDED_PNG = re.compile(r"(data:image/png;base64,)([A-Za-z0-9+/=\\\n]+)")
# The random id (uuid4) matplotlib gives an animation's HTML elements.
ANIMATION_ID = re.compile(r'id="_anim_img([0-9a-f]{32})"')


def paired_notebooks() -> list[Path]:
    """Every notebook that has (or should have) a twin: the chapters, the assignment sources;
    a twin written before its notebook counts too."""
    found = [*CHAPTERS.glob("*.ipynb"), *CHAPTERS.glob("*.md"), *SOURCES.glob("*/*.ipynb"),
             *SOURCES.glob("*/*.md")]
    return sorted({notebook_path(p) for p in found})


def twin_path(notebook: Path) -> Path:
    return notebook.with_suffix(".md")


def notebook_path(path: Path) -> Path:
    """The ``.ipynb`` of a notebook or of its twin."""
    return path.with_suffix(".ipynb")


def is_assignment_source(notebook: Path) -> bool:
    return SOURCES in notebook.resolve().parents


def first_line(cell) -> str:
    lines = cell.source.strip().splitlines()
    return lines[0] if lines else "(empty)"


def disagreements(notebook: Path) -> list[str]:
    """What differs between ``notebook`` and its twin, one line per cell, or ``[]``.

    Both sides are read as jupytext reads a twin (the notebook written out as its twin and
    read back), so only what the twin holds is compared: cell types, sources and metadata.
    """
    import jupytext

    twin = twin_path(notebook)
    name = notebook.relative_to(ROOT) if notebook.is_relative_to(ROOT) else notebook
    if not notebook.exists():
        return [f"{name}: only its text twin {twin.name} exists (run `python3 course.py "
                f"execute {twin.relative_to(ROOT) if twin.is_relative_to(ROOT) else twin}`)"]
    if not twin.exists():
        return [f"{name}: no text twin {twin.name} (run `python3 course.py execute {name}`, "
                "or `jupytext --sync` on it)"]
    ours = jupytext.reads(jupytext.writes(jupytext.read(notebook), fmt=TWIN_FORMAT),
                          fmt=TWIN_FORMAT).cells
    theirs = jupytext.read(twin, fmt=TWIN_FORMAT).cells
    problems = []
    for index, (cell, twin_cell) in enumerate(zip(ours, theirs, strict=False)):
        what = [part for part in ("cell_type", "source", "metadata")
                if cell.get(part) != twin_cell.get(part)]
        if what:
            problems.append(f"{name}: cell {index} ({first_line(cell)!r} in the notebook, "
                            f"{first_line(twin_cell)!r} in {twin.name}) differs in "
                            f"{', '.join(what)}")
    if len(ours) != len(theirs):
        longer, side = (ours, "the notebook") if len(ours) > len(theirs) else (theirs, twin.name)
        index = min(len(ours), len(theirs))
        problems.append(f"{name}: {len(ours)} cells in the notebook, {len(theirs)} in "
                        f"{twin.name}; cell {index} ({first_line(longer[index])!r}) is only "
                        f"in {side}")
    return problems


def updated_from_twin(notebook: Path) -> NotebookNode:
    """The notebook with the cells of its twin; cells the twin did not change keep their
    outputs and metadata (jupytext's ``--update``). Without a twin: the notebook as it is."""
    import jupytext
    import nbformat
    from jupytext.combine import combine_inputs_with_outputs

    twin = twin_path(notebook)
    if not twin.exists():
        return nbformat.read(notebook, as_version=4)
    text = jupytext.read(twin, fmt=TWIN_FORMAT)
    if not notebook.exists():
        return text
    return combine_inputs_with_outputs(text, nbformat.read(notebook, as_version=4),
                                       fmt=TWIN_FORMAT)


def without_volatile(nb: NotebookNode) -> NotebookNode:
    """The notebook as it is committed: no widget state (``metadata.widgets``, which changes on
    every run; a widget's output keeps its PNG and text summary, and the view that pointed at
    the state goes), no timing metadata, no random animation ids, images stored compactly.
    Changes ``nb`` in place."""
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        for output in cell.get("outputs", []):
            data = output.get("data", {})
            if WIDGET_VIEW in data and len(data) > 1:
                del data[WIDGET_VIEW]
            if "image/png" in data:
                data["image/png"] = compact_png(data["image/png"])
            if "text/html" in data:
                html = "".join(data["text/html"])
                data["text/html"] = stable_ids(
                    EMBEDDED_PNG.sub(lambda m: m[1] + embedded(m[2]), html))
    return nb


def stable_ids(html: str) -> str:
    """An animation's HTML with its random element id replaced by a hash of its content: the
    same animation gets the same id on every run, two different ones different ids."""
    found = ANIMATION_ID.search(html)
    if not found:
        return html
    digest = hashlib.sha256(html.replace(found[1], "").encode()).hexdigest()[:32]
    return html.replace(found[1], digest)


def embedded(encoded: str) -> str:
    """A PNG embedded in animation HTML, compacted, its lines broken as matplotlib does."""
    png = base64.b64decode(compact_png(encoded.replace("\\\n", "")))
    return base64.encodebytes(png).decode("ascii").replace("\n", "\\\n")


def compact_png(encoded: str) -> str:
    """A base64 PNG stored with a 256-colour palette: a third of the size for a matplotlib
    figure, within 3/255 of it in every pixel (a figure with transparency: a coarser
    palette). An already compact image is kept as it is."""
    from PIL import Image

    image = Image.open(io.BytesIO(base64.b64decode(encoded)))
    if image.mode == "P":
        return encoded
    if image.mode == "RGBA" and image.getextrema()[3][0] == 255:  # opaque, as figures are
        image = image.convert("RGB")
    method = Image.Quantize.MAXCOVERAGE if image.mode == "RGB" else Image.Quantize.FASTOCTREE
    out = io.BytesIO()
    image.quantize(colors=256, method=method).save(out, "PNG", optimize=True)
    return base64.b64encode(out.getvalue()).decode("ascii")
