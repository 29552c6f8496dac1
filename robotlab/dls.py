"""Numerical inverse kinematics: damped least squares for any arm, and a path tracker.

:func:`solve_ik` needs no closed form: it iterates on the task error with the arm's Jacobian,
keeps the joints within their limits and uses the spare degrees of freedom for a secondary
objective. :func:`track_path` runs it along a path, each target warm-started from the last.

>>> from robotlab import report_arm
>>> result = solve_ik(report_arm(), (5, 3, 0.4), task="planar")
>>> result.converged
True
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from .codegen import Kernel, Where, cholesky_solve, clip
from .errors import UnreachableError
from .poses import planar_target, pose_error, require_rigid
from .validation import broadcast_numbers

NULL_SPACE_UNTIL = 1e-6
TASK_ROWS = {"planar": [0, 1, 5], "position": [0, 1, 2], "pose": [0, 1, 2, 3, 4, 5]}


@dataclass(frozen=True)
class IKResult:
    """What :func:`solve_ik` found: ``q``, whether it ``converged``, and why not."""

    q: np.ndarray
    converged: bool
    iterations: int
    error: float
    message: str

    def __bool__(self) -> bool:
        return self.converged


def solve_ik(arm, target, q0=None, *, task: str = "pose", damping: float = 1e-2,
             null_gain: float = 0.1, tol: float = 1e-10, max_iter: int = 200) -> IKResult:
    """Damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 e + (I - J^+ J) k grad h.

    ``target`` is a 4x4 pose (or (x, y, psi) with ``task="planar"``). The damping lambda
    adapts (Levenberg-Marquardt): halved after a step that lowers the error, quadrupled and
    the step retried otherwise. Joint limits of the DH table are enforced by projection;
    unlimited revolute joints wrap. The null-space objective h pulls limited joints towards
    the middle of their range while the error is above 1e-6; the last steps are pure DLS.

    >>> from robotlab import report_arm
    >>> result = solve_ik(report_arm(), (5, 3, 0.4), task="planar")
    >>> result.converged, bool(abs(report_arm().fk(result.q)[0, 3] - 5) < 1e-9)
    (True, True)
    """
    if task not in TASK_ROWS:
        raise ValueError(f"task must be one of {sorted(TASK_ROWS)}, got {task!r}")
    (target,) = broadcast_numbers(target=target)
    if target.shape == (3,) and task == "planar":
        target = planar_target(*target)
    if target.shape != (4, 4):
        raise ValueError(f"target must be a 4x4 pose (or (x, y, psi) for task='planar'); "
                         f"got shape {target.shape}")
    require_rigid(target, "target")
    for name, value in (("damping", damping), ("null_gain", null_gain), ("tol", tol)):
        if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
            raise ValueError(f"{name} must be a finite number >= 0; got {value!r}")
    if not isinstance(max_iter, int) or max_iter < 0:
        raise ValueError(f"max_iter must be a whole number >= 0; got {max_iter!r}")
    (q,) = broadcast_numbers(q0=np.zeros(arm.n) if q0 is None else q0)
    if q.shape != (arm.n,):
        names = ", ".join(map(str, arm.variables))
        raise ValueError(f"q0 must be one start posture, {arm.n} joints ({names}); got shape "
                         f"{q.shape}")
    step = _compiled(arm, task)
    q, iterations, error, converged = step.iterate(target, q.tolist(), damping, null_gain, tol,
                                                   max_iter)
    q = np.array(q)
    if converged:
        return IKResult(q, True, iterations, error,
                        f"converged in {iterations} iterations (error {error:.1e})")
    low, high, limited = step.low, step.high, step.limited
    at_limit = [str(v) for v, value, lo, hi, lim in zip(arm.variables, q, low, high, limited,
                                                         strict=True)
                if lim and (np.isclose(value, lo) or np.isclose(value, hi))]
    why = f"; at a joint limit: {', '.join(at_limit)}" if at_limit else ""
    return IKResult(q, False, max_iter, error,
                    f"did not converge: error {error:.2e} after {max_iter} iterations "
                    f"(target out of reach, or blocked by joint limits{why})")


class _Step:
    """solve_ik's iteration for one arm and task, compiled from the arm's symbolic chain.

    ``evaluate(*q, *target)`` is one generated function giving the task error and the
    Jacobian's task rows together (common subexpressions shared); ``damped`` and ``null`` are
    the damped least-squares step and the null-space projection, unrolled Cholesky solves of
    the m x m system (m task rows). The loop runs on Python floats: no array per iteration.
    """

    def __init__(self, arm, task: str):
        rows = TASK_ROWS[task]
        self.task, self.m, self.n = task, len(rows), arm.n
        current, target = arm.fk_symbolic(), sp.Matrix(4, 4, sp.symbols("T0:16"))
        if task == "planar":
            errors, flags = _planar_error(current, target), []
        else:
            errors, flags = _pose_error(current, target, rotation=task == "pose")
        used = set().union(*(e.free_symbols for e in errors))
        self.target_entries = [(i, j) for i in range(3) for j in range(4) if target[i, j] in used]
        jacobian = arm._jacobian_of(arm._chain)[rows, :]
        self.evaluate = arm._kernel([sp.Matrix([[*errors, *jacobian, *flags]])],
                                    [target[i, j] for i, j in self.target_entries]).single
        self.damped = _damped_kernel(self.m, self.n).single
        self.null = _null_kernel(self.m, self.n).single
        self.arm, self.rows, self.near_pi = arm, rows, bool(flags)
        self.low, self.high, self.limited, revolute = _limits(arm)
        self.wraps = [bool(r and not lim) for r, lim in zip(revolute, self.limited, strict=True)]
        self.bounds = [(float(lo), float(hi)) for lo, hi in zip(self.low, self.high, strict=True)]
        self.limited_joints = [j for j in range(arm.n) if self.limited[j]]
        self.middle = {j: (float(self.low[j]) + float(self.high[j])) / 2
                       for j in self.limited_joints}
        self.span = {j: float(self.high[j]) - float(self.low[j]) for j in self.limited_joints}

    def error_and_jacobian(self, q: list[float], target_values: list[float],
                           target: np.ndarray) -> tuple[list[float], float, list[float]]:
        """The task error e, its norm and the Jacobian's task rows (row by row) at q."""
        m = self.m
        values = self.evaluate(*q, *target_values)
        e = values[:m]
        if self.near_pi and values[-1]:  # the rotation is near a half turn: the eigenvector
            e = pose_error(self.arm.fk(np.array(q)), target)[self.rows].tolist()
        return e, math.sqrt(sum(v * v for v in e)), values[m:m + m * self.n]

    def project(self, q: list[float]) -> list[float]:
        """Unlimited revolute joints wrapped to (-pi, pi], every joint clipped to its limits."""
        out = []
        for value, wraps, (low, high) in zip(q, self.wraps, self.bounds, strict=True):
            if wraps:
                value = (value + math.pi) % TAU - math.pi
                if value == -math.pi:
                    value = math.pi
            out.append(low if value < low else high if value > high else value)
        return out

    def least_squares(self, J: list[float], free: list[float], e: list[float],  # noqa: N803
                      lam2: float) -> tuple[list[float], list[float]]:
        """The damped step Jf^T (Jf Jf^T + lam2 I)^-1 e, Jf = J with frozen columns zeroed;
        and Jf."""
        if 0.0 in free:
            n = self.n
            J = [v * free[k % n] for k, v in enumerate(J)]  # noqa: N806
        try:
            return self.damped(*J, *e, lam2), J
        except (ValueError, ZeroDivisionError):  # not positive definite in floating point
            Jf = np.array(J).reshape(self.m, self.n)  # noqa: N806
            return (Jf.T @ np.linalg.solve(Jf @ Jf.T + lam2 * np.eye(self.m), e)).tolist(), J

    def null_space_part(self, Jf: list[float], v: list[float]) -> list[float]:  # noqa: N803
        """(I - Jf^+ Jf) v."""
        try:
            return self.null(*Jf, *v)
        except (ValueError, ZeroDivisionError):  # singular: LU, else least squares
            return _null_space_part(np.array(Jf).reshape(self.m, self.n), np.array(v)).tolist()

    def iterate(self, target: np.ndarray, q: list[float], damping: float, null_gain: float,
                tol: float, max_iter: int) -> tuple[list[float], int, float, bool]:
        """Damped least squares from q: the joints, the iterations taken, the final error and
        whether it fell below ``tol``."""
        target_values = [float(target[i, j]) for i, j in self.target_entries]
        n, limited_joints, middle, span = self.n, self.limited_joints, self.middle, self.span
        bounds = self.bounds
        q = self.project(q)
        e, error, J = self.error_and_jacobian(q, target_values, target)  # noqa: N806
        lam = damping
        for iteration in range(max_iter):
            if error < tol:
                return q, iteration, error, True
            free = [1.0] * n
            for _ in range(n):  # joints at a limit that the step would push further: frozen
                step, Jf = self.least_squares(J, free, e, lam * lam)  # noqa: N806
                blocked = [j for j in limited_joints if free[j] > 0 and (
                    (q[j] >= bounds[j][1] - 1e-12 and step[j] > 0)
                    or (q[j] <= bounds[j][0] + 1e-12 and step[j] < 0))]
                if not blocked:
                    break
                for j in blocked:
                    free[j] = 0.0
            candidates = [step]
            if error > NULL_SPACE_UNTIL:
                grad_h = [0.0] * n
                for j in limited_joints:
                    grad_h[j] = -(q[j] - middle[j]) / span[j] * free[j]
                if any(grad_h):  # (a zero gradient adds nothing: the same step twice)
                    null = self.null_space_part(Jf, grad_h)
                    candidates.insert(0, [s + null_gain * v for s, v in zip(step, null,
                                                                             strict=True)])
            for candidate in candidates:
                trial = self.project([a + b for a, b in zip(q, candidate, strict=True)])
                e_trial, error_trial, J_trial = self.error_and_jacobian(  # noqa: N806
                    trial, target_values, target)
                if error_trial < error:
                    q, e, error, J, lam = trial, e_trial, error_trial, J_trial, max(lam / 3, 1e-6)  # noqa: N806
                    break
            else:
                lam = min(lam * 3, 1e3)
        return q, max_iter, error, False


TAU = 2 * math.pi


def _planar_error(current: sp.Matrix, target: sp.Matrix) -> list[sp.Expr]:
    """[dx, dy, dpsi] of :func:`robotlab.poses.planar_error`, in sympy."""
    dpsi = sp.atan2(target[1, 0] * current[0, 0] - target[0, 0] * current[1, 0],
                    target[0, 0] * current[0, 0] + target[1, 0] * current[1, 0])
    return [target[0, 3] - current[0, 3], target[1, 3] - current[1, 3], dpsi]


def _pose_error(current: sp.Matrix, target: sp.Matrix,
                rotation: bool) -> tuple[list[sp.Expr], list[sp.Expr]]:
    """[dp; dtheta] of :func:`robotlab.poses.pose_error` in sympy (only dp unless
    ``rotation``), and a flag that is 1 within 1e-6 of a half turn, where dtheta needs the
    eigenvector of the numeric function."""
    dp = [target[i, 3] - current[i, 3] for i in range(3)]
    if not rotation:
        return dp, []
    R = target[:3, :3] * current[:3, :3].T  # noqa: N806
    angle = sp.acos(clip((R.trace() - 1) / 2, -1, 1))
    axis = [R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]
    near_pi = sp.pi - angle < 1e-6
    factor = Where(angle < 1e-9, sp.Rational(1, 2), Where(near_pi, 0, angle / (2 * sp.sin(angle))))
    return [*dp, *(a * factor for a in axis)], [Where(near_pi, 1, 0)]


def _least_squares_system(m: int, n: int):
    """Symbols of J (m x n, row by row) and the m x m matrix J J^T."""
    J = sp.Matrix(m, n, sp.symbols(f"J0:{m * n}"))  # noqa: N806
    return J, J * J.T


@cache
def _damped_kernel(m: int, n: int) -> Kernel:
    """(J row by row, e, lambda^2) -> J^T (J J^T + lambda^2 I)^-1 e."""
    J, gram = _least_squares_system(m, n)  # noqa: N806
    e, lam2 = sp.symbols(f"e0:{m}"), sp.Symbol("lam2")
    steps, x = cholesky_solve(gram + lam2 * sp.eye(m), e)
    return Kernel([(J.T * sp.Matrix(x)).T], [*J, *e, lam2], steps)


@cache
def _null_kernel(m: int, n: int) -> Kernel:
    """(J row by row, v) -> (I - J^+ J) v = v - J^T (J J^T)^-1 J v."""
    J, gram = _least_squares_system(m, n)  # noqa: N806
    v = sp.Matrix(sp.symbols(f"v0:{n}"))
    steps, x = cholesky_solve(gram, J * v)
    return Kernel([(v - J.T * sp.Matrix(x)).T], [*J, *v], steps)


def _null_space_part(J: np.ndarray, v: np.ndarray) -> np.ndarray:  # noqa: N803
    """(I - J^+ J) v, with J^+ = J^T (J J^T)^-1 (least squares where J J^T is singular)."""
    try:
        return v - J.T @ np.linalg.solve(J @ J.T, J @ v)
    except np.linalg.LinAlgError:
        return v - np.linalg.pinv(J) @ (J @ v)


def _limits(arm):
    low, high, limited = [], [], []
    for joint in arm.dh.joints:
        lim = joint.limits
        limited.append(lim is not None)
        low.append(lim[0] if lim else -np.inf)
        high.append(lim[1] if lim else np.inf)
    revolute = np.array([k == "R" for k in arm.dh.kinds])
    return np.array(low), np.array(high), np.array(limited), revolute


_COMPILED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _compiled(arm, task: str) -> _Step:
    steps = _COMPILED.setdefault(arm, {})
    if task not in steps:
        steps[task] = _Step(arm, task)
    return steps[task]


@dataclass(frozen=True)
class TrackedPath:
    """What :func:`track_path` found: joints ``q`` (N, n), one row per target, and the
    iterations each target took."""

    q: np.ndarray
    iterations: np.ndarray


def track_path(arm, targets, q0, *, task: str = "planar", **options) -> TrackedPath:
    """:func:`solve_ik` along a path, each target started from the previous solution.

    ``targets`` is a sequence of poses (N, 4, 4), or of (x, y, psi) rows with
    ``task="planar"``; ``options`` go to :func:`solve_ik`. Warm starts keep consecutive
    solutions close (no jumps between branches) and take a few iterations per sample.
    Raises :class:`~robotlab.UnreachableError` at the first target that is not reached.

    >>> from robotlab import report_arm
    >>> arm = report_arm()
    >>> path = track_path(arm, [(5, 3, 0), (5, 3.1, 0)], q0=[0.5, 1, 1, 2.5, 0])
    >>> path.q.shape, bool(np.allclose(arm.fk(path.q)[:, :2, 3], [[5, 3], [5, 3.1]]))
    ((2, 5), True)
    """
    q = np.asarray(q0, dtype=float)
    solutions, iterations = [], []
    for index, target in enumerate(targets):
        result = solve_ik(arm, target, q0=q, task=task, **options)
        if not result:
            raise UnreachableError(f"target {index} of the path: {result.message}",
                                   mask=np.arange(len(targets)) == index)
        q = result.q
        solutions.append(q)
        iterations.append(result.iterations)
    return TrackedPath(np.array(solutions), np.array(iterations))
