"""The answers of this assignment's hashed checks, one a variant, computed from each variant's
numbers (by robotlab where it can), never from the source's solution; and the range a guesser
would have to sweep for each. assignment.toml names the functions; tests/content/
test_exercises.py hashes the answers and compares them with the hashes in the check cells."""

from __future__ import annotations

import numpy as np

import robotlab as rl


def loads_by_hand(l1, l2, fx, fy):
    """Task 1: the planar 2R arm's joint loads at theta1 = 0, theta2 = 90 deg."""
    return rl.joint_loads(rl.planar_2r(l1, l2), [0, np.pi / 2], [fx, fy, 0], frame="base")


def loads_span(variants) -> list[float]:
    """|tau_1| <= (L1 + L2) |F| and |tau_2| <= L2 |F| (both signs), for the variant with the
    smallest product."""
    bounds = [((l1 + l2) * np.hypot(fx, fy), l2 * np.hypot(fx, fy))
              for l1, l2, fx, fy in variants]
    return [2 * b for b in min(bounds, key=np.prod)]


def holding_torques(mass, theta1_deg, theta2_deg):
    """Task 3: the torques of the vertical 2R arm (L1 = 2, L2 = 1) holding ``mass`` at the
    tool (the tool pushes up with its weight)."""
    q = np.radians([theta1_deg, theta2_deg])
    return rl.joint_loads(rl.planar_2r(2, 1), q, [0, 9.81 * mass, 0], frame="base")


def holding_span(variants) -> list[float]:
    """|tau_1| <= 3 m g and |tau_2| <= m g (both signs), for the lightest mass."""
    bounds = [(9.81 * mass * 3, 9.81 * mass) for mass, _, _ in variants]
    return [2 * b for b in min(bounds, key=np.prod)]
