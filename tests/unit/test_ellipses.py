"""Velocity (manipulability) and force ellipses: a hand case (the 2R arm, det J = L1 L2 s2)
and the velocity/force duality over random postures, each ellipse checked against the
eigen-decomposition of J J^T (and its inverse), which robotlab.algorithms.ellipses does not use."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import robotlab as rl
from robotlab.algorithms import ellipses
from robotlab.algorithms import trajectory as tr
from robotlab.course.ellipse_figures import plot_ellipses
from tests.unit.strategies import angles, joint_values


@given(st.floats(0.1, 3), st.floats(0.1, 3), angles, angles)
def test_two_link_manipulability_is_l1_l2_sin_theta2(l1, l2, t1, t2):
    """2R arm by hand: x = L1 c1 + L2 c12, y = L1 s1 + L2 s12, so
    J = [[-L1 s1 - L2 s12, -L2 s12], [L1 c1 + L2 c12, L2 c12]] and det J = L1 L2 s2."""
    arm = rl.planar_2r(l1, l2)
    J = ellipses.planar_jacobian(arm, [t1, t2])
    by_hand = np.array([[-l1 * np.sin(t1) - l2 * np.sin(t1 + t2), -l2 * np.sin(t1 + t2)],
                        [l1 * np.cos(t1) + l2 * np.cos(t1 + t2), l2 * np.cos(t1 + t2)]])
    np.testing.assert_allclose(J, by_hand, atol=1e-12)
    assert ellipses.manipulability(J) == pytest.approx(l1 * l2 * abs(np.sin(t2)), abs=1e-12)


def test_two_link_ellipses_at_the_square_elbow_by_hand():
    # Unit links, theta = (0, 90 deg): J = [[-1, -1], [1, 0]], J J^T = [[2, -1], [-1, 1]] with
    # eigenvalues (3 +- sqrt 5) / 2: the velocity semi-axes are their roots, the force ones
    # their inverse roots; the major velocity axis is the eigenvector (1, -(sqrt 5 - 1) / 2).
    J = ellipses.planar_jacobian(rl.planar_2r(1, 1), [0, np.pi / 2])
    velocity, force = ellipses.velocity_ellipse(J), ellipses.force_ellipse(J)
    big, small = np.sqrt((3 + np.sqrt(5)) / 2), np.sqrt((3 - np.sqrt(5)) / 2)
    np.testing.assert_allclose(velocity.lengths, [big, small], atol=1e-12)
    np.testing.assert_allclose(force.lengths, [1 / small, 1 / big], atol=1e-12)
    major = np.array([1, -(np.sqrt(5) - 1) / 2]) / np.hypot(1, (np.sqrt(5) - 1) / 2)
    assert abs(velocity.axes[:, 0] @ major) == pytest.approx(1, abs=1e-12)
    assert abs(force.axes[:, 1] @ major) == pytest.approx(1, abs=1e-12)


def _eigen_axes(matrix):
    """Semi-axes and unit axes of {x : x^T matrix^-1 x <= 1}, largest first (numpy's eigh)."""
    values, vectors = np.linalg.eigh(matrix)
    order = np.argsort(values)[::-1]
    return np.sqrt(values[order]), vectors[:, order]


def _same_axes(a, b):
    return np.allclose(np.abs(np.sum(a * b, axis=0)), 1, atol=1e-7)


@given(joint_values("RRRPR"))
def test_duality_velocity_and_force_ellipses_share_axes_with_inverse_lengths(q):
    arm = rl.report_arm()
    J = ellipses.planar_jacobian(arm, q)
    JJt = J @ J.T
    sigma = np.linalg.svd(J, compute_uv=False)
    if sigma[-1] < 1e-3 * sigma[0]:  # near a singular posture the axes are ill-conditioned
        return
    velocity, force = ellipses.tool_ellipses(arm, q)
    lengths, axes = _eigen_axes(JJt)  # the velocity ellipse: v^T (J J^T)^-1 v <= 1
    np.testing.assert_allclose(velocity.lengths, lengths, rtol=1e-9)
    assert _same_axes(velocity.axes, axes)
    lengths, axes = _eigen_axes(np.linalg.inv(JJt))  # the force ellipse: F^T J J^T F <= 1
    np.testing.assert_allclose(force.lengths, lengths, rtol=1e-7)
    assert _same_axes(force.axes, axes)
    assert _same_axes(force.axes[:, ::-1], velocity.axes)  # the duality: same axes ...
    np.testing.assert_allclose(velocity.lengths * force.lengths[::-1], 1, rtol=1e-9)  # ... 1/σ
    np.testing.assert_allclose(velocity.centre, arm.fk(q)[:2, 3])
    assert ellipses.manipulability(J) == pytest.approx(np.sqrt(np.linalg.det(JJt)), rel=1e-9)
    # Every boundary point is the image of a unit joint rate, and of unit joint loads.
    v, f = velocity.boundary(7) - velocity.centre, force.boundary(7) - force.centre
    np.testing.assert_allclose(np.einsum("ni,ij,nj->n", v, np.linalg.inv(JJt), v), 1,
                               rtol=1e-7)
    np.testing.assert_allclose(np.linalg.norm(f @ J, axis=1), 1, rtol=1e-7)


def test_singular_postures_have_no_force_ellipse_and_zero_manipulability():
    arm = rl.report_arm()
    J = ellipses.planar_jacobian(arm, np.zeros(5))  # the report's start: row v_x is zero
    assert ellipses.manipulability(J) == pytest.approx(0, abs=1e-12)
    assert ellipses.velocity_ellipse(J).lengths[1] == pytest.approx(0, abs=1e-12)
    with pytest.raises(ValueError, match=r"singular.*unbounded along \[-?1\.0, -?0\.0\]"):
        ellipses.force_ellipse(J)
    Q = tr.report_program().positions([0.0, 2.5])
    np.testing.assert_allclose(ellipses.manipulability(ellipses.planar_jacobian(arm, Q)),
                               [0, ellipses.manipulability(ellipses.planar_jacobian(arm, Q[1]))])


def test_bad_jacobians_are_refused_with_the_reason():
    with pytest.raises(ValueError, match=r"two rows v_x, v_y.*shape \(3, 5\)"):
        ellipses.velocity_ellipse(np.ones((3, 5)))
    with pytest.raises(ValueError, match="finite"):
        ellipses.manipulability(np.full((2, 2), np.nan))
    with pytest.raises(ValueError, match=r"one posture's rows"):
        ellipses.force_ellipse(np.ones((4, 2, 5)))


def test_plot_ellipses_draws_one_panel_per_posture_on_common_limits():
    arm = rl.report_arm()
    Q = tr.report_program().positions([2.5, 7.5, 12.5, 17.5])
    fig = plot_ellipses(arm, Q, ["a", "b", "c", "d"], columns=3)
    shown = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in shown] == ["a", "b", "c", "d"]
    assert len({ax.get_xlim() for ax in shown}) == 1
    for ax, q in zip(shown, Q, strict=True):  # each ellipse is centred at the tool
        x, y = arm.fk(q)[:2, 3]
        assert ax.get_xlim()[0] < x < ax.get_xlim()[1]
        assert ax.get_ylim()[0] < y < ax.get_ylim()[1]
    assert "1 m/s as" in fig.legends[0].get_title().get_text()
