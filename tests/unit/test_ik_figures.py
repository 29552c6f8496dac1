"""Chapter 04's pictures and what they rest on: the elbow names (by geometry), the targets that
joint limits take away (against a hand derivation and forward kinematics), the figures'
contents (what is drawn where), the IK explorer's two branches told apart."""

import math

import matplotlib.pyplot as plt
import numpy as np
import pytest

import robotlab as rl
from robotlab.algorithms import ik
from robotlab.core.arms import with_joint_limits
from robotlab.course import ik_figures
from robotlab.drawing import widgets as w

ARM = rl.report_arm()
RNG = np.random.default_rng(4)


def reachable_targets(count: int, outer: float = 15.5, inner: float = 0.5) -> np.ndarray:
    radius = np.sqrt(RNG.uniform(inner**2, outer**2, count))
    angle = RNG.uniform(-np.pi, np.pi, count)
    return np.c_[radius * np.cos(angle), radius * np.sin(angle)]


def test_elbow_up_is_left_of_the_line_from_the_base_to_the_target():
    for x, y in reachable_targets(50):
        for branch in (-1, 1):
            q = rl.ik_frame3(ARM, x, y, 0.0, branch)
            elbow = ARM.frames(np.r_[q, 0, 0])[2, :2, 3]
            side = np.sign(x * elbow[1] - y * elbow[0])  # > 0: left of base -> target
            assert side == (1 if ik.elbow_name(branch) == "elbow up" else -1)
    with pytest.raises(ValueError, match="branch must be"):
        ik.elbow_name(0)


def test_limits_are_set_by_joint_name_and_checked_by_the_whole_arm_solver():
    limited = with_joint_limits(ARM, theta2=(0.0, np.radians(150)))
    assert [j.limits for j in limited.dh.joints] == [None, (0.0, np.radians(150)), None,
                                                    (0.0, 5.0), None]
    assert ARM.dh.joints[1].limits is None  # the original arm is unchanged
    q = rl.ik_tool_auto(limited, 10.0, 5.0, 0.3, branch=1)
    np.testing.assert_allclose(limited.fk(q)[:2, 3], [10, 5], atol=1e-9)
    with pytest.raises(ValueError, match=r"theta2 = .* is outside its joint limits \[0, 2.61799\]"):
        rl.ik_tool_auto(limited, 10.0, 5.0, 0.3, branch=-1)
    both = with_joint_limits(ARM, theta1=(-np.pi / 2, np.pi / 2), theta2=(0.0, np.radians(150)))
    # elbow up: theta2 = -90 deg by the policy, theta1 = 101.25 deg; the refusal names both
    with pytest.raises(ValueError, match=r"theta1 = 1\.767.* \[-1\.5708, 1\.5708\] and "
                                         r"theta2 = -1\.5707.* \[0, 2\.61799\]"):
        rl.ik_tool_auto(both, 10.0, 5.0, 0.3, branch=-1)
    with pytest.raises(ValueError, match="no joint named theta9; the joints are theta1, theta2"):
        with_joint_limits(ARM, theta9=(0, 1))


def test_a_stop_on_theta2_opens_a_hole_of_radius_2_l1_sin_half_the_missing_angle():
    stop = np.radians(150)  # the folded arm reaches no closer than 2 * 8 * sin(15 deg)
    hole = 2 * 8 * np.sin((np.pi - stop) / 2)
    limited = with_joint_limits(ARM, theta2=(-stop, stop))
    angle = RNG.uniform(-np.pi, np.pi, 40)
    for radius, expected in ((hole - 1e-6, False), (hole + 1e-6, True), (16.0, True),
                             (16.0 + 1e-6, False)):
        within = ik.frame3_branches_within_limits(limited, radius * np.cos(angle),
                                                  radius * np.sin(angle), 0.3)
        assert within.shape == (40, 2) and (within == expected).all()


def test_branches_within_limits_agree_with_the_solutions_checked_one_by_one():
    limits = dict(theta1=(-np.pi / 2, np.pi / 2), theta2=(0.0, np.radians(150)),
                  theta3=(-1.0, 1.0))
    limited = with_joint_limits(ARM, **limits)
    targets = np.r_[reachable_targets(200), [[30.0, 0.0], [0.0, -17.0]]]
    phi = RNG.uniform(-np.pi, np.pi, len(targets))
    within = ik.frame3_branches_within_limits(limited, targets[:, 0], targets[:, 1], phi)
    for (x, y), angle, row in zip(targets, phi, within, strict=True):
        for column, branch in enumerate((1, -1)):
            try:
                q = rl.ik_frame3(ARM, x, y, angle, branch)
            except rl.UnreachableError:
                assert not row[column]
                continue
            np.testing.assert_allclose(ik.frame3_pose(ARM, q), [x, y, angle], atol=1e-9)
            inside = all(low <= v <= high for (low, high), v in zip(limits.values(), q,
                                                                    strict=True))
            assert row[column] == inside
    assert within.any() and not within.all()


def test_solution_count_in_out_on_the_boundary_and_at_the_base():
    assert ik_figures.solution_count(ARM, 5.0, 9.0) == 2
    assert ik_figures.solution_count(ARM, 16.0, 0.0) == 1
    assert ik_figures.solution_count(ARM, 12.0, 11.0) == 0
    assert ik_figures.solution_count(ARM, 0.0, 0.0) == math.inf
    short = rl.report_arm(L2=4)
    assert [ik_figures.solution_count(short, x, 0.0) for x in (2.0, 4.0, 8.0, 12.0)] == \
        [0, 1, 2, 1]


def test_elbow_picture_has_one_elbow_a_panel_and_the_target_on_top():
    target = (5.0, 9.0, np.radians(30))
    fig = ik_figures.plot_elbow_branches(ARM, target)
    titles = [ax.get_title() for ax in fig.axes]
    assert titles[0].startswith("elbow up: branch -1") and titles[1].startswith("elbow down")
    for ax, branch in zip(fig.axes, (-1, 1), strict=True):
        links = [line for line in ax.lines if line.get_color() == ik_figures.BRANCH_COLORS[branch]]
        chain = links[0].get_xydata()  # base, frame 1, the elbow, frame 3 (the 2R chain)
        np.testing.assert_allclose(chain[-1], target[:2], atol=1e-9)
        q = rl.ik_frame3(ARM, *target, branch=branch)
        np.testing.assert_allclose(chain[-2], 8 * np.array([np.cos(q[0]), np.sin(q[0])]))
        star = next(line for line in ax.lines if line.get_marker() == "*")
        assert star.get_xydata().tolist() == [list(target[:2])]
        assert star.get_zorder() > max(line.get_zorder() for line in links)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "elbow up (branch -1)" in labels and "elbow down (branch +1)" in labels
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:  # the elbow labels stay inside their panels
        (label,) = [t for t in ax.texts if t.get_text().startswith("elbow")]
        box, frame = label.get_window_extent(renderer), ax.get_window_extent(renderer)
        assert frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 <= box.y1 <= \
            frame.y1, label.get_text()
    plt.close(fig)


def test_triangle_picture_is_the_law_of_cosines_and_theta1_is_gamma_minus_beta():
    fig = ik_figures.plot_elbow_triangle(ARM, (5.0, 12.0))
    (ax,) = fig.axes
    (chain,) = [line.get_xydata() for line in ax.lines if len(line.get_xydata()) == 3
                and line.get_linestyle() == "-"]
    base, elbow, end = chain
    np.testing.assert_allclose([np.linalg.norm(elbow - base), np.linalg.norm(end - elbow),
                                np.linalg.norm(end)], [8, 8, 13])  # r = sqrt(25 + 144)
    # The interior angle at the elbow, from the drawing, and the law of cosines with it.
    inner = np.arccos((base - elbow) @ (end - elbow) / 64)
    assert 64 + 64 - 2 * 64 * np.cos(inner) == pytest.approx(13**2)
    theta1, theta2 = rl.ik_frame3(ARM, 5.0, 12.0, 0.0, branch=1)[:2]
    assert inner == pytest.approx(np.pi - theta2)
    # The right triangle over link 1's line: legs L1 + L2 cos theta2 and L2 sin theta2.
    (legs,) = [line.get_xydata() for line in ax.lines if line.get_linestyle() == "--"]
    foot = legs[1]
    assert np.linalg.norm(foot) == pytest.approx(8 + 8 * np.cos(theta2))
    assert np.linalg.norm(end - foot) == pytest.approx(8 * np.sin(theta2))
    gamma = np.arctan2(12, 5)
    beta = np.arctan2(np.linalg.norm(end - foot), np.linalg.norm(foot))  # at the base, O
    assert theta1 == pytest.approx(gamma - beta)
    for name, value in (("γ", gamma), ("β", beta), ("θ1", theta1), ("θ2", theta2)):
        assert f"{name} = {np.degrees(value):.1f}°" in ax.get_title()
    plt.close(fig)


def test_domain_picture_marks_each_target_by_its_number_of_solutions():
    targets = [(5, 9), (16, 0), (0, 0), (12, 11)]
    fig = ik_figures.plot_frame3_domain({"report": (ARM, targets)})
    (ax,) = fig.axes
    drawn = {tuple(line.get_xydata()[0]): line.get_marker() for line in ax.lines}
    assert drawn == {(5, 9): "o", (16, 0): "D", (0, 0): "s", (12, 11): "X"}
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend[0] == "reachable by frame 3" and len(legend) == 5
    plt.close(fig)


def test_tool_samples_are_split_by_collision_into_two_panels():
    samples = RNG.uniform([-3, -3, -3, 0, -3], [3, 3, 3, 5, 3], size=(60, 5))
    colliding = np.array([bool(rl.self_collisions(ARM, q)) for q in samples])
    fig = ik_figures.plot_tool_samples(ARM, samples, colliding)
    tool = ARM.fk(samples)[:, :2, 3]
    for ax, mask in zip(fig.axes, (~colliding, colliding), strict=True):
        np.testing.assert_allclose(ax.collections[0].get_offsets(), tool[mask])
        assert f"{mask.sum()} of 60" in ax.get_title()
    plt.close(fig)


def test_limited_reach_shades_each_target_by_the_branches_within_the_limits():
    limited = with_joint_limits(ARM, theta2=(0.0, np.radians(150)))
    fig = ik_figures.plot_limited_reach({"free": ARM, "one elbow": limited}, resolution=41)
    free, one = (ax.images[0].get_array() for ax in fig.axes)
    assert set(np.unique(free)) == {0, 2} and set(np.unique(one)) == {0, 1}
    grid = np.linspace(-17.6, 17.6, 41)
    assert free[20, 20 + 10] == 2 and free[20, 40] == 0  # (8.8, 0) inside, (17.6, 0) outside
    assert grid[20] == 0.0
    plt.close(fig)


def test_ik_explorer_tells_the_branches_apart():
    explorer = w.ik_explorer(ARM, target=(5.0, 9.0, np.radians(30)), fit="arm")
    down, up = explorer.drawings
    assert down.links.get_label() == "branch +1 (elbow down)"
    assert up.links.get_label() == "branch -1 (elbow up)"
    assert down.links.get_linestyle() == "-" and up.links.get_linestyle() != "-"
    assert down.links.get_color() != up.links.get_color()
    assert [t.get_text() for t in explorer.view.figure.legends[0].get_texts()] == \
        ["branch +1 (elbow down)", "branch -1 (elbow up)", "tool", "target"]
    tool, target = explorer.view.figure.legends[0].legend_handles[2:]
    assert tool.get_marker() == down.tool.get_marker() == "^"  # the tool's triangle
    assert target.get_marker() == explorer.marker.get_marker() == "*"
