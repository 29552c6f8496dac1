"""Manipulability (velocity) and force ellipses of the tool point of an arm moving in the XY
plane, and the manipulability measure: the velocity/force duality of the Jacobian made visible
([Yoshikawa]; [Craig, ch. 5]; [Lynch & Park, ch. 5.4]).

With ``J`` the two rows (v_x, v_y) of the Jacobian, ``v = J q'`` and ``tau = J^T F``:

- the joint rates of unit size, ``|q'| <= 1``, move the tool inside the **velocity ellipse**
  ``v^T (J J^T)^-1 v <= 1``: axes along the left singular vectors u_i of J, semi-axes sigma_i;
- the tool forces held by joint loads of unit size, ``|J^T F| <= 1``, fill the **force
  ellipse** ``F^T (J J^T) F <= 1``: the same axes, semi-axes 1 / sigma_i;
- the **manipulability** ``mu = sqrt(det(J J^T)) = sigma_1 sigma_2`` (Yoshikawa's w) is zero
  exactly where these two rows lose rank: the tool *point* cannot move in some direction. It
  sees position only; a posture where the rows (v_x, v_y, omega_z) together lose rank but the
  tool point still moves every way (the report's arm with its links in line and theta5 = 90
  deg) has mu > 0.

Where the tool moves fast it pushes weakly, and the other way round. A 2R arm with unit links
and its elbow square (J = [[-1, -1], [1, 0]]) has mu = L1 L2 |sin theta2| = 1; its force
ellipse's major axis is the velocity ellipse's minor one, and the other way round:

>>> J = np.array([[-1.0, -1.0], [1.0, 0.0]])
>>> round(float(manipulability(J)), 12)
1.0
>>> v, f = velocity_ellipse(J), force_ellipse(J)
>>> (v.lengths * f.lengths[::-1]).round(12).tolist()
[1.0, 1.0]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robotlab.core.arm import SerialArm

from .dls import TASK_ROWS

# A posture is singular when sigma_min is below this fraction of sigma_max: its force ellipse
# has no bound.
SINGULAR = 1e-10


def planar_jacobian(arm: SerialArm, q) -> np.ndarray:
    """The rows v_x, v_y of the arm's geometric Jacobian at q: shape (2, n), or (N, 2, n) for
    a batch of postures.

    >>> from robotlab import planar_2r
    >>> planar_jacobian(planar_2r(1, 1), [0, np.pi / 2]).round(12).tolist()
    [[-1.0, -1.0], [1.0, 0.0]]
    """
    return arm.jacobian(q)[..., :2, :]


def _rows(J) -> np.ndarray:  # noqa: N803
    J = np.asarray(J, dtype=float)  # noqa: N806
    if J.ndim < 2 or J.shape[-2] != 2:
        raise ValueError(f"J must have the two rows v_x, v_y (shape (2, n) or (N, 2, n)); got "
                         f"shape {J.shape}")
    if not np.all(np.isfinite(J)):
        raise ValueError("J must be finite")
    return J


def manipulability(J) -> np.ndarray:  # noqa: N803
    """Yoshikawa's manipulability sqrt(det(J J^T)) of the planar rows J (one per posture of a
    batch): the area of the velocity ellipse over pi, zero where the tool point cannot move in
    some direction (a singularity of position, not of the tool angle). Computed as
    sigma_1 sigma_2, which stays accurate near a singularity (the square root of a rounded
    determinant does not)."""
    return np.prod(np.linalg.svd(_rows(J), compute_uv=False), axis=-1)


@dataclass(frozen=True)
class Ellipse:
    """An ellipse in the plane: ``centre``, unit ``axes`` (columns, the major axis first) and
    the semi-axis ``lengths`` along them."""

    centre: np.ndarray
    axes: np.ndarray
    lengths: np.ndarray

    def boundary(self, samples: int = 120) -> np.ndarray:
        """Points on the ellipse, shape (samples, 2), closed (the last equals the first)."""
        angle = np.linspace(0.0, 2 * np.pi, samples)
        circle = np.stack([np.cos(angle), np.sin(angle)])
        return (self.centre[:, None] + self.axes @ (self.lengths[:, None] * circle)).T

    def scaled(self, factor: float) -> Ellipse:
        """The same ellipse with its semi-axes ``factor`` times as long (for drawing)."""
        return Ellipse(self.centre, self.axes, self.lengths * factor)


def _singular_values(J) -> tuple[np.ndarray, np.ndarray]:  # noqa: N803
    J = _rows(J)  # noqa: N806
    if J.ndim != 2:
        raise ValueError(f"J must be one posture's rows, shape (2, n); got shape {J.shape}")
    U, sigma, _ = np.linalg.svd(J)  # noqa: N806
    return U, sigma


def velocity_ellipse(J, centre=(0.0, 0.0)) -> Ellipse:  # noqa: N803
    """The tool velocities reachable with joint rates |q'| <= 1: semi-axes sigma_i along u_i.
    At a singular posture the minor semi-axis is 0 (a segment)."""
    U, sigma = _singular_values(J)  # noqa: N806
    return Ellipse(np.asarray(centre, dtype=float), U, sigma)


def force_ellipse(J, centre=(0.0, 0.0)) -> Ellipse:  # noqa: N803
    """The tool forces held with joint loads |J^T F| <= 1: the velocity ellipse's axes,
    semi-axes 1 / sigma_i, the major one first. A singular posture has none: the structure,
    not the drives, carries a force along u_2 however large (ValueError)."""
    U, sigma = _singular_values(J)  # noqa: N806
    if sigma[-1] <= SINGULAR * max(sigma[0], 1.0):
        raise ValueError(f"J is singular (sigma = {sigma[0]:.3g}, {sigma[-1]:.1e}): the force "
                         f"ellipse is unbounded along {np.round(U[:, 1], 4).tolist()}")
    return Ellipse(np.asarray(centre, dtype=float), U[:, ::-1], 1.0 / sigma[::-1])


def tool_ellipses(arm: SerialArm, q) -> tuple[Ellipse, Ellipse]:
    """The velocity and force ellipses of the arm at posture q, centred at the tool point."""
    tool = arm.fk(q)[:2, 3]
    J = planar_jacobian(arm, q)  # noqa: N806
    return velocity_ellipse(J, tool), force_ellipse(J, tool)


def smallest_singular_value(arm: SerialArm, q, task: str = "planar") -> np.ndarray:
    """The smallest singular value of the Jacobian's task rows at q (a number, or one per
    posture of a batch): 0 at a singular configuration, growing away from one. ``task`` picks
    the rows as in :func:`robotlab.solve_ik` ("planar": x, y and the rotation about z). The
    rows mix m/rad and rad/rad, so read it as a relative measure. A 2R arm with unit links and
    its elbow square has J = [[-1, -1], [1, 0]] (x, y rows), whose sigma_min is (sqrt(5) - 1) / 2:

    >>> from robotlab import planar_2r
    >>> round(float(smallest_singular_value(planar_2r(1, 1), [0, np.pi / 2], "position")), 12)
    0.61803398875
    """
    if task not in TASK_ROWS:
        raise ValueError(f"task must be one of {sorted(TASK_ROWS)}, got {task!r}")
    rows = arm.jacobian(q)[..., TASK_ROWS[task], :]
    return np.linalg.svd(rows, compute_uv=False)[..., -1]



__all__ = ["Ellipse", "force_ellipse", "manipulability", "planar_jacobian",
           "smallest_singular_value", "tool_ellipses", "velocity_ellipse"]
