"""Benchmarks of robotlab against the simple numpy way.

    python3 course.py bench [--repeat N] [--json PATH]

Each figure is the median over ``repeat`` timed runs in this process (a run of a fast case
loops enough times to last about a millisecond). The table is printed and saved as JSON
(default ``benchmarks/results/latest.json``).
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import sympy as sp

import robotlab as rl
from robotlab.report_code import ma_trans

RESULTS = Path(__file__).resolve().parent / "results" / "latest.json"
SAMPLES = 2501  # the report's t = 0:0.01:25


def numpy_loop_fk(Q):  # noqa: N803
    """A Python loop over samples of 4x4 products, as the report's MATLAB does it."""
    tool = np.eye(4)
    tool[0, 3] = 4
    out = np.empty((len(Q), 4, 4))
    for k, (t1, t2, t3, d4, t5) in enumerate(Q):
        out[k] = (ma_trans(0, 0, 0, t1) @ ma_trans(0, 8, 0, t2) @ ma_trans(0, 8, 0, t3)
                  @ ma_trans(np.pi / 2, 0, d4, np.pi) @ ma_trans(np.pi / 2, 5, 0, t5) @ tool)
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


def cold_symbolic(method: str) -> Callable[[], object]:
    def run():
        sp.core.cache.clear_cache()
        return getattr(rl.report_arm(), method)()
    return run


def cases(repeat: int) -> list[dict]:
    arm = rl.report_arm()
    rng = np.random.default_rng(0)
    Q = rng.uniform(-np.pi, np.pi, size=(SAMPLES, arm.n))  # noqa: N806
    q = Q[0]
    np.testing.assert_allclose(arm.fk(Q), numpy_loop_fk(Q), atol=1e-9)  # same answer first
    rows = [
        ("fk, one configuration", lambda: arm.fk(q), lambda: numpy_loop_fk(Q[:1]), 10e-6),
        (f"fk, {SAMPLES} samples batched", lambda: arm.fk(Q), lambda: numpy_loop_fk(Q), 0.3e-3),
        ("jacobian, one configuration", lambda: arm.jacobian(q), None, None),
        ("fk_symbolic(), cold cache", cold_symbolic("fk_symbolic"), None, 1.0),
        ("jacobian_symbolic(), cold cache", cold_symbolic("jacobian_symbolic"), None, None),
    ]
    sym_repeat = max(1, min(repeat, 5))
    out = []
    for name, fn, reference, target in rows:
        n = sym_repeat if "symbolic" in name else repeat
        seconds = median_time(fn, n)
        ref = median_time(reference, max(1, n // 10)) if reference else None
        out.append({"case": name, "seconds": seconds, "numpy_loop_seconds": ref,
                    "target_seconds": target,
                    "met": None if target is None else seconds <= target})
    return out


def format_table(rows: list[dict]) -> str:
    def fmt(s):
        if s is None:
            return "-"
        return f"{s * 1e6:.1f} us" if s < 1e-3 else f"{s * 1e3:.2f} ms" if s < 1 else f"{s:.2f} s"
    lines = [f"{'case':36} {'robotlab':>10} {'numpy loop':>11} {'ratio':>7} {'target':>9}  met",
             "-" * 82]
    for r in rows:
        ref = r["numpy_loop_seconds"]
        ratio = f"{ref / r['seconds']:.0f}x" if ref else "-"
        met = {True: "yes", False: "NO", None: "-"}[r["met"]]
        lines.append(f"{r['case']:36} {fmt(r['seconds']):>10} {fmt(ref):>11} {ratio:>7} "
                     f"{fmt(r['target_seconds']):>9}  {met}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=50, help="timed runs per case")
    parser.add_argument("--json", type=Path, default=RESULTS, help="where to save the table")
    args = parser.parse_args(argv)
    rows = cases(args.repeat)
    print(format_table(rows))
    args.json.parent.mkdir(parents=True, exist_ok=True)
    meta = {"python": platform.python_version(), "numpy": np.__version__,
            "sympy": sp.__version__, "machine": platform.machine(), "repeat": args.repeat}
    args.json.write_text(json.dumps({"meta": meta, "rows": rows}, indent=2))
    return rows


if __name__ == "__main__":
    main()
