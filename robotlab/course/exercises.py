"""The graded exercises' side of robotlab: whose numbers a student works with, and checks that
say right or wrong (with a hint) while the student works, without showing the answer.

- :func:`student_id` is the id the numbers are derived from: ``ROBOTLAB_STUDENT_ID`` (set by the
  grader, or by the student when starting JupyterLab), else ``JUPYTERHUB_USER``.
- :func:`variant` picks this student's numbers for a task from :data:`VARIANTS`, by a hash of
  the id and the task's name: the same id always gets the same numbers, the grader included.
- :func:`check` prints that a check passed, or raises :class:`NotYet` with a hint;
  :func:`check_raises` checks that bad input gets a clear error.
- :func:`close` compares an answer with an expected array: the same shape and close (plain
  ``np.allclose`` broadcasts, so a scalar answer passes against a constant vector);
  :func:`rebuilt_program` builds a joint program here from a student's program's plain data,
  so that what a check samples is computed by robotlab, not by the student's object.
- :func:`check_answer` compares a number worked out by hand with a salted, deliberately slow hash
  of the right one, rounded (the notebook holds one hash per variant, never the value). A
  student gets :data:`CHECKS_PER_TASK` different answers checked per task (recorded in the
  process and in :func:`checks_file`, so neither re-running the cell nor restarting the kernel
  gives more); after that the check says so and the grader, never limited
  (:func:`unlimited_checks`), marks the final answer.

>>> import os
>>> os.environ["ROBOTLAB_STUDENT_ID"] = "s123"
>>> variant("fk-predict") == variant("fk-predict")
True
>>> check("Task 1", True, hint="unused")
Task 1: right. (The grader runs more checks.)
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

import numpy as np

from robotlab.course.manifests import tupled

ID_VARIABLES = ("ROBOTLAB_STUDENT_ID", "JUPYTERHUB_USER")
# PBKDF2 rounds of an answer hash: about 0.1 s a hash (a check computes two), so trying every
# candidate answer on a check's grid costs hours, not seconds.
HASH_ROUNDS = 200_000
# Different answers a student may have checked per task: enough to catch a slip (a sign,
# degrees for radians, a rounding), too few to search for the answer.
CHECKS_PER_TASK = 3
CHECKS_FILE_ENV = "ROBOTLAB_CHECKS_FILE"
DEG = math.pi / 180

# Each task's numbers, one entry per variant (a student gets one of them by variant()): the
# variants of the assignments' manifests (course/source/*/assignment.toml), written into
# variants.json beside this module by `python3 course.py units --write`, since the kernel
# that grades a submission sees robotlab alone (the sandbox) and course/ is the instructor's.
VARIANTS_FILE = Path(__file__).with_name("variants.json")
VARIANTS: dict[str, list] = {
    name: [tupled(value) for value in values]
    for name, values in json.loads(VARIANTS_FILE.read_text(encoding="utf-8"))["variants"].items()}


class MissingStudentIdError(RuntimeError):
    """No student id is set: the exercises cannot pick the student's numbers."""


class NotYet(AssertionError):  # noqa: N818 - read as "not (right) yet" in a traceback
    """A visible check failed; the message holds the hint."""


def student_id() -> str:
    """The student's id: ``ROBOTLAB_STUDENT_ID``, else ``JUPYTERHUB_USER``."""
    for name in ID_VARIABLES:
        value = os.environ.get(name, "").strip()
        if value:
            return value
    raise MissingStudentIdError(
        "your student id is not set, so your exercise numbers cannot be chosen. Start "
        "JupyterLab with it, e.g. `ROBOTLAB_STUDENT_ID=jkowalski python3 course.py lab` (and "
        "the same for `course.py validate`); use the id your instructor grades you under. On "
        "JupyterHub your login is used.")


def _digest(*parts: str) -> int:
    return int.from_bytes(hashlib.sha256("\0".join(parts).encode()).digest()[:8], "big")


def variant_index(task: str, count: int) -> int:
    """Which of ``count`` variants of ``task`` this student has (0 <= index < count)."""
    if count < 1:
        raise ValueError(f"count must be at least 1, got {count}")
    return _digest("robotlab-variant", task, student_id()) % count


def variant(task: str):
    """This student's numbers for ``task`` (one entry of ``VARIANTS[task]``)."""
    if task not in VARIANTS:
        raise ValueError(f"unknown task {task!r}; known: {', '.join(sorted(VARIANTS))}")
    options = VARIANTS[task]
    return options[variant_index(task, len(options))]


def rng(task: str) -> np.random.Generator:
    """A random generator seeded by the student's id and ``task`` (the same for the grader)."""
    return np.random.default_rng(_digest("robotlab-rng", task, student_id()))


def check(label: str, ok: bool, hint: str) -> None:
    """Say that the check ``label`` passed, or raise :class:`NotYet` with ``hint``."""
    if not ok:
        raise NotYet(f"{label}: not right yet. Hint: {hint}")
    print(f"{label}: right. (The grader runs more checks.)")


def check_raises(label: str, call: Callable[[], object], error: type[Exception], word: str,
                 hint: str) -> None:
    """:func:`check` that ``call()`` raises ``error`` with ``word`` in its message."""
    try:
        call()
    except error as raised:
        check(label, word in str(raised), hint=f"say {word!r} in the error's message")
        return
    check(label, False, hint)


def close(actual, expected, rtol: float = 1e-5, atol: float = 1e-8) -> bool:
    """Whether ``actual`` has the shape of ``expected`` and is close to it everywhere (not
    numbers: False).

    >>> close([7.0, 0.0], [7, 0]), close(7.0, [7, 7]), close([7.0], [7, 7])
    (True, False, False)
    """
    try:
        actual = np.asarray(actual, dtype=float)
    except (TypeError, ValueError):
        return False
    expected = np.asarray(expected, dtype=float)
    return actual.shape == expected.shape and bool(np.allclose(actual, expected, rtol, atol))


def _plain(value, kind: type, what: str):
    if not isinstance(value, kind) or isinstance(value, bool):
        raise TypeError(f"{what} must be a {kind.__name__}, got {type(value).__name__}")
    return value


def rebuilt_program(program):
    """A :class:`~robotlab.algorithms.trajectory.JointProgram` made here from ``program``'s data
    only: its joint ``names``, start (``waypoints[0]``), each segment's ``duration`` and
    ``moves``, and its profile's ``name`` and ``blend``. A check samples this one, so an object
    that only claims positions, velocities or a duration gets no say.

    >>> from robotlab.algorithms import trajectory as tr
    >>> move = tr.JointProgram([0.0], [tr.Segment(2, {"q": 1.0})], ["q"], tr.trapezoid(0.5))
    >>> rebuilt_program(move).velocities([1.0]).tolist()
    [[1.0]]
    """
    from robotlab.algorithms import trajectory as tr

    names = [_plain(name, str, "a joint name") for name in list(program.names)]
    start = np.asarray(program.waypoints, dtype=float)[0]
    segments = [tr.Segment(float(segment.duration),
                           {_plain(joint, str, "a moved joint's name"):
                            float(segment.moves[joint]) for joint in list(segment.moves)})
                for segment in list(program.segments)]
    profile = tr.Profile(_plain(program.profile.name, str, "the profile's name"),
                         float(program.profile.blend))
    return tr.JointProgram(start, segments, names, profile)


def _rounded(value, decimals: int, grid: int = 0) -> str:
    array = np.atleast_1d(np.asarray(value, dtype=float)).ravel()
    if not np.isfinite(array).all():
        raise ValueError("the answer must be finite numbers")
    array = array + grid * 0.5 * 10.0**-decimals  # grid 1: the steps shifted by half a step
    return ",".join(f"{v:.{decimals}f}" for v in np.round(array, decimals) + 0.0)


def answer_hash(task: str, index: int, value, decimals: int, grid: int = 0) -> str:
    """The salted hash of ``value`` rounded to ``decimals`` (on ``grid`` 0, the usual rounding,
    or 1, steps shifted by half a step), for variant ``index`` of ``task``."""
    salt = f"robotlab:{task}:{index}{':half' * grid}".encode()
    text = _rounded(value, decimals, grid).encode()
    return hashlib.pbkdf2_hmac("sha256", text, salt, HASH_ROUNDS).hex()[:32]


def edge_distance(value, decimals: int, grid: int) -> float:
    """How far ``value`` is, in steps of the rounding (at most 0.5), from the nearest point
    where its rounding on ``grid`` changes; over every number of ``value``, the least."""
    steps = np.atleast_1d(np.asarray(value, dtype=float)).ravel() * 10.0**decimals
    steps = steps + grid * 0.5
    return float(np.min(np.abs(steps - np.floor(steps) - 0.5)))


def answer_hashes(task: str, answers: Sequence, decimals: int) -> list[str]:
    """The hashes a check cell holds: one per variant of ``task`` (``answers[i]`` is variant
    i's answer), each on the grid where that answer is farthest from a rounding edge (at least
    a quarter step away for one number), so that an answer a little off still passes.

    >>> len(answer_hashes("fk-singular", [20, 35, 50, 65, 110, 125, 140, 155], 3))
    8
    """
    if len(answers) != len(VARIANTS[task]):
        raise ValueError(f"{task}: {len(answers)} answers for {len(VARIANTS[task])} variants")
    return [answer_hash(task, i, value, decimals,
                        max((0, 1), key=lambda grid: edge_distance(value, decimals, grid)))
            for i, value in enumerate(answers)]


def matches(task: str, value, hashes: Sequence[str], decimals: int) -> bool:
    """Whether ``value`` rounded to ``decimals`` (on either grid) is this student's answer to
    ``task``."""
    index, given = _hashed(task, value, hashes, decimals)
    return hashes[index] in given


def _hashed(task: str, value, hashes: Sequence[str],
            decimals: int) -> tuple[int, tuple[str, ...]]:
    """This student's variant of ``task`` and the hashes of ``value`` on both grids (none: not
    numbers)."""
    if len(hashes) != len(VARIANTS[task]):
        raise ValueError(f"{task}: {len(hashes)} hashes for {len(VARIANTS[task])} variants")
    index = variant_index(task, len(hashes))
    try:
        return index, tuple(answer_hash(task, index, value, decimals, grid) for grid in (0, 1))
    except (TypeError, ValueError):  # not numbers: not the answer
        return index, ()


# --- how many answers a student had checked ------------------------------------------------------
_checked: dict[str, set[str]] = {}  # this process's record: outlives a deleted file
_unlimited = False


def checks_file() -> Path:
    """Where the answers a student had checked are recorded (digests of the answers they gave):
    ``ROBOTLAB_CHECKS_FILE``, else ``~/.local/state/robotlab/checks.json``."""
    path = os.environ.get(CHECKS_FILE_ENV, "").strip()
    return Path(path) if path else Path.home() / ".local" / "state" / "robotlab" / "checks.json"


def _read_checks() -> dict[str, list[str]]:
    with contextlib.suppress(OSError, ValueError):
        data = json.loads(checks_file().read_text())
        if isinstance(data, dict):
            return {k: list(v) for k, v in data.items() if isinstance(v, list)}
    return {}


def _checked_answers(key: str) -> set[str]:
    return _checked.get(key, set()) | set(_read_checks().get(key, []))


def _record_check(key: str, answers: set[str]) -> None:
    _checked[key] = answers
    data = _read_checks()
    data[key] = sorted(answers)
    path = checks_file()
    with contextlib.suppress(OSError):  # a read-only home: this process's record remains
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(data, indent=1))


@contextlib.contextmanager
def unlimited_checks() -> Iterator[None]:
    """Every check gives its verdict and none is counted: for the grader, in its own process
    (where the graded checks run; a student's kernel never sees it)."""
    global _unlimited
    before, _unlimited = _unlimited, True
    try:
        yield
    finally:
        _unlimited = before


def check_answer(label: str, task: str, value, hashes: Sequence[str], decimals: int,
                 hint: str) -> None:
    """:func:`check` of a worked-out answer against this student's entry of ``hashes``.

    Each different answer (rounded) uses one of the task's :data:`CHECKS_PER_TASK` checks; an
    answer checked before gets its verdict again for free; a new one after the last check gets
    no verdict, only a message (the grader marks the final answer)."""
    if _unlimited:
        check(label, matches(task, value, hashes, decimals), hint)
        return
    index = variant_index(task, len(VARIANTS[task]))
    try:  # an answer is recorded by a digest of it rounded (only answers the student gave)
        answer = hashlib.sha256(f"{task}:{index}:{_rounded(value, decimals)}".encode())
    except (TypeError, ValueError):  # not numbers: not the answer, and no check used
        check(label, False, hint)
        return
    key = f"{student_id()}:{task}:{index}"
    checked = _checked_answers(key)
    if answer.hexdigest()[:16] not in checked and len(checked) >= CHECKS_PER_TASK:
        print(f"{label}: you have used your {CHECKS_PER_TASK} checks for this task; the grader "
              "will mark your final answer.")
        return
    checked.add(answer.hexdigest()[:16])
    _record_check(key, checked)
    check(label, matches(task, value, hashes, decimals),
          f"{hint} ({len(checked)} of your {CHECKS_PER_TASK} checks of this task used)")
