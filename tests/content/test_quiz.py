"""The chapters' check-yourself questions: a right answer is told so, every known wrong answer
gets its own explanation, anything else a hint; each chapter asks 2-4 of them."""

import re

import numpy as np
import pytest

from robotlab.course import manifests, quiz
from robotlab.course.questions import QUESTIONS
from robotlab_tools import ROOT

NOTEBOOKS = ROOT / "notebooks"
CHAPTERS = manifests.chapters()
CHOICES = [q for q in QUESTIONS.values() if isinstance(q, quiz.Choice)]
NUMBERS = [q for q in QUESTIONS.values() if isinstance(q, quiz.Number)]


def asked(chapter) -> list[str]:
    twin = (NOTEBOOKS / f"{chapter.name}.md").read_text(encoding="utf-8")
    return re.findall(r"quiz\.ask\(\"(\d\d\.\d+)\"\)", twin)


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda c: c.number)
def test_every_chapter_asks_two_to_four_questions_each_with_an_answer_cell(chapter):
    twin = (NOTEBOOKS / f"{chapter.name}.md").read_text(encoding="utf-8")
    ids = asked(chapter)
    assert 2 <= len(ids) <= 4, f"{chapter.name} asks {ids}"
    assert sorted(ids) == sorted(q.id for q in quiz.chapter_questions(int(chapter.number)))
    for question_id in ids:  # the stored answer cell is unanswered: no solution in plain sight
        assert f'quiz.answer("{question_id}", None)' in twin


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda c: c.number)
def test_questions_are_numbered_in_reading_order(chapter):
    ids = asked(chapter)
    assert ids == [f"{chapter.number}.{k}" for k in range(1, len(ids) + 1)], ids


@pytest.mark.parametrize("question", QUESTIONS.values(), ids=lambda q: q.id)
def test_a_right_answers_explanation_does_not_repeat_right(question):
    """The feedback starts with "Right." already: no "Right. Right: ..."."""
    whys = [o.why for o in question.options if o.right] if isinstance(question, quiz.Choice) \
        else [question.why]
    assert not any(why.lower().startswith(("right", "correct")) for why in whys), whys


@pytest.mark.parametrize("question", CHOICES, ids=lambda q: q.id)
def test_a_choice_tells_right_from_wrong_and_says_why(question):
    for letter, option in zip(question.letters, question.options, strict=True):
        feedback = quiz.answer(question.id, letter)
        assert feedback.right is option.right
        assert option.why in feedback.message and len(option.why) > 20
        assert feedback.message.startswith("Right." if option.right else "Not quite.")
    assert quiz.answer(question.id, f"({question.letters[0].upper()})").right is not None
    assert quiz.answer(question.id, None).right is None
    unknown = quiz.answer(question.id, "zz")
    assert unknown.right is None and question.letters[-1] in unknown.message


@pytest.mark.parametrize("question", NUMBERS, ids=lambda q: q.id)
def test_a_number_is_right_within_its_tolerance_and_mistakes_get_their_explanation(question):
    value = np.asarray(question.value, dtype=float)
    if question.computed is not None:  # the hand-worked value is what robotlab computes
        assert np.allclose(np.asarray(question.computed(), dtype=float), value, atol=1e-9)
    assert quiz.answer(question.id, (value + 0.5 * question.tolerance).tolist()).right
    for mistake, why in question.mistakes:
        assert not np.allclose(mistake, value, atol=question.tolerance)
        feedback = quiz.answer(question.id, mistake)
        assert feedback.right is False and why in feedback.message
    far = quiz.answer(question.id, (value + 1e3 + 7 * question.tolerance).tolist())
    assert far.right is False and question.hint in far.message
    assert quiz.answer(question.id, "seven").right is None
    assert quiz.answer(question.id, None).message == quiz.NO_ANSWER


def test_feedback_without_a_question_or_with_a_bad_definition_says_what_is_wrong():
    with pytest.raises(KeyError, match=r"no question '99\.9'"):
        quiz.ask("99.9")
    with pytest.raises(ValueError, match="exactly one option must be right"):
        quiz.Choice("x", "?", (quiz.Option("a", "no"), quiz.Option("b", "no")))


def explanations(question) -> list[str]:
    """What follows "Right. " or "Not quite. " in the feedback of ``question``."""
    if isinstance(question, quiz.Choice):
        return [option.why for option in question.options]
    return [why for _, why in question.mistakes] + [question.why]


@pytest.mark.parametrize("question", list(QUESTIONS.values()), ids=lambda q: q.id)
def test_every_explanation_starts_a_sentence(question):
    """The feedback reads "Not quite. That is ...", never "Not quite. that is ...": two
    lower-case words cannot open it (a formula such as θ2 = 0 or dim null(J) may)."""
    for why in explanations(question):
        assert not re.match(r"[a-z]{2,} [a-z]+\b(?![(])", why), f"{question.id}: {why[:40]!r}"
