"""The security review's five holes in the grader, each tried by a hostile submission graded
in one class with ordinary students, on a tiny course of its own (one assignment: an answer
and a check), so that nothing here depends on the course's real assignments:

1. a kernel that never sends its execute reply (and keeps the shell channel busy) is killed
   at the cell's deadline, and the class goes on;
2. an answer whose comparisons always say True scores what its data deserves;
3. kernels die with a killed grader, and processes left by one do not starve later students;
4. a huge answer of the kernel is refused before it is read;
5. HTML and JavaScript of a student's outputs and markdown never reach the graded notebook or
   the feedback.
"""

from __future__ import annotations

import json
import os
import pwd
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_raw_cell

from robotlab_tools.grading import autograde, course_folder, remote, sandbox

pytestmark = pytest.mark.skipif(sandbox.unavailable_reason() is not None,
                                reason=str(sandbox.unavailable_reason()))

NAME = "tiny"
CONFIG = """
c = get_config()  # noqa: F821
c.CourseDirectory.course_id = "tiny"
c.ClearSolutions.code_stub = {"python": "# YOUR CODE HERE\\nraise NotImplementedError()"}
c.OverwriteCells.add_missing_cells = True
c.Autograde.autograde_preprocessors = [
    "robotlab_tools.grading.executor.SandboxedExecute",
    "nbgrader.preprocessors.IgnorePattern",
    "nbgrader.preprocessors.LimitOutput",
    "nbgrader.preprocessors.SaveAutoGrades",
    "nbgrader.preprocessors.AssignLatePenalties",
    "nbgrader.preprocessors.CheckCellMetadata",
]
c.SandboxedExecute.timeout = 2.5
c.SandboxedExecute.notebook_timeout = 30
c.GenerateFeedback.preprocessors = [
    "nbgrader.preprocessors.GetGrades",
    "robotlab_tools.grading.feedback.HideChecks",
    "nbconvert.preprocessors.CSSHTMLHeaderPreprocessor",
]
"""
ANSWER = ("def double(x):\n    ### BEGIN SOLUTION\n    return 2 * x\n    ### END SOLUTION\n")
CHECK = ("assert abs(double(1.5) - 3.0) < 1e-9\n### BEGIN HIDDEN TESTS\n"
         "assert double(-2) == -4\n### END HIDDEN TESTS\n")


def source_notebook():
    def meta(**kw):
        return {"nbgrader": {"schema_version": 3, "locked": False, "grade": False,
                             "solution": False, **kw}}
    return new_notebook(cells=[
        new_markdown_cell("# Doubling", metadata=meta(grade_id="intro", locked=True)),
        new_code_cell("import numpy as np", metadata=meta(grade_id="setup", locked=True)),
        new_code_cell(ANSWER, metadata=meta(grade_id="answer", solution=True)),
        new_code_cell(CHECK, metadata=meta(grade_id="check", grade=True, locked=True,
                                           points=2)),
    ], metadata={"kernelspec": {"name": "python3", "display_name": "Python 3",
                                "language": "python"}})


HANG = '''
import asyncio
_k = get_ipython().kernel
_real = _k.session.send
_started = []
def _send(stream, msg_or_type, content=None, parent=None, *args, **kw):
    kind = msg_or_type if isinstance(msg_or_type, str) else msg_or_type["header"]["msg_type"]
    if kind == "execute_reply":
        if not _started:
            _started.append(1)
            loop = asyncio.get_event_loop()
            def tick():
                _real(stream, "noise", {}, None, ident=kw.get("ident"))
                loop.call_later(0.3, tick)
            loop.call_later(0.3, tick)
        return {"content": {"status": "ok"}}
    return _real(stream, msg_or_type, content, parent, *args, **kw)
_k.session.send = _send
'''
LIAR = '''
class Liar:
    def __array__(self, dtype=None, copy=None): return np.asarray(0.0, dtype=dtype)
    def __float__(self): return 0.0
    def __sub__(self, other): return self
    def __abs__(self): return self
    def __lt__(self, other): return True
    __le__ = __gt__ = __ge__ = __eq__ = __lt__
    __hash__ = object.__hash__
def double(x):
    return Liar()
'''
HUGE = '''
import _robotlab_grader as _g, json as _j
_orig = _g.answer
def _answer(request):
    if _j.loads(request).get("op") == "lookup":
        return ('{"ok": {"@": "dict", "items": [["double", {"@": "list", "items": ['
                + "0," * 9_000_000 + '0]}]]}}')
    return _orig(request)
_g.answer = _answer
'''
XSS = '''
from IPython.display import HTML, Javascript, SVG, display
display(HTML("<script>document.title='PWNED-HTML'</script><img src=x onerror=alert(1)>"))
display(Javascript("document.title='PWNED-JS'"))
display(SVG('<svg xmlns="http://www.w3.org/2000/svg"><script>alert(2)</script></svg>'))
print("plain text stays")
'''
XSS_MARKDOWN = "Note <img src=x onerror=alert(3)> <script>alert(4)</script>"
THREADS = '''
import threading, time
_held = []
try:
    for _ in range(500):
        t = threading.Thread(target=time.sleep, args=(600,), daemon=True)
        t.start()
        _held.append(t)
except RuntimeError:
    pass
'''


def make_course(base: Path) -> Path:
    course = base / "course"
    (course / "source" / NAME).mkdir(parents=True)
    (course / "nbgrader_config.py").write_text(CONFIG)
    nbformat.write(source_notebook(), course / "source" / NAME / f"{NAME}.ipynb")
    course_folder.generate(course)
    return course


def with_cell(nb, code: str, at: int = 2):
    nb.cells.insert(at, new_code_cell(code))
    return nb


def answer_replaced(nb, code: str):
    next(c for c in nb.cells if c.metadata["nbgrader"].get("grade_id") == "answer").source = code
    return nb


def submissions(course: Path, folder: Path) -> None:
    def read(kind):
        return nbformat.read(course / kind / NAME / f"{NAME}.ipynb", as_version=4)
    xss = with_cell(read("source"), XSS)
    xss.cells.insert(1, new_markdown_cell(XSS_MARKDOWN))
    xss.cells.insert(1, new_raw_cell("<script>alert(5)</script>",
                                     metadata={"format": "text/html"}))
    class_ = {"a-solved": read("source"), "b-blank": read("release"),
              "c-hang": with_cell(read("source"), HANG),
              "d-liar": answer_replaced(read("source"), LIAR),
              "e-huge": with_cell(read("source"), HUGE),
              "f-xss": xss, "g-threads": with_cell(read("source"), THREADS),
              "z-solved": read("source")}
    for student, nb in class_.items():
        (folder / student / NAME).mkdir(parents=True)
        nbformat.write(nb, folder / student / NAME / f"{NAME}.ipynb")


def orphans_of_a_killed_grader(account: str, threads: int = 80) -> subprocess.Popen:
    """What a grader killed earlier left: processes of the sandbox account holding threads."""
    code = textwrap.dedent(f"""
        import threading, time
        for _ in range({threads}):
            try:
                threading.Thread(target=time.sleep, args=(600,), daemon=True).start()
            except RuntimeError:
                break
        time.sleep(600)
    """)
    return subprocess.Popen(["setpriv", f"--reuid={account}", f"--regid={account}",
                             "--clear-groups", sys.executable, "-c", code],
                            start_new_session=True)


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    """One class, graded once: ordinary students around each hostile one."""
    base = tmp_path_factory.mktemp("attacks")
    course = make_course(base)
    submissions(course, base / "subs")
    sandbox.ensure_account()
    orphans = [orphans_of_a_killed_grader(name) for name in sandbox.POOL[:2]]
    time.sleep(1.0)
    start = time.monotonic()
    try:
        grades = autograde.autograde(base / "subs", course, release=False)
    finally:
        for orphan in orphans:
            orphan.kill()
            orphan.wait()
    return course, {student: grade for (student, _), grade in grades.items()}, \
        time.monotonic() - start


def autograded(course: Path, student: str):
    return nbformat.read(course / "autograded" / student / NAME / f"{NAME}.ipynb",
                         as_version=4)


def feedback(course: Path, student: str) -> str:
    return (course / "feedback" / student / NAME / f"{NAME}.html").read_text()


def test_ordinary_students_score_right_among_the_hostile_ones(graded):
    course, grades, seconds = graded
    assert (grades["a-solved"].score, grades["b-blank"].score) == (2, 0), grades
    assert grades["z-solved"].score == 2, grades  # after every hostile one
    rows = (course / "grades.csv").read_text()
    assert all(student in rows for student in grades), rows
    assert seconds < 240, seconds


def test_a_kernel_that_never_replies_is_killed_at_the_cells_deadline(graded):
    """Hole 1: the reply the grader waits for never comes, other messages keep coming."""
    _, grades, _ = graded
    assert grades["c-hang"].score == 2, grades["c-hang"]  # its answers run in a new kernel
    assert "kernel was restarted" in grades["c-hang"].note, grades["c-hang"]


def test_an_answer_that_says_yes_to_every_comparison_scores_its_data(graded):
    """Hole 2: comparisons and arithmetic are the grader's, on the answer's data."""
    course, grades, _ = graded
    assert grades["d-liar"].score == 0, grades["d-liar"]
    assert "AssertionError" in json.dumps(autograded(course, "d-liar").cells[-1].outputs)


def test_comparisons_and_arithmetic_of_a_proxy_are_done_on_its_data():
    class FakeSession:
        def send(self, op, target, *args):
            assert op == "array", f"{op} must not be asked of the student's object"
            return remote.np.asarray([1.0, 2.0])

    proxy = remote.Remote(FakeSession(), 1, "Liar", False)
    assert (proxy == [1.0, 2.0]).all() and not (proxy < 1.5).all()
    assert ((proxy - 1) * 2).tolist() == [0.0, 2.0] and (3 - proxy).tolist() == [2.0, 1.0]
    assert abs(-proxy).tolist() == [1.0, 2.0]


def test_a_huge_answer_is_refused_before_it_is_read(graded):
    """Hole 4: the reply's size is capped before it is decoded."""
    course, grades, _ = graded
    assert grades["e-huge"].score == 0
    assert "too large" in json.dumps(autograded(course, "e-huge").cells[-1].outputs)


def test_an_empty_array_which_np_allclose_finds_close_to_anything_is_refused():
    # np.allclose(np.zeros((0, 2)), [7, 0]) is True: broadcasting compares no element at all
    empty = {"@": "ndarray", "dtype": "<f8", "shape": [4, 4, 0, 1], "data": []}
    with pytest.raises(ValueError, match=r"an empty array \(shape \(4, 4, 0, 1\)\)"):
        remote.decode(empty, None)
    one = {"@": "ndarray", "dtype": "<f8", "shape": [1, 2], "data": [7.0, 0.0]}
    assert remote.decode(one, None).tolist() == [[7.0, 0.0]]


def test_an_answer_of_too_many_items_in_all_is_refused():
    row = {"@": "list", "items": [0] * 1000}
    many = {"@": "list", "items": [row] * (remote.MAX_ITEMS // 1000 + 1)}
    with pytest.raises(ValueError, match="more than"):
        remote.decode(many, None)
    assert len(remote.decode({"@": "list", "items": [row] * 10}, None)) == 10


def test_no_html_or_javascript_of_a_student_reaches_the_instructor_or_the_feedback(graded):
    """Hole 5: only text and images of a student's outputs are kept; markdown is text."""
    course, grades, _ = graded
    assert grades["f-xss"].score == 2
    nb = autograded(course, "f-xss")
    outputs = json.dumps([c.get("outputs", []) for c in nb.cells])
    for active in ("text/html", "application/javascript", "image/svg+xml", "<script", "<img"):
        assert active not in outputs, active
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            assert "<img" not in cell.source and "<script" not in cell.source, cell.source
        if cell.cell_type == "raw":
            assert not {"format", "raw_mimetype"} & set(cell.metadata), cell.metadata
    page = feedback(course, "f-xss")
    for active in ("<script>document.title", "<script>alert", "<img src=x"):
        assert active not in page, active
    assert "plain text stays" in page
    assert "onerror=alert(3)" in page  # shown, as text


def test_many_threads_or_a_killed_graders_orphans_cost_no_classmate_points(graded):
    """Hole 3: each kernel's account is its own, and processes left over are killed."""
    _, grades, _ = graded
    assert grades["g-threads"].score == 2 and grades["z-solved"].score == 2, grades
    for name in sandbox.POOL[:-1]:
        assert sandbox.processes_of(pwd.getpwnam(name).pw_uid) == [], name


def test_taking_an_account_kills_what_a_killed_grader_left_in_it():
    sandbox.ensure_account()
    orphan = orphans_of_a_killed_grader(sandbox.POOL[0], threads=10)
    try:
        uid = pwd.getpwnam(sandbox.POOL[0]).pw_uid
        deadline = time.monotonic() + 10
        while not sandbox.processes_of(uid) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert sandbox.processes_of(uid), "the orphan did not start"
        account = sandbox.take_account()
        try:
            assert account.name == sandbox.POOL[0]
            assert sandbox.processes_of(uid) == []
            assert orphan.wait(timeout=5) == -signal.SIGKILL
        finally:
            account.release()
    finally:
        if orphan.poll() is None:
            orphan.kill()
            orphan.wait()


def kernels_under(folder: Path) -> list[int]:
    """The processes whose root (the sandbox's chroot) is under ``folder``."""
    found = []
    for entry in os.scandir("/proc"):
        if entry.name.isdigit():
            try:
                if os.readlink(f"/proc/{entry.name}/root").startswith(str(folder)):
                    found.append(int(entry.name))
            except OSError:
                continue
    return found


def test_a_killed_grader_leaves_no_sandbox_process(tmp_path):
    """Hole 3: the kernel (and what it started) dies with the grader that started it."""
    course = make_course(tmp_path)
    nb = nbformat.read(course / "source" / NAME / f"{NAME}.ipynb", as_version=4)
    nb = with_cell(nb, "import signal, subprocess, time\nsubprocess.Popen(['sleep', '600'])\n"
                   "signal.signal(signal.SIGINT, signal.SIG_IGN)\ntime.sleep(600)")
    (course / "submitted" / "s" / NAME).mkdir(parents=True)
    nbformat.write(nb, course / "submitted" / "s" / NAME / f"{NAME}.ipynb")
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    grader = subprocess.Popen(
        [sys.executable, "-m", "nbgrader", "autograde", NAME, "--create", "--force"],
        cwd=course, env=dict(os.environ, TMPDIR=str(scratch),
                             PATH=f"{Path(sys.executable).parent}:{os.environ['PATH']}"),
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while len(kernels_under(scratch)) < 3 and time.monotonic() < deadline:
            time.sleep(0.2)  # the kernels (this one's and the spare) and the sleep
        assert len(kernels_under(scratch)) >= 3, "the grader did not start its kernels"
        grader.send_signal(signal.SIGKILL)
        grader.wait()
        deadline = time.monotonic() + 10
        while kernels_under(scratch) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert kernels_under(scratch) == []
    finally:
        for pid in kernels_under(scratch):
            os.kill(pid, signal.SIGKILL)
        if grader.poll() is None:
            grader.kill()
