"""The course's units as their manifests describe them: one manifest beside each chapter's text
twin and one beside each assignment's source, read by everything that lists chapters or
assignments (the navigation and contents table, the slides, the book, the grader's tables, the
exercises' variants, the tests).

- A chapter ``notebooks/NN-name.md`` has ``notebooks/NN-name.toml``: its title, the report's
  sections it follows, its topic (the contents table's columns), its check-yourself questions
  (ids, in reading order; the questions themselves are ``robotlab/course/questions/chNN.py``)
  and its figures in reading order (an id, which the figure's code cell carries as
  ``figure: ID`` in its metadata, a short title and a caption), so that figure k of chapter NN
  is "Figure NN.k".
- An assignment ``course/source/<name>/<name>.md`` has ``course/source/<name>/assignment.toml``:
  its title, its chapter, its tasks (the answer cell's grade id, points, graded automatically
  or by hand, the names the task asks for, the known wrong answers with the hint each gets) and
  the per-student variants (the answer of a variant with a hashed check is computed by the
  function of ``answers.py`` beside it that the manifest names).

``python3 course.py units`` checks every unit against its parts
(:mod:`robotlab_tools.authoring.units`); ``course.py new-chapter`` and ``new-assignment``
scaffold one.

>>> [c.label for c in chapters()][:2]
['00 Start here', '01 The Denavit-Hartenberg notation']
>>> [(t.grade_id, t.points) for t in assignment("forward-kinematics").tasks][-1]
('explain-singular', 3)
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[2]  # the repository (or the student edition)
CHAPTER_MANIFESTS = "[0-9][0-9]-*.toml"
ASSIGNMENT_MANIFEST = "assignment.toml"
GRADED = ("auto", "hand")


class ManifestError(ValueError):
    """A manifest is missing, unreadable or lacks a field; the message names the file."""


@dataclass(frozen=True)
class Figure:
    """One figure of a chapter: ``id`` (the ``figure`` metadata of the code cell that draws it),
    a short ``title`` and a ``caption`` saying what it shows."""

    id: str
    title: str
    caption: str


class Paired:
    """A unit's notebook ``<folder>/<name>.ipynb`` and its text twin, ``<name>.md``."""

    name: str
    folder: Path

    @property
    def notebook(self) -> Path:
        return self.folder / f"{self.name}.ipynb"

    @property
    def twin(self) -> Path:
        return self.folder / f"{self.name}.md"


@dataclass(frozen=True)
class Chapter(Paired):
    """One chapter: ``notebooks/<name>.ipynb``, its text twin and its manifest."""

    name: str
    title: str
    report: str
    topic: str
    questions: tuple[str, ...]
    figures: tuple[Figure, ...]
    folder: Path

    @property
    def number(self) -> str:
        return self.name[:2]

    @property
    def label(self) -> str:
        return f"{self.number} {self.title}"

    @property
    def manifest(self) -> Path:
        return self.folder / f"{self.name}.toml"

    def link(self, text: str | None = None) -> str:
        """A Markdown link to the chapter's notebook."""
        return f"[{text or self.label}]({self.name}.ipynb)"


@dataclass(frozen=True)
class WrongAnswer:
    """A plausible wrong answer to a task (the answer cell's code) and the start of the hint
    its check must give."""

    answer: str
    hint: str


@dataclass(frozen=True)
class Task:
    """One task of an assignment. ``id`` is its answer cell's grade id; the cell graded is
    ``test-<id>`` (a test cell) for a task graded automatically, the answer cell itself (a
    written answer) for one graded by hand."""

    id: str
    points: int
    graded: str
    names: tuple[str, ...]
    concept: bool
    wrong: tuple[WrongAnswer, ...]

    @property
    def grade_id(self) -> str:
        return f"test-{self.id}" if self.graded == "auto" else self.id


@dataclass(frozen=True)
class Variant:
    """A table of per-student numbers (one entry a variant; a student gets one by
    ``exercises.variant(name)``). For a hashed check (``exercises.check_answer``): ``answer``
    names the function of the assignment's ``answers.py`` that computes a variant's right
    answer from its numbers, ``decimals`` what the check rounds it to, ``span`` the function
    that gives the range a guesser would have to sweep (all three None where the numbers are
    checked otherwise)."""

    name: str
    about: str
    values: tuple
    answer: str | None
    decimals: int | None
    span: str | None


@dataclass(frozen=True)
class Assignment(Paired):
    """One assignment: its source ``course/source/<name>/<name>.ipynb`` (``notebook``), its
    text twin and its manifest."""

    name: str
    title: str
    chapter: str
    tasks: tuple[Task, ...]
    variants: tuple[Variant, ...]
    folder: Path

    @property
    def manifest(self) -> Path:
        return self.folder / ASSIGNMENT_MANIFEST

    @property
    def answers(self) -> Path:
        return self.folder / "answers.py"

    @property
    def auto_points(self) -> int:
        return sum(t.points for t in self.tasks if t.graded == "auto")

    @property
    def total_points(self) -> int:
        return sum(t.points for t in self.tasks)


def tupled(value):
    """TOML's arrays as tuples, nested (a variant reads as it did in Python).

    >>> tupled([[90, 4, [30, 1]], 2.5])
    ((90, 4, (30, 1)), 2.5)
    """
    return tuple(tupled(v) for v in value) if isinstance(value, list) else value


def read(path: Path) -> dict:
    """A manifest's fields; a clear error if it is missing or not TOML."""
    try:
        with path.open("rb") as file:
            return tomllib.load(file)
    except FileNotFoundError:
        raise ManifestError(f"{path}: no such manifest") from None
    except tomllib.TOMLDecodeError as error:
        raise ManifestError(f"{path}: not valid TOML ({error})") from None


KINDS = {str: "text in quotes", int: "a whole number", bool: "true or false", list: "a list",
         dict: "a table"}


def field(data: dict, key: str, kind: type, where: str, default=...):
    """``data[key]``, which must be a ``kind``; ``where`` names the manifest (and table).

    >>> field({"points": "3"}, "points", int, "a.toml")
    Traceback (most recent call last):
    ...
    robotlab.course.manifests.ManifestError: a.toml: 'points' must be a whole number, got '3'
    """
    if key not in data:
        if default is not ...:
            return default
        raise ManifestError(f"{where}: {key!r} is missing")
    value = data[key]
    if not isinstance(value, kind) or (isinstance(value, bool) and kind is not bool):
        raise ManifestError(f"{where}: {key!r} must be {KINDS[kind]}, got {value!r}")
    return value


def chapter_from(path: Path) -> Chapter:
    """The chapter whose manifest is ``path`` (``notebooks/NN-name.toml``)."""
    data, where = read(path), str(path)
    figures = tuple(
        Figure(field(f, "id", str, f"{where} [[figures]] {k}"),
               field(f, "title", str, f"{where} [[figures]] {k}"),
               field(f, "caption", str, f"{where} [[figures]] {k}"))
        for k, f in enumerate(field(data, "figures", list, where, []), start=1))
    questions = field(data, "questions", list, where, [])
    if not all(isinstance(q, str) for q in questions):
        raise ManifestError(f"{where}: 'questions' must be a list of ids like \"02.1\"")
    return Chapter(path.stem, field(data, "title", str, where), field(data, "report", str, where),
                   field(data, "topic", str, where), tuple(questions), figures, path.parent)


def chapters(root: Path = REPOSITORY) -> tuple[Chapter, ...]:
    """Every chapter of ``root``'s ``notebooks/``, in the order of their numbers."""
    return tuple(chapter_from(p) for p in sorted((root / "notebooks").glob(CHAPTER_MANIFESTS)))


def chapter(number: int, root: Path = REPOSITORY) -> Chapter:
    """Chapter ``number``; a clear error naming the chapters there are."""
    found = chapters(root)
    for candidate in found:
        if int(candidate.number) == number:
            return candidate
    raise ValueError(f"no chapter {number!r}: the chapters are "
                     f"{[int(c.number) for c in found]}")


def task_from(data: dict, where: str) -> Task:
    graded = field(data, "graded", str, where, "auto")
    if graded not in GRADED:
        raise ManifestError(f"{where}: 'graded' must be one of {GRADED}, got {graded!r}")
    wrong = tuple(WrongAnswer(field(w, "answer", str, f"{where} wrong {k}"),
                              field(w, "hint", str, f"{where} wrong {k}"))
                  for k, w in enumerate(field(data, "wrong", list, where, []), start=1))
    return Task(field(data, "id", str, where), field(data, "points", int, where), graded,
                tuple(field(data, "names", list, where, [])),
                field(data, "concept", bool, where, False), wrong)


def variant_from(name: str, data: dict, where: str) -> Variant:
    where = f"{where} [variants.{name}]"
    return Variant(name, field(data, "about", str, where),
                   tupled(field(data, "values", list, where)),
                   field(data, "answer", str, where, None),
                   field(data, "decimals", int, where, None),
                   field(data, "span", str, where, None))


def assignment_from(path: Path) -> Assignment:
    """The assignment whose manifest is ``path`` (``course/source/<name>/assignment.toml``)."""
    data, where = read(path), str(path)
    tasks = tuple(task_from(t, f"{where} [[tasks]] {k}")
                  for k, t in enumerate(field(data, "tasks", list, where), start=1))
    variants = tuple(variant_from(name, v, where)
                     for name, v in field(data, "variants", dict, where, {}).items())
    return Assignment(path.parent.name, field(data, "title", str, where),
                      field(data, "chapter", str, where), tasks, variants, path.parent)


def assignments(root: Path = REPOSITORY) -> tuple[Assignment, ...]:
    """Every assignment of ``root``'s ``course/source/``, in the order of their chapters."""
    found = [assignment_from(p)
             for p in (root / "course" / "source").glob(f"*/{ASSIGNMENT_MANIFEST}")]
    return tuple(sorted(found, key=lambda a: (a.chapter, a.name)))


def assignment(name: str, root: Path = REPOSITORY) -> Assignment:
    """The assignment ``name``; a clear error naming the assignments there are."""
    found = {a.name: a for a in assignments(root)}
    if name not in found:
        raise ValueError(f"no assignment {name!r}: the assignments are {sorted(found)}")
    return found[name]
