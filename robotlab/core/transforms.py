"""Homogeneous transforms, written once in sympy.

Every kinematic formula in robotlab starts here: the four elementary
transforms and the Denavit-Hartenberg link transform built from them. The
numeric (numpy) forms are generated from these expressions by
:mod:`robotlab.core.codegen`, so there is no second, hand-written copy.

>>> import sympy as sp
>>> alpha, a, d, theta = sp.symbols("alpha a d theta")
>>> link_transform(alpha, a, d, theta)[0, :]
Matrix([[cos(theta), -sin(theta), 0, a]])
"""

from __future__ import annotations

from typing import Literal

import sympy as sp

Convention = Literal["modified", "standard"]
CONVENTIONS: tuple[Convention, ...] = ("modified", "standard")


def rot_x(angle) -> sp.Matrix:
    """Rotation about x by ``angle`` (radians), as a 4x4 homogeneous matrix."""
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def rot_z(angle) -> sp.Matrix:
    """Rotation about z by ``angle`` (radians), as a 4x4 homogeneous matrix."""
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def translation(x=0, y=0, z=0) -> sp.Matrix:
    """Pure translation by (x, y, z), as a 4x4 homogeneous matrix.

    >>> translation(4)[:3, 3].T
    Matrix([[4, 0, 0]])
    """
    return sp.Matrix([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]])


def trans_x(distance) -> sp.Matrix:
    """Translation along x."""
    return translation(x=distance)


def trans_z(distance) -> sp.Matrix:
    """Translation along z."""
    return translation(z=distance)


def link_transform(alpha, a, d, theta, convention: Convention = "modified") -> sp.Matrix:
    """The transform from frame i to frame i-1 of one DH row, its arguments in the row's order
    (alpha, a, d, theta), as the report's ``ma_trans(alfa, a, d, theta)``.

    ``modified`` (Craig, the report's convention): Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i).
    ``standard`` (distal, Denavit-Hartenberg's): Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).

    >>> link_transform(sp.pi / 2, 7, 0, 0)  # the report's T54 = ma_trans(pi/2, 7, 0, 0)
    Matrix([
    [1, 0,  0, 7],
    [0, 0, -1, 0],
    [0, 1,  0, 0],
    [0, 0,  0, 1]])
    >>> link_transform(0, 0, 2, sp.pi / 2)  # d = 2 along z, then theta = 90 deg about it
    Matrix([
    [0, -1, 0, 0],
    [1,  0, 0, 0],
    [0,  0, 1, 2],
    [0,  0, 0, 1]])
    """
    if convention == "modified":
        return rot_x(alpha) * trans_x(a) * rot_z(theta) * trans_z(d)
    if convention == "standard":
        return rot_z(theta) * trans_z(d) * trans_x(a) * rot_x(alpha)
    raise ValueError(f"unknown DH convention {convention!r}; expected one of {CONVENTIONS}")
