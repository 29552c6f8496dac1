"""Inverse kinematics (*odwrotne zadanie kinematyki*): closed forms and a numerical solver.

- :func:`planar_2r_angles` / ``arm.ik_frame3``: the report's problem, frame 3 of a planar
  RRR chain at (x, y) with x3 at angle phi, by the law of cosines and atan2;
- ``arm.ik_tool``: the full planar arm, with the redundant joints (d4, theta5) chosen by the user;
- :func:`solve_ik`: damped least squares with joint limits and a null-space objective;
- :func:`half_angle_roots`: a cos(theta) + b sin(theta) = c solved symbolically by u = tan(theta/2),
  as the report does it.

>>> from robotlab import report_arm
>>> import numpy as np
>>> np.round(report_arm().ik_frame3(16, 0, 0), 12).tolist()  # the stretched arm
[0.0, 0.0, 0.0]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp

from .errors import UnreachableError

BOUNDARY_TOL = 1e-12  # relative slack at the annulus' edges, for rounding in the target


def wrap(angle):
    """Angles wrapped to (-pi, pi].

    >>> float(wrap(3 * np.pi / 2))
    -1.5707963267948966
    """
    angle = np.asarray(angle, dtype=float)
    out = np.mod(angle + np.pi, 2 * np.pi) - np.pi
    return np.where(out == -np.pi, np.pi, out)


def annulus_message(inner: float, outer: float, what: str = "frame 3") -> str:
    return (f"{what} reaches distances {inner:g} <= r <= {outer:g} from the base "
            f"(|L1 - L2| <= r <= L1 + L2)")


def planar_2r_angles(x, y, L1: float, L2: float, branch: int = 1):  # noqa: N803
    """theta1, theta2 that put the end of a planar 2R chain (links L1, L2) at (x, y).

    By the law of cosines, in its numerically stable half-angle form:
    tan(theta2 / 2) = sqrt(((L1 + L2)^2 - r^2) / (r^2 - (L1 - L2)^2)), the sign of theta2
    being ``branch``; then theta1 = atan2(y, x) - atan2(L2 sin theta2, L1 + L2 cos theta2).
    (The textbook form theta2 = atan2(+-sqrt(1 - k^2), k) loses all accuracy near the folded
    boundary, where k is within rounding of -1.) At the outer and inner boundaries both
    branches coincide; at the origin (reachable only when L1 = L2) theta1 is arbitrary and 0 is
    returned. Raises :class:`UnreachableError` naming the unreachable samples.
    """
    if branch not in (1, -1):
        raise ValueError(f"branch must be +1 or -1 (the sign of theta2), got {branch!r}")
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    if not (np.isfinite(x).all() and np.isfinite(y).all()):
        raise ValueError("IK targets must be finite numbers (got NaN or inf)")
    r = np.hypot(x, y)
    outer, inner = L1 + L2, abs(L1 - L2)
    slack = BOUNDARY_TOL * outer
    bad = (r > outer + slack) | (r < inner - slack)
    if bad.any():
        if x.ndim == 0:
            message = (f"target ({float(x):g}, {float(y):g}) is {float(r):.6g} from the base; "
                       + annulus_message(inner, outer))
        else:
            first = tuple(int(i) for i in np.argwhere(bad)[0])
            message = (f"{int(bad.sum())} of {bad.size} targets are unreachable (first at index "
                       f"{first}: {float(r[first]):.6g} from the base); "
                       + annulus_message(inner, outer) + "; see .mask")
        raise UnreachableError(message, mask=bad, distance=np.where(bad, r, np.nan))
    to_outer = np.clip((outer - r) * (outer + r), 0.0, None)
    to_inner = np.clip((r - inner) * (r + inner), 0.0, None)
    theta2 = branch * 2 * np.arctan2(np.sqrt(to_outer), np.sqrt(to_inner))
    theta2 = np.where(to_inner == 0, np.pi, theta2) + 0.0  # folded: +pi for both branches
    theta1 = np.arctan2(y, x) - np.arctan2(L2 * np.sin(theta2), L1 + L2 * np.cos(theta2))
    theta1 = np.where(r == 0, 0.0, theta1)
    return wrap(theta1), theta2


def planar_3r_ik(x, y, phi, L1: float, L2: float, branch: int = 1) -> np.ndarray:  # noqa: N803
    """[theta1, theta2, theta3] putting frame 3 at (x, y) with x3 at angle phi; shape (..., 3)."""
    theta1, theta2 = planar_2r_angles(x, y, L1, L2, branch)
    phi = np.asarray(phi, dtype=float)
    if not np.isfinite(phi).all():
        raise ValueError("IK targets must be finite numbers (got NaN or inf)")
    theta3 = wrap(phi - theta1 - theta2)
    return np.stack(np.broadcast_arrays(theta1, theta2, theta3), axis=-1)


def split_targets(x, y=None, phi=None):
    """Accept (x, y, phi) as three arrays, or one array of shape (..., 3)."""
    if y is None and phi is None:
        targets = np.asarray(x, dtype=float)
        if targets.shape[-1:] != (3,):
            raise ValueError("targets must have shape (..., 3) as (x, y, angle); "
                             f"got {targets.shape}")
        return targets[..., 0], targets[..., 1], targets[..., 2]
    if y is None or phi is None:
        raise ValueError("give x, y and the angle, or one array of targets of shape (..., 3)")
    return x, y, phi


# --- symbolic: the report's tangent half-angle substitution -------------------------------------


@dataclass(frozen=True)
class HalfAngleSolution:
    """a cos(theta) + b sin(theta) = c with u = tan(theta/2): the quadratic in u and its roots."""

    quadratic: sp.Expr        # (a + c) u^2 - 2 b u + (c - a), equal to 0
    u_roots: tuple[sp.Expr, sp.Expr]
    theta_roots: tuple[sp.Expr, sp.Expr]
    discriminant: sp.Expr     # a^2 + b^2 - c^2: real roots need it >= 0


def half_angle_roots(a, b, c, u: sp.Symbol | None = None) -> HalfAngleSolution:
    """Solve a cos(theta) + b sin(theta) = c by the tangent half-angle substitution.

    cos = (1 - u^2)/(1 + u^2), sin = 2u/(1 + u^2) turn the equation into
    (a + c) u^2 - 2 b u + (c - a) = 0, so u = (b +- sqrt(a^2 + b^2 - c^2)) / (a + c).

    >>> a, b, c = sp.symbols("a b c")
    >>> half_angle_roots(a, b, c).discriminant
    a**2 + b**2 - c**2
    """
    u = u if u is not None else sp.Symbol("u")
    substituted = a * (1 - u**2) / (1 + u**2) + b * 2 * u / (1 + u**2) - c
    quadratic = sp.expand(sp.cancel(-substituted * (1 + u**2)))
    poly = sp.Poly(quadratic, u)
    A, B, C = (poly.coeff_monomial(u**k) for k in (2, 1, 0))  # noqa: N806
    disc = sp.expand((B**2 - 4 * A * C) / 4)
    roots = tuple(sp.simplify((-B / 2 + sign * sp.sqrt(disc)) / A) for sign in (1, -1))
    return HalfAngleSolution(quadratic, roots, tuple(2 * sp.atan(r) for r in roots), disc)


# --- numerical: damped least squares -------------------------------------------------------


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


def pose_error(current: np.ndarray, target: np.ndarray) -> np.ndarray:
    """6-vector [dp; dtheta] from the current to the target pose (base frame)."""
    dp = target[:3, 3] - current[:3, 3]
    R = target[:3, :3] @ current[:3, :3].T  # noqa: N806
    angle = np.arccos(np.clip((np.trace(R) - 1) / 2, -1.0, 1.0))
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-9:
        dtheta = axis / 2
    elif np.pi - angle < 1e-6:
        w, v = np.linalg.eigh((R + R.T) / 2)
        dtheta = v[:, np.argmax(w)] * angle
    else:
        dtheta = axis * angle / (2 * np.sin(angle))
    return np.concatenate([dp, dtheta])


def planar_error(current: np.ndarray, target: np.ndarray) -> np.ndarray:
    """[dx, dy, dpsi] from the current to the target pose of a planar arm (cheap form of
    ``pose_error(...)[[0, 1, 5]]`` when both rotations are about z)."""
    dpsi = math.atan2(target[1, 0] * current[0, 0] - target[0, 0] * current[1, 0],
                      target[0, 0] * current[0, 0] + target[1, 0] * current[1, 0])
    return np.array([target[0, 3] - current[0, 3], target[1, 3] - current[1, 3], dpsi])


def planar_angle(T) -> np.ndarray:  # noqa: N803
    """The angle of the x axis in the XY plane of poses T (..., 4, 4): atan2(r21, r11).
    The inverse of :func:`planar_target`'s angle.

    >>> float(planar_angle(planar_target(1.0, 2.0, 0.5)))
    0.5
    """
    T = np.asarray(T, dtype=float)  # noqa: N806
    return np.arctan2(T[..., 1, 0], T[..., 0, 0])


def planar_target(x, y, psi) -> np.ndarray:
    """Poses (..., 4, 4) at (x, y, 0) with the x axis at angle psi in the XY plane.

    >>> planar_target(1.0, 2.0, 0.0)[:2, 3].tolist()
    [1.0, 2.0]
    """
    x, y, psi = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x, y, psi)))
    c, s = np.cos(psi), np.sin(psi)
    target = np.zeros((*x.shape, 4, 4))
    target[..., 0, 0], target[..., 0, 1], target[..., 1, 0], target[..., 1, 1] = c, -s, s, c
    target[..., 2, 2], target[..., 3, 3] = 1.0, 1.0
    target[..., 0, 3], target[..., 1, 3] = x, y
    return target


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
    target = np.asarray(target, dtype=float)
    if target.shape == (3,) and task == "planar":
        target = planar_target(*target)
    if target.shape != (4, 4) or not np.isfinite(target).all():
        raise ValueError(f"target must be a finite 4x4 pose (or (x, y, psi) for task='planar'); "
                         f"got shape {target.shape}")
    rows = TASK_ROWS[task]
    if task == "planar":
        def task_error(q):
            return planar_error(arm.fk(q), target)
    else:
        def task_error(q):
            return pose_error(arm.fk(q), target)[rows]
    identity_task = np.eye(len(rows))
    low, high, limited, revolute = _limits(arm)
    finite_low, finite_high = np.where(limited, low, 0.0), np.where(limited, high, 1.0)
    mid, span = (finite_low + finite_high) / 2, finite_high - finite_low
    q = _project(np.zeros(arm.n) if q0 is None else np.array(q0, dtype=float), low, high,
                 limited, revolute)
    e = task_error(q)
    error, lam = float(np.linalg.norm(e)), damping
    for iteration in range(max_iter):
        if error < tol:
            return IKResult(q, True, iteration, error,
                            f"converged in {iteration} iterations (error {error:.1e})")
        J = arm.jacobian(q)[rows]  # noqa: N806
        free = np.ones(arm.n)
        for _ in range(arm.n):  # joints at a limit that the step would push further: frozen
            Jf = J * free  # noqa: N806
            step = Jf.T @ np.linalg.solve(Jf @ Jf.T + lam**2 * identity_task, e)
            blocked = limited & (free > 0) & (((q >= high - 1e-12) & (step > 0))
                                              | ((q <= low + 1e-12) & (step < 0)))
            if not blocked.any():
                break
            free[blocked] = 0.0
        candidates = [step]
        if error > NULL_SPACE_UNTIL:
            grad_h = np.where(limited, -(q - mid) / span, 0.0) * free
            null = _null_space_part(Jf, grad_h)
            candidates.insert(0, step + null_gain * null)
        for candidate in candidates:
            trial = _project(q + candidate, low, high, limited, revolute)
            e_trial = task_error(trial)
            error_trial = float(np.linalg.norm(e_trial))
            if error_trial < error:
                q, e, error, lam = trial, e_trial, error_trial, max(lam / 3, 1e-6)
                break
        else:
            lam = min(lam * 3, 1e3)
    at_limit = [str(v) for v, value, lo, hi, lim in zip(arm.variables, q, low, high, limited,
                                                         strict=True)
                if lim and (np.isclose(value, lo) or np.isclose(value, hi))]
    why = f"; at a joint limit: {', '.join(at_limit)}" if at_limit else ""
    return IKResult(q, False, max_iter, error,
                    f"did not converge: error {error:.2e} after {max_iter} iterations "
                    f"(target out of reach, or blocked by joint limits{why})")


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


def _project(q, low, high, limited, revolute):
    q = np.where(revolute & ~limited, wrap(q), q)
    return np.clip(q, low, high)
