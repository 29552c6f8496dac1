"""A student's kernel, started in the sandbox (:mod:`robotlab_tools.grading.sandbox`), and the
grader's two ways of using it: run a cell (outputs kept up to a size in bytes, a wall-time limit,
interrupted and if need be killed) and send a request to the helper inside
(:mod:`robotlab_tools.grading.kernel_side`), whose answer is JSON and nothing else.
"""

from __future__ import annotations

import contextlib
import json
import os
import queue
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from . import sandbox

HELPER = (Path(__file__).with_name("kernel_side.py")).read_text()
# Run when the kernel starts, before anything else: the helper as module _robotlab_grader,
# and the slowest imports done (only cached in sys.modules, no name is defined).
LOAD_HELPER = ("import os as _o, sys as _s, types as _t\n"
               "_m = _t.ModuleType('_robotlab_grader')\n"
               "exec(_o.environ.pop('ROBOTLAB_GRADER_HELPER'), _m.__dict__)\n"
               "_s.modules['_robotlab_grader'] = _m\n"
               "_m.register(get_ipython().kernel)\n"
               "import numpy as _n, sympy as _y\n"
               "del _o, _s, _t, _m, _n, _y")
GRACE = 3.0  # seconds an interrupted cell has to stop before the kernel is killed
START = 60.0  # seconds a kernel may take to start
MAX_REPLY_CHARS = 16 << 20  # largest answer of the helper read (JSON text)


class KernelLostError(Exception):
    """The kernel had to be killed (or died): what ran in it is gone."""


@dataclass
class Run:
    """What running one cell gave."""

    status: str = "ok"  # ok, error, timeout (interrupted), lost (killed or died)
    outputs: list = field(default_factory=list)
    ename: str = ""
    evalue: str = ""
    truncated: bool = False


class Kernel:
    """One kernel for one submission, started before it is needed (:meth:`launch`, then
    :meth:`connect`) and given the submission's files and environment variables
    (:meth:`adopt`, e.g. ROBOTLAB_STUDENT_ID) before any of its code runs."""

    def __init__(self, limits: sandbox.Limits, sandboxed: bool = True):
        self.limits, self.sandboxed = limits, sandboxed
        self.scratch = Path(tempfile.mkdtemp(prefix="robotlab-grade-"))
        self.files = self.scratch / "files"  # the kernel's start-up files (not the student's)
        self.files.mkdir()
        (self.scratch / "root").mkdir()
        self.home = sandbox.HOME if sandboxed else str(self.files)
        self.process: subprocess.Popen | None = None
        self.client = None
        self.info: dict = {}
        self.adopted: tuple[Path, dict[str, str]] | None = None
        self.account: sandbox.Account | None = None  # taken at the first launch

    # --- life cycle ----------------------------------------------------------------------------
    def launch(self) -> None:
        """Start the kernel process (and return at once)."""
        self.info = {"transport": "ipc", "ip": f"{self.home}/.k", "shell_port": 1,
                     "iopub_port": 2, "stdin_port": 3, "control_port": 4, "hb_port": 5,
                     "key": secrets.token_hex(16), "signature_scheme": "hmac-sha256",
                     "kernel_name": "python3"}
        for port in range(1, 6):  # sockets of a killed kernel
            with contextlib.suppress(FileNotFoundError):
                (self.files / f".k-{port}").unlink()
        (self.files / ".kernel.json").write_text(json.dumps(self.info))
        spec = self.scratch / "spec.json"
        if self.sandboxed and self.account is None:
            self.account = sandbox.take_account()
        parent_alive = os.pipe() if self.sandboxed else ()
        sandbox.write_spec(spec, limits=self.limits, env=self.environment(self.home),
                           account=self.account.name if self.account else sandbox.ACCOUNT,
                           parent_alive=parent_alive or None,
                           argv=[sys.executable, "-m", "ipykernel_launcher", "-f",
                                 f"{self.home}/.kernel.json",
                                 "--HistoryManager.hist_file=:memory:",
                                 f"--IPKernelApp.exec_lines={[LOAD_HELPER]!r}"],
                           files=self.files, root=self.scratch / "root",
                           sandboxed=self.sandboxed)
        log = open(self.scratch / "kernel.log", "wb")  # noqa: SIM115 - the kernel's
        try:
            self.process = subprocess.Popen(sandbox.launch_command(spec, self.sandboxed),
                                            stdin=subprocess.DEVNULL, stdout=log, stderr=log,
                                            start_new_session=True, pass_fds=parent_alive,
                                            preexec_fn=sandbox.die_with_parent)
        finally:
            log.close()
            for end in parent_alive:
                os.close(end)

    def connect(self) -> None:
        """Wait until the kernel answers; load the grader's helper into it."""
        from jupyter_client import BlockingKernelClient

        prefix = f"/proc/{self.kernel_pid()}/root{self.home}" if self.sandboxed else self.home
        self.client = BlockingKernelClient()
        self.client.load_connection_info(dict(self.info, ip=f"{prefix}/.k"))
        self.client.start_channels()
        deadline = time.monotonic() + START
        while True:
            self.client.kernel_info()
            try:
                self.client.get_shell_msg(timeout=1.0)
                break
            except queue.Empty:
                if not self.alive() or time.monotonic() > deadline:
                    self.kill()
                    raise KernelLostError(f"the kernel did not start: {self.log_tail()}") \
                        from None
        while True:  # the iopub channel is connected once a status message arrives
            with contextlib.suppress(queue.Empty):
                self.client.get_iopub_msg(timeout=0.2)
                continue
            break
        run = self.execute("import sys\nassert '_robotlab_grader' in sys.modules\ndel sys",
                           START, silent=True)
        if run.status != "ok":
            self.kill()
            raise KernelLostError(f"the grader's helper did not load: {self.log_tail()}")

    def ready(self) -> None:
        """Connect the kernel launched earlier; if it does not start, start a new one."""
        try:
            self.connect()
        except KernelLostError:
            self.start()

    def start(self) -> None:
        self.launch()
        self.connect()
        if self.adopted:
            self.adopt(*self.adopted)

    def adopt(self, files: Path, env: dict[str, str]) -> None:
        """Give the (unused) kernel the submission's files and environment variables."""
        self.adopted = (files, env)
        if self.sandboxed:
            home = Path(f"/proc/{self.kernel_pid()}/root{sandbox.HOME}")
            copy_regular_files(files, home, owner=(self.account.uid, self.account.gid))
        else:
            copy_regular_files(files, self.files)
        run = self.execute(f"import os\nos.environ.update({env!r})\ndel os", START, silent=True)
        if run.status != "ok":
            self.kill()
            raise KernelLostError(f"the kernel could not be set up: {run.ename}: {run.evalue}")

    def environment(self, home: str) -> dict[str, str]:
        venv_bin = str(Path(sys.executable).parent)
        return {"PATH": f"{venv_bin}:/usr/local/bin:/usr/bin:/bin", "HOME": home,
                "TMPDIR": "/tmp" if self.sandboxed else str(self.files), "LANG": "C.UTF-8",
                "MPLBACKEND": "module://matplotlib_inline.backend_inline",
                "MPLCONFIGDIR": f"{home}/.matplotlib", "IPYTHONDIR": f"{home}/.ipython",
                "JUPYTER_PLATFORM_DIRS": "1", "PYTHONDONTWRITEBYTECODE": "1",
                "PYDEVD_DISABLE_FILE_VALIDATION": "1", "OPENBLAS_NUM_THREADS": "1",
                "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "PYTHONHASHSEED": "0",
                "ROBOTLAB_GRADER_HELPER": HELPER}

    def kernel_pid(self) -> int:
        """The kernel's PID as the grader sees it (the child of ``unshare``)."""
        children = Path(f"/proc/{self.process.pid}/task/{self.process.pid}/children")
        deadline = time.monotonic() + START
        while time.monotonic() < deadline:
            with contextlib.suppress(OSError):
                found = children.read_text().split()
                if found:
                    return int(found[0])
            if self.process.poll() is not None:
                break
            time.sleep(0.01)
        raise KernelLostError(f"the sandbox did not start: {self.log_tail()}")

    def log_tail(self) -> str:
        with contextlib.suppress(OSError):
            return (self.scratch / "kernel.log").read_bytes()[-2000:].decode(errors="replace")
        return ""

    def alive(self) -> bool:
        return self.process is not None and self.process.poll() is None

    def interrupt(self) -> None:
        if self.alive():
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self.process.pid, signal.SIGINT)

    def kill_process(self) -> None:
        """Kill the kernel's processes only (safe from another thread: whoever waits on the
        kernel then sees it dead and cleans up)."""
        process = self.process
        if process is not None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(process.pid, signal.SIGKILL)

    def kill(self) -> None:
        if self.client is not None:
            self.client.stop_channels()
            self.client = None
        if self.process is not None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait()
            self.process = None

    def close(self) -> None:
        self.kill()
        if self.account is not None:
            self.account.release()
            self.account = None
        shutil.rmtree(self.scratch, ignore_errors=True)

    # --- running code --------------------------------------------------------------------------
    def execute(self, code: str, timeout: float, silent: bool = False) -> Run:
        """Run ``code``; on timeout interrupt it, and kill the kernel if it does not stop (then
        :attr:`Run.status` is "lost" and the kernel must be started again)."""
        if not self.alive():
            return Run("lost", ename="KernelLostError", evalue="the kernel is not running")
        msg_id = self.client.execute(code, silent=silent, store_history=not silent,
                                     allow_stdin=False)
        run, collector = Run(), OutputCollector(self.limits.output_bytes)
        wait = Wait(self, self.client.get_iopub_msg, timeout)
        try:
            for msg in wait:
                if msg["parent_header"].get("msg_id") != msg_id:
                    continue
                kind, content = msg["msg_type"], msg["content"]
                if kind == "status" and content["execution_state"] == "idle":
                    break
                if kind == "error":
                    run.status, run.ename = "error", content["ename"]
                    run.evalue = content["evalue"]
                collector.add(msg)
        except KernelLostError:
            run.status = "lost"
        if run.status != "lost" and not self.await_reply(msg_id, wait.deadline):
            run.status = "lost"  # its reply never came: the kernel is not to be trusted
            self.kill()
        if wait.interrupted and run.status != "lost":
            run.status = "timeout"
        run.outputs, run.truncated = collector.outputs, collector.truncated
        return run

    def await_reply(self, msg_id: str, deadline: float) -> bool:
        """Read the shell channel up to the reply to ``msg_id`` (to keep it in step), until
        ``deadline`` and no later (other messages do not extend it). False: no reply."""
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            try:
                reply = self.client.get_shell_msg(timeout=min(left, 1.0))
            except queue.Empty:
                continue
            if reply["parent_header"].get("msg_id") == msg_id:
                return True

    def request(self, message: dict, timeout: float) -> dict:
        """Send one request to the helper; its JSON reply (``{"ok": ...}`` or ``{"error":
        ...}``). Raises TimeoutError when it takes longer than ``timeout`` (the kernel is then
        interrupted), :class:`KernelLostError` when the kernel had to be killed."""
        if not self.alive():
            raise KernelLostError("the kernel is not running")
        msg = self.client.session.msg("robotlab_grader_request", {"request": json.dumps(message)})
        self.client.shell_channel.send(msg)
        wait = Wait(self, self.client.get_shell_msg, timeout)
        for reply in wait:
            if reply["parent_header"].get("msg_id") == msg["header"]["msg_id"]:
                break
        if wait.interrupted:
            raise TimeoutError(f"no answer within {timeout:.0f} s (interrupted)")
        text = reply["content"].get("reply")
        if isinstance(text, str) and len(text) > MAX_REPLY_CHARS:
            raise RuntimeError(f"the kernel's answer is too large ({len(text)} characters; at "
                               f"most {MAX_REPLY_CHARS})")
        try:
            return json.loads(text) if isinstance(text, str) else {}
        except (ValueError, RecursionError):
            raise RuntimeError("the kernel's answer could not be read") from None


class Wait:
    """The messages of one of the kernel's channels, for at most ``timeout`` seconds: then the
    kernel is interrupted, and killed (:class:`KernelLostError`) if it has not answered
    :data:`GRACE` seconds later; also when it dies."""

    def __init__(self, kernel: Kernel, receive, timeout: float):
        self.kernel, self.receive, self.timeout, self.interrupted = kernel, receive, timeout, False
        self.start = time.monotonic()

    @property
    def deadline(self) -> float:
        """When the wait ends for good: the time limit, and the grace after an interrupt."""
        return self.start + self.timeout + GRACE

    def __iter__(self):
        self.start = time.monotonic()
        deadline = self.start + self.timeout
        while True:
            now = time.monotonic()
            if now > deadline:
                if self.interrupted:
                    self.kernel.kill()
                    raise KernelLostError("the kernel had to be killed (it ignored the "
                                          "interrupt)")
                self.kernel.interrupt()
                self.interrupted, deadline = True, self.deadline
            try:
                msg = self.receive(timeout=min(0.2, max(deadline - now, 0.01)))
            except queue.Empty:
                if not self.kernel.alive():
                    self.kernel.kill()
                    raise KernelLostError("the kernel died") from None
                continue
            yield msg


class OutputCollector:
    """A cell's outputs in nbformat, cut once they hold ``limit`` bytes."""

    def __init__(self, limit: int):
        self.limit, self.size, self.truncated, self.outputs = limit, 0, False, []

    def add(self, msg: dict) -> None:
        from nbformat.v4 import new_output, output_from_msg

        kind = msg["msg_type"]
        if kind == "clear_output":
            self.outputs, self.size = [], 0
            return
        if kind not in ("stream", "display_data", "execute_result", "error"):
            return
        if self.truncated:
            return
        output = output_from_msg(msg)
        size = len(json.dumps(output, default=str).encode())
        if self.size + size > self.limit:
            self.truncated = True
            room = max(self.limit - self.size, 0)
            if kind == "stream":
                self.outputs.append(new_output("stream", name=output.name,
                                               text=output.text.encode()[:room].decode(
                                                   errors="ignore")))
            self.outputs.append(new_output(
                "stream", name="stderr",
                text=f"\n[output cut: this cell printed more than {self.limit} bytes]\n"))
            return
        self.size += size
        self.outputs.append(output)


def copy_regular_files(source: Path, target: Path, limit: int = 64 << 20,
                       owner: tuple[int, int] | None = None) -> None:
    """Copy the regular files of ``source`` (never symbolic links, devices, sockets; at most
    ``limit`` bytes in all) into ``target``, owned by ``owner`` (uid, gid) if given."""
    target.mkdir(parents=True, exist_ok=True)
    total = 0
    for folder, dirs, names in os.walk(source, followlinks=False):
        dirs[:] = [d for d in dirs if not os.path.islink(os.path.join(folder, d))]
        for name in names:
            path = Path(folder, name)
            if path.is_symlink() or not path.is_file():
                continue
            total += path.stat().st_size
            if total > limit:
                return
            destination = target / path.relative_to(source)
            destination.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(path, destination)
            if owner:
                for made in (destination, *destination.relative_to(target).parents):
                    os.chown(target / made, *owner)
