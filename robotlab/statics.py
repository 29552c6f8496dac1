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

One implementation serves both forms: :func:`propagate` runs on sympy matrices (the notebook's
derivation) and on batched numpy arrays (``arm.joint_loads``). For a load acting *on* the tool
(e.g. a weight hanging from it), pass its negative.

>>> from robotlab import report_arm
>>> report_arm().joint_loads([0, 0, 0, 0, 0], force=[0, 1, 0]).round(12).tolist()
[-7.0, 1.0, 9.0, 1.0, 4.0]
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import sympy as sp

from .exact import simplify_kinematic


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


def _numeric_matvec(R, v):  # noqa: N803
    return np.einsum("...ij,...j->...i", R, v)


def _require_modified(arm) -> None:
    # The recursion reads joint i's axis as z of frame i: true in the modified convention only.
    if arm.dh.convention != "modified":
        raise ValueError(f"{arm.name}: the statics recursion needs a modified DH table (joint i "
                         "on z_i); for a standard table use tau = arm.jacobian(q).T @ wrench")


def numeric_loads(arm, q, force, moment=(0, 0, 0), frame: str = "tool",
                  masses: LinkMasses | None = None, gravity=(0, 0, -9.81)) -> StaticLoads:
    """Numeric statics at joint values q (n,) or (N, n); wrench given in the tool or base frame."""
    _require_modified(arm)
    frames = arm.frames(q)  # (..., n + 2, 4, 4): base, 1..n, tool
    force, moment = _wrench(force, moment)
    if frame not in ("tool", "base"):
        raise ValueError(f"frame must be 'tool' or 'base', got {frame!r}")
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
    if masses is not None:
        weights, centres = _weights(arm, masses, gravity, R_world[..., :-1, :, :])
    force = np.broadcast_to(force, (*frames.shape[:-3], 3))
    moment = np.broadcast_to(moment, (*frames.shape[:-3], 3))
    loads = propagate(links, force, moment, arm.dh.kinds, weights=weights, centres=centres,
                      matvec=_numeric_matvec, cross=np.cross, z=lambda v: v[..., 2])
    return StaticLoads(np.stack(loads.forces, axis=-2), np.stack(loads.moments, axis=-2),
                       np.stack(loads.joints, axis=-1))


def symbolic_loads(arm, force=None, moment=None) -> StaticLoads:
    """The same recursion in sympy, from the DH table's link transforms; the default wrench is
    the report's f6 = (f6x, f6y, f6z) in the tool frame with n6 = 0."""
    _require_modified(arm)
    force = sp.Matrix(sp.symbols("f6x f6y f6z", real=True)) if force is None else sp.Matrix(force)
    moment = sp.zeros(3, 1) if moment is None else sp.Matrix(moment)
    transforms = [*arm.dh.link_transforms()[1:], arm.tool]
    links = [(T[:3, :3], T[:3, 3]) for T in transforms]
    loads = propagate(links, force, moment, arm.dh.kinds, matvec=lambda rot, v: rot * v,
                      cross=lambda a, b: a.cross(b), z=lambda v: v[2])
    simplify = lambda v: v.applyfunc(simplify_kinematic)  # noqa: E731
    return StaticLoads([simplify(f) for f in loads.forces], [simplify(m) for m in loads.moments],
                       sp.Matrix([simplify_kinematic(j) for j in loads.joints]))


def _wrench(force, moment) -> tuple[np.ndarray, np.ndarray]:
    out = []
    for name, value in (("force", force), ("moment", moment)):
        array = np.asarray(value, dtype=float)
        if array.shape[-1:] != (3,):
            raise ValueError(f"{name} must have 3 components (x, y, z), got shape {array.shape}")
        if not np.isfinite(array).all():
            raise ValueError(f"{name} must be finite, got {value!r}")
        out.append(array)
    return out[0], out[1]


def _weights(arm, masses: LinkMasses, gravity, R_world):  # noqa: N803
    m = np.asarray(masses.masses, dtype=float)
    c = np.asarray(masses.centres, dtype=float)
    if m.shape != (arm.n,) or c.shape != (arm.n, 3):
        raise ValueError(f"masses need {arm.n} masses and {arm.n} centres of mass (x, y, z in "
                         f"each link's frame); got shapes {m.shape} and {c.shape}")
    g = np.asarray(gravity, dtype=float)
    if g.shape != (3,):
        raise ValueError(f"gravity must be a 3-vector in the base frame, got shape {g.shape}")
    weights = np.einsum("...kji,j->...ki", R_world, g) * m[:, None]  # m_i g in frame i
    return [weights[..., i, :] for i in range(arm.n)], [c[i] for i in range(arm.n)]
