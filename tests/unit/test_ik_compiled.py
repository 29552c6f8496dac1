"""The compiled closed forms are the readable ones: robotlab.algorithms.ik's formulas (chapter
04's law of cosines, theta2 = atan2(+-sqrt(1 - k^2), k), chapter 05's policy), evaluated
exactly by sympy at the same inputs, against what ik_compiled's kernels give; and where the
formulas as written lose digits in floating point, the kernels do not."""

import math

import numpy as np
import pytest
import sympy as sp

import robotlab as rl
from robotlab.algorithms import ik
from robotlab.algorithms import ik_compiled as compiled
from robotlab.core.codegen import Kernel


def exact(value) -> float:
    return float(sp.N(value, 40))


def exact_frame3(x, y, phi, branch, L1, L2):
    """chapter 04's theta1, theta2, theta3 at these floats, in exact arithmetic."""
    values = ik.frame3_angles(*map(sp.Rational, (x, y, phi)), branch, *map(sp.Rational, (L1, L2)))
    return np.array([exact(v) for v in values[:3]])


@pytest.mark.parametrize("L2", [8.0, 6.0, 11.0])
def test_ik_frame3_is_chapter_04_s_formulas(L2):
    """Inside the annulus (1e-3 from its edges) to a few rounding errors, both branches."""
    arm = rl.report_arm(L2=L2)
    inner, outer = abs(8 - L2), 8 + L2
    rng = np.random.default_rng(1)
    for _ in range(30):
        r, a, phi = rng.uniform(inner + 1e-3, outer - 1e-3), rng.uniform(-4, 4), rng.uniform(-4, 4)
        x, y = r * math.cos(a), r * math.sin(a)
        for branch in (1, -1):
            q = rl.ik_frame3(arm, x, y, phi, branch)
            np.testing.assert_allclose(rl.wrap(q - exact_frame3(x, y, phi, branch, 8, L2)), 0,
                                       atol=1e-14)


@pytest.mark.parametrize("r", [1e-3, 1e-6, 1e-9, 1e-12])
def test_near_the_folded_arm_the_kernels_keep_every_digit(r):
    """L1 = L2, frame 3 r from the base: k is within r^2 / 128 of -1. The kernels factor
    1 - k^2 into (L1 + L2 - r)(L1 + L2 + r) r^2 / (4 L1^2 L2^2) and keep every digit, with
    the lengths as inputs (ik_frame3) or as numbers (the whole arm's kernels)."""
    x, y = r * math.cos(0.7), r * math.sin(0.7)
    np.testing.assert_allclose(rl.ik_frame3(rl.report_arm(), x, y, 0.0),
                               exact_frame3(x, y, 0.0, 1, 8, 8), rtol=0, atol=1e-15)
    closed = ik._closed(rl.report_arm())
    tool = rl.report_arm().fk([*rl.ik_frame3(rl.report_arm(), x, y, 0.0), 2.5, 0.4])
    pose = (tool[0, 3], tool[1, 3], math.atan2(tool[1, 0], tool[0, 0]))
    theta1, theta2, _, x3, y3, _ = closed.tool.single(*pose, 2.5, 0.4, 1.0)
    np.testing.assert_allclose([theta1, theta2], exact_frame3(x3, y3, 0.0, 1, 8, 8)[:2],
                               rtol=0, atol=1e-15)


def test_the_formula_as_written_loses_those_digits():
    """Why the kernels rewrite it: 1 - k^2 evaluated as written keeps only the digits of k's
    rounding, and theta2 at 1e-6 m from the base is off by 3e-10 rad."""
    x, y = 1e-6 * math.cos(0.7), 1e-6 * math.sin(0.7)
    X, Y = sp.symbols("x y", real=True)
    as_written = sp.lambdify((X, Y), ik.planar_2r_expressions(X, Y, 1, 8, 8)[1], "numpy")
    assert abs(as_written(x, y) - exact_frame3(x, y, 0.0, 1, 8, 8)[1]) > 1e-10


def test_the_compiled_policy_is_the_readable_one():
    """The policy's theta_n, x3, y3 (frame n anywhere but at the base, the circle crossing
    sqrt(L1^2 + L2^2) or not) equal chapter 05's formulas in exact arithmetic."""
    steps, values = compiled.shared_formula(ik.DERIVATION, "policy")
    at = compiled.AT
    inputs = [*compiled.LENGTHS, *(at[k] for k in compiled.FRAME_N)]
    kernel = Kernel([sp.Matrix([values])], inputs, steps)
    rng = np.random.default_rng(2)
    for _ in range(40):
        xn, yn = rng.uniform(-20, 20, 2)
        angle, (ax, ay) = rng.uniform(-4, 4), rng.uniform(-6, 6, 2)
        point = [8.0, 8.0, xn, yn, math.cos(angle), math.sin(angle), ax, ay]
        theta_n, x3, y3 = ik.policy(*map(sp.Rational, point))
        got = kernel.single(*point)
        assert abs(rl.wrap(got[0] - exact(theta_n))) < 1e-13
        np.testing.assert_allclose(got[1:], [exact(x3), exact(y3)], rtol=0, atol=1e-13)


def test_the_rewrites_are_identities_and_guard_the_edges():
    """Each rewrite on its own: the distance, the factored radicand, a quotient and a direction
    guarded where the distance is 0, a wrapped sum of angles as one."""
    a, b, c, d = sp.symbols("a b c d", real=True)
    program = compiled.Program()
    r, root, direction, quotient = program.stable_all([
        sp.sqrt(a**2 + b**2), sp.sqrt(1 - (a**2 + b**2) / 4), a / sp.sqrt(a**2 + b**2),
        rl.core.codegen.clip((4 - a**2 - b**2) / sp.sqrt(a**2 + b**2), -1, 1)])
    angle = program.stable(rl.core.codegen.Wrap(sp.atan2(b, a) - sp.atan2(d, c)))
    kernel = Kernel([sp.Matrix([[r, root, direction, quotient, angle]])], [a, b, c, d],
                    program.steps)
    for point in [(0.3, -1.2, 2.0, 0.5), (-1.9, 0.1, -1.0, -1.0)]:
        exact_values = [math.hypot(*point[:2]), math.sqrt(1 - math.hypot(*point[:2])**2 / 4),
                        point[0] / math.hypot(*point[:2]),
                        max(-1, min(1, (4 - math.hypot(*point[:2])**2) / math.hypot(*point[:2]))),
                        float(rl.wrap(math.atan2(point[1], point[0])
                                      - math.atan2(point[3], point[2])))]
        np.testing.assert_allclose(kernel.single(*point), exact_values, rtol=1e-14, atol=1e-15)
    # At the base: the direction is x0 and the clip decides; just outside the reach, 0.
    assert kernel.single(0.0, 0.0, 1.0, 0.0)[1:4] == [1.0, 1.0, 1.0]
    assert kernel.single(2.0 + 1e-15, 0.0, 1.0, 0.0)[1] == 0.0
