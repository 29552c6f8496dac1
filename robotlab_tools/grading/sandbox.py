"""Where a submission's code runs when it is graded: a kernel in a sandbox.

The kernel runs as a dedicated unprivileged account (:data:`ACCOUNT`), in its own mount, PID,
network and IPC namespaces, chrooted into a small tmpfs root that holds only what a kernel
needs: ``/usr``, ``/etc``, the Python installation and the course environment, robotlab
(all read-only) and the student's own files in ``/home/student`` (the only writable place,
with ``/tmp``; all of it is one tmpfs of :attr:`Limits.scratch_bytes`). The instructor's
course folder, the repository (its ``.git`` holds the sources), the other submissions and
the network do not exist in there. Resource limits: address space, processes, file size; the
wall-time limits are the grader's (:mod:`robotlab_tools.grading.kernel`).

The grader (root) talks to the kernel over Unix sockets in the sandbox's ``/home/student``,
reached from outside through ``/proc/<pid>/root``.

    python -m robotlab_tools.grading.sandbox launch SPEC.json   (run by the grader, as root, inside
                                                        ``unshare``: builds the root, drops
                                                        privileges, execs the kernel)
"""

from __future__ import annotations

import contextlib
import ctypes
import json
import os
import pwd
import resource
import shutil
import signal
import subprocess
import sys
from dataclasses import asdict, dataclass
from pathlib import Path

ACCOUNT = "robotlab-sandbox"
HOME = "/home/student"  # the student's folder, inside the sandbox
UNSHARE = ("unshare", "--mount", "--pid", "--net", "--ipc", "--fork", "--kill-child",
           "--mount-proc")


@dataclass(frozen=True)
class Limits:
    """What one submission may use. Times in seconds, sizes in bytes."""

    cell_seconds: float = 10.0  # one cell (or one test cell's calls into the kernel)
    notebook_seconds: float = 120.0  # the whole notebook, restarts included
    memory_bytes: int = 2 << 30  # address space of each process (RLIMIT_AS)
    output_bytes: int = 100_000  # stored output of one cell
    scratch_bytes: int = 256 << 20  # everything the kernel can write (one tmpfs)
    processes: int = 64  # processes and threads of the sandbox account (RLIMIT_NPROC)
    file_bytes: int = 64 << 20  # largest file written (RLIMIT_FSIZE)


def unavailable_reason() -> str | None:
    """Why the sandbox cannot be used here (None: it can)."""
    if not hasattr(os, "geteuid") or sys.platform != "linux":
        return "the sandbox needs Linux"
    if os.geteuid() != 0:
        return ("the sandbox needs root (to run each kernel as the unprivileged account "
                f"{ACCOUNT} in its own namespaces); this grader runs as uid {os.geteuid()}")
    if shutil.which("unshare") is None:
        return "the sandbox needs util-linux's unshare, which is not installed"
    try:
        pwd.getpwnam(ACCOUNT)
    except KeyError:
        return f"the sandbox account {ACCOUNT} does not exist (create it: {' '.join(USERADD)})"
    return None


USERADD = ("useradd", "--system", "--no-create-home", "--home-dir", "/nonexistent",
           "--shell", "/usr/sbin/nologin", ACCOUNT)
# Each kernel runs as one account of a small pool (:func:`take_account`), so that the process
# limit (RLIMIT_NPROC counts per account) of one submission is not shared with another's.
# The numbered ones are created by :func:`ensure_account`; the plain one (which .ci/run makes)
# is the last resort.
POOL = (*(f"{ACCOUNT}-{n}" for n in range(1, 8)), ACCOUNT)
LOCKS = Path("/run/robotlab-sandbox")  # <account>.lock: held by the grader using the account


def ensure_account() -> None:
    """Create the sandbox accounts when running as root and they are missing."""
    if hasattr(os, "geteuid") and os.geteuid() == 0 and shutil.which("useradd"):
        for name in POOL:
            try:
                pwd.getpwnam(name)
            except KeyError:
                subprocess.run([*USERADD[:-1], name], check=True, capture_output=True)


class Account:
    """A sandbox account held by this grader (a lock file) until :meth:`release`; nothing else
    runs as it meanwhile: processes left by a grader killed earlier are killed when taken."""

    def __init__(self, name: str, lock: int):
        entry = pwd.getpwnam(name)
        self.name, self.uid, self.gid, self.lock = name, entry.pw_uid, entry.pw_gid, lock
        kill_processes(self.uid)

    def release(self) -> None:
        kill_processes(self.uid)
        os.close(self.lock)


def take_account(wait: float = 60.0) -> Account:
    """A free account of :data:`POOL` (waiting up to ``wait`` seconds for one)."""
    import fcntl
    import time

    LOCKS.mkdir(mode=0o700, parents=True, exist_ok=True)
    deadline = time.monotonic() + wait
    while True:
        for name in POOL:
            try:
                pwd.getpwnam(name)
            except KeyError:
                continue
            lock = os.open(LOCKS / f"{name}.lock", os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o600)
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(lock)
                continue
            return Account(name, lock)
        if time.monotonic() > deadline:
            raise RuntimeError(f"no sandbox account is free (all of {', '.join(POOL)} in use)")
        time.sleep(0.2)


def processes_of(uid: int) -> list[int]:
    """The PIDs of the live processes whose real uid is ``uid``."""
    found = []
    for entry in os.scandir("/proc"):
        if entry.name.isdigit():
            try:
                status = Path(entry.path, "status").read_text()
            except OSError:
                continue
            fields = dict(x.split(":", 1) for x in status.splitlines() if ":" in x)
            if fields.get("Uid", "").split()[:1] == [str(uid)] and \
                    not fields.get("State", "").strip().startswith("Z"):  # zombies: dead
                found.append(int(entry.name))
    return found


def kill_processes(uid: int) -> None:
    """Kill every process of ``uid`` (never root's), until none is left (they may fork)."""
    if uid == 0:
        raise ValueError("uid 0 is not a sandbox account")
    for _ in range(100):
        pids = processes_of(uid)
        if not pids:
            return
        for pid in pids:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)


def die_with_parent() -> None:
    """In the kernel's ``unshare``, before exec: die when the grader dies (the kernel then
    goes with it: ``--kill-child``, and again after the launcher's setuid, which clears it)."""
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)


def read_only_paths() -> list[str]:
    """What the kernel needs to see, besides /usr and /etc: this Python installation, the
    environment (a venv) and the robotlab package (an editable install lives in the repository,
    of which nothing else is shown)."""
    import robotlab

    paths = {os.path.realpath(sys.base_prefix), os.path.realpath(sys.prefix),
             os.path.realpath(Path(robotlab.__file__).parent)}
    return sorted(p for p in paths if not p.startswith(("/usr/", "/etc/")))


def launch_command(spec_path: Path, sandboxed: bool) -> list[str]:
    launcher = [sys.executable, "-m", "robotlab_tools.grading.sandbox", "launch", str(spec_path)]
    return [*UNSHARE, *launcher] if sandboxed else launcher


def write_spec(path: Path, *, limits: Limits, env: dict, argv: list[str], files: Path,
               root: Path, sandboxed: bool, account: str = ACCOUNT,
               parent_alive: tuple[int, int] | None = None) -> None:
    """``parent_alive``: a pipe (read, write) whose write end only the launcher's parent keeps
    (at EOF, the parent is gone)."""
    path.write_text(json.dumps({"limits": asdict(limits), "env": env, "argv": argv,
                                "files": str(files), "root": str(root), "account": account,
                                "sandboxed": sandboxed, "read_only": read_only_paths(),
                                "parent_alive": parent_alive}))


def _die_with_parent_again(parent_alive: list[int] | None) -> None:
    """After setuid (which clears the parent-death signal): set it again, then make sure the
    parent did not die before (its pipe's write end is then closed)."""
    import select

    die_with_parent()
    if parent_alive:
        read, write = parent_alive
        os.close(write)
        if select.select([read], [], [], 0)[0]:
            os._exit(1)
        os.close(read)


# --- the launcher: runs as root inside the namespaces, then becomes the kernel ----------------
MS_RDONLY, MS_NOSUID, MS_NODEV, MS_REMOUNT, MS_BIND, MS_REC = 1, 2, 4, 32, 4096, 16384
PR_SET_NO_NEW_PRIVS, PR_SET_PDEATHSIG = 38, 1


def _mount(source: str | None, target: str, fstype: str | None, flags: int,
           data: str | None = None) -> None:
    libc = ctypes.CDLL(None, use_errno=True)
    args = [None if s is None else s.encode() for s in (source, target, fstype, data)]
    if libc.mount(args[0], args[1], args[2], ctypes.c_ulong(flags), args[3]) != 0:
        error = ctypes.get_errno()
        raise OSError(error, f"mount {source} on {target}: {os.strerror(error)}")


def _bind_read_only(path: str, root: str) -> None:
    target = root + path
    if os.path.islink(path):
        os.makedirs(os.path.dirname(target), exist_ok=True)
        os.symlink(os.readlink(path), target)
        return
    if not os.path.isdir(path):
        return
    os.makedirs(target, exist_ok=True)
    _mount(path, target, None, MS_BIND | MS_REC)
    _mount(None, target, None, MS_REMOUNT | MS_BIND | MS_RDONLY | MS_NOSUID | MS_NODEV)


def _build_root(spec: dict, uid: int, gid: int) -> str:
    root = spec["root"]
    size = spec["limits"]["scratch_bytes"]
    _mount("robotlab-sandbox", root, "tmpfs", MS_NOSUID | MS_NODEV, f"size={size},mode=755")
    for path in ("/usr", "/etc", "/bin", "/sbin", "/lib", "/lib64", "/lib32",
                 *spec["read_only"]):
        _bind_read_only(path, root)
    os.makedirs(root + "/dev")
    for device in ("null", "zero", "full", "random", "urandom"):
        open(root + "/dev/" + device, "w").close()
        _mount("/dev/" + device, root + "/dev/" + device, None, MS_BIND)
    os.symlink("/proc/self/fd", root + "/dev/fd")
    os.makedirs(root + "/proc")
    _mount("/proc", root + "/proc", None, MS_BIND | MS_REC)
    for shared in ("/tmp", "/dev/shm"):
        os.makedirs(root + shared, exist_ok=True)  # exists if the repository is below it
        os.chmod(root + shared, 0o1777)
    home = root + HOME
    shutil.copytree(spec["files"], home, symlinks=False)
    for name in [".", *os.listdir(home)]:
        os.chown(os.path.join(home, name), uid, gid)
    os.chmod(home, 0o700)
    return root


def _limit(spec: dict) -> None:
    limits = spec["limits"]
    for which, value in ((resource.RLIMIT_AS, limits["memory_bytes"]),
                         (resource.RLIMIT_FSIZE, limits["file_bytes"]),
                         (resource.RLIMIT_CORE, 0)):
        resource.setrlimit(which, (value, value))
    if spec["sandboxed"]:
        resource.setrlimit(resource.RLIMIT_NPROC, (limits["processes"],) * 2)


def launch(spec_path: str) -> None:
    """Build the sandbox (when asked), drop to the sandbox account and exec the kernel."""
    spec = json.loads(Path(spec_path).read_text())
    env = spec["env"]
    if spec["sandboxed"]:
        account = pwd.getpwnam(spec.get("account", ACCOUNT))
        uid, gid = account.pw_uid, account.pw_gid
        root = _build_root(spec, uid, gid)
        os.chroot(root)
        os.chdir(HOME)
        _limit(spec)
        os.setgroups([])
        os.setgid(gid)
        os.setuid(uid)
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0:
            raise OSError(ctypes.get_errno(), "prctl(PR_SET_NO_NEW_PRIVS)")
        _die_with_parent_again(spec.get("parent_alive"))
    else:
        os.chdir(spec["files"])
        env = dict(env, HOME=spec["files"])
        _limit(spec)
    os.execve(spec["argv"][0], spec["argv"], env)


if __name__ == "__main__":
    if sys.argv[1:2] != ["launch"] or len(sys.argv) != 3:
        sys.exit(__doc__)
    launch(sys.argv[2])
