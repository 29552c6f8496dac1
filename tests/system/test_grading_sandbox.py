"""The contract the assignments' test cells rely on: the checks run in the grader's process,
the student's names reach them as plain data or as proxies of the student's sandboxed kernel
(calls, attributes, exceptions of the same builtin type); and the grader's limits and refusal.
Every assignment graded through the sandbox: test_grading_exercises.py."""

from __future__ import annotations

import copy
import time
from pathlib import Path

import nbformat
import numpy as np
import pytest

import robotlab as rl
from robotlab_tools.grading import autograde, remote, sandbox
from robotlab_tools.grading.executor import take_kernel
from robotlab_tools.grading.kernel import Kernel

NEEDS_SANDBOX = pytest.mark.skipif(sandbox.unavailable_reason() is not None,
                                   reason=str(sandbox.unavailable_reason()))


@pytest.fixture(scope="module")
def kernel():
    """A sandboxed kernel (a trusted one where the sandbox is not available) with answers."""
    kernel = take_kernel(sandbox.Limits(cell_seconds=3), sandbox.unavailable_reason() is None)
    kernel.ready()
    kernel.adopt(Path(__file__).parent / "no-such-folder", {"ROBOTLAB_STUDENT_ID": "s123"})
    run = kernel.execute(
        "import os\nimport numpy as np\nimport robotlab as rl\n"
        "def ik_2r(x, y, L1, L2, branch=1):\n"
        "    if np.hypot(x, y) > L1 + L2:\n        raise ValueError('out of reach')\n"
        "    return np.float64(0.5), 0.25\n"
        "class Mine(Exception):\n    pass\n"
        "def mine():\n    raise Mine('custom')\n"
        "def loads(arm, q):\n    return arm.jacobian(q).T @ np.ones(6)\n"
        "def student():\n    return os.environ['ROBOTLAB_STUDENT_ID']\n"
        "arm3 = rl.planar_3r(3, 2, 1)\n"
        "data = {'a': [1, 2.5, None, 'x'], 'b': (True, np.arange(3)), 'c': 1 + 2j}\n"
        "def forever():\n    import signal, time\n"
        "    signal.signal(signal.SIGINT, signal.SIG_IGN)\n    time.sleep(60)\n", 60)
    assert run.status == "ok", run
    yield kernel
    kernel.close()


def fetch(kernel: Kernel, *names: str, seconds: float = 30):
    return remote.lookup(remote.Session(kernel, time.monotonic() + seconds), list(names))


def test_plain_data_comes_back_as_data(kernel):
    data = fetch(kernel, "data")["data"]
    assert data["a"] == [1, 2.5, None, "x"] and data["c"] == 1 + 2j
    assert data["b"][0] is True and isinstance(data["b"], tuple)
    np.testing.assert_array_equal(data["b"][1], [0, 1, 2])
    assert data["b"][1].dtype == np.arange(3).dtype


def test_functions_and_objects_are_proxies_evaluated_in_the_kernel(kernel):
    found = fetch(kernel, "ik_2r", "arm3", "loads", "student")
    assert isinstance(found["ik_2r"], remote.Remote)
    t1, t2 = found["ik_2r"](1, 1, 1, 1)
    assert isinstance(t1, np.float64) and (t1, t2) == (0.5, 0.25)
    arm3 = found["arm3"]
    assert arm3.n == 3 and arm3.dh.kinds == "RRR"
    np.testing.assert_allclose(arm3.fk([0, 0, 0])[:3, 3], [6, 0, 0], atol=1e-12)
    assert np.allclose(arm3.fk([0, 0, 0])[:3, 3], [6, 0, 0]) and len(arm3.fk([0, 0, 0])) == 4
    arm = rl.report_arm()  # the grader's own arm, sent to the student's function
    q = [0.1, 0.2, 0.3, 1.0, 0.4]
    np.testing.assert_allclose(found["loads"](arm, q), arm.jacobian(q).T @ np.ones(6))
    assert found["student"]() == "s123"


def test_exceptions_keep_their_builtin_type_and_message(kernel):
    found = fetch(kernel, "ik_2r", "mine")
    with pytest.raises(ValueError, match="reach"):
        found["ik_2r"](5, 0, 1, 1)
    with pytest.raises(Exception, match="Mine: custom"):  # not builtin: its MRO's Exception
        found["mine"]()
    assert "no_such_name" not in fetch(kernel, "no_such_name")


def test_a_call_that_ignores_the_interrupt_costs_a_timeout_not_the_grader(kernel):
    forever = fetch(kernel, "forever")["forever"]
    session = remote.Session(kernel, time.monotonic() + 1)
    start = time.monotonic()
    with pytest.raises(Exception, match=r"killed|ignored"):
        session.send("call", forever, (), {})
    assert time.monotonic() - start < 10
    assert not kernel.alive()


def test_without_the_sandbox_grading_refuses_unless_trusted(monkeypatch, tmp_path):
    monkeypatch.setattr(sandbox, "unavailable_reason", lambda: "the sandbox needs root")
    monkeypatch.setattr(sandbox, "ensure_account", lambda: None)
    with pytest.raises(SystemExit, match=r"(?s)refusing to grade untrusted submissions: the "
                       r"sandbox needs root.*--trust-submissions"):
        autograde.autograde(tmp_path, tmp_path)
    (tmp_path / "source" / "statics").mkdir(parents=True)
    with pytest.raises(SystemExit, match="no submissions in"):  # trusted: it goes on
        autograde.autograde(tmp_path / "submissions", tmp_path, release=False, trust=True)


def test_a_notebook_over_its_time_limit_keeps_what_ran_and_says_so(tmp_path):
    from robotlab_tools.grading.executor import Grading

    check = nbformat.v4.new_code_cell("assert slow() == 1", id="check", metadata={"nbgrader": {
        "grade": True, "solution": False, "grade_id": "test-slow", "points": 1,
        "locked": True}})
    answer = nbformat.v4.new_code_cell("import time\ndef slow():\n    return 1",
                                       metadata={"nbgrader": {"grade": False, "solution": True,
                                                              "grade_id": "slow"}})
    nb = nbformat.v4.new_notebook(cells=[answer, check, nbformat.v4.new_code_cell(
        "time.sleep(1.5)"), nbformat.v4.new_code_cell("time.sleep(1.5)"), copy.deepcopy(check)])
    limits = sandbox.Limits(cell_seconds=3, notebook_seconds=2.5)
    notes = Grading(nb, nbformat.v4.new_notebook(cells=[answer, check]), tmp_path, limits,
                    "s1", sandbox.unavailable_reason() is None).run()
    assert nb.cells[1].outputs == []  # the first check passed
    assert nb.cells[4].outputs[0].ename == "TimeoutError"  # the last one did not run
    assert notes[0].startswith("cell 4 (time.sleep(1.5)): stopped after")
    assert notes[0].endswith("s (the notebook's time limit)")
    assert notes[1:] == ["not every cell ran: the notebook's time limit (2.5 s) was reached"]
