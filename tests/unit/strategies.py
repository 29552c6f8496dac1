"""Hypothesis strategies for joint values."""

import numpy as np
from hypothesis import strategies as st

angles = st.floats(-np.pi, np.pi, allow_nan=False)
slides = st.floats(-10, 10, allow_nan=False)


def joint_values(kinds: str):
    """A list of joint values for an arm whose joints are ``kinds`` ('RRRPR')."""
    return st.tuples(*[angles if k == "R" else slides for k in kinds]).map(list)
