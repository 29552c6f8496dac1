"""The chapters' check-yourself questions, one module a chapter (``chNN.py``, each with a
``QUESTIONS`` tuple), collected here by id ("02.1": chapter 02, question 1).

>>> from robotlab.course.questions import QUESTIONS
>>> all(q.id.split(".")[0].isdigit() for q in QUESTIONS.values())
True
"""

from __future__ import annotations

import importlib
import pkgutil


def _collect() -> dict:
    questions = {}
    for module in sorted(m.name for m in pkgutil.iter_modules(__path__) if m.name[:2] == "ch"):
        for question in importlib.import_module(f"{__name__}.{module}").QUESTIONS:
            if question.id in questions:
                raise ValueError(f"two questions with the id {question.id!r}")
            questions[question.id] = question
    return questions


QUESTIONS = _collect()
