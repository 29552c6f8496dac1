"""The report's printed numbers (section 2.3), reproduced by robotlab.

The matrices below are typed in from the report's MATLAB session; robotlab did not produce
them. The report's example used a4 = 7 (``ma_trans(pi/2, 7, 0, 0)``) while its program
(``L4=5``) uses L4 = 5 (erratum 2.M4; Table 1 keeps l4 symbolic).
"""

import numpy as np
import pytest
import sympy as sp

import robotlab as rl
from robotlab.course.report_code import ma_trans

# >> [T43]=ma_trans(pi/2,0,0,pi) and >> [T54]=ma_trans(pi/2,7,0,0), as printed.
REPORT_T43 = np.array([[-1, 0, 0, 0], [0, 0, -1, 0], [0, -1, 0, 0], [0, 0, 0, 1]])
REPORT_T54 = np.array([[1, 0, 0, 7], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
REPORT_T21 = np.array([[1, 0, 0, 8], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


@pytest.mark.parametrize(("row", "expected"), [
    ((0, 0, 0, 0), np.eye(4)), ((0, 8, 0, 0), REPORT_T21), ((sp.pi / 2, 0, 0, sp.pi), REPORT_T43),
    ((sp.pi / 2, 7, 0, 0), REPORT_T54),
])
def test_link_transform_reproduces_printed_matrices(row, expected):
    alpha, a, d, theta = row
    T = np.array(rl.link_transform(alpha, a, d, theta), dtype=float)
    np.testing.assert_allclose(T, expected, atol=1e-15)


def test_link_transform_is_ma_trans_symbolically():
    alpha, a, d, theta = sp.symbols("alpha a d theta")
    cA, sA, cQ, sQ = sp.cos(alpha), sp.sin(alpha), sp.cos(theta), sp.sin(theta)
    ma = sp.Matrix([[cQ, -sQ, 0, a], [sQ * cA, cQ * cA, -sA, -sA * d],
                    [sQ * sA, cQ * sA, cA, cA * d], [0, 0, 0, 1]])
    assert sp.simplify(rl.link_transform(alpha, a, d, theta) - ma) == sp.zeros(4, 4)


def test_report_P0_with_the_example_link_length():
    """P5 = [4 0 0 0]' gives P0 = [-4 0 0 0]'; P5 = [4 0 0 1]' gives [5 0 0 1]' (L4 = 7)."""
    arm = rl.report_arm(L4=7, L5=0)  # the example multiplies P5 by T10..T54 itself
    T05 = arm.fk([0, 0, 0, 0, 0])
    np.testing.assert_allclose(T05 @ [4, 0, 0, 0], [-4, 0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(T05 @ [4, 0, 0, 1], [5, 0, 0, 1], atol=1e-12)
    chain = ma_trans(0, 0, 0, 0) @ REPORT_T21 @ REPORT_T21 @ REPORT_T43 @ REPORT_T54
    np.testing.assert_allclose(T05, chain, atol=1e-12)


def test_report_arm_zero_posture_puts_tool_at_7_0_0():
    """16 along x, back L4 = 5 (x4 = -x3 since theta4 = 180 deg), back L5 = 4: x = 7."""
    T = rl.report_arm().fk([0, 0, 0, 0, 0])
    np.testing.assert_allclose(T[:3, 3], [7, 0, 0], atol=1e-12)
    np.testing.assert_allclose(T[:3, :3], np.diag([-1, -1, 1]), atol=1e-12)


def test_link_transform_takes_a_table_rows_order_as_ma_trans_does():
    """Positional arguments in the row's order (alpha, a, d, theta), with d and theta nonzero
    and different, so that a swapped order could not pass: the report's ma_trans (typed in
    from section 2.3) gives the same matrix."""
    row = (0.7, 3.0, 1.5, 0.4)
    np.testing.assert_allclose(np.array(rl.link_transform(*row), dtype=float),
                               ma_trans(*row), atol=1e-15)
