"""The answers of this assignment's hashed checks, one a variant, computed from each variant's
numbers (by robotlab where it can), never from the source's solution; and the range a guesser
would have to sweep for each. assignment.toml names the functions; tests/content/
test_exercises.py hashes the answers and compares them with the hashes in the check cells."""

from __future__ import annotations

import numpy as np

import robotlab as rl


def tool_position(theta1_deg, d4, theta5_deg):
    """Task 1: (X0, Y0) of the tool, theta2 = theta3 = 0."""
    q = [np.radians(theta1_deg), 0, 0, d4, np.radians(theta5_deg)]
    return rl.report_arm().fk(q)[:2, 3]


def tool_span(variants) -> list[float]:
    """The tool lies within 11 + 4 + 4 m of the base: X0 and Y0 each in 38 m."""
    return [38, 38]


def blocked_direction(theta1_deg):
    """Task 4: the direction (deg, in [0, 180)) the stretched arm cannot move the tool in."""
    return theta1_deg % 180


def direction_span(variants) -> list[float]:
    """An angle in [0, 180)."""
    return [180]
