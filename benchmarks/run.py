"""Benchmarks of robotlab against the simple numpy way and, where installed, Robotics Toolbox.

    python3 course.py bench [--repeat N] [--json PATH] [--no-notebooks] [--no-browser]

Each figure is the median over ``repeat`` timed runs in this process (a run of a fast case
loops enough times to last about a millisecond). The table is printed and saved as JSON
(default ``benchmarks/results/latest.json``). The peer, Robotics Toolbox for Python, is
installed by ``pip install -r benchmarks/requirements.txt``; without it its column is empty.
Where Chromium is installed, one row times the whole round trip a lecturer sees: a slider of
``teach`` nudged in JupyterLab until its new picture is in the page. Each notebook's row
gives its run time and the size of its committed file.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import platform
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import sympy as sp

import robotlab as rl
from robotlab.algorithms import trajectory as tr
from robotlab.course.report_code import ma_trans
from robotlab.drawing import widgets
from robotlab_tools.authoring import execute as execute_notebooks
from robotlab_tools.testing import browser as jupyter_browser

ROOT = Path(__file__).resolve().parent.parent
RESULTS = Path(__file__).resolve().parent / "results" / "latest.json"


def numpy_loop_fk(Q):  # noqa: N803
    """A Python loop over samples of 4x4 products, as the report's MATLAB does it."""
    tool = np.eye(4)
    tool[0, 3] = 4
    out = np.empty((len(Q), 4, 4))
    for k, (t1, t2, t3, d4, t5) in enumerate(Q):
        out[k] = (ma_trans(0, 0, 0, t1) @ ma_trans(0, 8, 0, t2) @ ma_trans(0, 8, 0, t3)
                  @ ma_trans(np.pi / 2, 0, d4, np.pi) @ ma_trans(np.pi / 2, 5, 0, t5) @ tool)
    return out


def numpy_loop_ik(xy):
    """The correct closed form, one target at a time in a Python loop (the simple way)."""
    out = np.empty((len(xy), 3))
    for k, (x, y) in enumerate(xy):
        c2 = (x * x + y * y - 128) / 128
        t2 = np.arctan2(np.sqrt(1 - c2 * c2), c2)
        t1 = np.arctan2(y, x) - np.arctan2(8 * np.sin(t2), 8 + 8 * np.cos(t2))
        out[k] = t1, t2, -t1 - t2
    return out


def median_time(fn: Callable[[], object], repeat: int) -> float:
    """Median seconds per call of ``fn``."""
    fn()
    start = time.perf_counter()
    fn()
    once = time.perf_counter() - start
    loops = max(1, int(1e-3 / max(once, 1e-9)))
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(loops):
            fn()
        times.append((time.perf_counter() - start) / loops)
    return statistics.median(times)


def cold(compute: Callable[[rl.SerialArm], object]) -> Callable[[], object]:
    """``compute`` of a freshly made report arm, sympy's cache cleared first."""
    def run():
        sp.core.cache.clear_cache()
        return compute(rl.report_arm())
    return run


class Peer:
    """Robotics Toolbox for Python on the same arm, if it is installed."""

    def __init__(self):
        try:
            import roboticstoolbox as rtb
            from spatialmath import SE3
        except ImportError:
            self.robot = None
            return
        self.rtb, self.SE3 = rtb, SE3
        links = [rtb.RevoluteMDH(alpha=0, a=0), rtb.RevoluteMDH(alpha=0, a=8),
                 rtb.RevoluteMDH(alpha=0, a=8),
                 rtb.PrismaticMDH(alpha=np.pi / 2, a=0, theta=np.pi, qlim=[0, 5]),
                 rtb.RevoluteMDH(alpha=np.pi / 2, a=5)]
        self.robot = rtb.DHRobot(links, tool=SE3(4, 0, 0), name="report arm")
        # Its fastest forms, compiled: the arm as an elementary-transform sequence, whose eval
        # and jacob0 return arrays as robotlab's fk and jacobian do (DHRobot.fkine builds an
        # SE3 object in Python, 5-20 times slower).
        self.ets = self.robot.ets()

    def available(self) -> bool:
        return self.robot is not None

    def from_table(self, arm):
        """The same arm as an RTB robot, built from robotlab's modified DH table (revolute
        joints, no tool): RTB's own PUMA model uses standard DH, other frames."""
        links = [self.rtb.RevoluteMDH(alpha=float(j.alpha), a=float(j.a), d=float(j.d),
                                      offset=float(j.theta)) for j in arm.dh.joints]
        return self.rtb.DHRobot(links, name=arm.name)


def full_arm_poses(arm, count: int = 200, seed: int = 0):
    """Random reachable tool poses: FK of random joint values (d4 within its stroke)."""
    rng = np.random.default_rng(seed)
    Q = rng.uniform([-np.pi, -np.pi, -np.pi, 0, -np.pi], [np.pi, np.pi, np.pi, 5, np.pi],  # noqa: N806
                    size=(count, 5))
    return Q, arm.fk(Q)


def reaches(arm, q, pose, atol: float = 1e-9) -> bool:
    """Success as the lecturer sees it: FK of the answer is the pose, joints within limits."""
    within = all(lo <= v <= hi for v, j in zip(q, arm.dh.joints, strict=True) if j.limits
                 for lo, hi in [j.limits])
    return within and bool(np.allclose(arm.fk(q), pose, atol=atol))


def per_pose(solve, poses, loops: int = 5) -> tuple[float, list]:
    """Median over the poses of the best-of-``loops`` time of one call; and the answers."""
    times, answers = [], []
    for pose in poses:
        best = np.inf
        for _ in range(loops):
            start = time.perf_counter()
            answer = solve(pose)
            best = min(best, time.perf_counter() - start)
        times.append(best)
        answers.append(answer)
    return statistics.median(times), answers


def whole_arm_rows(arm, peer: Peer, poses) -> list[dict]:
    """Issue 17's table: one call per reachable pose, as a lecturer's script or a widget makes
    them; success by FK of the answer (within the joint limits), not by the solver's flag. RTB's
    ``ETS.ik_LM`` solves the same poses from the same start; its median is each row's RTB
    column and the target of ``solve_ik``."""
    start = [0.1, 0.5, 0.3, 2.5, 0.0]
    targets = [(float(T[0, 3]), float(T[1, 3]), float(rl.planar_angle(T))) for T in poses]
    rtb = None
    if peer.available():
        ets = peer.robot.ets()
        rtb, answers = per_pose(lambda pose: ets.ik_LM(pose, q0=start, mask=[1, 1, 0, 0, 0, 1],
                                                       slimit=100, tol=1e-20)[0], list(poses))
        rtb_ok = np.mean([reaches(arm, q, T) for q, T in zip(answers, poses, strict=True)])
    solvers = {
        "ik_tool_auto (closed form)": (lambda p: rl.ik_tool_auto(arm, *p), 10e-6),
        "solve_ik (damped least squares)":
            (lambda p: rl.solve_ik(arm, p, q0=start, task="planar").q, rtb),
    }
    rows = []
    for name, (solve, target) in solvers.items():
        seconds, answers = per_pose(solve, targets)
        ok = np.mean([reaches(arm, q, T) for q, T in zip(answers, poses, strict=True)])
        rows.append({"case": f"{name}, one pose", "seconds": seconds, "numpy_loop_seconds": None,
                     "rtb_seconds": rtb, "target_seconds": target,
                     "met": None if target is None else bool(seconds <= target),
                     "note": f"median of {len(poses)} random reachable poses, one call each; "
                             f"reaches the pose (FK, within limits): {ok:.1%}"
                             + (f"; RTB ETS.ik_LM (compiled, restarts) {rtb_ok:.1%}"
                                if rtb else "")})
    if rtb:  # the third row: the peer on its own
        rows.append({"case": "RTB ETS.ik_LM (compiled), restarts, one pose", "seconds": rtb,
                     "numpy_loop_seconds": None, "rtb_seconds": None, "target_seconds": None,
                     "met": None, "note": f"the same poses and start: reaches {rtb_ok:.1%}"})
    return rows


def puma_row(peer: Peer) -> dict:
    """solve_ik on PUMA 560 full poses, started 0.3 rad off the pose's own joints; RTB's
    ``ETS.ik_LM`` on the same arm (Craig's table), poses and starts."""
    puma = rl.puma560()
    rng = np.random.default_rng(2)
    true = rng.uniform(-2.5, 2.5, size=(50, 6))
    starts = true + rng.uniform(-0.3, 0.3, size=true.shape)
    poses = puma.fk(true)
    seconds, answers = per_pose(lambda k: rl.solve_ik(puma, poses[k], q0=starts[k]).q,
                                range(len(true)), loops=3)
    ok = np.mean([reaches(puma, qk, T, 1e-8) for qk, T in zip(answers, poses, strict=True)])
    rtb, note = None, ""
    if peer.available():
        ets = peer.from_table(puma).ets()
        np.testing.assert_allclose(ets.eval(true[0]), poses[0], atol=1e-12)  # the same arm
        rtb, found = per_pose(lambda k: ets.ik_LM(poses[k], q0=starts[k], slimit=100,
                                                  tol=1e-20)[0], range(len(true)), loops=3)
        rtb_ok = np.mean([reaches(puma, qk, T, 1e-8) for qk, T in zip(found, poses,
                                                                      strict=True)])
        note = f"; RTB ETS.ik_LM {rtb_ok:.0%}"
    return {"case": "solve_ik, PUMA 560 full pose, one pose", "seconds": seconds,
            "numpy_loop_seconds": None, "rtb_seconds": rtb, "target_seconds": 200e-6,
            "met": bool(seconds <= 200e-6),
            "note": f"50 random poses, started 0.3 rad off: reaches {ok:.0%}{note}"}


def rows_for(repeat: int, notebooks: bool, browser: bool = False) -> list[dict]:
    arm = rl.report_arm()
    peer = Peer()
    t = tr.report_times()
    Q = tr.report_program().positions(t)  # noqa: N806 - the report's 2501 samples
    q = Q[1234]
    np.testing.assert_allclose(arm.fk(Q), numpy_loop_fk(Q), atol=1e-9)  # same answer first
    rect_t = np.linspace(0, 20, 2001)
    xy = tr.report_rectangle().positions(rect_t)
    np.testing.assert_allclose(rl.ik_frame3(arm, xy[:, 0], xy[:, 1], 0.0), numpy_loop_ik(xy),
                               atol=1e-9)
    Qp, poses = full_arm_poses(arm)  # noqa: N806
    psi = rl.planar_angle(poses)
    rows: list[dict] = []

    def add(name, fn, reference=None, peer_fn=None, target=None, n=repeat, note="", per=1):
        seconds = median_time(fn, n) / per
        ref = median_time(reference, max(1, n // 10)) if reference else None
        other = median_time(peer_fn, max(1, n // 10)) if peer_fn and peer.available() else None
        rows.append({"case": name, "seconds": seconds, "numpy_loop_seconds": ref,
                     "rtb_seconds": other, "target_seconds": target,
                     "met": None if target is None else seconds <= target, "note": note})

    if peer.available():  # the same answers first
        np.testing.assert_allclose(peer.ets.eval(Q), arm.fk(Q), atol=1e-9)
        np.testing.assert_allclose(peer.ets.jacob0(q), arm.jacobian(q), atol=1e-9)
    add("fk, one configuration", lambda: arm.fk(q), lambda: numpy_loop_fk(Q[:1]),
        peer_fn=lambda: peer.ets.eval(q), target=10e-6)
    add("fk, 2501 samples (report program)", lambda: arm.fk(Q), lambda: numpy_loop_fk(Q),
        peer_fn=lambda: peer.ets.eval(Q), target=0.3e-3)
    add("jacobian, one configuration", lambda: arm.jacobian(q),
        peer_fn=lambda: peer.ets.jacob0(q))
    add("ik_frame3, 2001-sample rectangle", lambda: rl.ik_frame3(arm, xy[:, 0], xy[:, 1], 0.0),
        lambda: numpy_loop_ik(xy), target=0.3e-3)
    add("ik_frame3, one target", lambda: rl.ik_frame3(arm, 3.0, 4.0, 0.0),
        lambda: numpy_loop_ik(xy[:1]), target=5e-6)
    rest = Qp[:, 3:]
    add("ik_tool, 200 poses in one call, per pose",
        lambda: rl.ik_tool(arm, poses[:, 0, 3], poses[:, 1, 3], psi, rest), target=100e-6, per=200,
        note="closed form for the whole arm, d4 and theta5 given (the pose's own)")
    _, many = full_arm_poses(arm, 2001, seed=1)
    many_psi = rl.planar_angle(many)
    solved = rl.ik_tool_auto(arm, many[:, 0, 3], many[:, 1, 3], many_psi)
    ok = np.mean([reaches(arm, qi, T) for qi, T in zip(solved, many, strict=True)])
    add("ik_tool_auto, 2001 poses in one call",
        lambda: rl.ik_tool_auto(arm, many[:, 0, 3], many[:, 1, 3], many_psi), target=0.3e-3,
        note=f"policy, then d4 searched where it misses: reaches {ok:.1%} of 2001 random "
             "reachable poses")
    rows.extend(whole_arm_rows(arm, peer, poses))
    rows.append(puma_row(peer))
    sym_n = max(1, min(repeat, 5))
    add("fk_symbolic(), cold cache", cold(rl.SerialArm.fk_symbolic), target=1.0, n=sym_n)
    add("jacobian_symbolic(), cold cache", cold(rl.SerialArm.jacobian_symbolic), n=sym_n)
    add("statics_symbolic(), cold cache", cold(rl.statics_symbolic), n=sym_n)
    teach = widgets.teach(arm)
    angles = iter(np.tile(np.arange(-170, 171, 10.0), 1000))
    add("teach: one slider change (kernel side)",
        lambda: setattr(teach.sliders[1], "value", next(angles)), target=20e-3,
        n=max(3, repeat // 5))
    if browser:
        rows.extend(browser_rows(max(5, repeat)))
    if notebooks:
        rows.extend(notebook_rows())
    return rows


# In the page: nudge a slider's handle with a key press, resolve with the milliseconds until the
# image of the same widget (teach's HBox) has a new src.
NUDGE = """(handle, key) => new Promise((resolve, reject) => {
    const img = handle.closest('.widget-box.widget-hbox').querySelector('img');
    const before = img.src;
    const observer = new MutationObserver(() => {
        if (img.src !== before) { observer.disconnect(); resolve(performance.now() - t0); }
    });
    observer.observe(img, {attributes: true, attributeFilter: ['src']});
    setTimeout(() => { observer.disconnect(); reject(new Error('no new image within 5 s')); },
               5000);
    const t0 = performance.now();
    handle.dispatchEvent(new KeyboardEvent('keydown', {key, bubbles: true}));
})"""


def browser_rows(presses: int) -> list[dict]:
    """A slider of notebook 02's teach widget nudged in JupyterLab (headless Chromium): key
    press to new picture in the page, through the kernel and back."""
    if jupyter_browser.CHROMIUM is None or importlib.util.find_spec("playwright") is None:
        print("browser round trip skipped: no Chromium or no Playwright", file=sys.stderr)
        return []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        with (jupyter_browser.lab_server(work) as url,
              jupyter_browser.chromium(work / "profile") as context):
            page = context.new_page()
            panel = jupyter_browser.open_and_run(page, url, "02-forward-kinematics.ipynb")
            handle = jupyter_browser.slider(panel, "θ2 [°]").locator(".noUi-handle")
            handle.evaluate(NUDGE, "ArrowRight")  # warm up
            times = [handle.evaluate(NUDGE, "ArrowLeft" if k % 2 else "ArrowRight") / 1e3
                     for k in range(presses)]
    return [{"case": "teach: key press -> new image (browser)",
             "seconds": statistics.median(times), "numpy_loop_seconds": None,
             "rtb_seconds": None, "target_seconds": 50e-3,
             "met": statistics.median(times) <= 50e-3,
             "note": f"JupyterLab in headless Chromium, {presses} presses: max "
                     f"{max(times) * 1e3:.1f} ms (until the new PNG is in the page; painting "
                     "follows at the next frame)"}]


def notebook_rows() -> list[dict]:
    """Execution time of each chapter notebook, on a copy, in a fresh kernel, and the size of
    the committed file."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
            copy = Path(tmp) / path.name
            copy.write_bytes(path.read_bytes())
            seconds = execute_notebooks.execute(copy)
            size = path.stat().st_size
            rows.append({"case": f"notebook {path.stem}", "seconds": seconds,
                         "numpy_loop_seconds": None, "rtb_seconds": None,
                         "target_seconds": None, "met": None, "bytes": size,
                         "note": f"file {size / 1e3:.0f} kB"})
    return rows


def format_table(rows: list[dict]) -> str:
    def fmt(s):
        if s is None:
            return "-"
        return f"{s * 1e6:.1f} us" if s < 1e-3 else f"{s * 1e3:.2f} ms" if s < 1 else f"{s:.2f} s"

    def ratio(other, mine):
        return f"{other / mine:.1f}x" if other else "-"

    head = (f"{'case':40} {'robotlab':>10} {'numpy loop':>11} {'ratio':>7} {'RTB':>10} "
            f"{'ratio':>7} {'target':>9}  met")
    lines = [head, "-" * len(head)]
    for r in rows:
        met = {True: "yes", False: "NO", None: "-"}[r["met"]]
        lines.append(f"{r['case']:40} {fmt(r['seconds']):>10} {fmt(r['numpy_loop_seconds']):>11} "
                     f"{ratio(r['numpy_loop_seconds'], r['seconds']):>7} "
                     f"{fmt(r['rtb_seconds']):>10} {ratio(r['rtb_seconds'], r['seconds']):>7} "
                     f"{fmt(r['target_seconds']):>9}  {met}")
        if r["note"] and len(r["note"]) <= 20:  # short (a notebook's size): on the same line
            lines[-1] += f"  {r['note']}"
        elif r["note"]:
            lines.append(f"{'':42}{r['note']}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=50, help="timed runs per case")
    parser.add_argument("--json", type=Path, default=RESULTS, help="where to save the table")
    parser.add_argument("--no-notebooks", action="store_true", help="skip the notebook timings")
    parser.add_argument("--no-browser", action="store_true",
                        help="skip the slider round trip in JupyterLab (needs Chromium)")
    args = parser.parse_args(argv)
    if not Peer().available():
        print("Robotics Toolbox is not installed: its column stays empty (.venv/bin/pip install "
              "-r benchmarks/requirements.txt)", file=sys.stderr)
    rows = rows_for(args.repeat, notebooks=not args.no_notebooks, browser=not args.no_browser)
    print(format_table(rows))
    args.json.parent.mkdir(parents=True, exist_ok=True)
    meta = {"python": platform.python_version(), "numpy": np.__version__,
            "sympy": sp.__version__, "machine": platform.machine(), "repeat": args.repeat,
            "peer": Peer().available()}
    args.json.write_text(json.dumps({"meta": meta, "rows": rows}, indent=2))
    return rows


if __name__ == "__main__":
    main()
