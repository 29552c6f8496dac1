"""The report's arm and a few classic arms, each built from its DH table.

>>> arm = report_arm()
>>> arm.dh.kinds, arm.n
('RRRPR', 5)
"""

from __future__ import annotations

from dataclasses import replace

import sympy as sp

from .arm import SerialArm
from .dh import DHTable, prismatic, revolute
from .exact import exact_length
from .transforms import translation


def report_arm(L1=8, L2=8, L4=5, L5=4) -> SerialArm:  # noqa: N803 - the report's names
    """The report's RRR-P-R arm (Table 1): theta1, theta2, theta3, d4 (theta4 = 180 deg), theta5.

    The tool point is [L5, 0, 0] in frame 5. The revolute joints turn freely; the slide d4 is
    limited to [0, 5] (the report states no limits; its program uses this stroke). Lengths
    may be sympy symbols:

    >>> L1 = sp.Symbol("L1", positive=True)
    >>> report_arm(L1=L1).parameters
    {L1}
    """
    table = DHTable([
        revolute(),
        revolute(a=L1),
        revolute(a=L2),
        prismatic(alpha=sp.pi / 2, theta=sp.pi, limits=D4_LIMITS),
        revolute(alpha=sp.pi / 2, a=L4),
    ])
    return SerialArm(table, tool=translation(exact_length(L5)), name="report arm (RRR-P-R)")


D4_LIMITS = (0.0, 5.0)  # the slide's stroke: the report's program uses d4 in [0, 5]


def planar_2r(L1=1, L2=1) -> SerialArm:  # noqa: N803
    """Two revolute joints in the plane; the tool at the end of link 2."""
    table = DHTable([revolute(), revolute(a=L1)])
    return SerialArm(table, tool=translation(exact_length(L2)), name="planar 2R")


def planar_3r(L1=1, L2=1, L3=1) -> SerialArm:  # noqa: N803
    """Three revolute joints in the plane; the tool at the end of link 3."""
    table = DHTable([revolute(), revolute(a=L1), revolute(a=L2)])
    return SerialArm(table, tool=translation(exact_length(L3)), name="planar 3R")


def scara(L1=0.4, L2=0.25, h=0.5) -> SerialArm:  # noqa: N803
    """A SCARA arm (RRPR): two arm links in the plane at height h, a vertical slide d3
    (positive down, as the quill of a SCARA moves), and a wrist roll theta4."""
    table = DHTable([
        revolute(d=h),
        revolute(a=L1),
        prismatic(alpha=sp.pi, a=L2),
        revolute(),
    ])
    return SerialArm(table, name="SCARA (RRPR)")


def puma560() -> SerialArm:
    """The PUMA 560 with Craig's modified DH table (Introduction to Robotics, Fig. 3.18),
    lengths in metres: a2 = 0.4318, a3 = 0.02032, d3 = 0.14909, d4 = 0.43307."""
    table = DHTable([
        revolute(),
        revolute(alpha=-sp.pi / 2),
        revolute(a=0.4318, d=0.14909),
        revolute(alpha=-sp.pi / 2, a=0.02032, d=0.43307),
        revolute(alpha=sp.pi / 2),
        revolute(alpha=-sp.pi / 2),
    ])
    return SerialArm(table, name="PUMA 560 (Craig)")


def with_joint_limits(arm: SerialArm, **limits: tuple[float, float]) -> SerialArm:
    """The same arm with joint limits (radians or lengths) set by joint name; the other
    joints keep theirs. A design choice made explicit: which targets stay reachable.

    >>> import math
    >>> arm = with_joint_limits(report_arm(), theta2=(0.0, math.pi))
    >>> [j.limits for j in arm.dh.joints[1:4]]
    [(0.0, 3.141592653589793), None, (0.0, 5.0)]
    """
    names = [str(v) for v in arm.variables]
    unknown = sorted(set(limits) - set(names))
    if unknown:
        raise ValueError(f"no joint named {', '.join(unknown)}; the joints are {', '.join(names)}")
    joints = [replace(j, limits=limits.get(name, j.limits))
              for j, name in zip(arm.dh.joints, names, strict=True)]
    return SerialArm(DHTable(joints, arm.dh.convention), arm.tool, arm.base, arm.name)
