"""Drawings: artists are made once and moved in place, to the right coordinates."""

import itertools

import matplotlib.colors
import matplotlib.pyplot as plt
import numpy as np
import pytest

import robotlab as rl
from robotlab.algorithms import trajectory as tr
from robotlab.drawing import plotting as pl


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


def test_xy_axes_are_styled_in_one_place():
    arm = rl.report_arm()
    pictures = [pl.ArmDrawing(arm, np.zeros(5)).ax, pl.plot_path([[0, 0], [1, 2]]),
                pl.plot_points([[0, 0], [1, 2]]), pl.plot_circle(3.0),
                pl.plot_workspace(arm, np.zeros(5), np.ones(5), samples=10)]
    for ax in pictures:
        assert (ax.get_xlabel(), ax.get_ylabel()) == ("X0 [m]", "Y0 [m]")
        assert ax.get_aspect() == 1.0 and ax.xaxis.get_gridlines()[0].get_visible()
    ax = pl.plot_path([[0, 0], [1, 2]], xlabel="Y0 [m]", ylabel="X0 [m]", title="swapped")
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_title()) == ("Y0 [m]", "X0 [m]", "swapped")


def test_circle_and_points_are_where_asked():
    ax = pl.plot_circle(16.0, label="reach")
    np.testing.assert_allclose(np.hypot(*ax.lines[0].get_data()), 16.0)
    filled = pl.plot_circle(2.0, fill=True)
    np.testing.assert_allclose(np.hypot(*filled.patches[0].get_xy().T), 2.0)
    points = pl.plot_points([[1, 2], [3, 4]], color="C3").collections[0].get_offsets()
    np.testing.assert_allclose(points, [[1, 2], [3, 4]])


def test_fit_view_holds_the_points_in_a_square():
    ax = plt.figure().add_subplot()
    centre, half = pl.fit_view(ax, [[-2, 1], [6, 3], [0, 5]], margin=0.25)
    np.testing.assert_allclose(centre, [2, 3])
    assert half == pytest.approx(5.0)  # the wider side, 8, halved and 25 % added
    np.testing.assert_allclose([ax.get_xlim(), ax.get_ylim()], [[-3, 7], [-2, 8]])
    with pytest.raises(ValueError, match="fit must be"):
        pl.check_fit("zoom")


def test_time_plots_draw_every_curve_with_its_label():
    t = np.linspace(0, 1, 11)
    ax = pl.plot_time(t, {"a": t, "b": 2 * t}, "speed [m/s]", title="two")
    assert [line.get_label() for line in ax.lines] == ["a", "b"]
    assert [line.get_linestyle() for line in ax.lines] == ["-", "--"]
    np.testing.assert_allclose(ax.lines[1].get_ydata(), 2 * t)
    assert ax.get_legend() is not None and ax.get_ylabel() == "speed [m/s]"
    columns = np.c_[t, -t]
    fig = pl.plot_stacked(t, {"re": columns, "im": 2 * columns}, ["x", "y"], instants=[0.5])
    assert [ax.get_ylabel() for ax in fig.axes] == ["x", "y"]
    np.testing.assert_allclose(fig.axes[1].lines[1].get_ydata(), -2 * t)
    assert fig.axes[0].lines[-1].get_xdata()[0] == 0.5  # the instant's vertical line


def test_joint_rates_are_labelled_per_second():
    arm = rl.report_arm()
    t = tr.report_times()
    program = tr.report_program()
    fig = pl.plot_joints(arm, t, {"linear": program.velocities(t),
                                  "quintic": program.with_profile(tr.QUINTIC).velocities(t)},
                         derivative=1, title="rates")
    assert [ax.get_ylabel() for ax in fig.axes] == ["θ1 [deg/s]", "θ2 [deg/s]", "θ3 [deg/s]",
                                                    "d4 [m/s]", "θ5 [deg/s]"]
    assert fig.axes[1].lines[0].get_ydata().max() == pytest.approx(18)  # 90 deg in 5 s
    assert len(fig.axes[0].lines) == 2 and fig.get_suptitle() == "rates"
    assert pl.joint_label(arm, 3, derivative=2) == "d4 [m/s²]"
    # One trajectory at a time onto the same axes, with a label and a style, still works.
    again = pl.plot_joints(arm, t, program.positions(t), axes=fig.axes, ls=":", label="third")
    assert again.axes[0].lines[-1].get_label() == "third"
    assert again.axes[0].lines[-1].get_linestyle() == ":"


def test_task_path_and_postures():
    t = np.linspace(0, 20, 201)
    xy = tr.report_rectangle().positions(t)
    fig = pl.plot_task_path(t, xy, title="Figure 5")
    by_label = {ax.get_ylabel(): ax for ax in fig.axes}
    x_axis, path = by_label["x [m]"], by_label["Y0 [m]"]
    np.testing.assert_allclose(x_axis.lines[0].get_ydata(), xy[:, 0])
    np.testing.assert_allclose(path.lines[-1].get_xydata(), [[1, 5]])  # the start, marked
    arm = rl.report_arm()
    Q = [[*rl.ik_frame3(arm, 5, 9, 0.5, b), 2.0, 0.0] for b in (1, -1)]
    ax = pl.plot_postures(arm, Q, ["+1", "-1"], colors=["C0", "C1"], target=(5, 9))
    assert [text.get_text() for text in ax.get_legend().get_texts()] == ["+1", "-1", "target"]
    np.testing.assert_allclose(ax.lines[-1].get_xydata(), [[5, 9]])


def test_dh_link_picture_puts_frame_i_where_the_link_transform_does():
    alpha, a, theta, d = np.radians(40), 3.0, np.radians(50), 1.5
    ax = pl.plot_dh_link(alpha, a, d, theta)
    a_leg, d_leg = (np.array(line.get_data_3d()).T for line in ax.lines[-2:])
    np.testing.assert_allclose(a_leg, [[0, 0, 0], [a, 0, 0]], atol=1e-12)
    # By hand: Rx(alpha) Tx(a) Rz(theta) Tz(d) puts the origin at (a, -d sin alpha, d cos alpha).
    np.testing.assert_allclose(d_leg[1], [a, -d * np.sin(alpha), d * np.cos(alpha)], atol=1e-12)
    # The two turns as arcs (by hand): alpha about x_{i-1} at the end of the a leg, from
    # z_{i-1} = (0, 0, 1) to z_i = (0, -sin alpha, cos alpha); theta about z_i at origin i,
    # from x_{i-1} to x_i = Rx(alpha) (cos theta, sin theta, 0).
    twist, turn = (np.array(line.get_data_3d()).T for line in ax.lines
                   if line.get_color() == pl.PALETTE[3])
    r = np.linalg.norm(twist[0] - [a, 0, 0])
    np.testing.assert_allclose(twist[[0, -1]] - [a, 0, 0],
                               r * np.array([[0, 0, 1], [0, -np.sin(alpha), np.cos(alpha)]]),
                               atol=1e-12)
    x_i = [np.cos(theta), np.cos(alpha) * np.sin(theta), np.sin(alpha) * np.sin(theta)]
    np.testing.assert_allclose(turn[[0, -1]] - d_leg[1], r * np.array([[1, 0, 0], x_i]),
                               atol=1e-12)
    assert {t.get_text() for t in ax.texts} >= {r"$\alpha_{i-1}$  ", r"$\theta_i$"}


def _arrows(ax):
    """(tail, head) of every arrow annotation on ax."""
    return [(np.array(a.xyann), np.array(a.xy)) for a in ax.texts
            if getattr(a, "arrow_patch", None) is not None]


def test_path_arrows_point_the_way_the_path_goes():
    t = np.linspace(0, 1, 101)
    half_circle = np.c_[np.cos(np.pi * t), np.sin(np.pi * t)]  # counter-clockwise
    ax = pl.plot_path(half_circle, arrows=4)
    arrows = _arrows(ax)
    assert len(arrows) == 4
    for tail, head in arrows:
        direction = head - tail
        assert tail[0] * direction[1] - tail[1] * direction[0] > 0  # counter-clockwise
    assert pl.arrow_stops([[0, 0], [0, 0]], 3).size == 0  # a path that does not move: none


def test_travel_panels_show_each_stop_with_the_path_so_far():
    arm, program = rl.report_arm(), tr.report_program()
    t = tr.report_times()
    Q = program.positions(t)
    stops = np.searchsorted(t, program.boundaries)
    fig = pl.travel_panels(arm, Q, stops, [f"{b:g} s" for b in program.boundaries])
    panels = [ax for ax in fig.axes if ax.get_visible()]
    assert len(panels) == 6 and [ax.get_title() for ax in panels][-1] == "25 s"
    tool = arm.fk(Q)[:, :2, 3]
    for k, ax in enumerate(panels):
        travelled = ax.lines[1].get_xydata()
        np.testing.assert_allclose(travelled[-1], tool[stops[k]], atol=1e-12)
        assert len(_arrows(ax)) == k  # one arrow on each segment travelled
        low, high = np.array([ax.get_xlim(), ax.get_ylim()]).T
        assert np.all(tool >= low) and np.all(tool <= high)  # common limits hold the path
    # the path in the player's and the animation's colours, and one legend for the symbols
    scene = pl.TrajectoryScene(arm, t, Q, plt.figure().add_subplot())
    assert panels[0].lines[1].get_color() == scene.trace.get_color()
    assert panels[0].lines[0].get_linestyle() == "--"
    (legend,) = fig.legends
    names = [text.get_text() for text in legend.get_texts()]
    assert {"revolute joint", "tool point", "frame x axis", "tool path travelled"} <= set(names)


def test_limits_and_impulses_are_marked():
    ax = pl.plot_time(np.linspace(0, 1, 5), np.zeros(5), "v [deg/s]")
    pl.mark_limits(ax, 2.0, "v_max")
    assert sorted(line.get_ydata()[0] for line in ax.lines[1:]) == [-2.0, 2.0]
    labels = [text.get_text() for text in ax.texts]
    assert labels == ["v_max", "−v_max"] and ax.get_ylim()[1] > 2.0  # room above the limit
    pl.mark_impulses(ax, [0.0, 1.0], "infinite", up=[True, False])
    heads = [head for _, head in _arrows(ax)]
    assert [h[0] for h in heads] == [0.0, 1.0] and heads[0][1] > 0 > heads[1][1]


def test_chain_vectors_run_from_origin_to_origin_and_sum_to_the_tool():
    arm = rl.report_arm()
    q = [0.35, 0.87, -0.7, 3.0, 1.05]
    ax = pl.plot_chain_vectors(arm, q, ["L1", "L2", "d4", "L4", "L5"])
    arrows = [(np.array(a.xyann), np.array(a.xy)) for a in ax.texts if hasattr(a, "xyann")]
    origins = arm.frames(q)[1:, :2, 3]  # frames 0 and 1 share the base
    for (start, end), (first, second) in zip(arrows[:-1], itertools.pairwise(origins),
                                             strict=True):
        np.testing.assert_allclose(start, first, atol=1e-12)
        np.testing.assert_allclose(end, second, atol=1e-12)
    np.testing.assert_allclose(arrows[-1][0], [0, 0], atol=1e-12)
    np.testing.assert_allclose(arrows[-1][1], arm.fk(q)[:2, 3], atol=1e-12)
    with pytest.raises(ValueError, match="one per vector, 5 at this posture; got 2"):
        pl.plot_chain_vectors(arm, q, ["L1", "L2"])


def test_impulses_reach_past_every_finite_value_drawn_and_say_infinite():
    t = np.linspace(0, 1, 11)
    ax = pl.plot_time(t, 21.6 * (1 - 2 * t), "a [deg/s²]")  # a cubic's finite jumps at the ends
    pl.mark_impulses(ax, [0.0, 1.0], "infinite", up=[True, False])
    (_, top), (_, bottom) = (head for _, head in _arrows(ax))
    assert top > 1.4 * 21.6 and bottom < -1.4 * 21.6  # not read as "about 21"
    assert [text.get_text() for text in ax.texts].count("∞") == 2


def test_chain_vectors_tell_the_links_apart_and_keep_labels_off_other_arrows():
    """Chapter 02's worked example: five arrows in five distinct hues (not vermillion beside
    orange), each label closer to its own arrow than to any other, and x3 drawn at theta123."""
    arm = rl.report_arm()
    q = np.array([np.radians(20), np.radians(50), np.radians(-40), 3.0, np.radians(60)])
    ax = pl.plot_chain_vectors(arm, q, ["L1", "L2", "d4", "L4", "L5"], x_axes=[3])
    arrows = [a for a in ax.texts if hasattr(a, "xyann")][:-1]
    colours = [a.arrow_patch.get_edgecolor() for a in arrows]
    assert len({tuple(np.round(c, 3)) for c in colours}) == 5
    assert not {"#D55E00", "#E69F00"} <= {matplotlib.colors.to_hex(c).upper() for c in colours}
    segments = [(np.array(a.xyann), np.array(a.xy)) for a in arrows]

    def distance(point, segment):
        a, b = segment
        s = np.clip((point - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
        return np.linalg.norm(point - (a + s * (b - a)))

    labels = [t for t in ax.texts if t.get_text() in {"L1", "L2", "d4", "L4", "L5"}]
    for k, label in enumerate(labels):
        gaps = [distance(np.array(label.get_position()), s) for s in segments]
        assert np.argmin(gaps) == k, label.get_text()
    (x3,) = [line for line in ax.lines if line.get_linestyle() == ":"]
    direction = np.diff(np.c_[x3.get_xdata(), x3.get_ydata()], axis=0)[0]
    assert np.degrees(np.arctan2(direction[1], direction[0])) == pytest.approx(30)
