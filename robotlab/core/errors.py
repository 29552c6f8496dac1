"""Errors that say what happened and why."""

from __future__ import annotations

import numpy as np


class UnreachableError(ValueError):
    """A target outside the reachable set. ``mask`` marks the unreachable samples of a
    vectorized call (True = unreachable); ``distance`` holds their distances."""

    def __init__(self, message: str, mask=None, distance=None):
        super().__init__(message)
        self.mask = None if mask is None else np.asarray(mask, dtype=bool)
        self.distance = distance
