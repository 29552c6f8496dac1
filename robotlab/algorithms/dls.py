"""Numerical inverse kinematics: damped least squares for any arm, and a path tracker.

:func:`solve_ik` needs no closed form: it iterates on the task error with the arm's Jacobian,
keeps the joints within their limits and uses the spare degrees of freedom for a secondary
objective. Its iterations are code generated from the arm's symbolic chain (compiled on the
first call for an arm and task: about 0.3 s for the report's arm), so one target costs about
as much as Robotics Toolbox's compiled solver. :func:`track_path` runs it along a path, each
target warm-started from the last.

>>> from robotlab import report_arm
>>> result = solve_ik(report_arm(), (5, 3, 0.4), task="planar")
>>> result.converged
True
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass
from functools import cache, cached_property

import numpy as np
import sympy as sp

from robotlab.core.codegen import MATH_NAMES, Kernel, Where, Wrap, clip, ldl_solve
from robotlab.core.errors import UnreachableError
from robotlab.core.poses import planar_target, pose_error, require_rigid
from robotlab.core.validation import broadcast_numbers, plain_row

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
    adapts (Levenberg-Marquardt): divided by 3 after a step that lowers the error, multiplied
    by 3 and the step retried otherwise. Joint limits of the DH table are enforced by projection;
    unlimited revolute joints wrap. The null-space objective h pulls limited joints towards
    the middle of their range while the error is above 1e-6; the last steps are pure DLS.

    >>> from robotlab import report_arm
    >>> result = solve_ik(report_arm(), (5, 3, 0.4), task="planar")
    >>> result.converged, bool(abs(report_arm().fk(result.q)[0, 3] - 5) < 1e-9)
    (True, True)
    """
    if task not in TASK_ROWS:
        raise ValueError(f"task must be one of {sorted(TASK_ROWS)}, got {task!r}")
    planar = plain_row(target, 3) if task == "planar" else None
    if planar is not None:  # one (x, y, psi) of plain numbers: no array
        x, y, psi = planar
        c, s = math.cos(psi), math.sin(psi)
        entries, target = [c, -s, 0.0, x, s, c, 0.0, y, 0.0, 0.0, 1.0, 0.0], None
    else:
        (target,) = broadcast_numbers(target=target)
        if target.shape == (3,) and task == "planar":
            target = planar_target(*target)
        if target.shape != (4, 4):
            raise ValueError(f"target must be a 4x4 pose (or (x, y, psi) for task='planar'); "
                             f"got shape {target.shape}")
        require_rigid(target, "target")
        entries = target[:3].ravel().tolist()
    for name, value in (("damping", damping), ("null_gain", null_gain), ("tol", tol)):
        if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
            raise ValueError(f"{name} must be a finite number >= 0; got {value!r}")
    if not isinstance(max_iter, int) or max_iter < 0:
        raise ValueError(f"max_iter must be a whole number >= 0; got {max_iter!r}")
    q = [0.0] * arm.n if q0 is None else plain_row(q0, arm.n)
    if q is None:
        (q,) = broadcast_numbers(q0=q0)
        if q.shape != (arm.n,):
            names = ", ".join(map(str, arm.variables))
            raise ValueError(f"q0 must be one start posture, {arm.n} joints ({names}); got "
                             f"shape {q.shape}")
        q = q.tolist()
    step = _compiled(arm, task)
    target_values = [entries[k] for k in step.target_entries]
    q, iterations, error, converged = step.iterate(target_values, target, q, damping, null_gain,
                                                   tol, max_iter)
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

    The step is one generated function (:attr:`fused`): from joint values it gives the
    projected joints q (limits, wrapping), the task error's norm, the damped step and the
    null-space part of the limits' gradient as the next candidates, and whether a joint at a
    limit blocks the step, all from the symbolic FK and Jacobian with common subexpressions
    shared and the m x m solves (m task rows) as unrolled LDL^T factorizations. The
    iterations themselves are generated too (:attr:`loop`, the step pasted in): they run on
    Python floats, no call and no array per iteration. Where that step does not apply (a
    joint blocked at a limit, a zero pivot, a rotation error near a half turn) an iteration
    takes the general step, as the numpy loop did: :attr:`evaluate` (e and J),
    :attr:`damped` and :attr:`null` (the solves for any J), numpy as the last resort.
    """

    def __init__(self, arm, task: str):
        rows = TASK_ROWS[task]
        self.arm, self.rows, self.m, self.n = arm, rows, len(rows), arm.n
        current, target = arm.fk_symbolic(), sp.Matrix(4, 4, sp.symbols("T0:16"))
        if task == "planar":
            errors, flags = _planar_error(current, target), []
        else:
            errors, flags = _pose_error(current, target, rotation=task == "pose")
        used = set().union(*(e.free_symbols for e in errors))
        self.target_entries = [k for k in range(12) if target[k] in used]  # row by row
        self.target_symbols = [target[k] for k in self.target_entries]
        self.errors, self.flags = errors, flags
        self.jacobian = arm._jacobian_of(arm._chain)[rows, :]
        self.low, self.high, self.limited, revolute = _limits(arm)
        self.wraps = [bool(r and not lim) for r, lim in zip(revolute, self.limited, strict=True)]
        self.bounds = [(float(lo), float(hi)) for lo, hi in zip(self.low, self.high, strict=True)]
        self.limited_joints = [j for j in range(arm.n) if self.limited[j]]
        self.middle = {j: (float(self.low[j]) + float(self.high[j])) / 2
                       for j in self.limited_joints}
        self.span = {j: float(self.high[j]) - float(self.low[j]) for j in self.limited_joints}

    # --- the fused step ----------------------------------------------------------------------
    def _fused_kernel(self, with_null: bool) -> Kernel:
        """(joints before projection, target entries, lambda^2, null gain k) -> the projected
        joints q, |e|, a flag (1: the general step applies), the next candidates q + (dq + k
        dq_null) and q + dq (the first equal to the second without ``with_null``), the
        near-half-turn flag (pose task). dq = J^T (J J^T + lambda^2 I)^-1 e is the damped
        step, dq_null = (I - J^+ J) grad h the null-space part."""
        arm, m, n = self.arm, self.m, self.n
        raw, lam2, gain = arm.variables, sp.Symbol("lam2"), sp.Symbol("gain")
        q = [sp.Dummy(f"q{j}") for j in range(n)]
        projected = []
        for value, wraps, (low, high) in zip(raw, self.wraps, self.bounds, strict=True):
            if wraps:  # wrapped only when outside (-pi, pi]: a projected q projects to itself
                value = Where((value > -sp.pi) & (value <= sp.pi), value, Wrap(value))
            projected.append(clip(value, low, high) if math.isfinite(low + high) else value)
        at_q = dict(zip(arm.variables, q, strict=True))
        e = [sp.Dummy(f"e{i}") for i in range(m)]
        flags = [sp.Dummy("flag") for _ in self.flags]
        entries = [v.xreplace(at_q) for v in self.jacobian]
        J = sp.Matrix(m, n, [v if v.is_number else sp.Dummy(f"J{k}")  # noqa: N806
                             for k, v in enumerate(entries)])
        defined = [(s, v) for s, v in zip(J, entries, strict=True) if not s.is_number]
        error = sp.Dummy("error")
        steps = [(tuple(q), tuple(projected)),
                 ((*e, *flags, *(s for s, _ in defined)),
                  (*(v.xreplace(at_q) for v in [*self.errors, *self.flags]),
                   *(v for _, v in defined))),
                 (error, sp.sqrt(sum(v**2 for v in e)))]
        gram = J * J.T
        G = sp.zeros(m, m)  # noqa: N806
        for a in range(m):
            for b in range(a, m):
                value = sp.expand(gram[a, b])
                G[a, b] = G[b, a] = value if value.is_number else sp.Dummy(f"G{a}{b}")
                if not value.is_number:
                    steps.append((G[a, b], value))
        solve, x = ldl_solve(G + lam2 * sp.eye(m), e)
        steps += solve
        dq = [sp.Dummy(f"dq{j}") for j in range(n)]
        steps.append((tuple(dq), tuple(J.T * sp.Matrix(x))))
        plain = [a + b for a, b in zip(q, dq, strict=True)]
        if with_null:
            v = sp.Matrix([-(q[j] - self.middle[j]) / self.span[j] if j in self.middle else 0
                           for j in range(n)])
            solve, x = ldl_solve(G, J * v)
            combined = [sp.Dummy(f"c{j}") for j in range(n)]  # dq + k dq_null, then q + it
            steps += [*solve, (tuple(combined),
                               tuple(d + gain * w for d, w in zip(dq, v - J.T * sp.Matrix(x),
                                                                  strict=True)))]
            first = [a + c for a, c in zip(q, combined, strict=True)]
        else:
            first = plain
        blocked = sum(Where(((q[j] >= high - 1e-12) & (dq[j] > 0))
                            | ((q[j] <= low + 1e-12) & (dq[j] < 0)), 1, 0)
                      for j, (low, high) in enumerate(self.bounds) if j in self.middle)
        return arm._kernel([sp.Matrix([[*q, error, blocked, *first, *plain, *flags]])],
                           [*self.target_symbols, lam2, gain], steps)

    @cached_property
    def fused_kernels(self) -> tuple[Kernel, Kernel]:
        """The fused step without the null-space part (the last iterations) and with it
        (while the error is above 1e-6), indexed by ``with_null`` (the same for an arm without
        joint limits, whose null-space objective is zero)."""
        plain = self._fused_kernel(with_null=False)
        return plain, self._fused_kernel(with_null=True) if self.middle else plain

    @cached_property
    def fused(self) -> tuple:
        """The fused steps' generated functions, indexed by ``with_null``."""
        return tuple(kernel.single for kernel in self.fused_kernels)

    @cached_property
    def loop(self):
        """The iterations of :meth:`iterate` as one generated function, the fused step pasted
        in (no call per iteration): ``loop(*raw, *target, lam, gain, tol, max_iter, it)`` gives
        (code, it, lam, |e|, *q). Code 0: converged; 3: max_iter reached; 1: this iteration at
        q needs the general step; 2: the same at the projection of ``raw``."""
        n, flags = self.n, bool(self.flags)
        q, c, p = ([f"{name}{j}" for j in range(n)] for name in "qcp")
        current = [*q, "err", "blk", *c, *p]
        trial = [f"o_{v}" for v in current] + (["o_near"] if flags else [])
        arguments = [f"T{k}" for k in range(len(self.target_entries))]

        def state(code, it="it", error="err", joints=q) -> str:
            return f"({code}, {it}, lam, {error}, {', '.join(joints)})"

        def evaluate(with_null: bool, raw, fail, indent) -> list[str]:
            kernel = self.fused_kernels[with_null]
            pasted = kernel.inline([*raw, *arguments, "lam2", "gain"], trial, indent + "    ")
            lines = [f"{indent}try:", *pasted, f"{indent}except (ZeroDivisionError, ValueError):",
                     f"{indent}    return {fail}"]
            if flags:  # a rotation error near a half turn: numpy's eigenvector
                lines += [f"{indent}if o_near:", f"{indent}    return {fail}"]
            return lines

        def accept(indent) -> list[str]:
            return [f"{indent}{v} = o_{v}" for v in current]

        def attempt(with_null: bool, raw) -> list[str]:
            return [*evaluate(with_null, raw, state(1), "            "),
                    "            if o_err < err:", *accept("                "),
                    "                lam = lam_next", "                it += 1",
                    "                continue"]

        until = repr(NULL_SPACE_UNTIL)
        raw = [f"u{j}" for j in range(n)]
        lines = [f"def loop({', '.join([*raw, *arguments])}, lam, gain, tol, max_iter, it):",
                 "    lam2 = lam * lam",
                 *evaluate(True, raw, state(2, error="0.0", joints=raw), "    "), *accept("    "),
                 "    while it < max_iter:",
                 "        if err < tol:", f"            return {state(0)}",
                 "        if blk:", f"            return {state(1)}",
                 "        lam_next = max(lam / 3, 1e-6)", "        lam2 = lam_next * lam_next",
                 f"        if err > {until}:", *attempt(True, c), *attempt(True, p),
                 "        else:", *attempt(False, p),
                 "        lam = min(lam * 3, 1e3)", "        lam2 = lam * lam", "        it += 1",
                 f"        if err > {until}:", *evaluate(True, q, state(1), "            "),
                 "        else:", *evaluate(False, q, state(1), "            "),
                 *accept("        "),
                 f"    return {state(3)}"]
        scope = dict(MATH_NAMES)
        exec(compile("\n".join(lines), f"<robotlab solve_ik loop of {self.arm.name}>", "exec"),
             scope)
        return scope["loop"]

    # --- the general step, compiled when first needed ------------------------------------------
    @cached_property
    def evaluate(self):
        """(q, target entries) -> e, J (row by row), the near-half-turn flag."""
        return self.arm._kernel([sp.Matrix([[*self.errors, *self.jacobian, *self.flags]])],
                                self.target_symbols).single

    @cached_property
    def damped(self):
        """(J, e, lambda^2) -> J^T (J J^T + lambda^2 I)^-1 e."""
        return _damped_kernel(self.m, self.n).single

    @cached_property
    def null(self):
        """(J, v) -> (I - J^+ J) v."""
        return _null_kernel(self.m, self.n).single

    def state(self, raw: list[float], target_values: list[float], target: np.ndarray | None,
              lam2: float, gain: float, with_null: bool) -> list:
        """The fused step's outputs at the projection of ``raw``: [q, |e|, general, first
        candidate, second candidate, ...]; general is 1 where the general step must be taken
        (a solve that failed, a rotation near a half turn: its e is numpy's)."""
        try:
            out = self.fused[with_null](*raw, *target_values, lam2, gain)
        except (ValueError, ZeroDivisionError):  # a solve not positive definite
            return self.general_state(self.project(raw), target_values, target)
        if self.flags and out[-1]:  # a rotation error near a half turn: numpy's eigenvector
            return self.general_state(out[:self.n], target_values, target)
        return out

    def general_state(self, q: list[float], target_values: list[float],
                      target: np.ndarray | None) -> list:
        """:meth:`state`'s layout at q from the general evaluation, marked general."""
        error, _, _ = self.error_and_jacobian(q, target_values, target)
        return [*q, error, 1, *[0.0] * (2 * self.n)]

    def error_and_jacobian(self, q: list[float], target_values: list[float],
                           target: np.ndarray) -> tuple[float, list[float], list[float]]:
        """The task error's norm, the error e and the Jacobian's task rows (row by row) at q."""
        m = self.m
        values = self.evaluate(*q, *target_values)
        e = values[:m]
        if self.flags and values[-1]:
            e = pose_error(self.arm.fk(np.array(q)), target)[self.rows].tolist()
        return math.sqrt(sum(v * v for v in e)), e, values[m:m + m * self.n]

    def project(self, q: list[float]) -> list[float]:
        """Unlimited revolute joints wrapped to (-pi, pi], every joint clipped to its limits
        (as the fused step's projection)."""
        out = []
        for value, wraps, (low, high) in zip(q, self.wraps, self.bounds, strict=True):
            if wraps and not -math.pi < value <= math.pi:
                value = math.pi - (math.pi - value) % math.tau
            out.append(min(max(value, low), high))
        return out

    def blocked(self, q: list[float], step: list[float], free: list[float]) -> list[int]:
        """Free limited joints at a limit that ``step`` pushes further."""
        return [j for j in self.limited_joints if free[j] > 0 and (
            (q[j] >= self.bounds[j][1] - 1e-12 and step[j] > 0)
            or (q[j] <= self.bounds[j][0] + 1e-12 and step[j] < 0))]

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

    def general_step(self, q, J, e, lam: float, error: float):  # noqa: N803
        """The damped step with joints at a limit frozen, and the null-space part (or None)."""
        free = [1.0] * self.n
        for _ in range(self.n):  # joints at a limit that the step would push further: frozen
            step, Jf = self.least_squares(J, free, e, lam * lam)  # noqa: N806
            blocked = self.blocked(q, step, free)
            if not blocked:
                break
            for j in blocked:
                free[j] = 0.0
        if error <= NULL_SPACE_UNTIL:
            return step, None
        grad_h = [0.0] * self.n
        for j in self.limited_joints:
            grad_h[j] = -(q[j] - self.middle[j]) / self.span[j] * free[j]
        if not any(grad_h):
            return step, None
        try:
            return step, self.null(*Jf, *grad_h)
        except (ValueError, ZeroDivisionError):  # singular: LU, else least squares
            return step, _null_space_part(np.array(Jf).reshape(self.m, self.n),
                                          np.array(grad_h)).tolist()

    def candidates(self, out: list, target_values: list[float], target: np.ndarray | None,
                   lam: float, gain: float) -> list[list[float]]:
        """The general step's candidates at the state ``out``: q + (dq + k dq_null) while
        the error is above 1e-6 and dq_null is not zero, then q + dq."""
        n = self.n
        q, error = out[:n], out[n]
        _, e, J = self.error_and_jacobian(q, target_values, target)  # noqa: N806
        step, null = self.general_step(q, J, e, lam, error)
        plain = [a + s for a, s in zip(q, step, strict=True)]
        if null is None:
            return [plain]
        return [[a + (s + gain * v) for a, s, v in zip(q, step, null, strict=True)], plain]

    def iterate(self, target_values: list[float], target: np.ndarray | None, q: list[float],
                damping: float, null_gain: float, tol: float,
                max_iter: int) -> tuple[list[float], int, float, bool]:
        """Damped least squares from q towards the target (its entries ``target_values`` in
        the order of :attr:`target_entries`; the 4x4 ``target`` for a pose task): the joints,
        the iterations taken, the final error and whether it fell below ``tol``. The
        generated :attr:`loop` runs the iterations; one it hands back takes the general
        step here."""
        n, loop = self.n, self.loop
        raw, lam, iteration = q, damping, 0
        while True:
            code, iteration, lam, error, *q = loop(*raw, *target_values, lam, null_gain, tol,
                                                   max_iter, iteration)
            if code == 0:
                return q, iteration, error, True
            if code == 3:
                return q, max_iter, error, False
            out = self.general_state(self.project(raw) if code == 2 else q, target_values,
                                     target)
            q, error = out[:n], out[n]
            if iteration >= max_iter:
                return q, max_iter, error, False
            if error < tol:
                return q, iteration, error, True
            lam_next = max(lam / 3, 1e-6)
            for candidate in self.candidates(out, target_values, target, lam, null_gain):
                trial = self.state(candidate, target_values, target, lam_next * lam_next,
                                   null_gain, error > NULL_SPACE_UNTIL)
                if trial[n] < error:
                    raw, lam = trial[:n], lam_next
                    break
            else:  # the step at q again, with more damping
                raw, lam = q, min(lam * 3, 1e3)
            iteration += 1



def _planar_error(current: sp.Matrix, target: sp.Matrix) -> list[sp.Expr]:
    """[dx, dy, dpsi] of :func:`robotlab.core.poses.planar_error`, in sympy."""
    dpsi = sp.atan2(target[1, 0] * current[0, 0] - target[0, 0] * current[1, 0],
                    target[0, 0] * current[0, 0] + target[1, 0] * current[1, 0])
    return [target[0, 3] - current[0, 3], target[1, 3] - current[1, 3], dpsi]


def _pose_error(current: sp.Matrix, target: sp.Matrix,
                rotation: bool) -> tuple[list[sp.Expr], list[sp.Expr]]:
    """[dp; dtheta] of :func:`robotlab.core.poses.pose_error` in sympy (only dp unless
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
    steps, x = ldl_solve(gram + lam2 * sp.eye(m), e)
    return Kernel([(J.T * sp.Matrix(x)).T], [*J, *e, lam2], steps)


@cache
def _null_kernel(m: int, n: int) -> Kernel:
    """(J row by row, v) -> (I - J^+ J) v = v - J^T (J J^T)^-1 J v."""
    J, gram = _least_squares_system(m, n)  # noqa: N806
    v = sp.Matrix(sp.symbols(f"v0:{n}"))
    steps, x = ldl_solve(gram, J * v)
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
