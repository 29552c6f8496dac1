"""A real class hub on 127.0.0.1 with throwaway local accounts, for tests/system/test_hub.py and the
hub benchmark (benchmarks/hub.py). Needs root (useradd, and the hub starts servers as users).

    with ClassHub(students=30) as hub:
        hub.run_course("hub", "release", "inverse-kinematics")
        hub.spawn_all()
        hub.student(name).post("assignments/fetch", ...)

Every account it makes is named ``rlh<4 hex>-...`` with the comment ``robotlab hub test`` and
is removed on exit (also after a failure), with its home, its processes and the group; an
account left by a killed run (same prefix shape and comment) is removed at the next start.
No other account is touched.
"""

from __future__ import annotations

import contextlib
import json
import os
import pwd
import re
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.parse
import urllib.request
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from robotlab_tools import ROOT
from robotlab_tools.testing.browser import free_port, wait_until_serving

from . import server as hub

COMMENT = "robotlab hub test"
NAME = re.compile(r"rlh[0-9a-f]{4}-[a-z0-9-]+$")


def why_not_runnable() -> str:
    """Why a class hub cannot run on this machine, or "" if it can."""
    if not hasattr(os, "geteuid") or os.geteuid() != 0:
        return "the class hub test makes local accounts and starts servers as them: it needs root"
    if not hub.PROXY.exists():
        return f"no configurable-http-proxy in {hub.PROXY.parent} (python3 course.py hub install)"
    for tool in ("useradd", "userdel", "runuser", "chpasswd"):
        if shutil.which(tool) is None:
            return f"no {tool} on this machine"
    return ""


def remove_leftovers() -> list[str]:
    """Remove test accounts a killed run left behind (our name shape and comment only)."""
    import psutil

    gone = []
    for entry in pwd.getpwall():
        if NAME.match(entry.pw_name) and entry.pw_gecos == COMMENT:
            for process in psutil.process_iter(["uids"]):
                if process.info["uids"] and process.info["uids"].real == entry.pw_uid:
                    process.kill()
            subprocess.run(["userdel", "-r", entry.pw_name], capture_output=True, check=False)
            gone.append(entry.pw_name)
    for group in Path("/etc/group").read_text().splitlines():
        name = group.split(":")[0]
        if NAME.match(name) and name.endswith("-students"):
            subprocess.run(["groupdel", name], capture_output=True, check=False)
    return gone


class Client:
    """HTTP as one hub user (or service) with their token: the hub API and their server."""

    def __init__(self, base: str, name: str, token: str):
        self.base, self.name, self.token = base, name, token

    def request(self, method: str, url: str, body=None, timeout: float = 120):
        data = None if body is None else (body if isinstance(body, bytes)
                                          else json.dumps(body).encode())
        request = urllib.request.Request(url, data=data, method=method, headers={
            "Authorization": f"token {self.token}", "Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(request, timeout=timeout) as response:
                text = response.read().decode()
                return response.status, (json.loads(text) if text.strip() else None)
        except urllib.error.HTTPError as error:
            return error.code, error.read().decode()[:300]

    def hub(self, method: str, path: str, body=None):
        return self.request(method, f"{self.base}/hub/api/{path}", body)

    def server(self, method: str, path: str, body=None, user: str | None = None):
        """``path`` on the server of ``user`` (default: their own)."""
        path = urllib.parse.quote(path, safe="/?=&")
        return self.request(method, f"{self.base}/user/{user or self.name}/{path}", body)


class ClassHub:
    """The course's hub (``course.py hub serve``) with an instructor and ``students`` accounts."""

    def __init__(self, students: int, cull_timeout: int = 3600):
        self.prefix = f"rlh{secrets.token_hex(2)}-"
        self.instructor = f"{self.prefix}teacher"
        self.students = [f"{self.prefix}s{i:02d}" for i in range(1, students + 1)]
        self.cull_timeout = cull_timeout
        self.work = Path(tempfile.mkdtemp(prefix="robotlab-hub-", dir="/tmp"))
        os.chmod(self.work, 0o755)  # the homes and the exchange are in here
        self.settings = hub.Settings(self.work / "state", self.instructor,
                                     f"{self.prefix}students")
        self.port = free_port()
        self.base = f"http://127.0.0.1:{self.port}"
        self.admin = Client(self.base, "robotlab-scripts", secrets.token_hex(16))
        self.passwords: dict[str, str] = {}
        self.clients: dict[str, Client] = {}
        self.process: subprocess.Popen | None = None

    # --- life cycle ---
    def __enter__(self) -> ClassHub:
        remove_leftovers()
        try:
            self.start()
        except BaseException:
            self.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def start(self) -> None:
        home = self.work / "home"
        home.mkdir()
        os.chmod(home, 0o755)
        self.passwords = hub.create_accounts(self.settings, [self.instructor], home=home,
                                             comment=COMMENT, students=False)
        self.passwords.update(hub.create_accounts(self.settings, self.students, home=home,
                                                  comment=COMMENT))
        env = dict(os.environ, ROBOTLAB_HUB_API_TOKEN=self.admin.token,
                   ROBOTLAB_HUB_API_PORT=str(free_port()),
                   ROBOTLAB_HUB_PROXY_API_PORT=str(free_port()),
                   ROBOTLAB_HUB_CULL_TIMEOUT=str(self.cull_timeout))
        self.log = open(self.work / "hub.log", "w")  # noqa: SIM115 - closed in close()
        self.process = subprocess.Popen(
            [sys.executable, str(ROOT / "course.py"), "hub", "serve", *self.state_args(),
             "--ip", "127.0.0.1", "--port", str(self.port)],
            env=env, stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)
        wait_until_serving(f"{self.base}/hub/api/", self.process, timeout=120)

    def state_args(self) -> list[str]:
        return ["--state", str(self.settings.state), "--instructor", self.instructor,
                "--group", self.settings.group]

    def close(self) -> None:
        """Stop every server, the hub and the proxy; remove the accounts and the folder."""
        uids = set()
        for name in [self.instructor, *self.students]:
            try:
                uids.add(pwd.getpwnam(name).pw_uid)
            except KeyError:
                continue
        if self.process and self.process.poll() is None:
            with ThreadPoolExecutor(16) as pool:
                list(pool.map(lambda n: self.admin.hub("DELETE", f"users/{n}/server"),
                              self.clients))
        pids = self.pids(uids)
        if self.process and self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGTERM)
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
        for pid in pids | self.pids(uids):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                continue
        for name in [self.instructor, *self.students]:
            subprocess.run(["userdel", "-r", name], capture_output=True, check=False)
        subprocess.run(["groupdel", self.settings.group], capture_output=True, check=False)
        if hasattr(self, "log"):
            self.log.close()
        keep = os.environ.get("ROBOTLAB_HUB_KEEP")  # a folder to keep the hub's log in
        if keep:  # for a post-mortem: the hub's log and the instructor's course
            shutil.copy2(self.work / "hub.log", Path(keep) / "hub.log")
            shutil.rmtree(Path(keep) / "hub-state", ignore_errors=True)
            shutil.copytree(self.settings.state, Path(keep) / "hub-state", symlinks=True)
        shutil.rmtree(self.work, ignore_errors=True)

    def pids(self, uids: set[int]) -> set[int]:
        """The hub's own processes (proxy, culler) and every process of the test's accounts."""
        import psutil

        found = set()
        if self.process:
            with contextlib.suppress(psutil.NoSuchProcess):
                found |= {p.pid for p in psutil.Process(self.process.pid).children(True)}
        for pidfile in self.settings.private.glob("*.pid"):
            found.add(int(pidfile.read_text().strip() or 0))
        for process in psutil.process_iter(["uids"]):
            if process.info["uids"] and process.info["uids"].real in uids:
                found.add(process.pid)
        return found - {0, os.getpid()}

    # --- acting as someone ---
    def student(self, name: str) -> Client:
        """A client with a fresh token of ``name`` (the hub user is created if need be)."""
        if name not in self.clients:
            self.admin.hub("POST", f"users/{name}")
            status, answer = self.admin.hub("POST", f"users/{name}/tokens",
                                            {"note": "class hub test", "expires_in": 3600})
            assert status == 201, (status, answer)
            self.clients[name] = Client(self.base, name, answer["token"])
        return self.clients[name]

    def spawn(self, name: str, timeout: float = 300) -> float:
        """Start ``name``'s server as they would; seconds until it is ready."""
        client = self.student(name)
        start = time.monotonic()
        status, answer = client.hub("POST", f"users/{name}/server")
        assert status in (201, 202), (name, status, answer)
        while time.monotonic() - start < timeout:
            status, info = client.hub("GET", f"users/{name}")
            if status == 200 and info["servers"].get("", {}).get("ready"):
                return time.monotonic() - start
            time.sleep(0.5)
        raise AssertionError(f"{name}'s server was not ready within {timeout} s")

    def as_user(self, name: str, code: str, timeout: float = 60) -> dict:
        """Run Python ``code`` as the account ``name``; it prints one JSON value, returned."""
        result = subprocess.run(hub.as_user(name, [sys.executable, "-c", code]),
                                capture_output=True, text=True, timeout=timeout, cwd="/")
        assert result.returncode == 0, result.stderr[-2000:]
        return json.loads(result.stdout.strip().splitlines()[-1])

    def course_command(self, *args: str, timeout: float = 900) -> subprocess.CompletedProcess:
        """``python3 course.py hub ARGS`` with this hub's state, as root."""
        return subprocess.run([sys.executable, str(ROOT / "course.py"), "hub", *args,
                               *self.state_args()], capture_output=True, text=True,
                              timeout=timeout)

    def memory_of_servers(self) -> dict[str, float]:
        """Resident memory (MiB) of each user's server with its kernels."""
        import psutil

        memory = {}
        for name in self.clients:
            uid = pwd.getpwnam(name).pw_uid
            total = sum(p.memory_info().rss for p in psutil.process_iter(["uids"])
                        if p.info["uids"] and p.info["uids"].real == uid)
            memory[name] = total / 2**20
        return memory


# --- what a student does ------------------------------------------------------------------------

def grade_id(cell) -> str | None:
    return cell.metadata.get("nbgrader", {}).get("grade_id")


def answered(released: dict, answers: dict[str, str], marker: str = ""):
    """The released notebook (a contents-API model's content) with ``answers`` (grade_id ->
    source) in its answer cells and, if given, a first cell saying whose work it is."""
    import nbformat

    nb = nbformat.from_dict(released)
    for cell in nb.cells:
        if grade_id(cell) in answers:
            cell.source = answers[grade_id(cell)]
    if marker:
        nb.cells.insert(0, nbformat.v4.new_markdown_cell(f"Work of {marker}"))
    return nb


def source_cells(assignment: str) -> list:
    """The graded cells of the course's source of ``assignment`` (read as root)."""
    import nbformat

    nb = nbformat.read(ROOT / "course" / "source" / assignment / f"{assignment}.ipynb", 4)
    return [c for c in nb.cells if grade_id(c)]


def solutions(assignment: str) -> dict[str, str]:
    """grade_id -> the solution's source."""
    return {grade_id(c): c.source for c in source_cells(assignment)
            if c.metadata["nbgrader"].get("solution")}


def points(assignment: str, by_hand: bool = False) -> dict[str, float]:
    """grade_id -> the points of each autograded test cell (``by_hand``: of each answer graded
    by hand, a written answer), as the source's nbgrader metadata gives them."""
    return {grade_id(c): float(c.metadata["nbgrader"]["points"])
            for c in source_cells(assignment) if c.metadata["nbgrader"].get("grade")
            and bool(c.metadata["nbgrader"].get("solution")) == by_hand}


def put_notebook(client: Client, path: str, nb) -> None:
    status, answer = client.server("PUT", f"api/contents/{path}",
                                   {"type": "notebook", "format": "json", "content": nb})
    assert status in (200, 201), (client.name, status, answer)


def nbgrader_action(client: Client, action: str, assignment: str) -> dict:
    """fetch, submit or fetch_feedback through the student's own server (the Assignments
    tab's API)."""
    deadline = time.monotonic() + 60
    while True:  # a server just spawned may not have nbgrader's handlers yet: 404 until then
        status, answer = client.server("POST", f"assignments/{action}",
                                       {"course_id": hub.COURSE_ID, "assignment_id": assignment})
        if status != 404 or time.monotonic() > deadline:
            break
        time.sleep(1.0)
    assert status == 200 and answer["success"], (client.name, action, status, answer)
    return answer
