"""Numeric poses: wrapped angles, planar poses and their angle, errors between two poses.

>>> T = planar_target(1.0, 2.0, 0.5)
>>> T[:2, 3].tolist(), float(planar_angle(T))
([1.0, 2.0], 0.5)
"""

from __future__ import annotations

import math

import numpy as np


def wrap(angle):
    """Angles wrapped to (-pi, pi].

    >>> float(wrap(3 * np.pi / 2))
    -1.5707963267948966
    """
    angle = np.asarray(angle, dtype=float)
    out = np.mod(angle + np.pi, 2 * np.pi) - np.pi
    return np.where(out == -np.pi, np.pi, out)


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


def planar_angle(T) -> np.ndarray:  # noqa: N803
    """The angle of the x axis in the XY plane of poses T (..., 4, 4): atan2(r21, r11).
    The inverse of :func:`planar_target`'s angle.

    >>> float(planar_angle(planar_target(1.0, 2.0, 0.5)))
    0.5
    """
    T = np.asarray(T, dtype=float)  # noqa: N806
    return np.arctan2(T[..., 1, 0], T[..., 0, 0])


def pose_error(current: np.ndarray, target: np.ndarray) -> np.ndarray:
    """6-vector [dp; dtheta] from the current to the target pose (base frame).

    >>> pose_error(np.eye(4), planar_target(1.0, 0.0, 0.5)).round(6).tolist()
    [1.0, 0.0, 0.0, 0.0, 0.0, 0.5]
    """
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
    ``pose_error(...)[[0, 1, 5]]`` when both rotations are about z).

    >>> planar_error(np.eye(4), planar_target(1.0, 0.0, 0.5)).tolist()
    [1.0, 0.0, 0.5]
    """
    dpsi = math.atan2(target[1, 0] * current[0, 0] - target[0, 0] * current[1, 0],
                      target[0, 0] * current[0, 0] + target[1, 0] * current[1, 0])
    return np.array([target[0, 3] - current[0, 3], target[1, 3] - current[1, 3], dpsi])


RIGID_TOL = 1e-6


def require_rigid(T: np.ndarray, name: str) -> None:  # noqa: N803
    """Raise ValueError unless the 4x4 ``T`` is a rigid transform: a rotation (R^T R = I,
    det R = +1, to 1e-6) and a last row [0, 0, 0, 1].

    >>> require_rigid(np.diag([5.0, 5.0, 1.0, 1.0]), "target")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ValueError: target is not a rigid transform: ... not orthonormal (R^T R - I up to 24); ...
    """
    R = T[:3, :3]  # noqa: N806
    deviation = float(np.abs(R.T @ R - np.eye(3)).max())
    if deviation > RIGID_TOL:
        why = f"its rotation part is not orthonormal (R^T R - I up to {deviation:.3g})"
    elif np.linalg.det(R) < 0:
        why = "its rotation part is a reflection (det R = -1)"
    elif np.abs(T[3] - [0, 0, 0, 1]).max() > RIGID_TOL:
        why = f"its last row is {T[3].tolist()}, not [0, 0, 0, 1]"
    else:
        return
    raise ValueError(f"{name} is not a rigid transform: {why}; a pose is [R p; 0 0 0 1] "
                     "with R a rotation")
