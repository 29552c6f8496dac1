"""Drawings: artists are made once and moved in place, to the right coordinates."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

import robotlab as rl
from robotlab import plotting as pl
from robotlab import trajectory as tr


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_arm_drawing_updates_existing_artists():
    arm = rl.report_arm()
    drawing = pl.ArmDrawing(arm, [0, 0, 0, 0, 0], show_frames=True)
    before = list(drawing.ax.get_children())
    q = [0, np.pi / 2, 0, 5, 0]  # the posture at t = 10 s
    drawing.update(q)
    assert list(drawing.ax.get_children()) == before
    np.testing.assert_allclose(drawing.tool.get_xydata(), [[13, -1]], atol=1e-12)
    # links: base, frame 1 (same point), (8,0), frame 3 at (8,8), frame 4 at (13,8), ...
    np.testing.assert_allclose(drawing.links.get_xydata()[:5],
                               [[0, 0], [0, 0], [8, 0], [8, 8], [13, 8]], atol=1e-12)
    # the slide's guide stays at frame 3 while the rod (d4) reaches frame 4
    np.testing.assert_allclose(drawing.slides[0].get_xydata(), [[8, 8]], atol=1e-12)
    assert len(drawing.frame_axes) == arm.n + 2


def test_joint_plot_has_units_per_joint_kind():
    arm = rl.report_arm()
    t = tr.report_times()
    fig = pl.plot_joints(arm, t, tr.report_program().positions(t))
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels == ["θ1 [deg]", "θ2 [deg]", "θ3 [deg]", "d4 [m]", "θ5 [deg]"]
    assert fig.axes[-1].get_xlabel() == "t [s]"
    assert fig.axes[1].lines[0].get_ydata().max() == pytest.approx(90)


def test_animation_frames_follow_the_program():
    arm = rl.report_arm()
    t = tr.report_times()
    Q = tr.report_program().positions(t)
    anim = pl.animate(arm, t, Q, frames=3)
    html = anim.to_jshtml()  # what a static notebook shows: frames as images, JS controls
    assert html.count("data:image/png;base64") == 3
    artists = anim._func(2)  # the last frame
    assert artists[-1].get_text() == "t = 25.00 s"
    tool = next(a for a in artists if getattr(a, "get_marker", lambda: None)() == "^")
    np.testing.assert_allclose(tool.get_xydata(), [[13, -7]], atol=1e-12)


def test_panels_and_workspace():
    arm = rl.report_arm()
    Q = tr.report_program().positions([0, 5, 10, 15, 20])
    fig = pl.posture_panels(arm, Q, [f"{k}" for k in range(5)])
    assert sum(ax.get_visible() for ax in fig.axes) == 5
    low, high = [-np.pi, -np.pi, -np.pi, 0, -np.pi], [np.pi, np.pi, np.pi, 5, np.pi]
    ax = pl.plot_workspace(arm, low, high, samples=500)
    points = ax.collections[0].get_offsets()
    assert len(points) == 500 and np.linalg.norm(points, axis=1).max() <= 16 + 5 + 5 + 4


def test_joint_load_plot_keeps_values_and_names_units():
    arm = rl.report_arm()
    t = np.array([0.0, 1.0])
    loads = np.array([[1.0, 2.0, 3.0, 4.0, 5.0], [0.5, 0.5, 0.5, 0.5, 0.5]])
    fig = pl.plot_joint_loads(arm, t, loads)
    assert [ax.get_ylabel() for ax in fig.axes] == ["l1 [N·m]", "l2 [N·m]", "l3 [N·m]", "l4 [N]",
                                                    "l5 [N·m]"]
    np.testing.assert_allclose(fig.axes[4].lines[0].get_ydata(), [5.0, 0.5])  # no deg scaling


def test_joint_plot_can_unwrap_revolute_angles():
    arm = rl.report_arm()
    Q = np.array([[3.1, 0, 0, 4.0, 0], [-3.1, 0, 0, 4.0, 0]])  # a wrap between the samples
    fig = pl.plot_joints(arm, [0.0, 1.0], Q, unwrap=True)
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(),
                               np.degrees([3.1, 2 * np.pi - 3.1]))
    np.testing.assert_allclose(fig.axes[3].lines[0].get_ydata(), [4.0, 4.0])
