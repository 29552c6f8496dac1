"""The report's MATLAB code, transcribed line by line into numpy, errors included.

The notebooks run these beside robotlab's own results to show what the report's code really
produces; the tests use them as an independent reference where the report is right.
Nothing in robotlab's own kinematics calls this module.

>>> ma_trans(np.pi / 2, 7, 0, 0).round(4).tolist()[1]
[0.0, 0.0, -1.0, -0.0]
"""

from __future__ import annotations

import numpy as np


def ma_trans(alfa, a, d, theta) -> np.ndarray:
    """``function [T]=ma_trans(alfa,a,d,theta)`` (section 2.3)."""
    cA, sA, cQ, sQ = np.cos(alfa), np.sin(alfa), np.cos(theta), np.sin(theta)  # noqa: N806
    return np.array([[cQ, -sQ, 0, a],
                     [sQ * cA, cQ * cA, -sA, -sA * d],
                     [sQ * sA, cQ * sA, cA, cA * d],
                     [0, 0, 0, 1]])


def joint_ladder(t: float) -> list[float]:
    """The joint program's if/elif ladder (section 2.3): [theta1, theta2, theta3, d4, theta5]."""
    pi = np.pi
    if t < 5:
        return [0, 0, 0, 1 * t, 0]
    if t < 10:
        return [0, pi / 10 * t - pi / 2, 0, 5, 0]
    if t < 15:
        return [0, pi / 2, 0, 5, -pi / 10 * t + pi]
    if t < 20:
        return [0, pi / 2, pi / 5 * t - 3 * pi, 5, -pi / 2]
    return [-pi / 10 * t + 2 * pi, pi / 2, pi, 5, -pi / 2]


def rectangle_ladder(t: float) -> list[float]:
    """The Cartesian rectangle of section 3.3 (Figure 5): [x, y]."""
    if t < 5:
        return [1, -2 * t + 5]
    if t < 10:
        return [t - 4, -5]
    if t < 15:
        return [6, 2 * t - 25]
    return [-t + 21, 5]


def matlab_ik(x, y, fi, L1=8.0, L2=8.0):  # noqa: N803
    """The report's th1, th2, th3 lines (section 3.3), as written, in complex arithmetic
    (MATLAB's sqrt of a negative number is complex, and so is everything after it)."""
    with np.errstate(divide="ignore", invalid="ignore"):  # MATLAB returns Inf/NaN silently too
        return _matlab_ik(np.asarray(x, dtype=complex), np.asarray(y, dtype=complex), fi, L1, L2)


def _matlab_ik(x, y, fi, L1, L2):  # noqa: N803
    sqrt, atan, cos, sin = np.sqrt, np.arctan, np.cos, np.sin
    c = (x**2 + y**2 - L2**2 + L1**2) / (2 * L1)
    th1 = 2 * atan((y + sqrt(y**2 - x**2 - c**2)) / (x + c))
    th2 = 2 * atan((cos(th1) + sqrt(cos(th1) ** 2 - sin(th1) ** 2
                                    - ((y - sin(th1) * L2) / L2) ** 2))
                   / (sin(th1) + ((y - sin(th1) * L1) / L2)))
    b3 = -cos(th1) * sin(th2) - sin(th1) * cos(th2)
    a3 = cos(th1) * cos(th2) - sin(th1) * sin(th2)
    th3 = 2 * atan((b3 + sqrt(b3**2 - a3**2 - cos(fi) ** 2))
                   / (cos(th1) * cos(th2) - sin(th2) * sin(th2) + cos(fi)))
    return th1, th2, th3


def matlab_round_trip(th1, th2, th3, L1=8.0, L2=8.0):  # noqa: N803
    """The report's check loop: ``P3 = [5 0 0 1]'``, ``P0 = T*P3``, ``xx = P0(1); yy = P0(3)``."""
    c1, s1, c2, s2 = np.cos(th1), np.sin(th1), np.cos(th2), np.sin(th2)
    c3, s3 = np.cos(th3), np.sin(th3)
    zero, one = np.zeros_like(c1), np.ones_like(c1)
    T = np.array([  # noqa: N806
        [(c1 * c2 - s1 * s2) * c3 + (-c1 * s2 - s1 * c2) * s3,
         (c1 * c2 - s1 * s2) * (-s3) + (-c1 * s2 - s1 * c2) * c3, zero,
         (c1 * c2 - s1 * s2) * L2 + c1 * L1],
        [(s1 * c2 + c1 * s2) * c3 + (-s1 * s2 + c1 * c2) * s3,
         (s1 * c2 + c1 * s2) * (-s3) + (-s1 * s2 + c1 * c2) * c3, zero,
         (s1 * c2 + c1 * s2) * L2 + s1 * L1],
        [zero, zero, one, zero], [zero, zero, zero, one]])
    P0 = np.einsum("ij...,j->i...", T, np.array([5, 0, 0, 1]))  # noqa: N806
    return P0[0], P0[2]
