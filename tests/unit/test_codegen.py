"""robotlab.core.codegen's evaluators against numpy's and Python's own functions: the batch's sines
and cosines from half-angle tangents, the signless atan2, the simplifications of Largest."""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import example, given
from hypothesis import strategies as st

from robotlab.core.codegen import Angle, Kernel, Largest, Wrap

X, Y = sp.symbols("x y")
SPECIAL = [0.0, -0.0, np.pi, -np.pi, np.pi / 2, -np.pi / 2, 3 * np.pi / 2, 1e-300, 5e-324,
           1e6, -1e10, 2.0**60, np.nextafter(np.pi, 4), np.nextafter(np.pi, 0)]


@given(st.lists(st.floats(-1e12, 1e12, allow_nan=False), min_size=1, max_size=40))
@example(SPECIAL)
def test_a_batch_s_sine_and_cosine_from_the_half_tangent_are_numpy_s_to_a_few_ulp(angles):
    """The batch takes sin a and cos a from t = tan(a / 2); within 4e-16 of numpy's sin and
    cos, finite for every double (no double is an odd multiple of pi/2), and one input still
    gets Python's math.sin / math.cos exactly."""
    kernel = Kernel([sp.Matrix([[sp.sin(X), sp.cos(X), sp.sin(X) * sp.cos(X)]])], [X])
    a = np.array(angles)
    batch = kernel(a[:, None])[:, 0, 0]
    assert np.all(np.isfinite(batch))
    np.testing.assert_allclose(batch[:, 0], np.sin(a), rtol=0, atol=4e-16)
    np.testing.assert_allclose(batch[:, 1], np.cos(a), rtol=0, atol=4e-16)
    np.testing.assert_allclose(batch[:, 2], np.sin(a) * np.cos(a), rtol=0, atol=4e-16)
    singles = np.array([kernel.single(v) for v in angles])
    np.testing.assert_array_equal(singles[:, :2], np.c_[[math.sin(v) for v in angles],
                                                        [math.cos(v) for v in angles]])


def test_a_lone_sine_keeps_numpy_s_sine():
    kernel = Kernel([sp.Matrix([[sp.sin(X), sp.cos(Y)]])], [X, Y])
    a = np.linspace(-7, 7, 101)
    np.testing.assert_array_equal(kernel(np.c_[a, a])[:, 0, 0], np.c_[np.sin(a), np.cos(a)])


def wrapped_atan2(y, x, atan2=math.atan2):
    """atan2 with -pi made +pi: the expected value, from Python's (or numpy's) own atan2."""
    angle = float(atan2(y, x))
    return math.pi if angle == -math.pi else angle


EDGES = [(0.0, 0.0), (-0.0, -0.0), (0.0, -0.0), (-0.0, 0.0), (0.0, -3.0), (-0.0, -3.0),
         (-2.4e-23, -1.0), (-5e-324, -1e300), (1.0, 0.0)]


@given(st.floats(-10, 10), st.floats(-10, 10))
def test_angle_is_atan2_in_the_half_open_range_and_zero_at_the_origin(y0, x0):
    """Angle(y, x): atan2 in (-pi, pi] (-pi, for y = -0.0 or a tiny y < 0 with x < 0, made
    +pi) and 0 where x = y = 0; Wrap(atan2(y, x)) the same but at the origin; one input
    (Python's atan2) and a batch (numpy's, which may differ from it in the last digit)."""
    kernel = Kernel([sp.Matrix([[Angle(Y, X), Wrap(sp.atan2(Y, X))]])], [Y, X])
    for y, x in [(y0, x0), *EDGES]:
        for got, atan2 in ((kernel.single(y, x), math.atan2),
                           (kernel(np.array([[y, x]]))[0, 0, 0].tolist(), np.arctan2)):
            angle = wrapped_atan2(y, x, atan2)
            assert got == [0.0 if x == y == 0 else angle, angle]
            assert all(-math.pi < a <= math.pi for a in got)


def test_largest_drops_a_zero_beside_a_nonnegative_argument():
    assert Largest(sp.Float(0.0), sp.sqrt(Largest(X, 0))) == sp.sqrt(Largest(X, 0))
    assert Largest(Largest(X, 0), 0) == Largest(X, 0)
    assert Largest(X, 0).is_nonnegative and Largest(X, Y).is_nonnegative is None


def test_the_2r_closed_form_lambdifies_with_numpy_and_is_zero_at_the_origin():
    """planar_2r_expressions is public sympy: sympy's own lambdify (numpy) evaluates it without
    robotlab's kernel names, as the kernels do; theta1 at the origin is the number 0."""
    from robotlab import report_arm
    from robotlab.algorithms import ik

    x, y = sp.symbols("x y", real=True)
    theta1, theta2, _ = ik.planar_2r_expressions(x, y, 1, 8, 8)
    rng = np.random.default_rng(4)
    px, py = rng.uniform(-11, 11, (2, 50))
    angles = np.c_[sp.lambdify((x, y), [theta1, theta2], "numpy")(px, py)].T
    np.testing.assert_allclose(angles, ik.ik_frame3(report_arm(), px, py, 0.0)[:, :2], atol=1e-12)
    # and, independently of robotlab's kernels, the elbow's end is the target (by hand)
    reach = np.hypot(px, py) <= 16
    elbow_end = 8 * np.exp(1j * angles[:, 0]) + 8 * np.exp(1j * angles.sum(axis=1))
    np.testing.assert_allclose(elbow_end[reach], (px + 1j * py)[reach], atol=1e-9)
    assert theta1.subs({x: 0, y: 0}) == 0
    assert sp.lambdify(x, Wrap(x), "numpy")(np.array([4.0])) == pytest.approx(4 - 2 * np.pi)
