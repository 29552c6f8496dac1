"""Self-collision of a planar arm drawn as segments (the report leaves collisions to the reader).

Each link is the segment between successive frame origins (base, 1..n, tool), named by the
frames it joins: for the report's arm '1-2' is link 1 (L1), '2-3' link 2 (L2), '3-4' the slide
d4 (absent at d4 = 0), '4-5' the link L4 and '5-tool' the tool link L5. Two links that are not
neighbours in the chain collide when their segments intersect or overlap; two neighbours,
which always share their joint, collide when the second folds back along the first. Real
links lie in different layers along z, so this check is conservative: it flags every posture
where the drawing crosses itself.

>>> from robotlab import report_arm
>>> self_collisions(report_arm(), [0, 0, 0, 0, 0])  # L4 back along link 2, L5 over 1, 2
[('1-2', '5-tool'), ('2-3', '4-5'), ('2-3', '5-tool')]
"""

from __future__ import annotations

import numpy as np

from robotlab.core.arm import SerialArm


def link_segments(arm: SerialArm, q) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(name, start, end) in the XY plane of every link of nonzero length."""
    origins = arm.frames(q)[:, :2, 3]
    names = ["0", *map(str, range(1, arm.n + 1)), "tool"]
    return [(f"{names[k]}-{names[k + 1]}", origins[k], origins[k + 1])
            for k in range(len(origins) - 1)
            if np.linalg.norm(origins[k + 1] - origins[k]) > 1e-12]


def segments_intersect(p1, p2, q1, q2, tol: float = 1e-9) -> bool:
    """Do segments p1-p2 and q1-q2 share a point (crossing, touching or overlapping)?

    >>> segments_intersect(np.array([0, 0]), np.array([2, 0]), np.array([1, -1]), np.array([1, 1]))
    True
    """
    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def on_segment(a, b, p):
        return (min(a[0], b[0]) - tol <= p[0] <= max(a[0], b[0]) + tol
                and min(a[1], b[1]) - tol <= p[1] <= max(a[1], b[1]) + tol)

    d1, d2 = cross(q1, q2, p1), cross(q1, q2, p2)
    d3, d4 = cross(p1, p2, q1), cross(p1, p2, q2)
    if ((d1 > tol and d2 < -tol) or (d1 < -tol and d2 > tol)) and \
       ((d3 > tol and d4 < -tol) or (d3 < -tol and d4 > tol)):
        return True
    return any(abs(d) <= tol and on_segment(a, b, p) for d, a, b, p in
               ((d1, q1, q2, p1), (d2, q1, q2, p2), (d3, p1, p2, q1), (d4, p1, p2, q2)))


def folds_back(start, joint, end, tol: float = 1e-9) -> bool:
    """Does the link joint-end lie back along the link start-joint (collinear, turned by 180°)?

    >>> folds_back(np.array([0, 0]), np.array([2, 0]), np.array([1, 0]))
    True
    >>> folds_back(np.array([0, 0]), np.array([2, 0]), np.array([2, 1]))
    False
    """
    first, second = joint - start, end - joint
    cross = first[0] * second[1] - first[1] * second[0]
    return bool(abs(cross) <= tol * np.linalg.norm(first) * np.linalg.norm(second)
                and first @ second < 0)


def self_collisions(arm: SerialArm, q) -> list[tuple[str, str]]:
    """Pairs of links whose segments meet beyond a shared joint, e.g. [('1-2', '4-5')]: links
    that are not neighbours and cross or overlap, and neighbours folded back onto each other.

    Links joined through a zero-length link (such as the slide at d4 = 0) count as neighbours.
    """
    segments = link_segments(arm, q)
    hits = []
    for i, (name_a, a1, a2) in enumerate(segments):
        if i + 1 < len(segments) and folds_back(a1, a2, segments[i + 1][2]):
            hits.append((name_a, segments[i + 1][0]))
        for name_b, b1, b2 in segments[i + 2:]:
            if segments_intersect(a1, a2, b1, b2):
                hits.append((name_a, name_b))
    return hits
