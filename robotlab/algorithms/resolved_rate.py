"""Resolved-rate motion: the tool moved along a Cartesian straight line by joint steps.

The planar task of the report's arm has three coordinates x = (x, y, psi) and the arm five
joints, so J = dx/dq is 3 x 5. Each step asks for the small task displacement dx that
brings the tool from where it is to the line's next point (the step along the line plus
the error left by the last step) and takes the damped-least-squares joint step
[Nakamura & Hanafusa], [Wampler]

    dq = J^T (J J^T + lambda^2 I)^-1 dx  +  (I - J^+ J) k grad h,

the second term moving the arm in the null space of J (the tool stands still) to raise a
secondary objective h: here the slide d4 kept near the middle of its stroke,
h(q) = -sum_i (q_i - mid_i)^2 / (2 span_i) over the joints with limits.
:func:`robotlab.algorithms.dls.solve_ik` iterates the same step to convergence at one target;
here one step per sample is the whole motion.

>>> import robotlab as rl
>>> arm = rl.report_arm()
>>> q0 = rl.ik_tool_auto(arm, 14.0, -4.0, 0.0)
>>> motion = follow_line(arm, (14.0, -4.0, 0.0), (8.0, 8.0, 0.5), q0, steps=400)
>>> bool(motion.deviation().max() < 1e-3), motion.q.shape
(True, (401, 5))
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from robotlab.core.poses import planar_angle, planar_error, planar_target
from robotlab.core.validation import broadcast_numbers

from .dls import TASK_ROWS
from .trajectory import CUBIC, Profile

PLANAR_ROWS = TASK_ROWS["planar"]  # x, y and the rotation about z of the geometric Jacobian


def dls_step(J: np.ndarray, dx: np.ndarray, damping: float) -> np.ndarray:  # noqa: N803
    """The joint step minimising |J dq - dx|^2 + damping^2 |dq|^2: J^T (J J^T + l^2 I)^-1 dx.

    >>> J = np.array([[1.0, 1.0]])  # one task coordinate, two joints
    >>> dls_step(J, np.array([2.0]), 0.0).tolist()  # the least-norm step, shared equally
    [1.0, 1.0]
    """
    square = J @ J.T + damping**2 * np.eye(J.shape[0])
    return J.T @ np.linalg.solve(square, dx)


def null_space_projector(J: np.ndarray) -> np.ndarray:  # noqa: N803
    """I - J^+ J with J^+ = J^T (J J^T)^-1 (J of full row rank): J times it is zero.

    >>> P = null_space_projector(np.array([[1.0, 1.0]]))
    >>> P.tolist()  # the null space of [1 1] is the direction (1, -1)
    [[0.5, -0.5], [-0.5, 0.5]]
    """
    return np.eye(J.shape[1]) - J.T @ np.linalg.solve(J @ J.T, J)


def line_targets(start, end, steps: int, profile: Profile = CUBIC) -> np.ndarray:
    """Planar poses (x, y, psi) from ``start`` to ``end`` on a straight line, ``steps`` + 1 of
    them, spaced in time by ``profile`` (rest to rest: slow near the ends).

    >>> line_targets((0, 0, 0), (2, 0, 1), 2).tolist()
    [[0.0, 0.0, 0.0], [1.0, 0.0, 0.5], [2.0, 0.0, 1.0]]
    """
    (start,), (end,) = broadcast_numbers(start=start), broadcast_numbers(end=end)
    if start.shape != (3,) or end.shape != (3,):
        raise ValueError(f"start and end must be planar poses (x, y, psi); got shapes "
                         f"{start.shape} and {end.shape}")
    if not isinstance(steps, int) or steps < 1:
        raise ValueError(f"steps must be a whole number >= 1; got {steps!r}")
    s, _, _ = profile(np.linspace(0.0, 1.0, steps + 1))
    return start + s[:, None] * (end - start)


def distance_from_line(points, start, end) -> np.ndarray:
    """Distance of each point (N, >=2) from the straight line through ``start`` and ``end``
    (their first two coordinates).

    >>> distance_from_line([[0, 3], [5, -1]], (0, 0), (2, 0)).tolist()
    [3.0, 1.0]
    """
    points = np.asarray(points, dtype=float)[:, :2]
    start, end = (np.asarray(p, dtype=float)[:2] for p in (start, end))
    direction = (end - start) / np.linalg.norm(end - start)
    offset = points - start
    return np.abs(offset[:, 0] * direction[1] - offset[:, 1] * direction[0])


@dataclass(frozen=True)
class RateMotion:
    """A resolved-rate motion: at the times ``t`` (N,), the ``targets`` (N, 3) asked for, the
    joints ``q`` (N, n) and the tool's planar pose ``tool`` (N, 3) that forward kinematics
    gives for them."""

    t: np.ndarray
    targets: np.ndarray
    q: np.ndarray
    tool: np.ndarray

    def deviation(self) -> np.ndarray:
        """Distance of the tool from the straight line through the first and last target, at
        every sample (length units)."""
        return distance_from_line(self.tool, self.targets[0], self.targets[-1])

    def error(self) -> np.ndarray:
        """Position error |tool - target| at every sample (length units)."""
        return np.linalg.norm(self.tool[:, :2] - self.targets[:, :2], axis=1)


def _free_mask(arm, free) -> np.ndarray:
    mask = np.zeros(arm.n, dtype=bool)
    if free is None:
        mask[:] = True
        return mask
    indices = np.asarray(free, dtype=int)
    if indices.ndim != 1 or np.any((indices < 0) | (indices >= arm.n)):
        raise ValueError(f"free must list joint indices 0..{arm.n - 1}; got {free!r}")
    mask[indices] = True
    return mask


def _mid_stroke_gradient(arm) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    limited = np.array([joint.limits is not None for joint in arm.dh.joints])
    low = np.array([joint.limits[0] if joint.limits else 0.0 for joint in arm.dh.joints])
    high = np.array([joint.limits[1] if joint.limits else 1.0 for joint in arm.dh.joints])
    return limited, (low + high) / 2, high - low


def follow_line(arm, start, end, q0, *, duration: float = 10.0, steps: int = 400,
                damping: float = 0.01, null_gain: float = 0.0,
                free: Sequence[int] | None = None, profile: Profile = CUBIC) -> RateMotion:
    """Move the tool of a planar arm on the straight line from pose ``start`` to ``end``
    ((x, y, psi) each) in ``duration`` seconds: ``steps`` damped-least-squares steps from
    the posture ``q0``, timed by ``profile``.

    ``null_gain`` k > 0 adds the null-space step (I - J^+ J) k dt grad h, which pulls the
    joints with limits towards mid-stroke without moving the tool. grad h = -(q - mid) / span
    is a pure number, so k is in joint units per second (m/s for the slide), and a joint
    pulled alone would relax with the time constant span / k (the tool's own motion and the
    projector make the real relaxation slower). ``free`` lists the joints allowed to move
    (the others keep their value in ``q0``). Joint limits are not enforced: the motion shows
    where the joints go (:func:`robotlab.algorithms.dls.solve_ik` is a solver that respects them).
    """
    for name, value in (("duration", duration), ("damping", damping),
                        ("null_gain", null_gain)):
        if not (isinstance(value, int | float) and np.isfinite(value) and value >= 0):
            raise ValueError(f"{name} must be a finite number >= 0; got {value!r}")
    (q,) = broadcast_numbers(q0=q0)
    if q.shape != (arm.n,):
        raise ValueError(f"q0 must be one posture of {arm.n} joints; got shape {q.shape}")
    targets = line_targets(start, end, steps, profile)
    dt = duration / steps
    mask = _free_mask(arm, free)
    limited, mid, span = _mid_stroke_gradient(arm)
    path = [q.copy()]
    for target in targets[1:]:
        J = arm.jacobian(q)[PLANAR_ROWS] * mask  # noqa: N806  locked joints: zero columns
        dx = planar_error(arm.fk(q), planar_target(*target))
        dq = dls_step(J, dx, damping)
        if null_gain > 0:  # in the null space of the free joints' columns
            grad_h = np.where(limited, -(q - mid) / span, 0.0)
            dq[mask] += null_gain * dt * null_space_projector(J[:, mask]) @ grad_h[mask]
        q = q + dq
        path.append(q.copy())
    Q = np.array(path)  # noqa: N806
    T = arm.fk(Q)  # noqa: N806
    return RateMotion(np.linspace(0.0, duration, steps + 1), targets, Q,
                      np.c_[T[:, :2, 3], planar_angle(T)])


def joint_interpolation(q_start, q_end, steps: int, profile: Profile = CUBIC) -> np.ndarray:
    """Joint values moving every joint at once from ``q_start`` to ``q_end`` on the same
    ``profile`` (a joint-space straight line), ``steps`` + 1 postures.

    >>> joint_interpolation([0.0, 0.0], [1.0, 2.0], 2, profile=Profile("linear")).tolist()
    [[0.0, 0.0], [0.5, 1.0], [1.0, 2.0]]
    """
    (q_start,), (q_end,) = broadcast_numbers(q_start=q_start), broadcast_numbers(q_end=q_end)
    if q_start.shape != q_end.shape or q_start.ndim != 1:
        raise ValueError(f"q_start and q_end must be two postures of the same joints; got "
                         f"shapes {q_start.shape} and {q_end.shape}")
    s, _, _ = profile(np.linspace(0.0, 1.0, steps + 1))
    return q_start + s[:, None] * (q_end - q_start)
