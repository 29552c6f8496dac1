"""Every chapter and assignment checked as a unit: its manifest against its parts, each
disagreement said in a line that names the file and what to do.

    python -m robotlab_tools.authoring.units           every unit, its problems, what is left
                                                       to fill in (exit status 1 if any)
    python -m robotlab_tools.authoring.units --write   also write robotlab/course/variants.json
                                                       from the assignments' manifests

A chapter (``notebooks/NN-name.toml``, see :mod:`robotlab.course.manifests`): its twin opens
with its title; the questions its manifest lists are the ones its twin asks (``quiz.ask``, each
with its unanswered ``quiz.answer``), in that order, and the ones ``questions/chNN.py``
defines; every figure of the manifest is drawn by exactly one code cell that carries its id as
``figure`` metadata, in the manifest's order, and every picture the notebook stores is such a
figure; the gallery (``notebooks/figures.md``) shows the same titles and captions.

An assignment (``course/source/<name>/assignment.toml``): its source opens with its title; its
tasks are the source's graded cells (grade ids, points, automatic or by hand, in order) and
its task headings; each name a task asks for is defined by its answer cell and checked by its
test cell, and by each of its wrong answers; the variants are the ones the source uses, each
hashed check's variant names its answer, rounding and guess range in ``answers.py``; and
``robotlab/course/variants.json`` (what the graded kernel reads: it sees robotlab only) is
written from the manifests.

What is left to fill in is every line of a unit that still holds the scaffold's mark
(:data:`TO_WRITE`): ``course.py new-chapter`` and ``new-assignment`` make units that pass every
check here and leave only those lines.
"""

from __future__ import annotations

import importlib.util
import json
import re
import sys
from pathlib import Path

from robotlab.course import manifests
from robotlab.course.manifests import Assignment, Chapter, ManifestError, Variant
from robotlab_tools import ROOT

TO_WRITE = "✎"  # the scaffold's mark on everything an author must still write
FIGURE_ID = re.compile(r"[a-z0-9]+(-[a-z0-9]+)*")
ASKED = re.compile(r'quiz\.ask\("([^"]*)"\)')
USED_VARIANT = re.compile(r'ex\.variant\("([^"]*)"\)')
HASHED_CHECK = re.compile(r'ex\.check_answer\(\s*"[^"]*",\s*"([^"]*)",.*?decimals=(\d+)',
                          re.DOTALL)
TASK_HEADING = re.compile(r"## Task (\d+) \((\d+) points?(, graded by hand)?\)")
VARIANTS_FILE = Path("robotlab") / "course" / "variants.json"
GALLERY = Path("notebooks") / "figures.md"


def relative(path: Path, root: Path) -> str:
    return str(path.relative_to(root)) if path.is_relative_to(root) else str(path)


def twin_cells(twin: Path) -> list:
    import jupytext

    return jupytext.read(twin, fmt="md:myst").cells


def notebook_cells(notebook: Path) -> list:
    import nbformat

    return nbformat.read(notebook, as_version=4).cells


def first_line(cell) -> str:
    lines = cell.source.strip().splitlines()
    return lines[0] if lines else "(empty)"


def has_picture(cell) -> bool:
    """Whether a code cell's stored outputs show a picture (an image, a widget's stored PNG, an
    animation's frames)."""
    for output in cell.get("outputs", []):
        data = output.get("data", {})
        if "image/png" in data or "data:image/png" in "".join(data.get("text/html", "")):
            return True
    return False


def load_module(path: Path, name: str):
    """The Python module at ``path`` (a unit's questions or answers), imported afresh."""
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def answers_module(assignment: Assignment):
    """The assignment's ``answers.py``, imported afresh."""
    return load_module(assignment.answers, f"_unit_answers_{assignment.name}")


def variant_answers(assignment: Assignment, variant: Variant) -> list:
    """The right answer of each entry of ``variant`` (a hashed check's), computed by the
    function of ``answers.py`` its manifest names (an entry's numbers are its arguments)."""
    function = getattr(answers_module(assignment), variant.answer)
    return [function(*value) if isinstance(value, tuple) else function(value)
            for value in variant.values]


def variant_span(assignment: Assignment, variant: Variant) -> list[float]:
    """What a guesser would have to sweep for the hashed check of ``variant``: each number's
    range, for its easiest entry (from the function of ``answers.py`` its manifest names)."""
    return getattr(answers_module(assignment), variant.span)(variant.values)


def sequence_problems(where: str, theirs: list[str], ours: list[str], does: str,
                      do: str) -> list[str]:
    """What differs between the ids ``where`` has (``theirs``: what it ``does``, e.g. "asks")
    and those its manifest lists (``ours``).

    >>> for line in sequence_problems("a.md", ["1", "3"], ["1", "2"], "asks", "ask"):
    ...     print(line)
    a.md asks '3', which its manifest does not list
    a.md: its manifest lists '2', which it does not ask
    """
    problems = [f"{where} {does} {i!r}, which its manifest does not list" for i in theirs
                if i not in ours]
    problems += [f"{where}: its manifest lists {i!r}, which it does not {do}"
                 for i in ours if i not in theirs]
    if not problems and theirs != ours:
        problems.append(f"{where} {does} {theirs}, in another order than its manifest lists "
                        f"them, {ours}")
    return problems


# --- chapters -----------------------------------------------------------------------------------

def question_problems(chapter: Chapter, cells: list, root: Path) -> list[str]:
    twin = relative(chapter.twin, root)
    text = "\n".join(c.source for c in cells)
    problems = [f"{twin}: question id {q!r} is not of the form \"{chapter.number}.k\""
                for q in chapter.questions if not re.fullmatch(rf"{chapter.number}\.\d+", q)]
    problems += sequence_problems(twin, ASKED.findall(text), list(chapter.questions), "asks",
                                  "ask")
    problems += [f"{twin} asks {q!r} with no answer cell `quiz.answer(\"{q}\", None)` after it"
                 for q in chapter.questions if f'quiz.answer("{q}", None)' not in text]
    module = root / "robotlab" / "course" / "questions" / f"ch{chapter.number}.py"
    if not chapter.questions:
        return problems
    if not module.exists():
        return [*problems, f"{relative(module, root)} is missing: the module that defines "
                           f"chapter {chapter.number}'s questions {list(chapter.questions)}"]
    try:
        defined = [q.id for q in load_module(module, f"_unit_ch{chapter.number}").QUESTIONS]
    except Exception as error:  # a module that does not import is a problem of the unit
        return [*problems, f"{relative(module, root)} does not load: {error!r}"]
    return problems + sequence_problems(relative(module, root), sorted(defined),  # any order
                                        sorted(chapter.questions), "defines", "define")


def figure_problems(chapter: Chapter, cells: list, root: Path) -> list[str]:
    twin, manifest = relative(chapter.twin, root), relative(chapter.manifest, root)
    ids = [f.id for f in chapter.figures]
    problems = [f"{manifest}: figure id {i!r} is not lowercase words joined by '-'"
                for i in ids if not FIGURE_ID.fullmatch(i)]
    problems += [f"{manifest}: figure id {i!r} is listed {ids.count(i)} times"
                 for i in sorted(set(ids)) if ids.count(i) > 1]
    problems += [f"{manifest}: figure {f.id!r} has no {part}" for f in chapter.figures
                 for part in ("title", "caption") if not getattr(f, part).strip()]
    marked = [c.metadata["figure"] for c in cells if "figure" in c.metadata]
    problems += [f"{twin}: {marked.count(i)} cells are marked `figure: {i}`" for i in
                 sorted(set(marked)) if marked.count(i) > 1]
    problems += sequence_problems(twin, marked, ids, "marks the figure",
                                  "mark (no code cell has `figure: ID` in its metadata)")
    if problems or not chapter.notebook.exists():
        return problems
    notebook = relative(chapter.notebook, root)
    stored = notebook_cells(chapter.notebook)
    if [c.metadata["figure"] for c in stored if "figure" in c.metadata] != marked:
        return [f"{notebook} marks other figures than its twin: run `python3 course.py execute "
                f"{twin}`"]
    for number, cell in enumerate(stored):
        if cell.cell_type != "code":
            continue
        figure = cell.metadata.get("figure")
        if figure and not has_picture(cell):
            problems.append(f"{notebook}: figure {figure!r} (cell {number}) stores no picture: "
                            f"run `python3 course.py execute {twin}`")
        elif not figure and has_picture(cell):
            problems.append(f"{notebook}: cell {number} ({first_line(cell)!r}) stores a picture "
                            f"that is not a figure of {manifest}: list it there ([[figures]] "
                            "id, title, caption) and mark the cell with `figure: ID` in its "
                            "metadata")
    return problems


def gallery_sections(root: Path) -> dict[str, list[tuple[str, str]]]:
    """The gallery's tables: a chapter's label -> its (title, caption) rows."""
    path = root / GALLERY
    if not path.exists():
        return {}
    sections: dict[str, list[tuple[str, str]]] = {}
    for part in re.split(r"^## ", path.read_text(encoding="utf-8"), flags=re.MULTILINE)[1:]:
        label, _, body = part.partition("\n")
        rows = [line.strip()[2:-2].split(" | ", 1) for line in body.splitlines()
                if line.startswith("| ") and not line.startswith("| figure |")]
        sections[label.strip()] = [(r[0], r[1] if len(r) > 1 else "") for r in rows]
    return sections


def gallery_problems(chapters: tuple[Chapter, ...], root: Path) -> list[str]:
    sections = gallery_sections(root)
    where = str(GALLERY)
    labels = [c.label for c in chapters if c.figures]
    problems = [f"{where}: section '## {s}' is no chapter with figures (the chapters with "
                f"figures: {labels})" for s in sections if s not in labels]
    for chapter in chapters:
        if not chapter.figures:
            continue
        ours = [(f.title, f.caption) for f in chapter.figures]
        theirs = sections.get(chapter.label)
        if theirs is None:
            problems.append(f"{where} has no section '## {chapter.label}' (its figures' titles "
                            f"and captions, as in {relative(chapter.manifest, root)})")
        elif theirs != ours:
            k = next((k for k, (a, b) in enumerate(zip(theirs, ours, strict=False)) if a != b),
                     min(len(theirs), len(ours)))
            shown = [" | ".join(rows[k]) if k < len(rows) else "(none)"
                     for rows in (theirs, ours)]
            problems.append(f"{where}: section '## {chapter.label}' differs from "
                            f"{relative(chapter.manifest, root)} at row {k + 1}: the gallery "
                            f"has {shown[0]!r}, the manifest {shown[1]!r}")
    return problems


def chapter_problems(chapter: Chapter, root: Path) -> list[str]:
    """What is missing from chapter ``chapter`` or disagrees with its manifest."""
    twin = relative(chapter.twin, root)
    if not chapter.twin.exists():
        return [f"{relative(chapter.manifest, root)} has no text twin {chapter.twin.name}"]
    problems = [] if chapter.notebook.exists() else [
        f"{twin} has no notebook: run `python3 course.py execute {twin}`"]
    cells = twin_cells(chapter.twin)
    heading = next((first_line(c) for c in cells if c.cell_type == "markdown"), "")
    if not heading.startswith("# ") or chapter.title.lower() not in heading.lower():
        problems.append(f"{twin} opens with {heading!r}, not a heading with its manifest's "
                        f"title {chapter.title!r}")
    return (problems + question_problems(chapter, cells, root)
            + figure_problems(chapter, cells, root))


def chapters_problems(root: Path) -> tuple[tuple[Chapter, ...], list[str]]:
    """Every chapter and its problems, and chapter twins without a manifest."""
    folder = root / "notebooks"
    problems, chapters = [], []
    for path in sorted(folder.glob(manifests.CHAPTER_MANIFESTS)):
        try:
            chapters.append(manifests.chapter_from(path))
        except ManifestError as error:
            problems.append(str(error).replace(str(root) + "/", ""))
    named = {c.name for c in chapters}
    problems += [f"{relative(twin, root)} has no manifest {twin.stem}.toml (`python3 course.py "
                 "new-chapter` makes a chapter with all its parts)"
                 for twin in sorted(folder.glob("[0-9][0-9]-*.md")) if twin.stem not in named]
    numbers = [c.number for c in chapters]
    problems += [f"notebooks/: {numbers.count(n)} chapters are numbered {n}"
                 for n in sorted(set(numbers)) if numbers.count(n) > 1]
    for chapter in chapters:
        problems += chapter_problems(chapter, root)
    return tuple(chapters), problems + gallery_problems(tuple(chapters), root)


# --- assignments --------------------------------------------------------------------------------

def defined_names(code: str) -> set[str]:
    from robotlab_tools.grading.executor import defined_names

    try:
        return defined_names(code)
    except SyntaxError:
        return set()


def referenced_names(code: str) -> set[str]:
    from robotlab_tools.grading.executor import referenced_names

    try:
        return referenced_names(code)
    except SyntaxError:
        return set()


def task_problems(assignment: Assignment, cells: list, root: Path) -> list[str]:
    twin = relative(assignment.twin, root)
    by_id = {c.metadata["nbgrader"]["grade_id"]: c for c in cells
             if "grade_id" in c.metadata.get("nbgrader", {})}
    graded = [(c.metadata["nbgrader"]["grade_id"], c.metadata["nbgrader"].get("points"),
               "auto" if c.cell_type == "code" else "hand")
              for c in cells if c.metadata.get("nbgrader", {}).get("grade")]
    ours = [(t.grade_id, t.points, t.graded) for t in assignment.tasks]
    problems = sequence_problems(twin, [g for g, _, _ in graded], [g for g, _, _ in ours],
                                 "grades the cell", "grade (no cell has that grade_id)")
    for (grade_id, points, how), task in zip(graded, assignment.tasks, strict=False):
        if grade_id != task.grade_id:
            continue
        if points != task.points:
            problems.append(f"{twin}: task {task.id!r} has {points} points in the source's "
                            f"nbgrader metadata (cell {grade_id!r}), {task.points} in "
                            f"{relative(assignment.manifest, root)}")
        if how != task.graded:
            problems.append(f"{twin}: task {task.id!r} is graded {how} in the source, "
                            f"{task.graded} in its manifest")
    headings = [TASK_HEADING.match(first_line(c)) for c in cells if c.cell_type == "markdown"
                and c.source.startswith("## Task")]
    for k, (task, heading) in enumerate(zip(assignment.tasks, headings, strict=False), start=1):
        wanted = (str(k), str(task.points), task.graded == "hand")
        if heading is None or (heading[1], heading[2], bool(heading[3])) != wanted:
            problems.append(f"{twin}: the heading of task {k} should start '## Task {k} "
                            f"({task.points} points{', graded by hand' * (task.graded == 'hand')})"
                            f"', as its manifest says")
    if len(headings) != len(assignment.tasks):
        problems.append(f"{twin} has {len(headings)} '## Task' headings for "
                        f"{len(assignment.tasks)} tasks")
    for task in assignment.tasks:
        answer = by_id.get(task.id)
        if answer is None or not answer.metadata["nbgrader"].get("solution"):
            problems.append(f"{twin}: task {task.id!r} has no answer cell (nbgrader solution "
                            f"cell with grade_id {task.id!r})")
            continue
        if task.graded == "hand":
            problems += [f"{relative(assignment.manifest, root)}: task {task.id!r} is graded "
                         f"by hand, but lists {part}" for part, value in
                         (("names", task.names), ("wrong answers", task.wrong)) if value]
            continue
        test = by_id.get(task.grade_id)
        for name in task.names:
            if name not in defined_names(answer.source):
                problems.append(f"{twin}: task {task.id!r} asks for {name!r}, which its answer "
                                "cell does not define")
            if test is not None and name not in referenced_names(test.source):
                problems.append(f"{twin}: task {task.id!r} asks for {name!r}, which its test "
                                f"cell {task.grade_id!r} never checks")
            problems += [f"{relative(assignment.manifest, root)}: wrong answer {k} of task "
                         f"{task.id!r} does not define {name!r} (it would fail as a NameError, "
                         "not get a hint)" for k, wrong in enumerate(task.wrong, start=1)
                         if name not in defined_names(wrong.answer)]
        if not task.names:
            problems.append(f"{relative(assignment.manifest, root)}: task {task.id!r} names "
                            "nothing it asks for (names = [...])")
        if not task.wrong:
            problems.append(f"{relative(assignment.manifest, root)}: task {task.id!r} has no "
                            "known wrong answer ([[tasks.wrong]] answer, hint)")
    concepts = [t.id for t in assignment.tasks if t.concept]
    if len(concepts) != 1 or any(t.concept and t.graded != "auto" for t in assignment.tasks):
        problems.append(f"{relative(assignment.manifest, root)}: one task, graded "
                        f"automatically, is the conceptual question (concept = true); found "
                        f"{concepts}")
    return problems


def variant_problems(assignment: Assignment, cells: list, root: Path) -> list[str]:
    twin, manifest = relative(assignment.twin, root), relative(assignment.manifest, root)
    text = "\n".join(c.source for c in cells)
    ours = {v.name: v for v in assignment.variants}
    problems = sequence_problems(twin, list(dict.fromkeys(USED_VARIANT.findall(text))),
                                 list(ours), "uses the variant", "use (ex.variant)")
    problems += [f"{manifest}: variant {v.name!r} has {len(v.values)} entries (a variant "
                 "table needs at least 2)" for v in assignment.variants if len(v.values) < 2]
    hashed = dict(HASHED_CHECK.findall(text))
    answers = None
    for name, variant in ours.items():
        named = (variant.answer, variant.decimals, variant.span)
        if name not in hashed:
            if any(p is not None for p in named):
                problems.append(f"{manifest}: variant {name!r} names an answer, but no hashed "
                                "check (ex.check_answer) of the source uses it")
            continue
        if None in named:
            problems.append(f"{manifest}: variant {name!r} has a hashed check: it needs answer, "
                            "decimals and span (the functions of answers.py and the rounding)")
            continue
        if variant.decimals != int(hashed[name]):
            problems.append(f"{twin}: the hashed check of {name!r} rounds to {hashed[name]} "
                            f"decimals, its manifest says {variant.decimals}")
        if answers is None:
            if not assignment.answers.exists():
                problems.append(f"{relative(assignment.answers, root)} is missing: it computes "
                                "the answers of the hashed checks")
                continue
            answers = answers_module(assignment)
        problems += [f"{relative(assignment.answers, root)} defines no function {function!r} "
                     f"(named by {manifest} for {name!r})"
                     for function in (variant.answer, variant.span)
                     if not callable(getattr(answers, function, None))]
    problems += [f"{twin}: a hashed check uses {name!r}, which is no variant of its manifest"
                 for name in hashed if name not in ours]
    return problems


def assignment_problems(assignment: Assignment, root: Path, chapters: tuple[Chapter, ...]
                        ) -> list[str]:
    """What is missing from ``assignment`` or disagrees with its manifest."""
    twin, manifest = relative(assignment.twin, root), relative(assignment.manifest, root)
    problems = [] if assignment.chapter in [c.number for c in chapters] else [
        f"{manifest}: chapter {assignment.chapter!r} does not exist"]
    if not assignment.twin.exists():
        return [*problems, f"{manifest} has no source twin {assignment.twin.name}"]
    if not assignment.notebook.exists():
        problems.append(f"{twin} has no notebook: run `python3 course.py execute {twin}`")
    cells = twin_cells(assignment.twin)
    heading = next((first_line(c) for c in cells if c.cell_type == "markdown"), "")
    if not heading.startswith("# ") or assignment.title not in heading:
        problems.append(f"{twin} opens with {heading!r}, not a heading with its manifest's "
                        f"title {assignment.title!r}")
    return (problems + task_problems(assignment, cells, root)
            + variant_problems(assignment, cells, root))


def assignments_problems(root: Path, chapters: tuple[Chapter, ...]
                         ) -> tuple[tuple[Assignment, ...], list[str]]:
    folder = root / "course" / "source"
    problems, found = [], []
    for path in sorted(p for p in folder.iterdir() if p.is_dir()):
        if not (path / manifests.ASSIGNMENT_MANIFEST).exists():
            problems.append(f"{relative(path, root)}/ has no {manifests.ASSIGNMENT_MANIFEST} "
                            "(`python3 course.py new-assignment` makes an assignment with all "
                            "its parts)")
            continue
        try:
            found.append(manifests.assignment_from(path / manifests.ASSIGNMENT_MANIFEST))
        except ManifestError as error:
            problems.append(str(error).replace(str(root) + "/", ""))
    names = [v.name for a in found for v in a.variants]
    problems += [f"course/source: the variant {n!r} is in {names.count(n)} assignments' "
                 "manifests (a variant's name is the course's)"
                 for n in sorted(set(names)) if names.count(n) > 1]
    for assignment in found:
        problems += assignment_problems(assignment, root, chapters)
    return tuple(sorted(found, key=lambda a: (a.chapter, a.name))), problems


def variants_json(assignments: tuple[Assignment, ...]) -> str:
    """robotlab/course/variants.json as the manifests make it: one line a variant."""
    lines = [f"    {json.dumps(v.name)}: {json.dumps(v.values)}"
             for a in assignments for v in a.variants]
    about = ("the assignments' per-student variants, written from course/source/*/assignment.toml"
             " by `python3 course.py units --write`: do not edit")
    return ("{\n  \"about\": " + json.dumps(about) + ",\n  \"variants\": {\n"
            + ",\n".join(lines) + "\n  }\n}\n")


def variants_problems(assignments: tuple[Assignment, ...], root: Path) -> list[str]:
    path = root / VARIANTS_FILE
    if path.exists() and path.read_text(encoding="utf-8") == variants_json(assignments):
        return []
    return [f"{VARIANTS_FILE} is not what the assignments' manifests say: run "
            "`python3 course.py units --write`"]


# --- everything ---------------------------------------------------------------------------------

def problems(root: Path = ROOT) -> list[str]:
    """Every problem of every unit of the course at ``root``, a line each ([] when none)."""
    chapters, found = chapters_problems(root)
    assignments, more = assignments_problems(root, chapters)
    return found + more + variants_problems(assignments, root)


def unit_files(root: Path) -> list[Path]:
    """Every file that is part of a unit (what :func:`to_write` reads; of the README, its
    table of assignments)."""
    folder = root / "notebooks"
    files = [*sorted(folder.glob("[0-9][0-9]-*.md")), *sorted(folder.glob("[0-9][0-9]-*.toml")),
             root / GALLERY,
             *sorted((root / "robotlab" / "course" / "questions").glob("ch[0-9][0-9].py"))]
    for path in sorted((root / "course" / "source").glob("*/")):
        files += [path / f"{path.name}.md", path / manifests.ASSIGNMENT_MANIFEST,
                  path / "answers.py"]
    return [*files, root / "README.md"]


def to_write(root: Path = ROOT) -> list[str]:
    """Every line of a unit still marked :data:`TO_WRITE`: what the author must still write,
    as the scaffold says it ("path:line: what")."""
    left = []
    for path in unit_files(root):
        if path.exists():
            left += [f"{relative(path, root)}:{number}: {line.strip()}"
                     for number, line in enumerate(path.read_text(encoding="utf-8")
                                                   .splitlines(), start=1) if TO_WRITE in line
                     and (path.name != "README.md" or line.startswith("| `"))]
    return left


def write_variants(root: Path = ROOT) -> Path:
    """Write robotlab/course/variants.json from the assignments' manifests."""
    path = root / VARIANTS_FILE
    path.write_text(variants_json(manifests.assignments(root)), encoding="utf-8")
    return path


def main(args: list[str]) -> int:
    if args[:1] == ["--write"]:
        print(f"wrote {write_variants()}")
    for chapter in manifests.chapters():
        print(f"chapter {chapter.label}: questions {len(chapter.questions)}, figures "
              f"{len(chapter.figures)}")
    for assignment in manifests.assignments():
        print(f"assignment {assignment.name} (chapter {assignment.chapter}): tasks "
              f"{len(assignment.tasks)}, points {assignment.auto_points} automatic + "
              f"{assignment.total_points - assignment.auto_points} by hand, variant tables "
              f"{len(assignment.variants)}")
    found, left = problems(), to_write()
    if found:
        print("\nProblems (fix each, then run this again):\n" + "\n".join(found))
    if left:
        print(f"\nStill to write (the lines marked {TO_WRITE}):\n" + "\n".join(left))
    if not found and not left:
        print("\nEvery unit is complete.")
    return 1 if found or left else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
