"""The class hub: JupyterHub for the course, with nbgrader's exchange (``python3 course.py hub``).

    python -m robotlab_tools.hub.server COMMAND (course.py hub COMMAND)

    serve [--ip IP] [--port N] [JUPYTERHUB ARGS]   start the hub (as root)
    install              make the course's Python usable by every account (course.py hub
                         install also installs the proxy)
    accounts ROSTER      local accounts for the students named in ROSTER (one a line); prints
                         each new initial password
    release ASSIGNMENT   put an assignment in the exchange for the class
    grade ASSIGNMENT     (as root) collect the latest submission of each student, autograde
                         them in the sandbox (robotlab_tools.grading.autograde) and release the
                         feedback to the exchange
    sync-chapters        (run as a student by the hub at each spawn)
    singleuser [ARGS]    sync-chapters, then jupyterhub-singleuser ARGS (a container's
                         command, hub/kubernetes/)
    server-configs       write the servers' settings only (an image)

Every command takes ``--state DIR`` (default hub/state): the hub's database and secrets
(``hub/``, root only), the instructor's nbgrader course (``course/``, the instructor's only),
the exchange (``exchange/``) and the students' server settings (``singleuser-config/``).
``--instructor NAME`` (default ``instructor``) is the account that owns the course and the
exchange; ``--group NAME`` (default ``robotlab-students``) holds the students' accounts. Both
are remembered in ``DIR/settings.json`` by ``serve`` and ``accounts``.
"""

from __future__ import annotations

import argparse
import csv
import grp
import hashlib
import json
import os
import pwd
import secrets
import shutil
import stat
import subprocess
import sys
from datetime import date
from pathlib import Path
from typing import NamedTuple

from robotlab_tools import ROOT
from robotlab_tools.editions.student import INSTRUCTOR_PLUGINS
from robotlab_tools.grading.autograde import autograde

HUB = ROOT / "hub"
PROXY = HUB / "node_modules" / ".bin" / "configurable-http-proxy"
SHARED_PYTHON = HUB / "python"
DEFAULTS = {"state": str(HUB / "state"), "instructor": "instructor", "group": "robotlab-students"}
# Each student's folder of chapters (their server opens on it). Not "robotlab": a folder of
# that name in the home would shadow the package for `import robotlab` run from there.
CHAPTERS = "robotlab-course"
MANIFEST = ".robotlab-chapters.json"  # what was handed out: name -> sha256
COURSE_ID = "robotlab"


class Settings(NamedTuple):
    """Where the hub keeps its state and who owns the course."""

    state: Path
    instructor: str
    group: str

    @property
    def course(self) -> Path:
        return self.state / "course"

    @property
    def exchange(self) -> Path:
        return self.state / "exchange"

    @property
    def inbound(self) -> Path:
        return self.exchange / COURSE_ID / "inbound"

    @property
    def private(self) -> Path:
        return self.state / "hub"

    def config_dir(self, role: str) -> Path:
        """Jupyter settings of the students' (``student``) or instructor's servers."""
        return self.state / f"{role}-config"


def load_settings(args: argparse.Namespace) -> Settings:
    """The command line over ``settings.json`` over the defaults."""
    state = Path(args.state or DEFAULTS["state"]).resolve()
    saved = json.loads((state / "settings.json").read_text()) if (
        state / "settings.json").exists() else {}
    pick = {key: getattr(args, key) or saved.get(key) or DEFAULTS[key]
            for key in ("instructor", "group")}
    return Settings(state, **pick)


def save_settings(settings: Settings) -> None:
    settings.state.mkdir(parents=True, exist_ok=True)
    (settings.state / "settings.json").write_text(json.dumps(
        {"instructor": settings.instructor, "group": settings.group}, indent=2))


def account(name: str) -> pwd.struct_passwd:
    try:
        return pwd.getpwnam(name)
    except KeyError:
        sys.exit(f"there is no local account {name!r} (create it: course.py hub accounts)")


def as_user(name: str, command: list) -> list[str]:
    """``command`` run as the account ``name``: as is if we are that account already."""
    command = [str(part) for part in command]
    if os.geteuid() == account(name).pw_uid:
        return command
    if os.geteuid() != 0:
        sys.exit(f"this step runs as {name!r} or as root; this is uid {os.geteuid()}")
    user = account(name)
    shared = [f"{key}={value}" for key, value in python_env().items()]
    return ["runuser", "-u", name, "--", "env", f"HOME={user.pw_dir}", f"USER={name}",
            f"LOGNAME={name}", *shared, *command]


def reachable_by_all(path: Path) -> bool:
    """Whether any account can read ``path`` (and search every folder above it)."""
    return bool(os.stat(path).st_mode & stat.S_IROTH) and all(
        os.stat(p).st_mode & stat.S_IXOTH for p in path.parents)


def python_env() -> dict[str, str]:
    """What other accounts need to run the course's Python: nothing, unless the Python the
    venv was made from lives where they cannot read it (pyenv under /root, as on the
    development machines). Then its copy in hub/python (share_python), or they would load
    another libpython of the system's with a different standard library."""
    if reachable_by_all(Path(sys.base_prefix) / "lib"):
        return {}
    return {"PYTHONHOME": str(SHARED_PYTHON), "LD_LIBRARY_PATH": str(SHARED_PYTHON / "lib")}


def share_python() -> None:
    """Copy the standard library and libpython of the venv's Python into hub/python when the
    students' and the instructor's accounts cannot reach the original (see python_env)."""
    if not python_env() or ((SHARED_PYTHON / "VERSION").exists() and (
            SHARED_PYTHON / "VERSION").read_text() == sys.version):
        return
    base, version = Path(sys.base_prefix), f"python{sys.version_info[0]}.{sys.version_info[1]}"
    print(f"Copying the standard library of {base} to {SHARED_PYTHON} (other accounts cannot "
          "read it where it is) ...", flush=True)
    shutil.rmtree(SHARED_PYTHON, ignore_errors=True)
    shutil.copytree(base / "lib" / version, SHARED_PYTHON / "lib" / version,
                    ignore=shutil.ignore_patterns("site-packages", "test", "idlelib"))
    for library in (base / "lib").glob("libpython*.so*"):
        shutil.copy2(library, SHARED_PYTHON / "lib", follow_symlinks=False)
    (SHARED_PYTHON / "VERSION").write_text(sys.version)


# --- the hub's folders ------------------------------------------------------------------------

def prepare(settings: Settings) -> None:
    """Create (or repair) the state folder: every folder with its owner and mode.

    state/ 0755 root; hub/ 0700 root (database, cookie secret); course/ 0700 the instructor's
    (sources, gradebook, grades); exchange/ 1777 root (nbgrader wants it writable by all: the
    sticky bit keeps anyone from renaming what is not theirs); exchange/robotlab/ 0755 the
    instructor's; *-config/ 0755 root, read by every server.
    """
    if os.geteuid() != 0:
        sys.exit("the hub's folders are set up by root (it creates folders owned by "
                 f"{settings.instructor!r} and starts each student's server as that student)")
    owner = account(settings.instructor)
    save_settings(settings)
    folders = {settings.state: (0o755, 0), settings.private: (0o700, 0),
               settings.exchange: (0o1777, 0),
               settings.exchange / COURSE_ID: (0o755, owner.pw_uid),
               settings.course: (0o700, owner.pw_uid)}
    for folder, (mode, uid) in folders.items():
        folder.mkdir(parents=True, exist_ok=True)
        os.chown(folder, uid, owner.pw_gid if uid else 0)
        os.chmod(folder, mode)
    if not (settings.course / "source").exists():  # the course's sources, once; then theirs
        for item in ("source", "nbgrader_config.py"):
            src = ROOT / "course" / item
            copy = shutil.copytree if src.is_dir() else shutil.copy2
            copy(src, settings.course / item)
        for path in [settings.course, *settings.course.rglob("*")]:
            os.chown(path, owner.pw_uid, owner.pw_gid)
    write_server_configs(settings)


def write_server_configs(settings: Settings) -> None:
    """The Jupyter settings every student's (and the instructor's) server reads, besides the
    course's own jupyter-config/: where the exchange is and, for students, the UI."""
    exchange = (f"c.Exchange.root = {str(settings.exchange)!r}\n"
                f"c.CourseDirectory.course_id = {COURSE_ID!r}\n")
    student = settings.config_dir("student")
    (student / "labconfig").mkdir(parents=True, exist_ok=True)
    (student / "nbgrader_config.py").write_text(
        '"""Written by robotlab_tools.hub.server: the course\'s exchange, for students."""\n'
        "import os\n\nc = get_config()  # noqa: F821\n" + exchange
        # fetched assignments go beside the chapters (the server's folder), not in the home
        + f"c.Exchange.assignment_dir = os.path.expanduser('~/{CHAPTERS}')\n"
        # submissions that no other student can read (robotlab_tools/hub/exchange.py)
        + "c.ExchangeFactory.submit = 'robotlab_tools.hub.exchange.PrivateSubmit'\n")
    # The student edition's UI plus the Assignments tab (fetch, submit, feedback) and the
    # Nbgrader menu that opens it (its formgrader and course items vanish with their plugins).
    shown = ("@jupyter/nbgrader:assignment-list", "@jupyter/nbgrader:menu")
    hidden = [p for p in INSTRUCTOR_PLUGINS if p not in shown]
    (student / "labconfig" / "page_config.json").write_text(json.dumps(
        {"disabledExtensions": dict.fromkeys(hidden, True)}, indent=2))
    (student / "jupyter_server_config.json").write_text(json.dumps({
        "ServerApp": {"jpserver_extensions": {"nbgrader.server_extensions.formgrader": False,
                                              "nbgrader.server_extensions.course_list": False}},
        # no "Jupyter news" question, no update checks: a class has no use for them
        "LabApp": {"news_url": None, "check_for_updates_class": "jupyterlab.NeverCheckForUpdate"},
    }, indent=2))
    instructor = settings.config_dir("instructor")
    instructor.mkdir(parents=True, exist_ok=True)
    (instructor / "nbgrader_config.py").write_text(
        '"""Written by robotlab_tools.hub.server: the instructor\'s course and the exchange."""\n'
        "c = get_config()  # noqa: F821\n" + exchange
        + f"c.CourseDirectory.root = {str(settings.course)!r}\n")
    for path in (student, instructor, *student.rglob("*"), *instructor.rglob("*")):
        os.chmod(path, 0o755 if path.is_dir() else 0o644)


def check_reachable(settings: Settings) -> None:
    """Every student's server runs the course's Python as that student: it and the exchange
    must be reachable by them (every parent folder searchable), the sources must not."""
    blocked = [str(p) for path in (ROOT / ".venv", settings.exchange)
               for p in (path, *path.parents) if not os.stat(p).st_mode & stat.S_IXOTH]
    if blocked:
        sys.exit("students' servers could not reach the course's Python or the exchange: "
                 f"{blocked[0]} is not searchable by others (chmod o+x it, or put the "
                 "repository and the state folder where every account can reach them)")
    os.chmod(ROOT / "course", 0o700)  # the repository's sources: root only


# --- accounts ---------------------------------------------------------------------------------

def create_accounts(settings: Settings, names: list[str], home: Path | None = None,
                    comment: str = "robotlab student", students: bool = True) -> dict[str, str]:
    """A local account per new name (in the students' group if ``students``), its home 0700;
    returns the initial password of each account created (existing ones are left as is)."""
    if os.geteuid() != 0:
        sys.exit("accounts are created by root (useradd)")
    save_settings(settings)
    try:
        grp.getgrnam(settings.group)
    except KeyError:
        subprocess.run(["groupadd", settings.group], check=True)
    passwords = {}
    for name in names:
        with_home = ["-d", str(home / name)] if home else []
        try:
            pwd.getpwnam(name)
            continue
        except KeyError:
            group = ["-G", settings.group] if students else []
            subprocess.run(["useradd", "-m", *with_home, "-s", "/bin/bash", "-c", comment,
                            *group, name], check=True)
        os.chmod(pwd.getpwnam(name).pw_dir, 0o700)
        passwords[name] = secrets.token_urlsafe(9)
    set_passwords(passwords)
    return passwords


def set_passwords(passwords: dict[str, str]) -> None:
    if passwords:
        subprocess.run(["chpasswd"], input="".join(f"{n}:{p}\n" for n, p in passwords.items()),
                       text=True, check=True)


# --- each student's chapters ------------------------------------------------------------------

def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def sync_chapters(source: Path, folder: Path, today: date | None = None) -> list[str]:
    """Give a student the course's chapters in ``folder``, never losing their edits.

    A chapter they do not have is copied; one they have not edited since it was handed out
    is replaced by the new version; one they edited stays as it is and the new version is
    put beside it as ``NAME (updated YYYY-MM-DD).ipynb``. Returns what was done, a line each.
    """
    folder.mkdir(exist_ok=True)
    manifest_path = folder / MANIFEST
    handed = json.loads(manifest_path.read_text()) if manifest_path.exists() else {}
    done = []
    for chapter in sorted(source.glob("*.ipynb")):
        mine, new = folder / chapter.name, sha256(chapter)
        if not mine.exists():
            shutil.copyfile(chapter, mine)
            done.append(f"added {chapter.name}")
        elif handed.get(chapter.name) == new:
            continue
        elif sha256(mine) == handed.get(chapter.name):
            shutil.copyfile(chapter, mine)
            done.append(f"updated {chapter.name}")
        elif sha256(mine) != new:
            beside = mine.with_name(f"{mine.stem} (updated {today or date.today()}).ipynb")
            shutil.copyfile(chapter, beside)
            done.append(f"kept your {chapter.name}; the new version is {beside.name}")
        handed[chapter.name] = new
    manifest_path.write_text(json.dumps(handed, indent=1))
    return done


# --- assignments ------------------------------------------------------------------------------

def nbgrader_as_instructor(settings: Settings, *args: str,
                           check: bool = True) -> subprocess.CompletedProcess:
    """nbgrader run as the instructor in their course folder, with the hub's exchange."""
    env = dict(os.environ, JUPYTER_CONFIG_PATH=str(settings.config_dir("instructor")),
               PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}")
    command = as_user(settings.instructor, [sys.executable, "-m", "nbgrader", *args])
    result = subprocess.run(command, cwd=settings.course, env=env, capture_output=True,
                            text=True)
    if check and result.returncode:
        sys.exit(f"nbgrader {' '.join(args)} failed:\n{result.stdout}\n{result.stderr}")
    return result


def release(settings: Settings, assignment: str) -> None:
    """Generate the student version of ``assignment`` and put it in the exchange's outbound;
    the inbound gets the sticky bit, so no student can rename or remove another's submission."""
    nbgrader_as_instructor(settings, "generate_assignment", assignment, "--force")
    nbgrader_as_instructor(settings, "release_assignment", assignment, "--force")
    subprocess.run(as_user(settings.instructor, ["chmod", "3733", settings.inbound]), check=True)


class Refused(NamedTuple):
    entry: str
    reason: str


def owned_by_the_student(entry: Path) -> str:
    """Why ``entry`` (``student+assignment+time+random`` in the inbound) is not wholly that
    student's, or "" if every file and folder in it belongs to the account it names.

    nbgrader's collect only warns when a submission is owned by someone else, and its
    submissions are 0777 folders: a student who creates ``classmate+...`` or changes a file in
    a classmate's folder would otherwise be graded as that classmate.
    """
    student = entry.name.split("+")[0]
    try:
        uid = pwd.getpwnam(student).pw_uid
    except KeyError:
        return f"{student!r} is not an account here"
    for path in (entry, *entry.rglob("*")):
        owner = path.lstat().st_uid
        if owner != uid or path.is_symlink():
            who = pwd.getpwuid(owner).pw_name if owner in {p.pw_uid for p in pwd.getpwall()} \
                else str(owner)
            what = "a symlink" if path.is_symlink() else f"owned by {who}"
            return f"{path.relative_to(entry.parent)} is {what}, not by {student}"
    return ""


def set_aside_forged(settings: Settings, assignment: str) -> list[Refused]:
    """Rename every submission of ``assignment`` not wholly its student's to
    ``.refused+NAME`` in the inbound (the instructor owns the inbound, so may rename in it),
    where nbgrader's collect never looks; the instructor can inspect it there."""
    refused = []
    for entry in sorted(settings.inbound.glob(f"*+{assignment}+*")):
        reason = owned_by_the_student(entry)
        if reason:
            entry.rename(entry.with_name(f".refused+{entry.name}"))
            refused.append(Refused(entry.name, reason))
    return refused


def grade(settings: Settings, assignment: str) -> dict:
    """As root: collect (as the instructor), autograde in the sandbox, release the feedback (as
    the instructor).

    The submissions' code runs in :mod:`robotlab_tools.grading.sandbox` (as its unprivileged
    account,
    which can read neither the sources nor the gradebook), which only root can set up; what
    grading wrote in the course folder is then given back to the instructor. Returns
    {"grades": {student: Grade}, "refused": [Refused]}.
    """
    if os.geteuid() != 0:
        sys.exit("grading on the hub runs each submission in the sandbox, which root sets up: "
                 "run `course.py hub grade` as root")
    refused = set_aside_forged(settings, assignment)
    collected = settings.course / "collected" / assignment
    shutil.rmtree(collected, ignore_errors=True)
    nbgrader_as_instructor(settings, "collect", assignment, "--update",
                           f"--CourseDirectory.submitted_directory=collected/{assignment}")
    try:
        grades = autograde(collected, settings.course, release=False) \
            if collected.exists() else {}
        feedback_under_submitted_names(settings, assignment, collected)
    finally:
        give_back_to_instructor(settings)
    nbgrader_as_instructor(settings, "release_feedback", assignment)
    return {"grades": {s: g for (s, a), g in grades.items() if a == assignment},
            "refused": refused}


def give_back_to_instructor(settings: Settings) -> None:
    """Every file of the course folder owned by the instructor again (grading ran as root)."""
    owner = account(settings.instructor)
    for path in (settings.course, *settings.course.rglob("*")):
        os.chown(path, owner.pw_uid, owner.pw_gid, follow_symlinks=False)


def feedback_under_submitted_names(settings: Settings, assignment: str,
                                   collected: Path) -> None:
    """A student who renamed the notebook finds feedback under the name they submitted:
    nbgrader's fetch_feedback looks for each notebook of the submission by its own name."""
    graded = f"{assignment}.html"
    for folder in collected.glob(f"*/{assignment}"):
        feedback = settings.course / "feedback" / folder.parent.name / assignment
        if not (feedback / graded).exists() or (folder / f"{assignment}.ipynb").exists():
            continue
        for notebook in folder.glob("*.ipynb"):
            shutil.copyfile(feedback / graded, feedback / f"{notebook.stem}.html")


def print_grades(result: dict) -> None:
    for item in result["refused"]:
        print(f"refused: {item.entry}: {item.reason}")
    print(f"{'student':24} score")
    for student, g in sorted(result["grades"].items()):
        print(f"{student:24} {g.score:g} / {g.max_score:g}" + (f"   ({g.note})" if g.note else ""))


# --- the hub itself ---------------------------------------------------------------------------

def serve(settings: Settings, ip: str, port: int, extra: list[str]) -> None:
    if not PROXY.exists():
        sys.exit(f"no configurable-http-proxy in {PROXY.parent}: run `python3 course.py hub` "
                 "(it installs it with npm)")
    prepare(settings)
    share_python()
    check_reachable(settings)
    env = dict(os.environ, ROBOTLAB_HUB_STATE=str(settings.state),
               ROBOTLAB_HUB_INSTRUCTOR=settings.instructor, ROBOTLAB_HUB_GROUP=settings.group,
               ROBOTLAB_HUB_IP=ip, ROBOTLAB_HUB_PORT=str(port))
    os.execve(sys.executable, [sys.executable, "-m", "jupyterhub", "-f",
                               str(HUB / "jupyterhub_config.py"), *extra], env)


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(prog="course.py hub", description=__doc__.split("\n")[0])
    parser.add_argument("command", nargs="?", default="serve",
                        choices=["serve", "accounts", "release", "grade", "sync-chapters",
                                 "singleuser", "server-configs", "install"])
    parser.add_argument("target", nargs="?", help="ROSTER (accounts) or ASSIGNMENT")
    parser.add_argument("--state")
    parser.add_argument("--instructor")
    parser.add_argument("--group")
    parser.add_argument("--ip", default="0.0.0.0")  # a hub serves its class
    parser.add_argument("--port", type=int, default=8000)
    parser.add_argument("--json", action="store_true", help="grade: print the result as JSON")
    args, extra = parser.parse_known_args(argv)
    if args.command in ("sync-chapters", "singleuser"):
        for line in sync_chapters(ROOT / "notebooks", Path.home() / CHAPTERS):
            print(line)
        if args.command == "singleuser":  # a container's start (hub/kubernetes/Dockerfile)
            single = Path(sys.executable).parent / "jupyterhub-singleuser"
            os.execv(single, [str(single), *extra])
        return
    if args.command == "install":
        share_python()
        return
    settings = load_settings(args)
    if args.command == "server-configs":  # an image's settings (hub/kubernetes/Dockerfile)
        write_server_configs(settings)
        return
    if args.command == "serve":
        serve(settings, args.ip, args.port, extra)
    elif args.command == "accounts":
        names = [line.split(",")[0].strip() for line in Path(args.target).read_text().splitlines()
                 if line.strip() and not line.startswith("#")]
        passwords = create_accounts(settings, [settings.instructor], students=False)
        passwords.update(create_accounts(settings, names))
        writer = csv.writer(sys.stdout)
        for name, password in passwords.items():
            writer.writerow([name, password])
    elif args.command == "release":
        release(settings, args.target)
        print(f"released {args.target} to {settings.exchange / COURSE_ID / 'outbound'}")
    elif args.command == "grade":
        result = grade(settings, args.target)
        if args.json:
            print(json.dumps({"grades": {s: g._asdict() for s, g in result["grades"].items()},
                              "refused": [r._asdict() for r in result["refused"]]}))
        else:
            print_grades(result)


if __name__ == "__main__":
    main(sys.argv[1:])
