"""The class hub, measured: a real hub on 127.0.0.1 with N throwaway local accounts (root only).

    python3 course.py bench-hub [--students 30]      (or: .venv/bin/python benchmarks/hub.py)

Prints and saves (benchmarks/results/hub.json): the time to spawn every student's server at
once (each the course's full JupyterLab), the resident memory of a student's server idle and
with one kernel that imported the course's stack, and the time to collect, autograde and
release the feedback of N solved submissions of the inverse-kinematics assignment through
``course.py hub grade``. Figures for sizing a class: README, "A class on JupyterHub".
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from robotlab_tools.hub.harness import (
    ClassHub,
    answered,
    nbgrader_action,
    points,
    put_notebook,
    solutions,
    why_not_runnable,
)

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results" / "hub.json"
ASSIGNMENT = "inverse-kinematics"
STACK = ("import robotlab, sympy, numpy, matplotlib.pyplot, ipywidgets\n"
         "robotlab.report_arm().fk([0, 0, 0, 0, 0])")


def run_in_kernel(client, code: str) -> None:
    """Start a kernel on the student's server and run ``code`` in it (the kernel stays)."""
    from websocket import create_connection

    status, kernel = client.server("POST", "api/kernels", {"name": "python3"})
    assert status == 201, (status, kernel)
    url = f"{client.base.replace('http', 'ws')}/user/{client.name}/api/kernels/{kernel['id']}"
    ws = create_connection(f"{url}/channels", header=[f"Authorization: token {client.token}"],
                           timeout=120)
    msg_id = f"bench-{time.monotonic_ns()}"
    ws.send(json.dumps({"header": {"msg_id": msg_id, "msg_type": "execute_request",
                                   "username": client.name, "session": msg_id,
                                   "version": "5.3"},
                        "parent_header": {}, "metadata": {}, "channel": "shell",
                        "content": {"code": code, "silent": False}}))
    while True:
        message = json.loads(ws.recv())
        if (message.get("parent_header", {}).get("msg_id") == msg_id
                and message["msg_type"] == "execute_reply"):
            assert message["content"]["status"] == "ok", message["content"]
            break
    ws.close()


def submit_solved(hub: ClassHub, name: str, answers: dict) -> None:
    client = hub.student(name)
    nbgrader_action(client, "fetch", ASSIGNMENT)
    path = f"{ASSIGNMENT}/{ASSIGNMENT}.ipynb"
    _, model = client.server("GET", f"api/contents/{path}")
    put_notebook(client, path, answered(model["content"], answers))
    nbgrader_action(client, "submit", ASSIGNMENT)


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--students", type=int, default=30)
    parser.add_argument("--json", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    reason = why_not_runnable()
    if reason:
        sys.exit(f"cannot measure the class hub here: {reason}")
    figures = {}
    with ClassHub(args.students) as hub:
        assert hub.course_command("release", ASSIGNMENT).returncode == 0
        start = time.monotonic()
        with ThreadPoolExecutor(args.students) as pool:
            spawns = list(pool.map(hub.spawn, hub.students))
        figures["spawn all servers at once (s)"] = time.monotonic() - start
        figures["slowest spawn (s)"] = max(spawns)
        time.sleep(5)  # let the servers settle
        figures["student server, idle (MiB)"] = statistics.median(
            hub.memory_of_servers().values())
        with ThreadPoolExecutor(8) as pool:
            list(pool.map(lambda n: run_in_kernel(hub.student(n), STACK), hub.students))
        figures["student server with a kernel of the course (MiB)"] = statistics.median(
            hub.memory_of_servers().values())
        answers = solutions(ASSIGNMENT)
        with ThreadPoolExecutor(args.students) as pool:
            list(pool.map(lambda n: submit_solved(hub, n, answers), hub.students))
        start = time.monotonic()
        graded = hub.course_command("grade", ASSIGNMENT, "--json")
        figures["collect, autograde, release feedback (s)"] = time.monotonic() - start
        assert graded.returncode == 0, graded.stderr[-2000:]
        scores = json.loads(graded.stdout.strip().splitlines()[-1])["grades"]
        full = sum(points(ASSIGNMENT).values())
        assert all(g["score"] == full for g in scores.values()), scores
    result = {"students": args.students, "machine": f"{platform.machine()}, "
              f"{__import__('os').cpu_count()} cores", "figures": figures}
    print(f"class hub, {args.students} students ({result['machine']}):")
    for name, value in figures.items():
        print(f"  {name:52} {value:8.1f}")
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2))
    return result


if __name__ == "__main__":
    main()
