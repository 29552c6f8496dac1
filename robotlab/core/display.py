"""How numbers are printed, set in one place so that notebook outputs are reproducible.

>>> import numpy as np
>>> tidy(np.array([-1e-17, -0.0, 0.5]))
array([0. , 0. , 0.5])
"""

from __future__ import annotations

import numpy as np

PRECISION = 4  # the report's MATLAB "format short"


def configure() -> None:
    """Set numpy's print options for the course: 4 decimals, no scientific noise."""
    np.set_printoptions(precision=PRECISION, suppress=True, floatmode="maxprec", sign="-",
                        linewidth=100)


def tidy(array, tol: float = 1e-12) -> np.ndarray:
    """A copy with float noise below ``tol`` set to zero and no negative zeros."""
    out = np.array(array, dtype=float)
    out[np.abs(out) < tol] = 0.0
    return out + 0.0
