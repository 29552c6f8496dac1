"""Resolved-rate motion (chapter 05): the damped-least-squares step and the null-space
projector against their definitions (numpy's pseudo-inverse, the 5 x 5 normal equations), the
motion along a line against its stated error and against the closed form (ik_tool)."""

import numpy as np
import pytest
from hypothesis import given

import robotlab as rl
from robotlab.algorithms import resolved_rate as rr
from tests.unit.strategies import joint_values

ARM = rl.report_arm()
# the chapter's line: ends (x, y, psi), and its start posture with the slide nearly retracted
A, B = (10.0, -10.0, -0.5), (-5.0, 15.0, np.pi / 2)


def planar_jacobian(q):
    return ARM.jacobian(q)[rr.PLANAR_ROWS]


@given(joint_values("RRRPR"))
def test_the_damped_step_solves_the_normal_equations_and_tends_to_the_pseudo_inverse(q):
    J = planar_jacobian(q)
    dx = np.array([0.3, -0.2, 0.1])
    if np.linalg.svd(J, compute_uv=False)[-1] < 1e-3:
        return  # (nearly) singular: the pseudo-inverse itself is ill-defined
    np.testing.assert_allclose(rr.dls_step(J, dx, 0.0), np.linalg.pinv(J) @ dx, atol=1e-8)
    damped = np.linalg.solve(J.T @ J + 0.3**2 * np.eye(5), J.T @ dx)  # the 5 x 5 form
    np.testing.assert_allclose(rr.dls_step(J, dx, 0.3), damped, atol=1e-10)


@given(joint_values("RRRPR"))
def test_the_null_space_projector_leaves_the_tool_still_and_has_rank_two(q):
    J = planar_jacobian(q)
    if np.linalg.svd(J, compute_uv=False)[-1] < 1e-3:
        return
    P = rr.null_space_projector(J)
    np.testing.assert_allclose(J @ P, 0, atol=1e-9)
    np.testing.assert_allclose(P @ P, P, atol=1e-9)
    np.testing.assert_allclose(P, P.T, atol=1e-9)
    assert np.linalg.matrix_rank(P, tol=1e-8) == 2  # 5 joints - 3 task coordinates


def test_a_null_space_motion_moves_the_tool_only_to_second_order():
    """The chapter's 'slide alone': d4 + 1 m with the other joints compensating."""
    q = rl.ik_tool_auto(ARM, *A)
    P = rr.null_space_projector(planar_jacobian(q))
    direction = P[:, 3] / P[3, 3]
    moved = []
    for eps in (1e-2, 1e-3):
        before, after = ARM.fk(q), ARM.fk(q + eps * direction)
        moved.append(np.linalg.norm(after[:2, 3] - before[:2, 3]))
    assert moved[1] < moved[0] / 50  # O(eps^2): ten times smaller eps, ~100 times less motion


def test_the_tool_follows_the_line_within_a_millimetre_and_the_error_is_second_order():
    q0 = rl.ik_tool_auto(ARM, *A)
    motion = rr.follow_line(ARM, A, B, q0, steps=400)
    assert motion.deviation().max() < 1e-3 and motion.error().max() < 1e-3
    np.testing.assert_allclose(motion.targets[[0, -1]], [A, B], atol=1e-12)
    fine = rr.follow_line(ARM, A, B, q0, steps=800)
    assert fine.error().max() < motion.error().max() / 3  # halving the step: about a quarter
    # the tool's pose is forward kinematics of the joints
    T = ARM.fk(motion.q)
    np.testing.assert_allclose(motion.tool[:, :2], T[:, :2, 3], atol=1e-12)
    # it ends on the pose the closed form reaches (ik_tool_auto: another posture, same tool)
    closed = ARM.fk(rl.ik_tool_auto(ARM, *B))
    np.testing.assert_allclose(T[-1][:2, 3], closed[:2, 3], atol=1e-3)
    np.testing.assert_allclose(T[-1][:2, :2], closed[:2, :2], atol=1e-3)


def test_with_the_spare_joints_locked_the_motion_is_the_closed_form():
    """d4 and theta5 held: three joints for three task coordinates, no redundancy left, so the
    resolved-rate joints must be ik_tool's at every sample (same elbow)."""
    start, end = (14.0, -4.0, 0.0), (8.0, 8.0, 0.5)
    q0 = rl.ik_tool_auto(ARM, *start)
    motion = rr.follow_line(ARM, start, end, q0, steps=400, free=[0, 1, 2])
    np.testing.assert_allclose(motion.q[:, 3:], np.broadcast_to(q0[3:], (401, 2)), atol=0)
    targets = motion.targets
    closed = rl.ik_tool(ARM, targets[:, 0], targets[:, 1], targets[:, 2], q0[3:],
                         branch=int(np.sign(q0[1])))
    difference = rl.wrap(closed[:, :3] - motion.q[:, :3])
    assert np.abs(difference).max() < 1e-3


def test_the_null_space_objective_keeps_the_slide_in_its_stroke_on_the_same_line():
    """The chapter's section 7: from d4 = 0.5 m the least-norm motion leaves [0, 5] m, the
    objective brings d4 towards 2.5 m, and both keep the tool on the line."""
    q0 = rl.ik_tool_auto(ARM, *A, fixed=[0.5])
    least_norm = rr.follow_line(ARM, A, B, q0)
    with_objective = rr.follow_line(ARM, A, B, q0, null_gain=2.0)
    assert least_norm.q[:, 3].min() < -0.4
    assert with_objective.q[:, 3].min() >= 0.5 - 1e-9 and with_objective.q[:, 3].max() < 5
    assert abs(with_objective.q[-1, 3] - 2.5) < 0.3
    for motion in (least_norm, with_objective):
        assert motion.deviation().max() < 1e-3


def test_joint_space_interpolation_bows_away_from_the_line():
    """The chapter's section 6: same ends, the joint-space tool path is metres off the line."""
    q_start, q_end = rl.ik_tool_auto(ARM, *A), rl.ik_tool_auto(ARM, *B)
    q = rr.joint_interpolation(q_start, q_end, 400)
    np.testing.assert_allclose(q[[0, -1]], [q_start, q_end], atol=1e-12)
    tool = ARM.fk(q)[:, :2, 3]
    np.testing.assert_allclose(tool[[0, -1]], [A[:2], B[:2]], atol=1e-9)
    assert rr.distance_from_line(tool, A, B).max() > 5


@pytest.mark.parametrize(("call", "message"), [
    (lambda: rr.follow_line(ARM, A, B, [0, 0, 0]), "q0 must be one posture of 5 joints"),
    (lambda: rr.follow_line(ARM, A, B, np.zeros(5), steps=0), "steps must be a whole number"),
    (lambda: rr.follow_line(ARM, A, B, np.zeros(5), damping=-1), "damping must be"),
    (lambda: rr.follow_line(ARM, A, B, np.zeros(5), null_gain=np.nan), "null_gain must be"),
    (lambda: rr.follow_line(ARM, A, B, np.zeros(5), free=[7]), "free must list joint indices"),
    (lambda: rr.follow_line(ARM, (1, 2), B, np.zeros(5)), "planar poses"),
    (lambda: rr.joint_interpolation([0, 0], [1, 2, 3], 4), "two postures of the same joints"),
])
def test_bad_input_says_what_is_wrong(call, message):
    with pytest.raises(ValueError, match=message):
        call()
