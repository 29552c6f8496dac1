"""Statics (*analiza statyczna*): loads from the tool back to the base, two ways.

The recursion of the report's chapter 4 (Craig's outward-to-inward iteration), for i = n..1:

    f_i = R f_{i+1} - w_i
    n_i = R n_{i+1} + P x (R f_{i+1}) - c_i x w_i

where R, P are the orientation and origin of frame i+1 in frame i (frame n+1 is the tool
frame), (f_{n+1}, n_{n+1}) is the wrench the tool exerts **on its environment** (Craig's
convention: the report's f6, n6), and w_i = m_i g is the weight of link i acting at its centre
of mass c_i (no weights in the report). f_i, n_i are the force and moment that link i-1 exerts
on link i, in frame i; the drive of joint i carries tau_i = n_i . z_i (revolute) or
f_i . z_i (prismatic); the rest of f_i, n_i is carried by the structure.

One implementation serves both forms: :func:`propagate` runs on sympy matrices
(:func:`statics_symbolic`, the notebook's derivation) and on batched numpy arrays
(:func:`static_loads`, :func:`joint_loads`). Each entry point is a function of an arm: it asks
the arm's kinematics for the frames it needs (``arm.frames(q)`` or the DH table's link
transforms) and runs the recursion on them (``robotlab.joint_loads``, ``static_loads`` and
``statics_symbolic``). For a load acting *on* the tool (e.g. a weight hanging
from it), pass its negative.

>>> from robotlab import report_arm
>>> joint_loads(report_arm(), [0, 0, 0, 0, 0], force=[0, 1, 0]).round(12).tolist()
[-7.0, 1.0, 9.0, 1.0, 4.0]
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import sympy as sp

from robotlab.core.exact import simplify_kinematic
from robotlab.core.validation import (
    batched_vector,
    fixed_vector,
    float_array,
    overflow_guard,
    symbolic_vector,
)


@dataclass(frozen=True)
class StaticLoads:
    """Every frame's force and moment (link i-1 on link i, in frame i) and every drive's load."""

    forces: list    # f_1..f_n
    moments: list   # n_1..n_n
    joints: object  # tau_1..tau_n: numpy array (..., n) or sympy Matrix


@dataclass(frozen=True)
class LinkMasses:
    """Masses m_i and centres of mass c_i (in frame i) of links 1..n."""

    masses: Sequence[float]
    centres: Sequence[Sequence[float]]


def propagate(links: Sequence[tuple], force, moment, kinds: str, *, weights=None, centres=None,
              matvec: Callable, cross: Callable, z: Callable) -> StaticLoads:
    """The recursion above. ``links[i]`` = (R, P) of frame i+2 in frame i+1 (the last one: the
    tool in frame n); ``weights[i]`` the weight of link i+1 in its own frame, or None.
    ``matvec``, ``cross`` and ``z`` (the z component) make it run on sympy or numpy."""
    n = len(kinds)
    f, m = force, moment
    forces, moments = [None] * n, [None] * n
    for i in reversed(range(n)):
        R, P = links[i]  # noqa: N806
        rotated = matvec(R, f)
        f = rotated
        m = matvec(R, m) + cross(P, rotated)
        if weights is not None:
            f = f - weights[i]
            m = m - cross(centres[i], weights[i])
        forces[i], moments[i] = f, m
    joints = [z(moments[i]) if kinds[i] == "R" else z(forces[i]) for i in range(n)]
    return StaticLoads(forces, moments, joints)


XYZ = ("x", "y", "z")
FRAMES = ("tool", "base")


def joint_loads(arm, q, force, moment=(0, 0, 0), frame: str = "tool") -> np.ndarray:
    """Drive torques/forces (length n, or (N, n)) that hold ``arm`` at rest at joint values q
    while the tool point exerts the wrench (force, moment) **on its environment** (Craig's
    convention, the report's f6, n6). ``frame="tool"``: components in the tool frame
    (orientation of the tool, origin at the tool point, the report's frame 6); ``"base"``: in
    the base frame. For a load acting *on* the tool (a weight it carries), pass the negative.
    Equal to J(q)^T [f; n] with both in the base frame.

    >>> from robotlab import report_arm
    >>> joint_loads(report_arm(), [0, 0, 0, 0, 0], [0, 0, 0], [0, 0, 1]).tolist()  # a pure moment
    [1.0, 1.0, 1.0, 0.0, 1.0]
    """
    return static_loads(arm, q, force, moment, frame).joints


def static_loads(arm, q, force=(0, 0, 0), moment=(0, 0, 0), frame: str = "tool",
                 masses: LinkMasses | None = None, gravity=(0, 0, -9.81)) -> StaticLoads:
    """Every frame's force and moment and every drive's load at joint values q (n,) or
    (N, n), the wrench as in :func:`joint_loads`; optionally with link weights (``masses``)
    under ``gravity`` (a base-frame vector; the report has no gravity). Forces and moments
    of shape (3,) or (N, 3) broadcast against q. Loads that overflow the float range raise.
    """
    _require_modified(arm)
    if not isinstance(frame, str) or frame not in FRAMES:
        raise ValueError(f"frame must be 'tool' or 'base', got {frame!r}")
    force = batched_vector(force, XYZ, "force")
    moment = batched_vector(moment, XYZ, "moment")
    gravity = fixed_vector(gravity, ("gx", "gy", "gz"), "gravity")
    weight = None if masses is None else _link_masses(arm, masses)
    frames = arm.frames(q)  # (..., n + 2, 4, 4): base, 1..n, tool
    batch = _common_batch(q, frames.shape[:-3], force, moment)
    frames = np.broadcast_to(frames, (*batch, *frames.shape[-3:]))
    with np.errstate(over="ignore", invalid="ignore"):
        loads = _propagate_numeric(arm, frames, force, moment, frame, weight, gravity)
    wrench = (f"force {force.tolist()}, moment {moment.tolist()}" if force.ndim == moment.ndim == 1
              else "these forces and moments")
    what = f"the loads for {wrench}{' and these link weights' if masses is not None else ''}"
    overflow_guard(loads.forces, what, 2)
    overflow_guard(loads.moments, what, 2)
    return loads


def statics_symbolic(arm, force=None, moment=None) -> StaticLoads:
    """The same recursion in sympy, from the DH table's link transforms; the default wrench is
    the report's f6 = (f6x, f6y, f6z) in the tool frame with n6 = 0.

    >>> from robotlab import planar_2r
    >>> statics_symbolic(planar_2r(), force=[0, 1, 0]).joints.T
    Matrix([[cos(theta2) + 1, 1]])
    """
    _require_modified(arm)
    force = (sp.Matrix(sp.symbols("f6x f6y f6z", real=True)) if force is None
             else symbolic_vector(force, XYZ, "force"))
    moment = sp.zeros(3, 1) if moment is None else symbolic_vector(moment, XYZ, "moment")
    transforms = [*arm.dh.link_transforms()[1:], arm.tool]
    links = [(T[:3, :3], T[:3, 3]) for T in transforms]
    loads = propagate(links, force, moment, arm.dh.kinds, matvec=lambda rot, v: rot * v,
                      cross=lambda a, b: a.cross(b), z=lambda v: v[2])
    simplify = lambda v: v.applyfunc(simplify_kinematic)  # noqa: E731
    return StaticLoads([simplify(f) for f in loads.forces], [simplify(m) for m in loads.moments],
                       sp.Matrix([simplify_kinematic(j) for j in loads.joints]))


def _require_modified(arm) -> None:
    # The recursion reads joint i's axis as z of frame i: true in the modified convention only.
    if arm.dh.convention != "modified":
        raise ValueError(f"{arm.name}: the statics recursion needs a modified DH table (joint i "
                         "on z_i); for a standard table use tau = arm.jacobian(q).T @ wrench")


def _common_batch(q, q_batch: tuple, force: np.ndarray, moment: np.ndarray) -> tuple:
    try:
        return np.broadcast_shapes(q_batch, force.shape[:-1], moment.shape[:-1])
    except ValueError:
        raise ValueError(f"q (shape {np.shape(q)}), force (shape {force.shape}) and moment "
                         f"(shape {moment.shape}) do not broadcast: give one wrench of shape "
                         f"(3,) or one per configuration, shape {(*q_batch, 3)}") from None


def _propagate_numeric(arm, frames, force, moment, frame, weight, gravity) -> StaticLoads:
    """The recursion on the world frames of base, 1..n and the tool (batched numpy)."""
    tool_R = frames[..., -1, :3, :3]  # noqa: N806
    if frame == "base":
        force = np.einsum("...ji,...j->...i", tool_R, force)
        moment = np.einsum("...ji,...j->...i", tool_R, moment)
    R_world = frames[..., 1:, :3, :3]  # noqa: N806 - frames 1..n and the tool
    p_world = frames[..., 1:, :3, 3]
    rel_rot = np.einsum("...kji,...kjl->...kil", R_world[..., :-1, :, :], R_world[..., 1:, :, :])
    rel_pos = np.einsum("...kji,...kj->...ki", R_world[..., :-1, :, :],
                        p_world[..., 1:, :] - p_world[..., :-1, :])
    links = [(rel_rot[..., i, :, :], rel_pos[..., i, :]) for i in range(arm.n)]
    weights = centres = None
    if weight is not None:
        masses, centres = weight
        in_frames = np.einsum("...kji,j->...ki", R_world[..., :-1, :, :], gravity)
        weights = [in_frames[..., i, :] * masses[i] for i in range(arm.n)]  # m_i g in frame i
    batch = frames.shape[:-3]
    force = np.broadcast_to(force, (*batch, 3))
    moment = np.broadcast_to(moment, (*batch, 3))
    loads = propagate(links, force, moment, arm.dh.kinds, weights=weights, centres=centres,
                      matvec=_numeric_matvec, cross=_numeric_cross, z=lambda v: v[..., 2])
    return StaticLoads(np.stack(loads.forces, axis=-2), np.stack(loads.moments, axis=-2),
                       np.stack(loads.joints, axis=-1))


def _numeric_matvec(R, v):  # noqa: N803
    return np.einsum("...ij,...j->...i", R, v)


def _numeric_cross(a, b):
    """a x b over the last axis; the same numbers as ``np.cross``, in half its time on the
    small arrays of one configuration (numpy's generic version moves axes around)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _link_masses(arm, masses: LinkMasses) -> tuple[np.ndarray, list[np.ndarray]]:
    """The masses m_1..m_n and centres c_1..c_n (in each link's frame), checked."""
    if not isinstance(masses, LinkMasses):
        raise TypeError("masses must be a LinkMasses(masses=[m1..mn], centres=[c1..cn]); got "
                        f"{type(masses).__name__} {masses!r}")
    m = float_array(masses.masses, "masses.masses")
    c = float_array(masses.centres, "masses.centres", XYZ)
    if m.shape != (arm.n,) or c.shape != (arm.n, 3):
        raise ValueError(f"masses need {arm.n} masses and {arm.n} centres of mass (x, y, z in "
                         f"each link's frame); got shapes {m.shape} and {c.shape}")
    if (m < 0).any():
        raise ValueError(f"masses.masses must not be negative; got {m.tolist()}")
    return m, [c[i] for i in range(arm.n)]
