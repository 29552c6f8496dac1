"""Chapter 05's figures: arrows point the way a path is travelled, a held joint is drawn on its
whole range and says so, limits are shaded, small multiples share limits fitted to the arm."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

import robotlab as rl
from robotlab.algorithms import trajectory as tr
from robotlab.course import path_figures as pf

ARM = rl.report_arm()
T = np.linspace(0, 20, 401)
XY = tr.report_rectangle().positions(T)


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def arrows(ax):
    return [a for a in ax.texts if getattr(a, "arrow_patch", None) is not None]


def test_arrows_point_along_the_direction_of_travel():
    ax = plt.figure().add_subplot()
    drawn = pf.direction_arrows(ax, XY, count=4)
    assert len(drawn) == 4
    for arrow in drawn:  # each from a sample to the next one along the path
        head, tail = np.array(arrow.xy), np.array(arrow.xyann)
        k = int(np.argmin(np.linalg.norm(XY - head, axis=1)))
        np.testing.assert_allclose(tail, XY[k - 1], atol=1e-12)


def test_figure_5_marks_the_corners_and_the_travel_direction():
    fig = pf.task_path(T, XY, corners=(0, 5, 10, 15))
    path = next(ax for ax in fig.axes if ax.get_legend() is not None)
    assert len(arrows(path)) == 8
    assert [t.get_text() for t in path.texts if t.get_text()] == [
        "t = 0 s", "t = 5 s", "t = 10 s", "t = 15 s"]


def test_a_held_joint_is_drawn_on_its_whole_range_and_says_so():
    q = rl.ik_tool(ARM, XY[:, 0], XY[:, 1], 0.0, [2.5, 0.0])
    fig = pf.joint_panels(ARM, T, q)
    d4, theta5 = fig.axes[3], fig.axes[4]
    assert d4.get_ylim() == pytest.approx((-0.5, 5.5))  # the stroke [0, 5] with a margin
    assert theta5.get_ylim() == pytest.approx((-180, 180))
    for ax, text in ((d4, "held at d4 = 2.5 m"), (theta5, "held at θ5 = 0°")):
        assert any(text in t.get_text() for t in ax.texts)
    assert not any("held" in t.get_text() for ax in fig.axes[:3] for t in ax.texts)
    assert len(d4.patches) == 2  # shaded: beyond 0 and beyond 5 m


def test_comparisons_get_a_legend_and_unwrapped_angles():
    q = np.zeros((3, 5))
    q[:, 2] = [3.1, -3.1, 3.0]  # a false jump of ~360 degrees, removed
    fig = pf.joint_panels(ARM, [0, 1, 2], {"a": q, "b": q + 0.1})
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == ["a", "b"]
    theta3 = fig.axes[2].lines[0].get_ydata()
    assert np.ptp(theta3) < 20  # 171.9 to 182.4 deg, not -177.6 to 182.4


def test_postures_are_small_multiples_on_common_limits_with_the_path():
    q = rl.ik_tool(ARM, XY[::100, 0], XY[::100, 1], 0.0, [2.5, 0.0])
    fig = pf.posture_grid(ARM, q, [f"{k}" for k in range(len(q))], path=XY, columns=4)
    panels = [ax for ax in fig.axes if ax.get_visible()]
    assert len(panels) == len(q)
    assert len({(ax.get_xlim(), ax.get_ylim()) for ax in panels}) == 1
    assert all(len(arrows(ax)) == 4 for ax in panels)
    origins = ARM.frames(q)[..., :2, 3].reshape(-1, 2)
    (x0, x1), (y0, y1) = panels[0].get_xlim(), panels[0].get_ylim()
    assert origins[:, 0].min() >= x0 and origins[:, 0].max() <= x1
    assert origins[:, 1].min() >= y0 and origins[:, 1].max() <= y1
    assert x1 - x0 < 2.5 * np.ptp(origins[:, 0]).max()  # fitted to the arm, not the workspace
    key = [t.get_text() for t in fig.legends[0].get_texts()]  # what the marks are
    assert key == ["links", "revolute joint", "slide guide (frame 3's origin)", "tool",
                   "tool path"]


def test_the_slide_guide_of_the_key_is_drawn_at_frame_3_s_origin():
    q = np.array([0.4, 0.9, -0.3, 2.5, 0.2])
    fig = pf.posture_grid(ARM, q[None], ["q"])
    guide = next(line for line in fig.axes[0].lines if line.get_marker() not in ("o", "^", "None")
                 and len(line.get_xdata()) == 1)
    np.testing.assert_allclose(guide.get_xydata()[0], ARM.frames(q)[3, :2, 3], atol=1e-12)


def test_tool_paths_side_by_side_draw_each_motion_with_the_line():
    from robotlab.algorithms import resolved_rate as rr

    a, b = (10.0, -10.0, -0.5), (-5.0, 15.0, np.pi / 2)
    q_a, q_b = rl.ik_tool_auto(ARM, *a), rl.ik_tool_auto(ARM, *b)
    fig = pf.tool_paths(ARM, {"joint": rr.joint_interpolation(q_a, q_b, 50),
                              "line": rr.follow_line(ARM, a, b, q_a, steps=50).q},
                        line=[a, b])
    assert [ax.get_title() for ax in fig.axes] == ["joint", "line"]
    for ax in fig.axes:
        labels = [line.get_label() for line in ax.lines]
        assert "the straight line" in labels and "tool path" in labels
        assert len(arrows(ax)) == 4
        assert [t.get_text() for t in ax.texts if t.get_text()] == ["A", "B"]


def test_the_task_path_s_legend_and_corner_labels_stay_off_the_path():
    fig = pf.task_path(T, XY, corners=(0, 5, 10, 15))
    path = next(ax for ax in fig.axes if ax.get_legend() is not None)
    fig.canvas.draw()
    legend = path.get_legend().get_window_extent()
    assert legend.x0 > path.get_window_extent().x1  # beside the axes, not on the rectangle
    (x0, x1), (y0, y1) = path.get_xlim(), path.get_ylim()
    labels = [t for t in path.texts if t.get_text().startswith("t = ")]
    assert len(labels) == 4
    for label in labels:  # every corner label inside the axes, outside the rectangle
        box = label.get_window_extent().transformed(path.transData.inverted())
        assert x0 <= box.x0 and box.x1 <= x1 and y0 <= box.y0 and box.y1 <= y1
        assert box.y0 >= 5 or box.y1 <= -5


def test_the_round_trip_shows_the_report_s_line_beside_the_rectangle():
    fig = pf.round_trip(np.c_[np.zeros(5), np.arange(5.0)], XY, XY)
    left, right = fig.axes
    assert left.get_xlabel() == "yy = P0(3) [m]"
    assert [t.get_text() for t in right.get_legend().get_texts()] == [
        "desired rectangle", "FK of the correct IK"]
