"""Whole-arm IK of the report's arm: every reachable pose solved within the joint limits, the
solution set, one target and a batch alike; every answer checked by forward kinematics."""

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

import robotlab as rl
from robotlab.algorithms import ik

ARM = rl.report_arm()
angles = st.floats(-np.pi, np.pi, allow_nan=False)
# The slide over its stroke, with its ends and the stretched/folded elbow (singular) often.
strokes = st.one_of(st.floats(0, 5), st.sampled_from([0.0, 5.0]), st.floats(4.999, 5),
                    st.floats(0, 1e-3))
elbows = st.one_of(angles, st.sampled_from([0.0, np.pi, -np.pi]), st.floats(-1e-6, 1e-6))
postures = st.tuples(angles, elbows, angles, strokes, angles).map(np.array)


def pose_of(q):
    T = ARM.fk(q)
    return T, (float(T[0, 3]), float(T[1, 3]), float(rl.planar_angle(T)))


def assert_same_joints(a, b, atol=1e-12):
    """Joint values equal to ``atol``, angles as angles: theta = pi and theta = -pi (a hair to
    either side of the cut, as rounding decides) are one posture."""
    difference = np.asarray(a) - np.asarray(b)
    angles = [k for k, kind in enumerate(ARM.dh.kinds[:difference.shape[-1]]) if kind == "R"]
    difference[..., angles] = rl.wrap(difference[..., angles])
    np.testing.assert_allclose(difference, 0, atol=atol)


def assert_reaches(q, T, atol=1e-9):
    np.testing.assert_allclose(ARM.fk(q), T, atol=atol)
    assert np.all((q[..., 3] >= 0) & (q[..., 3] <= 5)), q


@given(postures, st.sampled_from([1, -1]))
def test_ik_tool_auto_solves_every_reachable_pose_within_the_limits(q_true, branch):
    """Poses from FK of joints within the limits: always solved (policy, else the search)."""
    T, pose = pose_of(q_true)
    q = rl.ik_tool_auto(ARM, *pose, branch=branch)
    assert_reaches(q, T, atol=1e-7 if abs(np.sin(q_true[1])) < 1e-5 else 1e-9)


@given(st.lists(postures, min_size=1, max_size=20))
def test_one_target_and_a_batch_agree(qs):
    Q = np.array(qs)
    T = ARM.fk(Q)
    x, y, psi = T[:, 0, 3], T[:, 1, 3], rl.planar_angle(T)
    batch = rl.ik_tool_auto(ARM, x, y, psi)
    singles = np.array([rl.ik_tool_auto(ARM, *map(float, p)) for p in zip(x, y, psi, strict=True)])
    assert_reaches(batch, T, atol=1e-7)
    assert_reaches(singles, T, atol=1e-7)
    # Equal to rounding, away from the stretched elbow (where sqrt(rounding) shows).
    regular = np.abs(np.sin(batch[:, 1])) > 1e-3
    assert_same_joints(batch[regular], singles[regular])
    frame3 = rl.ik_frame3(ARM, np.c_[ik.frame3_pose(ARM, Q)], branch=-1)
    single3 = np.array([rl.ik_frame3(ARM, *map(float, p), branch=-1)
                        for p in ik.frame3_pose(ARM, Q)])
    regular = np.abs(np.sin(frame3[:, 1])) > 1e-3
    assert_same_joints(frame3[regular], single3[regular])


def test_the_policy_keeps_mid_stroke_where_it_reaches():
    """Where d4 = 2.5 reaches the pose, the answer is the policy's: d4 = 2.5 and frame 3 at
    sqrt(128) from the base whenever the circle passes there."""
    rng = np.random.default_rng(3)
    Q = rng.uniform([-np.pi, -np.pi, -np.pi, 0, -np.pi], [np.pi, np.pi, np.pi, 5, np.pi],
                    size=(2000, 5))
    T = ARM.fk(Q)
    x, y, psi = T[:, 0, 3], T[:, 1, 3], rl.planar_angle(T)
    q = rl.ik_tool_auto(ARM, x, y, psi)
    assert_reaches(q, T)
    searched = q[:, 3] != 2.5
    assert 0 < searched.mean() < 0.1  # the policy's misses, each solved by another d4
    with pytest.raises(rl.UnreachableError) as info:
        rl.ik_tool_auto(ARM, x, y, psi, fixed=[2.5])
    np.testing.assert_array_equal(info.value.mask, searched)
    r3 = np.linalg.norm(ARM.frames(q)[:, 3, :2, 3], axis=-1)
    on_policy = np.isclose(np.abs(q[:, 1]), np.pi / 2)
    np.testing.assert_allclose(r3[on_policy], np.hypot(8, 8), atol=1e-9)


@given(postures)
@example(np.array([1.5, 0.0, np.pi, 0.0, 0.0]))  # stretched elbow, slide at its limit
def test_the_solution_set_holds_the_pose_s_own_joints_and_only_solutions(q_true):
    T, pose = pose_of(q_true)
    solutions = ik.tool_solutions(ARM, *pose)
    assert any(lo - 1e-9 <= q_true[3] <= hi + 1e-9 for lo, hi in solutions.intervals)
    rng = np.random.default_rng(0)
    for lo, hi in solutions.intervals:
        for d in (lo, hi, rng.uniform(lo, hi)):
            arcs = solutions.theta_intervals(d)
            assert arcs, (d, solutions)
            for a, b in arcs:
                for theta in (a, b, rng.uniform(a, b)):
                    for branch in solutions.branches:
                        np.testing.assert_allclose(ARM.fk(solutions.joints(d, theta, branch)), T,
                                                   atol=1e-6)
    own = solutions.theta_intervals(float(np.clip(q_true[3], 0, 5)))
    assert all(-np.pi < a <= np.pi and a <= b for a, b in own)
    into = [np.mod(q_true[4] - a + 1e-7, 2 * np.pi) - 1e-7 for a, _ in own]
    assert any(offset <= b - a + 1e-7 for offset, (a, b) in zip(into, own, strict=True))


@given(st.floats(0, 2 * np.pi), st.floats(0, 2 * np.pi), st.floats(20, 32))
def test_the_solution_set_is_empty_exactly_when_ik_tool_auto_raises(direction, psi, distance):
    x, y = distance * np.cos(direction), distance * np.sin(direction)
    solutions = ik.tool_solutions(ARM, x, y, psi)
    if solutions:
        lo, hi = solutions.intervals[0]
        theta = solutions.theta_intervals((lo + hi) / 2)[0][0]
        np.testing.assert_allclose(ARM.fk(solutions.joints((lo + hi) / 2, theta))[:2, 3], [x, y],
                                   atol=1e-7)
        assert_reaches(rl.ik_tool_auto(ARM, x, y, psi), rl.planar_target(x, y, psi), atol=1e-7)
    else:
        with pytest.raises(rl.UnreachableError, match="no joints within the limits"):
            rl.ik_tool_auto(ARM, x, y, psi)


def test_tool_solutions_needs_an_arm_like_the_report_s_and_one_pose():
    with pytest.raises(ValueError, match="one limited slide"):
        ik.tool_solutions(rl.planar_3r(), 1.0, 1.0, 0.0)
    with pytest.raises(ValueError, match=r"takes one pose: .* got shape \(1,\); call it once"):
        ik.tool_solutions(ARM, np.array([10.0]), 5.0, 0.3)
    assert ik.tool_solutions(ARM, np.float64(10.0), np.array(5.0), 0.3).intervals  # 0-d: one


def test_chapter_05_s_policy_on_the_rectangle_crosses_exactly_the_links_the_text_names():
    """Chapter 05, section 4: with d4 = 2.5, theta5 = 0, psi = 0 the drawing crosses L1 with L4
    and the tool link, and L2 with L4 (sampled as the chapter samples it)."""
    from robotlab.algorithms import trajectory

    arm = rl.report_arm()
    xy = trajectory.report_rectangle().positions(np.linspace(0, 20, 2001))
    q_tool = rl.ik_tool(arm, xy[:, 0], xy[:, 1], 0.0, [2.5, 0.0], branch=+1)
    pairs = {pair for q in q_tool[::20] for pair in rl.self_collisions(arm, q)}
    assert pairs == {("1-2", "4-5"), ("1-2", "5-tool"), ("2-3", "4-5")}


@pytest.mark.parametrize("branch", [1, -1])
def test_a_batch_with_poses_the_policy_misses_agrees_with_one_call_per_pose(branch):
    """The batch decides in one pass where d4 = 2.5 reaches and searches the stroke elsewhere;
    one call per pose tries the policy first, then the search: the same joints."""
    rng = np.random.default_rng(11)
    Q = rng.uniform([-np.pi, -np.pi, -np.pi, 0, -np.pi], [np.pi, np.pi, np.pi, 5, np.pi],
                    (400, 5))
    T = ARM.fk(Q)
    x, y, psi = T[:, 0, 3], T[:, 1, 3], rl.planar_angle(T)
    batch = rl.ik_tool_auto(ARM, x, y, psi, branch=branch)
    singles = np.array([rl.ik_tool_auto(ARM, *map(float, p), branch=branch)
                        for p in zip(x, y, psi, strict=True)])
    assert_reaches(batch, T, atol=1e-7)
    assert np.sum(batch[:, 3] != 2.5) >= 5  # the search was needed
    regular = np.abs(np.sin(batch[:, 1])) > 1e-3
    assert_same_joints(batch[regular], singles[regular])


OTHER_ARMS = [rl.report_arm(L2=6.0), rl.report_arm(L1=5.0, L2=9.0, L4=3.0, L5=2.0)]


@pytest.mark.parametrize("arm", OTHER_ARMS, ids=["L2=6", "L1=5,L2=9,L4=3,L5=2"])
@given(st.lists(postures, min_size=1, max_size=10), st.sampled_from([1, -1]))
def test_arms_with_unequal_links_solve_every_reachable_pose_one_and_batch(arm, qs, branch):
    """Links of unequal length (frame 3's reach an annulus, theta1 by the general elbow
    formula): FK of every answer is the pose, one target and a batch alike."""
    Q = np.array(qs)
    T = arm.fk(Q)
    x, y, psi = T[:, 0, 3], T[:, 1, 3], rl.planar_angle(T)
    batch = rl.ik_tool_auto(arm, x, y, psi, branch=branch)
    singles = np.array([rl.ik_tool_auto(arm, *map(float, p), branch=branch)
                        for p in zip(x, y, psi, strict=True)])
    for q in (batch, singles):
        np.testing.assert_allclose(arm.fk(q), T, atol=1e-7)
        assert np.all((q[..., 3] >= 0) & (q[..., 3] <= 5)), q


@pytest.mark.parametrize("psi", [0.0, np.pi, -np.pi / 2, 0.7])
def test_frame_5_at_the_base_is_solved_as_any_other_pose(psi):
    """The tool 4 from the base pointing away from it puts frame 5 at the base (D = 0): every
    theta5 turns frame 3 about the base, none is singled out, and the answer still reaches the
    pose with frame 3 at sqrt(5^2 + 2.5^2) from the base. (psi = 0 and pi make D exactly 0
    in the batch too.)"""
    x, y = 4 * np.cos(psi), 4 * np.sin(psi)
    target = rl.planar_target(x, y, psi)
    pair = rl.ik_tool_auto(ARM, np.array([x, x]), np.array([y, y]), np.array([psi, psi]))
    for q in (rl.ik_tool_auto(ARM, x, y, psi), pair[0]):
        assert_reaches(q, target, atol=1e-12)
        assert q[3] == 2.5
        np.testing.assert_allclose(np.hypot(*ARM.frames(q)[3, :2, 3]), np.hypot(5, 2.5),
                                   atol=1e-12)


def test_the_solution_set_with_frame_5_at_the_base_is_every_theta5():
    """D = 0: frame 3 circles the base at rho = sqrt(25 + d4^2) <= 16 whatever theta5 is, so
    each d4 of the stroke keeps the whole circle of theta5 (once a ZeroDivisionError: one
    input's code divided by D rho before looking at the guard)."""
    solutions = ik.tool_solutions(ARM, 4.0, 0.0, 0.0)
    assert solutions.intervals == ((0.0, 5.0),)
    for d in (0.0, 2.5, 5.0):
        (start, end), = solutions.theta_intervals(d)
        assert end - start == pytest.approx(2 * np.pi)
        for theta in np.linspace(start, end, 7):
            for branch in solutions.branches:
                assert_reaches(solutions.joints(d, theta, branch), rl.planar_target(4.0, 0, 0),
                               atol=1e-12)


@pytest.mark.parametrize("y", [1e-158, 1e-161, 2e-162, 1e-310, 5e-324])
def test_frame_5_a_hair_from_the_base_is_solved_one_target_and_batch(y):
    """Frame 5 at (0, y) with y tiny: xn^2 + yn^2 is subnormal (the batch's distance lost its
    digits: the answer missed by up to 0.56 m) or 1 / D overflows (one target raised). Below
    1e-150 m frame 5 counts as at the base, where every theta5 reaches the pose."""
    target = rl.planar_target(4.0, y, 0.0)
    assert_reaches(rl.ik_tool_auto(ARM, 4.0, y, 0.0), target, atol=1e-12)
    assert_reaches(rl.ik_tool_auto(ARM, np.array([4.0]), np.array([y]), np.array([0.0]))[0], target,
                   atol=1e-12)


def test_a_pose_too_far_out_to_square_is_refused_not_nan():
    """A coordinate of 1e200 overflows the batch's squares (NaN joints were returned for it);
    now refused like any other pose out of reach, the other poses' fate unchanged."""
    with pytest.raises(rl.UnreachableError, match=r"1 of 2 poses; first at index \(0,\)\), the "
                                                  r"pose is too far out to compute") as info:
        rl.ik_tool_auto(ARM, np.array([1e200, 10.0]), np.array([0.0, 5.0]), np.array([0.0, 0.3]))
    assert info.value.mask.tolist() == [True, False]
    with pytest.raises(rl.UnreachableError, match="no nearer to the base than 1e"):
        rl.ik_tool_auto(ARM, 1e200, 0.0, 0.0)
    with pytest.raises(rl.UnreachableError, match=r"first at index \(0,\): 1e\+300 from the"):
        rl.ik_frame3(ARM, np.array([1e300, 1.0]), np.array([0.0, 1.0]), 0.0)


def test_a_link_of_zero_length_is_refused_by_the_closed_form():
    with pytest.raises(ValueError, match=r"links of positive length, got L1 = 8, L2 = 0.*solve_ik"):
        rl.ik_frame3(rl.report_arm(L2=0), 0.0, 8.0, 0.0)


@pytest.mark.parametrize("turns", [3, 1e3, 1e8, 1e14])
def test_a_target_angle_many_turns_out_is_the_same_pose(turns):
    """psi + 2 pi k: the pose the double stands for (sin and cos reduce it exactly); the
    closed forms' sums with psi lost 0.06 rad at 1e15 before psi was taken back first."""
    x, y = 10.0, 5.0
    psi = 0.3 + 2 * np.pi * turns
    target = rl.planar_target(x, y, psi)
    batch = [np.array([v]) for v in (x, y, psi)]
    for q in (rl.ik_tool_auto(ARM, x, y, psi), rl.ik_tool_auto(ARM, *batch)[0],
              rl.ik_tool(ARM, x, y, psi, [2.5, 0.4]), rl.ik_tool(ARM, *batch, [2.5, 0.4])[0]):
        assert_reaches(q, target, atol=1e-9)
    solutions = ik.tool_solutions(ARM, x, y, psi)
    assert_reaches(solutions.joints(2.5, solutions.theta_intervals(2.5)[0][0]), target)
    frame3 = rl.ik_frame3(ARM, x, y, psi)
    np.testing.assert_allclose(ik.frame3_pose(ARM, frame3)[:2], [x, y], atol=1e-9)
    assert np.isclose(np.cos(frame3.sum()), np.cos(psi)) and np.isclose(np.sin(frame3.sum()),
                                                                         np.sin(psi))
