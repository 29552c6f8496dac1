"""The answers of this assignment's hashed checks, one a variant, computed from each variant's
numbers (by robotlab where it can), never from the source's solution; and the range a guesser
would have to sweep for each. assignment.toml names the functions; tests/content/
test_exercises.py hashes the answers and compares them with the hashes in the check cells."""

from __future__ import annotations

import numpy as np

import robotlab as rl


def frame4_origin(theta1_deg, d4):
    """Task 4: (x, y) of frame 4's origin, the other joints 0."""
    q = [np.radians(theta1_deg), 0, 0, d4, 0]
    return rl.report_arm().frames(q)[4][:2, 3]


def frame4_span(variants) -> list[float]:
    """Frame 4 lies within 16 + 4.5 m of the base: x and y each in 42 m."""
    return [42, 42]
