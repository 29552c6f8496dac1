"""Widget logic without a browser: set a control, check the figure's artists and the numbers."""

import base64

import numpy as np
import pytest

import robotlab as rl
from robotlab.algorithms import trajectory as tr
from robotlab.drawing import plotting as pl
from robotlab.drawing import widgets as w


def test_teach_moves_the_drawn_arm_and_the_readout():
    arm = rl.report_arm()
    view = w.teach(arm)
    links = view.drawing.links
    for slider, value in zip(view.sliders, [30, -45, 20, 2.5, 60], strict=True):
        slider.value = value
    q = np.array([np.radians(30), np.radians(-45), np.radians(20), 2.5, np.radians(60)])
    np.testing.assert_allclose(view.q, q)
    T = arm.fk(q)
    np.testing.assert_allclose(view.tool_xy(), T[:2, 3], atol=1e-12)
    assert view.drawing.links is links  # moved in place, not redrawn from scratch
    np.testing.assert_allclose(links.get_xydata(), arm.frames(q)[:, :2, 3], atol=1e-12)
    assert f"<span class='tool-x'>{T[0, 3]:.4f}</span>" in view.readout.value
    assert f"{T[0, 0] + 0.0:.4f}" in view.readout.value
    assert view.summary().endswith(f"tool at ({T[0, 3]:.4f}, {T[1, 3]:.4f}, 0.0000)")


def test_teach_slider_ranges_follow_joint_limits():
    view = w.teach(rl.report_arm())
    assert (view.sliders[3].min, view.sliders[3].max) == (0.0, 5.0)  # the slide's stroke
    assert (view.sliders[0].min, view.sliders[0].max) == (-180.0, 180.0)
    assert view.sliders[0].description == "θ1 [°]" and view.sliders[3].description == "d4 [m]"


def test_display_data_has_a_static_picture_and_a_summary():
    view = w.teach(rl.report_arm())
    bundle = view._repr_mimebundle_()
    assert base64.b64decode(bundle["image/png"]).startswith(b"\x89PNG")
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert bundle["text/plain"].startswith("teach(report arm (RRR-P-R)): θ1 = 0°")


@pytest.mark.parametrize("arm", [rl.puma560(), rl.scara(), rl.planar_2r()], ids=lambda a: a.name)
def test_teach_works_for_other_arms(arm):
    view = w.teach(arm)
    view.sliders[0].value = 40
    q = np.zeros(arm.n)
    q[0] = np.radians(40)
    np.testing.assert_allclose(view.tool_xy(), arm.fk(q)[:2, 3], atol=1e-12)


def test_ik_explorer_draws_both_branches_on_the_target():
    arm = rl.report_arm()
    explorer = w.ik_explorer(arm, target=(5.0, 9.0, np.radians(30)))
    assert len(explorer.current) == 2
    for drawing, q in zip(explorer.drawings, explorer.current, strict=True):
        frame3 = arm.frames(q)[3]
        np.testing.assert_allclose(frame3[:2, 3], [5, 9], atol=1e-9)
        np.testing.assert_allclose(drawing.links.get_xydata()[3], [5, 9], atol=1e-9)
    assert not np.allclose(explorer.current[0], explorer.current[1])  # two distinct branches
    explorer.sliders[0].value = 20.0  # (20, 9) is 21.9 from the base: out of reach
    assert explorer.message.startswith("target (20, 9) is 21.9")
    assert "ik-unreachable" in explorer.readout.value
    assert not any(a.get_visible() for d in explorer.drawings for a in d.artists())
    assert explorer.summary().endswith("unreachable")


def test_ik_explorer_falls_back_to_dls_for_other_arms():
    arm = rl.planar_2r(1, 1)
    explorer = w.ik_explorer(arm, target=(1.0, 1.0, 0.0))
    (q,) = explorer.current
    np.testing.assert_allclose(arm.fk(q)[:2, 3], [1, 1], atol=1e-8)


def test_statics_explorer_bars_equal_the_loads():
    arm = rl.report_arm()
    q = [0.3, 0.5, -0.4, 2.0, 0.7]
    explorer = w.statics_explorer(arm, q, force=(3.0, -2.0, 0.0))
    expected = rl.joint_loads(arm, q, [3, -2, 0], frame="base")
    np.testing.assert_allclose([bar.get_height() for bar in explorer.bars], expected, atol=1e-12)
    explorer.frame.value = "tool"
    np.testing.assert_allclose(explorer.loads, rl.joint_loads(arm, q, [3, -2, 0], frame="tool"))
    assert f"l1 = {explorer.loads[0]:.3f}" in explorer.readout.value


def test_player_follows_the_trajectory():
    arm = rl.report_arm()
    t = tr.report_times()
    Q = tr.report_program().positions(t)
    play = w.player(arm, t, Q)
    play.slider.value = 1000  # t = 10 s
    np.testing.assert_allclose(play.drawing.tool.get_xydata()[0], [13, -1], atol=1e-12)
    assert play.title.get_text() == "t = 10.00 s"
    assert len(play.trace.get_xdata()) == 1001
    # The report's program at 10 s: theta2 = 90 deg, d4 = 5, the rest 0. By hand: frame 3 at
    # (8, 8) with x3 = y0; the tool is L4 + L5 = 9 back along x3 and d4 = 5 along -y3 = +x0:
    # (8 + 5, 8 - 9) = (13, -1).
    assert play.readout.value == (
        "t = <span class='player-time'>10.00</span> s: θ1 = 0.0°, θ2 = 90.0°, θ3 = 0.0°, "
        "d4 = 5.00 m, θ5 = 0.0°; tool at <span class='player-tool'>(13.0000, -1.0000)</span> m")
    with pytest.raises(ValueError, match="t has 3 samples but Q has 2"):
        w.player(arm, [0, 1, 2], Q[:2])


@pytest.mark.parametrize(("make", "message"), [
    (lambda arm: w.teach(arm, q=[0, 0, 0, 9, 0]),
     r"d4 = 9 m is outside its joint limits \[0, 5\] m"),
    (lambda arm: w.teach(arm, q=[0, 0]), "q must hold 5 joint values"),
    (lambda arm: w.statics_explorer(arm, np.zeros(5), force=(1, 2)),
     r"force needs 3 values \(fx, fy, fz\)"),
    (lambda arm: w.statics_explorer(arm, np.zeros(5), frame="world"),
     "frame must be 'base' or 'tool'"),
    (lambda arm: w.ik_explorer(arm, target=(1, 2)), r"target needs 3 values \(x, y, phi\)"),
    (lambda arm: w.ik_explorer(arm, target=(1, np.nan, 0)), "target must be finite"),
    (lambda arm: w.ik_explorer(arm, rest=[1.0]),
     r"rest \(the joints after frame 3\) needs 2 values \(d4, theta5\)"),
])
def test_widgets_refuse_bad_input_clearly(make, message):
    with pytest.raises(ValueError, match=message):
        make(rl.report_arm())


def test_widgets_never_clamp_silently():
    """A slider would clamp a value outside its range: unlimited angles are wrapped instead, and
    force and target sliders widen to hold what was asked for."""
    arm = rl.report_arm()
    teach = w.teach(arm, q=[np.radians(200), 0, 0, 2, 0])
    np.testing.assert_allclose(teach.sliders[0].value, -160)  # 200 deg is -160 deg
    np.testing.assert_allclose(teach.T, arm.fk([np.radians(200), 0, 0, 2, 0]), atol=1e-12)
    statics = w.statics_explorer(arm, np.zeros(5), force=(0, 50, 0))
    assert statics.sliders[1].value == 50 and statics.sliders[1].max >= 50
    np.testing.assert_allclose(statics.loads, rl.joint_loads(arm, np.zeros(5), [0, 50, 0],
                                                              frame="base"))
    explorer = w.ik_explorer(arm, target=(40, 0, 0))
    assert explorer.sliders[0].value == 40
    assert "unreachable" in explorer.readout.value


def _limits(ax):
    return np.array([ax.get_xlim(), ax.get_ylim()])


@pytest.mark.parametrize("make", [
    lambda arm, **kw: w.teach(arm, q=[0.3, 0.8, -0.5, 2.0, 0.4], **kw),
    lambda arm, **kw: w.ik_explorer(arm, target=(5.0, 9.0, 0.5), rest=[2.0, 0.0], **kw),
    lambda arm, **kw: w.statics_explorer(arm, [0.3, 0.8, -0.5, 2.0, 0.4], **kw),
    lambda arm, **kw: w.player(arm, [0.0, 1.0], [[0, 0, 0, 0, 0], [0.3, 0.8, -0.5, 2.0, 0.4]],
                               **kw),
], ids=["teach", "ik_explorer", "statics_explorer", "player"])
def test_fit_arm_zooms_to_the_drawn_arm(make):
    arm = rl.report_arm()
    whole, zoomed = make(arm), make(arm, fit="arm")
    (xw, yw), (xz, yz) = _limits(whole.ax), _limits(zoomed.ax)
    assert np.ptp(xz) < 0.7 * np.ptp(xw) and np.ptp(yz) < 0.7 * np.ptp(yw)
    drawn = np.vstack([line.get_xydata() for line in zoomed.ax.lines if line.get_visible()
                       and len(line.get_xydata())])
    assert (drawn[:, 0] >= xz[0]).all() and (drawn[:, 0] <= xz[1]).all()
    assert (drawn[:, 1] >= yz[0]).all() and (drawn[:, 1] <= yz[1]).all()
    assert zoomed.summary() == whole.summary()  # the same numbers, only the view differs


def test_fit_arm_follows_the_arm_out_of_view():
    view = w.teach(rl.report_arm(), fit="arm")  # q = 0: the arm folded along +x
    assert view.ax.get_xlim()[1] < 20
    view.sliders[0].value = 180  # the whole arm turned over to -x
    x_low, x_high = view.ax.get_xlim()
    assert x_low <= view.tool_xy()[0] <= x_high and x_low < -15


def test_fit_arm_shows_an_unreachable_target_beside_the_last_solution():
    explorer = w.ik_explorer(rl.report_arm(), target=(5.0, 9.0, 0.5), fit="arm")
    explorer.sliders[0].value = 25.0  # out of reach: the branches are hidden
    (x_low, x_high), (y_low, y_high) = _limits(explorer.ax)
    assert x_low <= 0 and x_high >= 25 and y_low <= 9 <= y_high  # the base and the target


def test_scale_draws_the_same_picture_larger():
    arm = rl.report_arm()
    small, large = w.teach(arm), w.teach(arm, scale=2.0)
    assert int(large.view.image.width) == 2 * int(small.view.image.width)
    assert large.view.figure.canvas.get_width_height() == tuple(
        2 * v for v in small.view.figure.canvas.get_width_height())
    # the controls grow with the picture: ipywidgets' sizes, for this widget only
    assert "robotlab-scale-200" in large.widget.children[1]._dom_classes
    css = large.widget.children[0].value
    assert "--jp-widgets-font-size: 26px" in css and "--jp-widgets-inline-width: 600px" in css
    assert small.widget is not None and not small.widget._dom_classes
    with pytest.raises(ValueError, match="scale must be a positive number"):
        w.teach(arm, scale=0)
    with pytest.raises(ValueError, match=r"fit must be 'workspace'.*or 'arm'"):
        w.ik_explorer(arm, fit="tight")


def test_player_and_animation_share_one_scene():
    arm = rl.report_arm()
    t = tr.report_times()
    Q = tr.report_program().positions(t)
    play = w.player(arm, t, Q)
    assert isinstance(play.scene, pl.TrajectoryScene)
    play.slider.value = 2500
    animation = pl.animate(arm, t, Q, frames=3)
    animation.to_jshtml()  # rendered, as a notebook does
    last = animation._func(2)  # animate's last frame, t = 25 s
    assert [a.get_text() for a in (last[-1], play.title)] == ["t = 25.00 s"] * 2
    np.testing.assert_allclose(play.drawing.links.get_xydata(), last[0].get_xydata())


def test_factories_keep_their_signatures():
    import inspect

    assert list(inspect.signature(w.teach).parameters)[:2] == ["arm", "q"]
    assert list(inspect.signature(w.ik_explorer).parameters)[:3] == ["arm", "target", "rest"]
    assert list(inspect.signature(w.statics_explorer).parameters)[:4] == [
        "arm", "q", "force", "frame"]
    assert list(inspect.signature(w.player).parameters)[:4] == ["arm", "t", "Q", "interval_ms"]
