"""The answers of this assignment's hashed checks, one a variant, computed from each variant's
numbers (by robotlab where it can), never from the source's solution; and the range a guesser
would have to sweep for each. assignment.toml names the functions; tests/content/
test_exercises.py hashes the answers and compares them with the hashes in the check cells."""

from __future__ import annotations

import numpy as np


def quintic_peak(delta_deg, duration):
    """Task 4: the quintic's peak acceleration, 10 / sqrt(3) delta / T^2 (deg/s^2)."""
    return 10 / np.sqrt(3) * delta_deg / duration**2


def quintic_span(variants) -> list[float]:
    """Below 10 delta / T^2, for the variant with the smallest delta / T^2."""
    return [10 * min(delta / duration**2 for delta, duration in variants)]
