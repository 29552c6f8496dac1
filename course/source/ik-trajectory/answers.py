"""The answers of this assignment's hashed checks, one a variant, computed from each variant's
numbers (by robotlab where it can), never from the source's solution; and the range a guesser
would have to sweep for each. assignment.toml names the functions; tests/content/
test_exercises.py hashes the answers and compares them with the hashes in the check cells."""

from __future__ import annotations

import numpy as np


def frame3_distance(x, y):
    """Task 4: how far frame 3 is from the base, the tool at (x, y) along +x0, d4 = 2.5,
    theta5 = 0 (frame 3 at (x - 9, y - 2.5))."""
    return np.hypot(x - 9, y - 2.5)


def distance_span(variants) -> list[float]:
    """Frame 3 lies within the arm's reach."""
    return [25]
