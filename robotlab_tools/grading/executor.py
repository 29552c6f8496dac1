"""nbgrader's Execute step, made safe for untrusted submissions (``SandboxedExecute``).

The student's cells run in a sandboxed kernel (:mod:`robotlab_tools.grading.kernel`). The graded
test cells do not: they run here, in the grader's process, as the instructor wrote them in
``source/`` (never the submission's copy), with the set-up cells of the source notebook run
here too (imports, ``arm = rl.report_arm()``); the names the student defined are fetched from
the kernel (:mod:`robotlab_tools.grading.remote`). So nothing the student's code does to numpy,
to the checks or to IPython can change a verdict. Limits: a wall time per cell (a test cell's calls
into the kernel included) and per notebook, the output of a cell in bytes, and those of the
sandbox. A cell over its time is interrupted; one that ignores the interrupt (or kills its
kernel) is lost and the kernel is started again, with the cells that had run well run again,
so only that cell's task is lost. Each of these is a note beside the score.
"""

from __future__ import annotations

import ast
import atexit
import builtins
import contextlib
import html
import io
import json
import linecache
import os
import sys
import threading
import time
import traceback
from pathlib import Path

import nbformat
from nbformat.v4 import new_output
from nbgrader.preprocessors import NbGraderPreprocessor
from traitlets import Bool, Float, Integer

from robotlab.course.exercises import unlimited_checks

from . import remote, sandbox
from .kernel import GRACE, Kernel, KernelLostError

TRUST_ENV = "ROBOTLAB_TRUST_SUBMISSIONS"
NOTES_ENV = "ROBOTLAB_GRADING_NOTES"
STUDENT_ENV = "ROBOTLAB_STUDENT_ID"


def is_test(cell) -> bool:
    meta = cell.metadata.get("nbgrader", {})
    return cell.cell_type == "code" and bool(meta.get("grade")) and not meta.get("solution")


def error_output(ename: str, evalue: str, traceback_lines: list[str] | None = None):
    return new_output("error", ename=ename, evalue=evalue,
                      traceback=traceback_lines or [f"{ename}: {evalue}"])


# What a student's output may show in the graded notebook and the feedback: nothing a browser
# runs (HTML, JavaScript, SVG, widgets, markdown with raw HTML) -- formgrader opens it as the
# instructor. The other parts of a display are dropped, its text/plain kept.
SHOWN = ("text/plain", "image/png", "image/jpeg", "image/gif")


def shown_outputs(outputs: list) -> list:
    """``outputs`` without any active part (see :data:`SHOWN`).

    >>> shown_outputs([new_output("display_data", data={"text/html": "<script>x</script>",
    ...                                                 "text/plain": "<HTML>"})])[0].data
    {'text/plain': '<HTML>'}
    """
    kept = []
    for output in outputs:
        if output.output_type in ("display_data", "execute_result"):
            data = {k: v for k, v in output.get("data", {}).items() if k in SHOWN}
            dropped = sorted(set(output.get("data", {})) - set(data))
            if not data:
                data = {"text/plain": f"[not shown: {', '.join(dropped) or 'empty'} output]"}
            output = new_output(output.output_type, data=data,
                                **({"execution_count": output.get("execution_count")}
                                   if output.output_type == "execute_result" else {}))
        elif output.output_type not in ("stream", "error"):
            continue
        kept.append(output)
    return kept


STUDENT_TEXT = "**The student's own text** (quoted, as far as the bar on its left goes)"
# The heading of the grader's notes (robotlab_tools.grading.feedback), which a student's text
# may imitate
GRADER_NOTES = "For the grader: the model answer and the rubric"


def inert_markdown(cell) -> None:
    """A student's markdown cell shown as text: its HTML escaped, no attachments, every line
    quoted under a label, so that it cannot pass for the instructor's text (the grader's notes
    after a written answer); one that copies the notes' heading or a rubric says so.

    >>> cell = nbformat.v4.new_markdown_cell("**Rubric**: <b>full</b> credit")
    >>> inert_markdown(cell)
    >>> print(cell.source)
    **The student's own text** (quoted, as far as the bar on its left goes), which imitates the
    grader's notes
    <BLANKLINE>
    > **Rubric**: &lt;b&gt;full&lt;/b&gt; credit
    """
    imitates = any(word in cell.source.lower() for word in (GRADER_NOTES.lower(), "rubric"))
    lines = html.escape(cell.source, quote=False).splitlines() or [""]
    quoted = "\n".join(f"> {line}".rstrip() for line in lines)
    label = STUDENT_TEXT + (", which imitates the\ngrader's notes" if imitates else "")
    cell.source = f"{label}\n\n{quoted}"
    cell.pop("attachments", None)


def unchanged_answer(cell) -> bool:
    """A written answer as released (nbgrader's checksum of it holds): the release's stub,
    left as it is so that nbgrader scores it 0 without a grader."""
    from nbgrader.utils import compute_checksum

    checksum = cell.metadata.get("nbgrader", {}).get("checksum")
    return checksum is not None and checksum == compute_checksum(cell)


def referenced_names(code: str) -> set[str]:
    """Names a cell may use: every identifier, and every string that is one (for checks such
    as ``"theta2" in globals()``)."""
    tree = ast.parse(code)
    names = {node.id for node in ast.walk(tree) if isinstance(node, ast.Name)}
    names |= {node.value for node in ast.walk(tree) if isinstance(node, ast.Constant)
              and isinstance(node.value, str) and node.value.isidentifier()}
    return names - set(dir(builtins))


def defined_names(code: str) -> set[str]:
    """Names a cell binds: imports, assignments, loop and with targets, functions, classes.

    >>> sorted(defined_names("import numpy as np; from robotlab.course import exercises as ex; "
    ...                      "arm = 1"))
    ['arm', 'ex', 'np']
    """
    names = set()
    for node in ast.walk(ast.parse(code)):
        if isinstance(node, ast.Import | ast.ImportFrom):
            names |= {(a.asname or a.name).split(".")[0] for a in node.names}
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            names.add(node.id)
        elif isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            names.add(node.name)
    return names


class Grading:
    """Grade one notebook: the kernel for the student's cells, a namespace for the checks."""

    def __init__(self, nb, source, files: Path, limits: sandbox.Limits, student: str,
                 sandboxed: bool):
        self.nb, self.limits, self.student, self.files = nb, limits, student, files
        self.source = source
        self.kernel = take_kernel(limits, sandboxed)
        code_cells = [c for c in source.cells if c.cell_type == "code"]
        self.checks = {c.metadata["nbgrader"]["grade_id"]: c.source
                       for c in code_cells if is_test(c)}
        # The source's set-up cells (imports, arm = ...), each with the position of the check
        # it precedes. A check runs every set-up cell before it in the SOURCE, whatever order
        # the submission put the checks in, and the names they define are never the student's.
        self.setup: list[tuple[int, str]] = []
        self.order: dict[str, int] = {}
        pending = []
        for cell in code_cells:
            meta = cell.metadata.get("nbgrader", {})
            if is_test(cell):
                self.order[meta["grade_id"]] = len(self.order)
                self.setup += [(self.order[meta["grade_id"]], code) for code in pending]
                pending = []
            elif not meta.get("solution") and not meta.get("grade"):
                pending.append(cell.source)
        self.trusted = set().union(*(defined_names(code) for _, code in self.setup))
        self.namespace: dict = {"__name__": "__main__"}
        self.fetched: dict = {}
        self.notes: list[str] = []
        self.succeeded: list[str] = []
        self.deadline = 0.0
        self.count = 0

    def note(self, text: str) -> None:
        if text not in self.notes:
            self.notes.append(text)

    def left(self) -> float:
        return self.deadline - time.monotonic()

    def run(self) -> list[str]:
        try:
            self.kernel.ready()
            self.kernel.adopt(self.files, {STUDENT_ENV: self.student})
        except KernelLostError as error:
            self.note(f"the kernel did not start ({error})")
        instructors = {c.source for c in self.source.cells if c.cell_type == "markdown"}
        for cell in self.nb.cells:
            if cell.cell_type == "markdown" and cell.source not in instructors \
                    and not unchanged_answer(cell):
                inert_markdown(cell)
            elif cell.cell_type == "raw":  # a raw cell of no format is not rendered
                cell.metadata.pop("format", None)
                cell.metadata.pop("raw_mimetype", None)
        self.deadline = time.monotonic() + self.limits.notebook_seconds  # from a ready kernel
        # The backstop, should a wait somewhere not end: past the notebook's time (and the
        # grace of a last interrupt) the kernel is killed, which ends every wait on it.
        watchdog = threading.Timer(self.limits.notebook_seconds + 2 * GRACE, self.overdue)
        watchdog.daemon = True
        watchdog.start()
        try:
            for index, cell in enumerate(self.nb.cells):
                if cell.cell_type != "code":
                    continue
                cell.outputs = []
                if self.left() <= 0:
                    self.note(f"not every cell ran: the notebook's time limit "
                              f"({self.limits.notebook_seconds:g} s) was reached")
                    cell.outputs = [error_output("TimeoutError", "not run: the notebook's time "
                                                 "limit was reached")]
                    continue
                self.count += 1
                cell.execution_count = self.count
                if is_test(cell):
                    self.run_check(cell)
                else:
                    self.run_in_kernel(cell, index)
        finally:
            watchdog.cancel()
            self.kernel.close()
        return self.notes

    def overdue(self) -> None:
        self.note(f"the notebook ran over its time limit ({self.limits.notebook_seconds:g} s); "
                  "its kernel was killed")
        self.kernel.kill_process()

    # --- the student's cells -----------------------------------------------------------------
    def run_in_kernel(self, cell, index: int) -> None:
        where = f"cell {index + 1} ({first_line(cell.source)})"
        timeout = min(self.limits.cell_seconds, self.left())
        run = self.kernel.execute(cell.source, timeout)
        cell.outputs = shown_outputs(run.outputs)
        if run.truncated:
            self.note(f"{where}: output cut at {self.limits.output_bytes} bytes")
        if run.ename == "MemoryError":
            self.note(f"{where}: memory limit ({self.limits.memory_bytes >> 20} MiB) reached")
        if run.status == "ok":
            self.succeeded.append(cell.source)
        elif run.status == "timeout":
            limit = ("time limit per cell" if timeout >= self.limits.cell_seconds
                     else "the notebook's time limit")
            self.note(f"{where}: stopped after {timeout:.0f} s ({limit})")
        elif run.status == "lost":
            self.note(f"{where}: did not stop when interrupted after {timeout:.0f} s (or "
                      "crashed its kernel); the kernel was restarted")
            cell.outputs.append(error_output("CellTimeoutError", "the cell did not stop when "
                                             "interrupted; its kernel was restarted"))
            self.restart()

    def restart(self) -> None:
        """A new kernel, with the cells that had run well run again (their outputs are kept
        from the first run)."""
        self.kernel.kill()
        if self.left() <= 0:
            return
        try:
            self.kernel.start()
        except KernelLostError as error:
            self.note(f"the kernel could not be restarted ({error})")
            return
        for code in list(self.succeeded):
            if self.left() <= 0:
                return
            run = self.kernel.execute(code, min(self.limits.cell_seconds, self.left()))
            if run.status == "lost":
                self.succeeded.remove(code)
                self.restart()
                return

    # --- the checks, in the grader's process ---------------------------------------------------
    def run_check(self, cell) -> None:
        grade_id = cell.metadata["nbgrader"]["grade_id"]
        if grade_id not in self.checks:
            cell.outputs = [error_output("KeyError", f"no check {grade_id!r} in the source")]
            return
        cell.source = self.checks[grade_id]  # the instructor's, as graded
        deadline = time.monotonic() + min(self.limits.cell_seconds, self.left())
        position = self.order[grade_id]
        for before, code in self.setup:
            if before <= position:
                self.grader_side(code, f"<set-up before {grade_id}>", deadline)
        self.setup = [(b, c) for b, c in self.setup if b > position]
        cell.outputs = self.grader_side(self.checks[grade_id], f"<check {grade_id}>", deadline)

    def grader_side(self, code: str, filename: str, deadline: float) -> list:
        """Run trusted code in the grader's namespace, the student's names fetched first."""
        for name, value in list(self.fetched.items()):  # fetched again: they may have changed
            if self.namespace.get(name) is value:
                del self.namespace[name]
        session = remote.Session(self.kernel, deadline)
        stdout = io.StringIO()
        outputs = []
        try:
            compiled = compile(code, filename, "exec")
            linecache.cache[filename] = (len(code), None, code.splitlines(True), filename)
            wanted = sorted(n for n in referenced_names(code)
                            if n not in self.namespace and n not in self.trusted)
            if wanted and self.kernel.alive():
                self.fetched = remote.lookup(session, wanted)
                self.namespace.update(self.fetched)
            with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stdout):
                exec(compiled, self.namespace)
        except KernelLostError as error:
            self.note(f"{filename[1:-1]}: a call into the student's code did not stop when "
                      "interrupted; the kernel was restarted")
            outputs.append(error_output("TimeoutError", str(error)))
            self.restart()
        except Exception as error:
            if isinstance(error, TimeoutError):
                self.note(f"{filename[1:-1]}: the student's code ran over the time limit")
            lines = traceback.format_exception(type(error), error, error.__traceback__)
            kept = [line for line in lines if __file__ not in line and
                    not line.startswith("  File \"" + str(Path(remote.__file__)))]
            outputs.append(error_output(type(error).__name__, str(error)[:2000], kept))
        text = stdout.getvalue()
        if text:
            outputs.insert(0, new_output("stream", name="stdout",
                                         text=text[: self.limits.output_bytes]))
        return outputs


_spare: list[Kernel] = []  # the next submission's kernel, started while this one is graded


def take_kernel(limits: sandbox.Limits, sandboxed: bool) -> Kernel:
    """A kernel never used, launched earlier if one was; launch the next one."""
    kernel = _spare.pop() if _spare else None
    if kernel is None or (kernel.limits, kernel.sandboxed) != (limits, sandboxed):
        if kernel is not None:
            kernel.close()
        kernel = Kernel(limits, sandboxed)
        kernel.launch()
    spare = Kernel(limits, sandboxed)
    spare.launch()
    _spare.append(spare)
    return kernel


@atexit.register
def _close_spare() -> None:
    while _spare:
        _spare.pop().close()


def first_line(code: str) -> str:
    lines = [line for line in code.splitlines() if line.strip()]
    return (lines[0][:40] + ("..." if len(lines[0]) > 40 else "")) if lines else "empty"


class SandboxedExecute(NbGraderPreprocessor):
    """Replaces nbgrader's ``Execute`` in ``Autograde.autograde_preprocessors``."""

    timeout = Float(10.0, help="Seconds a cell (or a check's calls into the student's "
                    "kernel) may take").tag(config=True)
    notebook_timeout = Float(120.0, help="Seconds a notebook may take").tag(config=True)
    memory_limit = Integer(2 << 30, help="Bytes of address space of a student's kernel"
                           ).tag(config=True)
    output_limit = Integer(100_000, help="Bytes of output kept per cell").tag(config=True)
    trust_submissions = Bool(False, help="Run kernels without the sandbox (only for code "
                             "you trust)").tag(config=True)

    def preprocess(self, nb, resources):
        from nbgrader.coursedir import CourseDirectory

        info = resources["nbgrader"]
        student, assignment, notebook = info["student"], info["assignment"], info["notebook"]
        trusted = self.trust_submissions or os.environ.get(TRUST_ENV) == "1"
        reason = sandbox.unavailable_reason()
        if reason and not trusted:
            raise RuntimeError(f"not graded: {reason} (and submissions are not trusted)")
        course = CourseDirectory(config=self.config)
        source = Path(course.format_path(course.source_directory, ".", assignment),
                      f"{notebook}.ipynb")
        limits = sandbox.Limits(cell_seconds=self.timeout,
                                notebook_seconds=self.notebook_timeout,
                                memory_bytes=self.memory_limit, output_bytes=self.output_limit)
        files = Path(resources["metadata"]["path"])
        previous = os.environ.get(STUDENT_ENV)
        os.environ[STUDENT_ENV] = student
        try:
            grading = Grading(nb, nbformat.read(source, as_version=4), files, limits, student,
                              sandboxed=not reason)
            with unlimited_checks():  # the grader marks every answer; budgets are the student's
                notes = grading.run()
        finally:
            if previous is None:
                os.environ.pop(STUDENT_ENV, None)
            else:
                os.environ[STUDENT_ENV] = previous
        folder = os.environ.get(NOTES_ENV)
        if folder:
            path = Path(folder, assignment, f"{student}.json")
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(json.dumps(notes))
        for text in notes:
            self.log.warning("%s: %s", student, text)
        sys.stdout.flush()
        return nb, resources
