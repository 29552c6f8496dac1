"""robotlab.course.exercises and the course's assignments, in-process: student ids and variants, the
checks (right says right, wrong gives a hint), the answer hashes against independently computed
answers, and every assignment's solution passing every check and hidden test in every variant."""

from __future__ import annotations

import contextlib
import io
import os
import re
from pathlib import Path

import nbformat
import numpy as np
import pytest

import robotlab as rl
from robotlab.course import exercises as ex
from robotlab_tools import ROOT

SOURCES = sorted((ROOT / "course" / "source").glob("*/*.ipynb"))


@pytest.fixture(autouse=True)
def own_checks_record(tmp_path, monkeypatch):
    """Each test's checks are counted afresh, in a file of its own (never the user's)."""
    monkeypatch.setenv(ex.CHECKS_FILE_ENV, str(tmp_path / "checks.json"))
    monkeypatch.setattr(ex, "_checked", {})


@pytest.fixture
def student(monkeypatch):
    def use(student_id):
        monkeypatch.delenv("JUPYTERHUB_USER", raising=False)
        if student_id is None:
            monkeypatch.delenv("ROBOTLAB_STUDENT_ID", raising=False)
        else:
            monkeypatch.setenv("ROBOTLAB_STUDENT_ID", student_id)
    return use


def test_student_id_comes_from_the_grader_then_jupyterhub_else_a_clear_instruction(
        student, monkeypatch):
    student(None)
    with pytest.raises(ex.MissingStudentIdError,
                       match=r"ROBOTLAB_STUDENT_ID=.* python3 course.py lab"):
        ex.student_id()
    monkeypatch.setenv("JUPYTERHUB_USER", "hub-login")
    assert ex.student_id() == "hub-login"
    monkeypatch.setenv("ROBOTLAB_STUDENT_ID", "s42")
    assert ex.student_id() == "s42"


def test_variants_are_deterministic_per_student_and_differ_between_students(student):
    seen = {}
    for sid in ("anna", "bartek", "celina", "dawid"):
        student(sid)
        picks = {task: ex.variant(task) for task in ex.VARIANTS}
        assert picks == {task: ex.variant(task) for task in ex.VARIANTS}
        assert ex.rng("t").random() == ex.rng("t").random()
        seen[sid] = picks
    assert seen["anna"] != seen["bartek"]
    for task in ex.VARIANTS:  # four students do not all share one variant of any task
        assert len({repr(p[task]) for p in seen.values()}) > 1, task
    with pytest.raises(ValueError, match="unknown task 'nope'"):
        ex.variant("nope")


def test_check_says_right_or_gives_the_hint(capsys):
    ex.check("Task 9", True, hint="never shown")
    assert capsys.readouterr().out == "Task 9: right. (The grader runs more checks.)\n"
    with pytest.raises(ex.NotYet, match=r"Task 9: not right yet\. Hint: look again"):
        ex.check("Task 9", False, hint="look again")


def test_check_raises_wants_the_error_and_its_word(capsys):
    def refuses():
        raise ValueError("vmax must be positive")

    ex.check_raises("T", refuses, ValueError, "vmax", hint="raise")
    assert capsys.readouterr().out.startswith("T: right.")
    with pytest.raises(ex.NotYet, match="say 'amax' in the error's message"):
        ex.check_raises("T", refuses, ValueError, "amax", hint="raise")
    with pytest.raises(ex.NotYet, match="Hint: raise it"):
        ex.check_raises("T", lambda: None, ValueError, "vmax", hint="raise it")
    with pytest.raises(ValueError):  # another error type is not caught: the check fails
        ex.check_raises("T", refuses, KeyError, "vmax", hint="raise")


def test_answer_hashes_accept_the_rounded_answer_only(student):
    student("anna")
    task = "fk-predict"
    hashes = [ex.answer_hash(task, i, (i, -i), 1) for i in range(len(ex.VARIANTS[task]))]
    k = ex.variant_index(task, len(hashes))
    assert ex.matches(task, (k + 0.04, -k), hashes, 1)
    assert ex.matches(task, (k, -k - 0.0), hashes, 1)  # -0.0 is 0.0
    assert not ex.matches(task, (k + 0.1, -k), hashes, 1)
    assert not ex.matches(task, "seven", hashes, 1)  # not numbers: not right, no crash
    assert not ex.matches(task, (k, -k), hashes[::-1], 1) or len(set(hashes)) == 1
    # salted per task and variant: the same value hashes differently elsewhere
    assert ex.answer_hash(task, 0, 1.0, 1) != ex.answer_hash(task, 1, 1.0, 1)
    assert ex.answer_hash(task, 0, 1.0, 1) != ex.answer_hash("dh-frame4", 0, 1.0, 1)
    with pytest.raises(ValueError, match="3 hashes for 8 variants"):
        ex.matches(task, 1.0, hashes[:3], 1)


# --- the assignments, run in this process ------------------------------------------------------


def cells(path: Path) -> list:
    return nbformat.read(path, as_version=4).cells


def strip_markers(source: str) -> str:
    """The instructor's code with the solution and hidden-test markers as plain comments."""
    return "\n".join(line for line in source.splitlines() if "### BEGIN" not in line
                     and "### END" not in line)


def run_notebook(path: Path, answers: dict[str, str] | None = None) -> dict[str, str]:
    """Run every code cell of a source notebook (answer cells replaced by ``answers`` where
    given); return, per graded cell, 'ok' or the exception's message."""
    namespace: dict = {}
    results = {}
    for cell in cells(path):
        if cell.cell_type != "code":
            continue
        meta = cell.metadata.get("nbgrader", {})
        source = strip_markers((answers or {}).get(meta.get("grade_id"), cell.source))
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                exec(compile(source, str(path), "exec"), namespace)
        except Exception as error:  # a failing cell is a result, as in the grader
            if meta.get("grade"):
                results[meta["grade_id"]] = f"{type(error).__name__}: {error}"
            continue
        if meta.get("grade"):
            results[meta["grade_id"]] = "ok"
    return results


def variant_count(path: Path) -> int:
    tasks = [t for t in ex.VARIANTS if any(f'"{t}"' in c.source for c in cells(path))]
    return max([len(ex.VARIANTS[t]) for t in tasks], default=1)


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: p.stem)
def test_every_solution_passes_every_check_in_every_variant(path, student, monkeypatch):
    student("any")
    for k in range(variant_count(path)):
        monkeypatch.setattr(ex, "variant_index", lambda task, count, k=k: k % count)
        results = run_notebook(path)
        assert set(results.values()) == {"ok"}, (k, results)


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: p.stem)
def test_wrong_answers_get_a_hint_not_a_pass(path, student):
    """Each answer replaced by a plausible wrong one: its check says 'not right yet' and gives
    a hint."""
    student("anna")
    answers = {c.metadata["nbgrader"]["grade_id"]: c.source for c in cells(path)
               if c.cell_type == "code" and c.metadata.get("nbgrader", {}).get("solution")}
    wrong = WRONG[path.stem]
    assert set(wrong) == set(answers), "a wrong answer for every answer cell"
    results = run_notebook(path, {gid: src for gid, src in wrong.items()})
    for gid, message in results.items():
        assert message.startswith("NotYet: Task ") and "not right yet. Hint: " in message, (
            gid, message)


WRONG = {
    "dh-table": {
        "ma-trans": "def ma_trans(alfa, a, d, theta):\n    return np.eye(4)",
        "planar-3r": "arm3 = rl.planar_3r(1, 1, 1)",
        "scara": "scara_arm = rl.SerialArm(rl.DHTable([rl.revolute(d=0.5), rl.revolute(a=0.4), "
                 "rl.prismatic(a=0.25), rl.revolute()]))",
        "frame4": "frame4_origin = (16.0, 1.0)",
    },
    "forward-kinematics": {
        "predict": "predicted = (7.0, 0.0)",
        "closed-form": "def tool_xy(q):\n    return 7.0, 0.0",
        "jacobian": "def planar_jacobian(q):\n    return np.zeros((3, 5))",
        "singular": "blocked_direction = theta1_singular + 90",
    },
    "trajectories": {
        "circle": "program = tr.JointProgram([0.0, 0.0], [tr.Segment(10, {'theta1': 2 * np.pi})],"
                  " names=['theta1', 'theta2'])",
        "trapezoid": "def trapezoid_move(dq, vmax, amax):\n    return 2 * abs(dq) / vmax, 0.25",
        "sync": "sync_program = tr.JointProgram(np.zeros(5), [tr.Segment(100, {'theta2': 1.0, "
                "'d4': 1.0})], names, profile=tr.trapezoid(0.25))",
        "quintic": "peak_acceleration = 6 * delta_quintic / T_quintic**2",
    },
    "inverse-kinematics": {
        "theta2": "def theta2(x, y, L1, L2, branch=1):\n    return np.arccos((x**2 + y**2 - L1**2"
                  " - L2**2) / (2 * L1 * L2))",
        "ik-2r": "def ik_2r(x, y, L1, L2, branch=1):\n    t2 = theta2(x, y, L1, L2, branch)\n"
                 "    return t2, t2",
        "theta3": "def theta3(th1, th2, phi):\n    return phi - th1 - th2",
        "branch": "theta2_left = np.degrees(np.arccos((x_branch**2 + y_branch**2 - 128) / 128))",
    },
    "ik-trajectory": {
        "frame3": "def frame3_pose(x, y, psi, d4, theta5):\n    return x, y, psi",
        "limits": "q_reach = rl.ik_tool(arm, *target_reach, [2.5, 0.0], branch=-1)",
        "self-motion": "def self_motion(q):\n    return np.array([0, 0, 0, 1.0, 0])",
        "distance": "frame3_distance = np.hypot(x_corner, y_corner)",
    },
    "statics": {
        "by-hand": "tau_by_hand = [L2_hand * fx_hand, L2_hand * fx_hand]",
        "jt-f": "def loads_jt(arm, q, force):\n    return arm.jacobian(q)[:3].T @ np.ones(3)",
        "gravity": "def holding_torques(q, m):\n    return [-9.81 * m * 3, -9.81 * m]",
        "unload": "unloading_force = [0.0, 1.0, 0.0]",
    },
}


# Programs that claim what they do not do: the checks sample a program rebuilt from the data.
FAKE_SYNC = """
class FakeProgram:
    names, profile, waypoints, duration = names, tr.trapezoid(0.25), np.zeros((2, 5)), 1.0
    segments = [tr.Segment(1.0, {"theta2": 1.0, "d4": 1.0})]
    def positions(self, t):
        s = np.clip(np.asarray(t, dtype=float), 0, 1)
        return np.outer(s, [0, np.radians(dtheta2_deg), 0, dd4, 0])
    def velocities(self, t):
        v = np.zeros((len(t), 5)); v[:, [1, 3]] = [np.radians(vmax_sync[0]), vmax_sync[1]]; return v
    def accelerations(self, t):
        a = np.zeros((len(t), 5)); a[:, [1, 3]] = [np.radians(amax_sync[0]), amax_sync[1]]; return a
sync_program = FakeProgram()
"""
FAKE_CIRCLE = """
class FakeCircle:  # draws the circle, but its segments hold theta2 at 0
    names, duration, profile = ["theta1", "theta2"], 10.0, tr.LINEAR
    waypoints, segments = np.zeros((2, 2)), [tr.Segment(10, {"theta1": 2 * np.pi})]
    def positions(self, t):
        t = np.asarray(t, dtype=float)
        return np.stack([2 * np.pi * t / 10, np.full_like(t, np.pi / 2)], axis=-1)
program = FakeCircle()
"""


def test_a_program_that_claims_its_motion_is_graded_on_its_data(student):
    """The review's hole: a fake whose velocities and accelerations equal the limits, lasting
    1 s, passed task 3; its data (one 1 s segment) breaks the limits, so it fails now."""
    student("anna")
    path = ROOT / "course" / "source" / "trajectories" / "trajectories.ipynb"
    results = run_notebook(path, {"sync": FAKE_SYNC, "circle": FAKE_CIRCLE})
    assert results["test-sync"].startswith("NotYet: Task 3, the end posture"), results
    assert results["test-circle"].startswith("NotYet: Task 1"), results


def test_close_wants_the_expected_shape():
    assert ex.close([7.0, 0.0], (7, 0)) and ex.close(np.eye(2), np.eye(2))
    assert not ex.close(7.0, [7, 7]) and not ex.close([7.0], [7, 7])
    assert not ex.close([[7.0, 7.0]], [7, 7]) and not ex.close("seven", [7, 7])


def hashed_answers() -> dict[str, tuple[int, list]]:
    """Every hashed check's answers, one per variant, computed here from robotlab and the
    variants independently of the notebooks: task -> (decimals of its check, answers)."""
    arm = rl.report_arm()
    return {
        "dh-frame4": (2, [arm.frames([np.radians(t), 0, 0, d, 0])[4][:2, 3]
                          for t, d in ex.VARIANTS["dh-frame4"]]),
        "fk-predict": (2, [arm.fk([np.radians(t1), 0, 0, d4, np.radians(t5)])[:2, 3]
                           for t1, d4, t5 in ex.VARIANTS["fk-predict"]]),
        "fk-singular": (3, [t % 180 for t in ex.VARIANTS["fk-singular"]]),
        "traj-quintic": (4, [10 / np.sqrt(3) * d / T**2 for d, T in ex.VARIANTS["traj-quintic"]]),
        "ikt-frame3": (4, [np.hypot(x - 9, y - 2.5) for x, y in ex.VARIANTS["ikt-frame3"]]),
        "statics-gravity": (2, [rl.joint_loads(rl.planar_2r(2, 1),
            np.radians([a, b]), [0, 9.81 * m, 0], frame="base")
            for m, a, b in ex.VARIANTS["statics-gravity"]]),
        "statics-hand": (2, [rl.joint_loads(rl.planar_2r(L1, L2), [0, np.pi / 2], [fx, fy, 0],
                                                              frame="base")
                             for L1, L2, fx, fy in ex.VARIANTS["statics-hand"]]),
        "ik-branch": (3, [np.degrees(rl.ik_frame3(arm, x, y, 0.0, branch=-1)[1])
                          for x, y in ex.VARIANTS["ik-branch"]]),
    }


HASHED_CHECK = re.compile(r'answer_hashes = \[[^\]]*?\n((?:\s+"[0-9a-f]{32}",?)+\s*)\]\s*'
                          r'ex\.check_answer\("[^"]*", "([\w-]+)",.*?decimals=(\d+)', re.DOTALL)


def source_checks() -> dict[str, tuple[int, list[str]]]:
    """Every hashed check in the sources: task -> (decimals, the hashes its cell holds)."""
    found = {}
    for path in SOURCES:
        for cell in cells(path):
            for hashes, task, decimals in HASHED_CHECK.findall(cell.source):
                found[task] = (int(decimals), re.findall(r"[0-9a-f]{32}", hashes))
    return found


def test_every_hashed_check_holds_the_hashes_of_the_right_answers():
    """The hashes in the check cells are those of the answers computed here, each on the grid
    (the usual rounding, or shifted by half a step) where it is far from a rounding edge."""
    answers = hashed_answers()
    checks = source_checks()
    assert sorted(checks) == sorted(answers)
    for task, (decimals, values) in answers.items():
        assert checks[task] == (decimals, ex.answer_hashes(task, values, decimals)), task


def test_a_right_answer_a_little_off_still_passes_and_a_step_off_does_not(student, monkeypatch):
    """A right answer off by a tenth of the check's step (in every number, either way) passes,
    on every variant; one two steps off does not."""
    student("any")
    checks = source_checks()
    for task, (decimals, values) in hashed_answers().items():
        step = 10.0**-decimals
        for k, value in enumerate(values):
            assert max(ex.edge_distance(value, decimals, grid) for grid in (0, 1)) > 0.1
            monkeypatch.setattr(ex, "variant_index", lambda task, count, k=k: k)
            hashes = checks[task][1]
            sign = 1 if k % 2 else -1
            assert ex.matches(task, np.asarray(value) + sign * 0.1 * step, hashes, decimals)
            if k == 0:
                assert not ex.matches(task, np.asarray(value) + 2 * step, hashes, decimals)


def sweep(task: str, guesses) -> list[str]:
    """What the check of ``task`` says to each guess, as a student's loop over it would see."""
    decimals, hashes = source_checks()[task]
    said = []
    for guess in guesses:
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            try:
                ex.check_answer("Task 4", task, guess, hashes, decimals, hint="think")
            except ex.NotYet as error:
                print(error)
        said.append(out.getvalue())
    return said


def test_guessing_through_the_check_stops_after_three_answers(student, tmp_path):
    """A student loops over every whole degree through the singular direction's check (their
    own notebook's hashes): three answers get a verdict, every later one only the message, the
    right one included; a new process (a restarted kernel) or deleting the record file in this
    one gives no new check; an answer checked before gets its verdict again."""
    import subprocess
    import sys

    student("anna")
    task = "fk-singular"
    right = ex.VARIANTS[task][ex.variant_index(task, 8)] % 180
    said = sweep(task, range(180))
    assert [s for s in said[:3] if "not right yet" in s] == said[:3]
    assert "(3 of your 3 checks of this task used)" in said[2]
    used = "Task 4: you have used your 3 checks for this task; the grader will mark your final "
    assert right >= 3 and said[3:] == [used + "answer.\n"] * 177
    assert sweep(task, [1.0])[0].startswith("Task 4: not right yet")  # checked before: free
    restarted = subprocess.run(
        [sys.executable, "-c", "import sys; from tests.content.test_exercises import sweep; "
         "print(sweep('fk-singular', [float(sys.argv[1])])[0])",
         str(right)], cwd=ROOT, capture_output=True, text=True, timeout=120,
        env={**os.environ, "ROBOTLAB_STUDENT_ID": "anna"})
    assert restarted.stdout.startswith(used), restarted.stdout + restarted.stderr
    ex.checks_file().unlink()
    assert sweep(task, [right]) == [used + "answer.\n"]
    with ex.unlimited_checks():  # the grader: never limited, never counted
        assert sweep(task, [right]) == ["Task 4: right. (The grader runs more checks.)\n"]


# The range a guesser would have to sweep for each hashed check, for its easiest variant (the
# one with the smallest range), from what the task tells the student.
def sweep_ranges() -> dict[str, list[float]]:
    hand = [((L1 + L2) * np.hypot(fx, fy), L2 * np.hypot(fx, fy))  # |tau_1|, |tau_2| at most
            for L1, L2, fx, fy in ex.VARIANTS["statics-hand"]]
    gravity = [(9.81 * m * 3, 9.81 * m) for m, _, _ in ex.VARIANTS["statics-gravity"]]
    return {
        "dh-frame4": [42, 42],  # frame 4 within 16 + 4.5 m of the base
        "fk-predict": [38, 38],  # the tool within 11 + 4 + 4 m of the base
        "fk-singular": [180],  # an angle in [0, 180)
        "traj-quintic": [10 * min(d / T**2 for d, T in ex.VARIANTS["traj-quintic"])],  # < 10 Δ/T²
        "ikt-frame3": [25],  # frame 3 within the arm's reach
        "ik-branch": [180],  # an angle of one sign
        "statics-hand": [2 * v for v in min(hand, key=np.prod)],
        "statics-gravity": [2 * v for v in min(gravity, key=np.prod)],
    }


SWEEP_HASHES = 100_000  # at 0.1 s a hash (HASH_ROUNDS = 200 000 here): 2.8 hours of a core


def test_sweeping_a_hashed_answer_offline_costs_hours():
    """Calling the hash directly, past the check's count: each candidate on the check's grid
    costs a PBKDF2 of HASH_ROUNDS rounds, and every hashed check has at least SWEEP_HASHES
    candidates on its grid in its range (of the weakest variant). Round answers (dh-frame4,
    fk-predict, statics-hand) are far fewer: README's table says how many."""
    import time

    assert ex.HASH_ROUNDS >= 200_000
    checks = source_checks()
    for task, spans in sweep_ranges().items():
        decimals = checks[task][0]
        candidates = np.prod([span * 10**decimals for span in spans])
        assert candidates >= SWEEP_HASHES, (task, candidates)
    start = time.perf_counter()
    ex.answer_hash("fk-singular", 0, 20.0, 3)
    print(f"one answer hash: {time.perf_counter() - start:.3f} s; a sweep of "
          f"{SWEEP_HASHES} candidates: {SWEEP_HASHES * (time.perf_counter() - start) / 3600:.1f} h")


def test_the_left_elbow_is_the_negative_branch():
    """Task 4 of inverse-kinematics, by geometry: the elbow of branch -1 is left of the line."""
    arm = rl.report_arm()
    for x, y in ex.VARIANTS["ik-branch"]:
        q = rl.ik_frame3(arm, x, y, 0.0, branch=-1)
        elbow = arm.frames([*q.tolist(), 0, 0])[2][:2, 3]
        assert x * elbow[1] - y * elbow[0] > 0
