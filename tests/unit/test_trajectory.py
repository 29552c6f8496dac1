"""Trajectories: the report's program against its MATLAB ladder, profiles against their
boundary conditions, velocities against finite differences."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import robotlab as rl
from robotlab.algorithms import trajectory as tr
from robotlab.course.report_code import joint_ladder


def test_report_program_equals_the_matlab_ladder():
    t = tr.report_times()
    assert t.shape == (2501,) and t[1] == pytest.approx(0.01) and t[-1] == 25
    expected = np.array([joint_ladder(ti) for ti in t])
    np.testing.assert_allclose(tr.report_program().positions(t), expected, atol=1e-12)


def test_segment_boundary_tool_positions_by_hand():
    """Worked out on paper from the arm's geometry (notebook 03 shows the working)."""
    Q = tr.report_program().positions([0, 5, 10, 15, 20, 25])
    tool = rl.report_arm().fk(Q)[:, :2, 3]
    hand = [(7, 0), (7, -5), (13, -1), (9, 3), (7, 13), (13, -7)]
    np.testing.assert_allclose(tool, hand, atol=1e-12)


@pytest.mark.parametrize("profile", [tr.LINEAR, tr.CUBIC, tr.QUINTIC, tr.trapezoid(0.2)])
def test_profiles_go_from_0_to_1_and_integrate(profile):
    s = np.linspace(0, 1, 20001)
    pos, vel, acc = profile(s)
    assert pos[0] == pytest.approx(0) and pos[-1] == pytest.approx(1)
    np.testing.assert_allclose(np.gradient(pos, s)[1:-1], vel[1:-1], atol=2e-3)
    if profile.name != "linear":
        assert vel[0] == pytest.approx(0) and vel[-1] == pytest.approx(0, abs=1e-12)
        smooth = np.abs(np.gradient(acc)) < 1e-3  # leave out the trapezoid's acceleration jumps
        np.testing.assert_allclose(np.gradient(vel, s)[smooth][5:-5], acc[smooth][5:-5],
                                   atol=1e-3 * np.abs(acc).max())


def test_quintic_has_zero_boundary_acceleration_and_known_peak():
    _, vel, acc = tr.QUINTIC(np.array([0.0, 0.5, 1.0]))
    assert acc[0] == acc[-1] == 0
    assert vel[1] == pytest.approx(1.875)  # 30/16: the classic peak of the 3-4-5 polynomial


@given(st.floats(-3, 3), st.floats(-3, 3), st.floats(0.5, 4), st.floats(-2, 2), st.floats(-2, 2),
       st.floats(-2, 2), st.floats(-2, 2))
def test_quintic_coefficients_solve_the_boundary_conditions(q0, q1, T, v0, v1, a0, a1):
    """Compare with a direct solve of the 6x6 boundary-condition system."""
    rows = []
    for t in (0, T):
        rows += [[t**k for k in range(6)], [k * t ** (k - 1) if k else 0 for k in range(6)],
                 [k * (k - 1) * t ** (k - 2) if k > 1 else 0 for k in range(6)]]
    expected = np.linalg.solve(np.array(rows, dtype=float), [q0, v0, a0, q1, v1, a1])
    np.testing.assert_allclose(tr.quintic_coefficients(q0, q1, T, v0, v1, a0, a1), expected,
                               atol=1e-8, rtol=1e-8)


def test_cubic_coefficients_meet_positions_and_velocities():
    c = tr.cubic_coefficients([0, 1], [2, -1], 3.0, v0=[0.5, 0], v1=[0, 1])
    np.testing.assert_allclose(tr.polyval(c, [0, 3]), [[0, 1], [2, -1]], atol=1e-12)
    np.testing.assert_allclose(tr.polyval(c, [0, 3], 1), [[0.5, 0], [0, 1]], atol=1e-12)


@pytest.mark.parametrize("profile", [tr.LINEAR, tr.QUINTIC, tr.trapezoid()])
def test_program_velocities_are_derivatives_of_positions(profile):
    program = tr.report_program(profile)
    t = np.linspace(0.001, 24.999, 4000)
    h = 1e-6
    fd = (program.positions(t + h) - program.positions(t - h)) / (2 * h)
    boundary = np.isclose(t[:, None] % 5, 0, atol=2e-6) | np.isclose(t[:, None] % 5, 5, atol=2e-6)
    np.testing.assert_allclose(np.where(boundary, 0, fd),
                               np.where(boundary, 0, program.velocities(t)), atol=1e-5)


def test_smooth_program_keeps_waypoints_and_holds_outside():
    linear, smooth = tr.report_program(), tr.report_program(tr.QUINTIC)
    knots = np.arange(0, 26, 5.0)
    np.testing.assert_allclose(smooth.positions(knots), linear.positions(knots), atol=1e-12)
    np.testing.assert_allclose(smooth.velocities(knots), 0, atol=1e-12)
    np.testing.assert_allclose(linear.positions([-1, 30]), linear.positions([0, 25]))
    np.testing.assert_allclose(linear.velocities([-1, 30]), 0)


@pytest.mark.parametrize(("kwargs", "message"), [
    (dict(start=[0, 0, 0]), "start needs 2 values"),
    (dict(segments=[]), "at least one segment"),
    (dict(segments=[tr.Segment(0, {"a": 1})]), "duration must be positive"),
    (dict(segments=[tr.Segment(1, {"c": 1})]), r"unknown joints \['c'\]"),
])
def test_program_errors(kwargs, message):
    args = dict(start=[0, 0], segments=[tr.Segment(1, {"a": 1})], names=["a", "b"]) | kwargs
    with pytest.raises(ValueError, match=message):
        tr.JointProgram(**args)


def test_profile_errors():
    with pytest.raises(ValueError, match="unknown profile 'bang'"):
        tr.Profile("bang")(0.5)
    with pytest.raises(ValueError, match="blend must be in"):
        tr.trapezoid(0.7)(0.5)


def test_tool_speed_by_hand_segment_by_segment():
    """Each segment moves one joint at a constant rate, so the tool moves on a circle about
    that joint (or straight, for the slide) at a constant speed: rate times the distance from
    the joint's axis to the tool, read off the boundary postures (notebook 03): slide 5 m in 5 s;
    theta2 by 90 deg about (8, 0) with the tool at (7, -5); theta5 by 90 deg about frame 5,
    L5 = 4 away; theta3 by 180 deg about (8, 8) with the tool at (9, 3); theta1 by 90 deg about
    the base with the tool at (7, 13)."""
    arm, program = rl.report_arm(), tr.report_program()
    quarter = np.pi / 2 / 5  # rad/s: 90 degrees in 5 s
    expected = [1.0, np.sqrt(26) * quarter, 4 * quarter, np.sqrt(26) * 2 * quarter,
                np.sqrt(7**2 + 13**2) * quarter]
    mid_segments = np.arange(5) * 5 + 2.5
    np.testing.assert_allclose(tr.tool_speed(arm, program, mid_segments), expected, rtol=1e-12)
    inside = np.linspace(0.2, 4.8, 7)
    for start, speed in zip(range(0, 25, 5), expected, strict=True):
        np.testing.assert_allclose(tr.tool_speed(arm, program, start + inside), speed, rtol=1e-12)


@pytest.mark.parametrize("profile", [tr.LINEAR, tr.QUINTIC])
def test_tool_speed_equals_finite_differences_of_fk(profile):
    arm, program = rl.report_arm(), tr.report_program(profile)
    t = np.linspace(0.01, 24.99, 500)
    t = t[np.abs((t + 2.5) % 5 - 2.5) > 1e-3]  # off the segment boundaries (kinks)
    h = 1e-6
    moved = arm.fk(program.positions(t + h))[:, :3, 3] - arm.fk(program.positions(t - h))[:, :3, 3]
    np.testing.assert_allclose(tr.tool_speed(arm, program, t),
                               np.linalg.norm(moved, axis=1) / (2 * h), atol=1e-6)


@pytest.mark.parametrize("profile", [tr.CUBIC, tr.QUINTIC, tr.trapezoid(0.2), tr.trapezoid(0.5)])
def test_profile_peaks_are_the_sampled_maxima(profile):
    _, vel, acc = profile(np.linspace(0, 1, 200001))
    np.testing.assert_allclose(profile.peaks, (np.abs(vel).max(), np.abs(acc).max()), rtol=1e-6)
    assert tr.LINEAR.peaks == (1.0, np.inf)


@given(st.floats(-200, 200).filter(lambda d: abs(d) > 1e-3), st.floats(0.1, 100),
       st.floats(0.1, 100), st.sampled_from(tr.SHAPES))
def test_the_fastest_move_keeps_within_the_limits_and_touches_the_one_that_binds(d, v, a, shape):
    timing = tr.fastest(d, v, a, shape)
    t = np.linspace(0, timing.duration, 4001)
    q, vel, acc = timing.program().motion(t).T
    assert q[0] == 0 and q[-1] == pytest.approx(d)
    peak_v, peak_a = np.abs(vel).max(), np.abs(acc).max()
    assert peak_v <= v * (1 + 1e-9) and peak_a <= a * (1 + 1e-9)
    touched = {"velocity": peak_v == pytest.approx(v, rel=1e-3),
               "acceleration": peak_a == pytest.approx(a, rel=1e-3)}
    assert all(touched[limit] for limit in timing.binds.split(" and "))  # so none is faster
    # the trapezoid (bang-coast-bang) is the fastest of the three within the same limits
    assert tr.fastest(d, v, a).duration <= timing.duration * (1 + 1e-12)


def test_fastest_by_hand_and_its_errors():
    # 90 deg at 30 deg/s, 60 deg/s²: ramps of 0.5 s (7.5 deg each), cruise 75 deg in 2.5 s
    assert tr.fastest(90, 30, 60).duration == pytest.approx(3.5)
    # 10 deg: v_max is never reached (10 < 30²/60 = 15), a triangle of 2·sqrt(10/60) s
    timing = tr.fastest(10, 30, 60)
    assert timing.binds == "acceleration" and timing.duration == pytest.approx(2 * (1 / 6) ** 0.5)
    assert tr.fastest(90, 30, 60, "cubic").duration == pytest.approx(1.5 * 90 / 30)
    assert tr.fastest(90, 300, 60, "quintic").duration == pytest.approx((10 / 3**0.5 * 1.5) ** 0.5)
    with pytest.raises(ValueError, match="linear move's acceleration is infinite"):
        tr.fastest(1, 1, 1, "linear")
    with pytest.raises(ValueError, match="v_max and a_max must be positive"):
        tr.fastest(1, 0, 1)
    with pytest.raises(ValueError, match="distance must be nonzero"):
        tr.fastest(0, 1, 1)
    with pytest.raises(ValueError, match="a_max must be finite"):
        tr.fastest(1, 1, np.inf)


@pytest.mark.parametrize("degree", [3, 5])
def test_the_symbolic_polynomials_are_the_numeric_coefficients_and_the_profiles(degree):
    import sympy as sp

    poly = tr.rest_to_rest(degree)
    values = {poly.q0: 0.3, poly.dq: 1.7, poly.T: 2.5}
    symbolic = [float(poly.solution[a].subs(values)) for a in poly.coefficients]
    numeric = (tr.cubic_coefficients if degree == 3 else tr.quintic_coefficients)(0.3, 2.0, 2.5)
    np.testing.assert_allclose(symbolic, numeric, atol=1e-12)
    s, shape = poly.solved
    grid = np.linspace(0, 1, 11)
    profile = tr.CUBIC if degree == 3 else tr.QUINTIC
    np.testing.assert_allclose(sp.lambdify(s, shape)(grid), profile(grid)[0], atol=1e-12)
    with pytest.raises(ValueError, match="degree must be 3"):
        tr.rest_to_rest(4)
