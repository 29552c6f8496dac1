"""The answers of this assignment's hashed checks, one a variant, computed from each variant's
numbers (by robotlab where it can), never from the source's solution; and the range a guesser
would have to sweep for each. assignment.toml names the functions; tests/content/
test_exercises.py hashes the answers and compares them with the hashes in the check cells."""

from __future__ import annotations

import numpy as np

import robotlab as rl


def left_elbow_theta2(x, y):
    """Task 4: theta2 (deg) of the left elbow, branch -1, for frame 3 at (x, y)."""
    return np.degrees(rl.ik_frame3(rl.report_arm(), x, y, 0.0, branch=-1)[1])


def theta2_span(variants) -> list[float]:
    """An angle of one sign."""
    return [180]
