"""Inverse kinematics: FK of IK gives the target back, branches, boundaries, errors."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given
from hypothesis import strategies as st

import robotlab as rl
from robotlab.algorithms import ik
from robotlab.algorithms import trajectory as tr
from robotlab.course import report_code as report

ARM = rl.report_arm()
coords = st.floats(-16.5, 16.5, allow_nan=False)
angles = st.floats(-np.pi, np.pi, allow_nan=False)


def frame3_pose(arm, q):
    """(x, y, phi) of frame 3 by forward kinematics."""
    return np.moveaxis(ik.frame3_pose(arm, q), -1, 0)


@given(angles, angles, angles)
def test_frame3_pose_is_the_hand_derived_fk(t1, t2, t3):
    """X0 = L1 c1 + L2 c12, Y0 = L1 s1 + L2 s12, phi = theta1 + theta2 + theta3 (section 3.2)."""
    expected = [8 * np.cos(t1) + 8 * np.cos(t1 + t2), 8 * np.sin(t1) + 8 * np.sin(t1 + t2)]
    for q in ([t1, t2, t3], [t1, t2, t3, 4.0, 1.0]):
        x, y, phi = ik.frame3_pose(ARM, q)
        np.testing.assert_allclose([x, y], expected, atol=1e-12)
        assert abs(rl.wrap(phi - (t1 + t2 + t3))) < 1e-12


@given(coords, coords, angles, st.sampled_from([1, -1]))
def test_fk_of_ik_frame3_is_the_target(x, y, phi, branch):
    assume(np.hypot(x, y) <= 16)
    q3 = rl.ik_frame3(ARM, x, y, phi, branch)
    gx, gy, gphi = frame3_pose(ARM, np.r_[q3, 0, 0])
    np.testing.assert_allclose([gx, gy], [x, y], atol=1e-9)
    assert abs(rl.wrap(gphi - phi)) < 1e-9
    assert np.sin(q3[1]) * branch >= -1e-9  # the branch is the sign of theta2 (pi: both)


@given(st.floats(0, 2 * np.pi), st.floats(0.5, 3), st.floats(0.5, 3))
def test_exact_at_the_outer_and_inner_boundary(direction, L1, L2):
    """Stretched (theta2 = 0) and folded (theta2 = pi): both branches give the target. At the
    folded boundary theta1 is ill-conditioned (rounding in cos theta2 is amplified by
    L2 / |L1 - L2|), so there the branches are compared through their FK only."""
    arm = rl.planar_3r(L1, L2, 1)
    for r, theta2 in ((L1 + L2, 0.0), (abs(L1 - L2), np.pi)):
        x, y = r * np.cos(direction), r * np.sin(direction)
        up, down = rl.ik_frame3(arm, x, y, 0.3, +1), rl.ik_frame3(arm, x, y, 0.3, -1)
        for q in (up, down):
            assert abs(rl.wrap(q[1] - theta2)) < 1e-6
            gx, gy, _ = frame3_pose(arm, q)
            np.testing.assert_allclose([gx, gy], [x, y], atol=1e-6)
        if theta2 == 0.0:
            np.testing.assert_allclose(rl.wrap(up - down), 0, atol=1e-7)


def test_origin_is_defined():
    q = rl.ik_frame3(ARM, 0, 0, 0.5)
    np.testing.assert_allclose(q, [0, np.pi, rl.wrap(0.5 - np.pi)], atol=1e-12)


def test_vectorized_equals_scalar_and_shapes():
    rng = np.random.default_rng(5)
    r, a = rng.uniform(0, 16, 200), rng.uniform(-np.pi, np.pi, 200)
    targets = np.stack([r * np.cos(a), r * np.sin(a), rng.uniform(-3, 3, 200)], axis=-1)
    batch = rl.ik_frame3(ARM, targets, branch=-1)
    assert batch.shape == (200, 3)
    singles = [rl.ik_frame3(ARM, *t, branch=-1) for t in targets]
    np.testing.assert_allclose(batch, singles, atol=1e-12)
    assert rl.ik_frame3(ARM, targets.reshape(20, 10, 3)).shape == (20, 10, 3)


def test_unreachable_targets_raise_with_distance_and_mask():
    message = r"target \(20, 0\) is 20 from the base.*0 <= r <= 16"
    with pytest.raises(rl.UnreachableError, match=message):
        rl.ik_frame3(ARM, 20, 0, 0)
    with pytest.raises(rl.UnreachableError, match=r"2 of 4 targets are unreachable") as info:
        rl.ik_frame3(ARM, [1, 17, 3, 30], [0, 0, 0, 0], 0)
    assert info.value.mask.tolist() == [False, True, False, True]
    assert isinstance(info.value, ValueError)
    arm = rl.planar_3r(3, 1, 1)
    with pytest.raises(rl.UnreachableError, match="2 <= r <= 4"):
        rl.ik_frame3(arm, 1, 0, 0)


@pytest.mark.parametrize(("args", "message"), [
    ((np.nan, 0, 0), "finite"), ((0, 0, np.inf), "finite"),
    ((np.zeros((3, 2)),), r"shape \(\.\.\., 3\)"),
])
def test_bad_targets(args, message):
    with pytest.raises(ValueError, match=message):
        rl.ik_frame3(ARM, *args)
    with pytest.raises(ValueError, match="branch must be"):
        rl.ik_frame3(ARM, 1, 1, 0, branch=2)


def test_ik_frame3_needs_a_planar_start():
    with pytest.raises(ValueError, match="planar RRR chain"):
        rl.ik_frame3(rl.puma560(), 0.1, 0.1, 0)


def test_rectangle_round_trip_both_branches():
    """The report's Figure 5 rectangle, phi = 0: back to the rectangle to 1e-9 (issue 4)."""
    t = np.linspace(0, 20, 2001)
    xy = np.array([report.rectangle_ladder(ti) for ti in t])
    np.testing.assert_allclose(tr.report_rectangle().positions(t), xy, atol=1e-12)
    for branch in (1, -1):
        q3 = rl.ik_frame3(ARM, xy[:, 0], xy[:, 1], 0.0, branch)
        gx, gy, gphi = frame3_pose(ARM, np.c_[q3, np.zeros((len(t), 2))])
        assert np.abs(np.c_[gx, gy] - xy).max() < 1e-9
        assert np.abs(rl.wrap(gphi)).max() < 1e-9


@given(st.floats(-3, 3), st.floats(-3, 3), st.floats(-3, 3), st.floats(0, 5), st.floats(-3, 3),
       st.sampled_from([1, -1]))
def test_ik_tool_round_trip(t1, t2, t3, d4, t5, branch):
    T = ARM.fk([t1, t2, t3, d4, t5])
    psi = np.arctan2(T[1, 0], T[0, 0])
    q = rl.ik_tool(ARM, T[0, 3], T[1, 3], psi, [d4, t5], branch)
    np.testing.assert_allclose(ARM.fk(q), T, atol=1e-9)
    np.testing.assert_allclose(q[3:], [d4, t5])


def test_ik_tool_unreachable_names_the_chosen_joints():
    with pytest.raises(rl.UnreachableError, match="for the chosen d4, theta5"):
        rl.ik_tool(ARM, 30, 0, 0, [0, 0])
    with pytest.raises(ValueError, match=r"2 joints after frame 3 \(d4, theta5\)"):
        rl.ik_tool(ARM, 1, 0, 0, [0, 0, 0])


def test_dls_reaches_random_reachable_poses_within_limits():
    rng = np.random.default_rng(7)
    for _ in range(25):
        q_true = rng.uniform([-3, -3, -3, 0, -3], [3, 3, 3, 5, 3])
        target = ARM.fk(q_true)
        result = rl.solve_ik(ARM, target, q0=[0.1, 0.5, 0.3, 2.5, 0.0], task="planar")
        assert result.converged, result.message
        np.testing.assert_allclose(ARM.fk(result.q), target, atol=1e-8)
        assert 0 <= result.q[3] <= 5


def test_track_path_follows_the_rectangle_and_names_a_failing_target():
    t = np.linspace(0, 20, 41)
    xy = tr.report_rectangle().positions(t)
    targets = np.c_[xy, np.zeros(len(t))]
    path = rl.track_path(ARM, targets, q0=[0.5, 1.0, 1.0, 2.5, 0.0])
    np.testing.assert_allclose(ARM.fk(path.q)[:, :2, 3], xy, atol=1e-8)
    assert np.abs(rl.wrap(rl.planar_angle(ARM.fk(path.q)))).max() < 1e-8
    assert path.iterations.shape == (41,) and ((path.q[:, 3] >= 0) & (path.q[:, 3] <= 5)).all()
    with pytest.raises(rl.UnreachableError, match="target 1 of the path: did not converge"):
        rl.track_path(ARM, [(5, 3, 0), (40, 0, 0)], q0=[0.5, 1.0, 1.0, 2.5, 0.0], max_iter=30)


def test_dls_spatial_arm_and_failure_message():
    puma = rl.puma560()
    q_true = np.array([0.3, -0.6, 0.4, 0.8, 0.9, -0.5])
    result = rl.solve_ik(puma, puma.fk(q_true), q0=q_true + 0.2)
    assert result and np.allclose(puma.fk(result.q), puma.fk(q_true), atol=1e-8)
    far = rl.solve_ik(ARM, (40, 0, 0), task="planar", max_iter=50)
    assert not far.converged and "did not converge" in far.message and "out of reach" in far.message
    assert far.error > 40 - 27.08  # no posture is closer than the arm's full reach
    with pytest.raises(ValueError, match="task must be one of"):
        rl.solve_ik(ARM, np.eye(4), task="xy")


def test_half_angle_roots_solve_the_equation():
    a, b, c, _theta = sp.symbols("a b c theta", real=True)
    solution = rl.half_angle_roots(a, b, c)
    assert sp.expand(solution.discriminant - (a**2 + b**2 - c**2)) == 0
    values = {a: 3, b: -2, c: 1}
    for root in solution.theta_roots:
        th = float(root.subs(values))
        assert abs(3 * np.cos(th) - 2 * np.sin(th) - 1) < 1e-12


def test_symbolic_closed_form_equals_numeric():
    """theta2 = atan2(+-sqrt(1 - k^2), k) with k from the law of cosines, evaluated by sympy."""
    x, y = sp.symbols("x y", real=True)
    k = (x**2 + y**2 - 128) / 128
    for branch in (1, -1):
        theta2 = sp.atan2(branch * sp.sqrt(1 - k**2), k)
        theta1 = sp.atan2(y, x) - sp.atan2(8 * sp.sin(theta2), 8 + 8 * sp.cos(theta2))
        for px, py in [(3, 4), (-5, 9), (10, -2)]:
            q = rl.ik_frame3(ARM, px, py, 0, branch)
            assert float(theta2.subs({x: px, y: py})) == pytest.approx(q[1], abs=1e-12)
            theta1_value = float(rl.wrap(float(theta1.subs({x: px, y: py}))))
            assert theta1_value == pytest.approx(q[0], abs=1e-12)


@pytest.mark.parametrize("length2", [8.0, 4.0])
def test_the_plus_half_angle_root_of_theta1_is_elbow_up(length2):
    """Chapter 04's pairing: theta1 = 2 atan((Y0 + sqrt(X0^2 + Y0^2 - c^2)) / (X0 + c)) is the
    elbow-up (branch -1) theta1, the - root the elbow-down one, anywhere inside the reach."""
    arm = rl.report_arm(L2=length2)
    inner, outer = abs(8 - length2), 8 + length2
    rng = np.random.default_rng(7)
    radius = np.sqrt(rng.uniform((inner + 1e-3)**2, (outer - 1e-3)**2, 500))
    angle = rng.uniform(-np.pi, np.pi, 500)
    x, y = radius * np.cos(angle), radius * np.sin(angle)
    c = (radius**2 + 64 - length2**2) / 16
    for sign, branch in ((1, -1), (-1, 1)):
        half_angle = 2 * np.arctan((y + sign * np.sqrt(radius**2 - c**2)) / (x + c))
        theta1 = rl.ik_frame3(arm, x, y, 0.0, branch)[..., 0]
        np.testing.assert_allclose(rl.wrap(half_angle - theta1), 0, atol=1e-9)


def test_self_collisions():
    assert rl.self_collisions(ARM, [0, np.pi / 2, 0, 5, 0]) == []
    # At q = 0 every link lies on the X0 axis, as intervals of x (by hand from the DH table):
    # link 1 [0, 8], link 2 [8, 16], the slide d4 of length 0, L4 back from 16 to 11, L5 from
    # 11 to 7. L4 overlaps link 2 along [11, 16] (folded back at the zero-length slide, so a
    # neighbour), L5 overlaps link 1 along [7, 8] and link 2 along [8, 11].
    assert rl.self_collisions(ARM, [0, 0, 0, 0, 0]) == [("1-2", "5-tool"), ("2-3", "4-5"),
                                                       ("2-3", "5-tool")]


def test_a_neighbour_collides_only_when_folded_back_along_its_link():
    arm = rl.planar_2r(8, 4)
    assert rl.self_collisions(arm, [0.3, np.pi]) == [("1-2", "2-tool")]  # link 2 back on 1
    for theta2 in (0.0, np.pi / 2, np.pi - 1e-3, -np.pi / 2):
        assert rl.self_collisions(arm, [0.3, theta2]) == []


def test_ik_tool_auto_reaches_every_reachable_pose_with_full_stroke():
    """Poses from FK of random joints (d4 in [0, 5]): with d4 = 5 every one is reached, frame 3
    where the policy puts it (sqrt(L1^2 + L2^2) from the base, theta2 = +-90 deg, when it can)."""
    rng = np.random.default_rng(21)
    Q = rng.uniform([-np.pi] * 3 + [0, -np.pi], [np.pi] * 3 + [5, np.pi], size=(500, 5))
    poses = ARM.fk(Q)
    psi = np.arctan2(poses[:, 1, 0], poses[:, 0, 0])
    q = rl.ik_tool_auto(ARM, poses[:, 0, 3], poses[:, 1, 3], psi, fixed=[5.0])
    np.testing.assert_allclose(ARM.fk(q), poses, atol=1e-9)
    r3 = np.linalg.norm(ARM.frames(q)[:, 3, :2, 3], axis=-1)
    on_policy = np.isclose(np.abs(q[:, 1]), np.pi / 2)
    np.testing.assert_allclose(r3[on_policy], np.hypot(8, 8), atol=1e-9)
    assert on_policy.mean() > 0.5


def test_ik_tool_auto_default_and_errors():
    q = rl.ik_tool_auto(ARM, 10.0, 5.0, 0.3)
    assert q[3] == 2.5  # the middle of the slide's stroke
    np.testing.assert_allclose(ARM.fk(q)[:2, 3], [10, 5], atol=1e-9)
    with pytest.raises(rl.UnreachableError, match="for the given d4"):
        rl.ik_tool_auto(ARM, 26.0, 0.0, 0.0, fixed=[2.5])  # beyond 16 + sqrt(5^2 + 2.5^2) + 4
    q = rl.ik_tool_auto(ARM, 26.0, 0.0, 0.0)  # d4 = 2.5 misses it: the slide is searched
    np.testing.assert_allclose(ARM.fk(q), rl.planar_target(26.0, 0.0, 0.0), atol=1e-9)
    assert q[3] == 5.0  # the longest reach, frame 3 as near sqrt(128) as it can be
    # Beyond 16 + sqrt(5^2 + 5^2) + 4 = 27.07 nothing reaches: how near frame 3 comes is said.
    with pytest.raises(rl.UnreachableError, match=r"no joints within the limits reach the tool "
                       r"pose: over d4 in \[0, 5\] and every theta5, frame 3 comes no nearer to "
                       r"the base than 16.9289; frame 3 reaches distances 0 <= r <= 16"):
        rl.ik_tool_auto(ARM, 28.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="at least 4 joints"):
        rl.ik_tool_auto(rl.planar_3r(), 1.0, 1.0, 0.0)
