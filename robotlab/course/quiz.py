"""Check-yourself questions inside the chapters: a question, an answer cell, instant feedback
that says right or wrong and why, without the answer in plain sight in the notebook.

The questions live in :mod:`robotlab.course.questions` (one module a chapter), not in the notebooks.
A chapter asks one like this::

    quiz.ask("02.1")             # shows the question
    quiz.answer("02.1", None)    # the student replaces None by an answer and runs the cell

>>> demo = Choice("demo", "2 + 2 = ?", (Option("3", "one short"), Option("4", "yes", right=True)))
>>> demo.judge("a")
Not quite. one short
>>> demo.judge("b")
Right. yes
"""

from __future__ import annotations

import string
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Feedback:
    """The verdict on one answer: shown as Markdown in a notebook, as text elsewhere."""

    right: bool | None  # None: no answer given (yet), or not an answer to this question
    message: str

    def _repr_markdown_(self) -> str:
        mark = {True: "✅ ", False: "❌ ", None: "✏️ "}[self.right]
        return mark + self.message

    def __repr__(self) -> str:
        return self.message


NO_ANSWER = "No answer yet: replace None by your answer and run the cell again."


@dataclass(frozen=True)
class Option:
    """One option of a multiple-choice question and why it is right or wrong."""

    text: str
    why: str
    right: bool = False


@dataclass(frozen=True)
class Choice:
    """A multiple-choice question with exactly one right option, answered by its letter."""

    id: str
    prompt: str
    options: tuple[Option, ...]

    def __post_init__(self):
        if sum(o.right for o in self.options) != 1:
            raise ValueError(f"question {self.id}: exactly one option must be right")

    @property
    def letters(self) -> str:
        return string.ascii_lowercase[:len(self.options)]

    def _repr_markdown_(self) -> str:
        lines = [f"**Check yourself ({self.id}).** {self.prompt}", ""]
        lines += [f"- **({k})** {o.text}" for k, o in zip(self.letters, self.options, strict=True)]
        return "\n".join([*lines, "", f"Answer with one letter: {', '.join(self.letters)}."])

    def __repr__(self) -> str:
        return self._repr_markdown_().replace("**", "")

    def judge(self, answer) -> Feedback:
        if answer is None:
            return Feedback(None, NO_ANSWER)
        letter = str(answer).strip().strip("()").lower()
        if len(letter) != 1 or letter not in self.letters:
            return Feedback(None, f"Answer with one letter, one of {', '.join(self.letters)} "
                                  f"(you wrote {answer!r}).")
        option = self.options[self.letters.index(letter)]
        return Feedback(option.right, ("Right. " if option.right else "Not quite. ") + option.why)


@dataclass(frozen=True)
class Number:
    """A question answered by a number (or a few numbers), within ``tolerance``.

    ``value`` is the answer worked out by hand; ``computed`` (optional) gets it from robotlab,
    and the tests hold the two equal. ``mistakes`` are (value, explanation) pairs for the
    wrong answers students are known to give; any other wrong answer gets the ``hint``."""

    id: str
    prompt: str
    value: float | tuple[float, ...]
    why: str
    hint: str
    tolerance: float = 1e-2
    unit: str = ""
    mistakes: tuple[tuple[float | tuple[float, ...], str], ...] = ()
    computed: Callable[[], object] | None = field(default=None, compare=False)

    def _repr_markdown_(self) -> str:
        unit = f" (in {self.unit})" if self.unit else ""
        size = np.size(self.value)
        how = "a number" if size == 1 else f"{size} numbers, as a list"
        return (f"**Check yourself ({self.id}).** {self.prompt}\n\n"
                f"Answer with {how}{unit}, to within ±{self.tolerance:g}.")

    def __repr__(self) -> str:
        return self._repr_markdown_().replace("**", "")

    def _close(self, answer: np.ndarray, value) -> bool:
        return bool(np.all(np.abs(answer - np.asarray(value, dtype=float)) <= self.tolerance))

    def judge(self, answer) -> Feedback:
        if answer is None:
            return Feedback(None, NO_ANSWER)
        try:
            given = np.asarray(answer, dtype=float)
        except (TypeError, ValueError):
            return Feedback(None, f"Answer with a number (you wrote {answer!r}).")
        if given.shape != np.shape(self.value):
            return Feedback(None, f"Answer with {np.size(self.value)} number(s) "
                                  f"(you gave {given.size}).")
        if not np.all(np.isfinite(given)):
            return Feedback(None, "Answer with finite numbers.")
        if self._close(given, self.value):
            return Feedback(True, "Right. " + self.why)
        for value, why in self.mistakes:
            if self._close(given, value):
                return Feedback(False, "Not quite. " + why)
        return Feedback(False, "Not quite. Hint: " + self.hint)


Question = Choice | Number


def _registry() -> dict[str, Question]:
    from robotlab.course.questions import QUESTIONS

    return QUESTIONS


def ask(question_id: str) -> Question:
    """The question ``question_id`` (e.g. ``"02.1"``), shown in the notebook."""
    questions = _registry()
    if question_id not in questions:
        raise KeyError(f"no question {question_id!r}; the questions are {sorted(questions)}")
    return questions[question_id]


def answer(question_id: str, value) -> Feedback:
    """Judge ``value`` as the answer to ``question_id``: right, or wrong and why."""
    return ask(question_id).judge(value)


def chapter_questions(number: int) -> Sequence[Question]:
    """The questions of chapter ``number``, in order."""
    return [q for q in _registry().values() if q.id.split(".")[0] == f"{number:02d}"]


__all__ = ["Choice", "Feedback", "Number", "Option", "answer", "ask", "chapter_questions"]
