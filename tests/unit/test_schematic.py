"""The schematic's geometry, checked against the arm's geometry worked out by hand (not against
forward kinematics): the dimension lines measure the links between frame origins, the arcs
sweep the joint angles from the right axes, the frames' axes across the page are the right
ones, no label lies under a joint marker, on a link or on another label."""

from itertools import combinations, pairwise

import matplotlib.pyplot as plt
import numpy as np
import pytest

import robotlab as rl
from robotlab.course import schematic

L1, L2, L4, L5 = 8.0, 8.0, 5.0, 4.0
RNG = np.random.default_rng(14)
POSTURES = [schematic.FIGURE_1_Q,
            *(np.r_[RNG.uniform(-3, 3, 3), RNG.uniform(0.5, 5), RNG.uniform(-3, 3)]
              for _ in range(5))]


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def direction(angle):
    return np.array([np.cos(angle), np.sin(angle)])


def by_hand(q):
    """The report's arm in the plane: links at theta1, theta12; the slide along -y3 (theta123
    - 90 deg); L4 back along -x3 (theta123 + 180 deg, as theta4 = 180 deg); the tool link
    turned by theta5 from it. Frame origins 1..5 and the tool point."""
    t1, t2, t3, d4, t5 = q
    o1 = np.zeros(2)
    o2 = o1 + L1 * direction(t1)
    o3 = o2 + L2 * direction(t1 + t2)
    o4 = o3 + d4 * direction(t1 + t2 + t3 - np.pi / 2)
    o5 = o4 + L4 * direction(t1 + t2 + t3 + np.pi)
    tool = o5 + L5 * direction(t1 + t2 + t3 + np.pi + t5)
    return o1, o2, o3, o4, o5, tool


def same_angle(a, b):
    return np.isclose(np.angle(np.exp(1j * (a - b))), 0, atol=1e-9)


@pytest.mark.parametrize("q", POSTURES, ids=range(len(POSTURES)))
def test_dimension_lines_measure_the_links_between_the_frame_origins(q):
    o1, o2, o3, o4, o5, tool = by_hand(q)
    found = schematic.dimensions(rl.report_arm(), q)
    assert [d.label for d in found] == ["$L_{1} = 8$", "$L_{2} = 8$", f"$d_{{4}} = {q[3]:.3g}$",
                                        "$L_{4} = 5$", "$L_{5} = 4$"]
    for dim, (start, end), length in zip(found, [(o1, o2), (o2, o3), (o3, o4), (o4, o5),
                                                 (o5, tool)], [L1, L2, q[3], L4, L5],
                                         strict=True):
        np.testing.assert_allclose(dim.start, start, atol=1e-9)
        np.testing.assert_allclose(dim.end, end, atol=1e-9)
        assert dim.length == pytest.approx(length)
        p, r = dim.line  # drawn parallel to the measured segment, |offset| beside it
        np.testing.assert_allclose(r - p, end - start, atol=1e-9)
        assert np.dot(p - start, end - start) == pytest.approx(0, abs=1e-9)
        assert np.linalg.norm(p - start) == pytest.approx(abs(dim.offset))


@pytest.mark.parametrize("q", POSTURES, ids=range(len(POSTURES)))
def test_arcs_sweep_the_joint_angles_from_the_previous_x_axis(q):
    t1, t2, t3, _, t5 = q
    o1, o2, o3, _, o5, _ = by_hand(q)
    found = schematic.arcs(rl.report_arm(), q)
    assert [a.label.split(" =")[0] for a in found] == [f"$\\theta_{{{i}}}" for i in (1, 2, 3, 5)]
    starts = [0.0, t1, t1 + t2, t1 + t2 + t3 + np.pi]  # x0, x1, x2, x4 (= -x3)
    for arc, centre, start, theta in zip(found, [o1, o2, o3, o5], starts, [t1, t2, t3, t5],
                                         strict=True):
        np.testing.assert_allclose(arc.centre, centre, atol=1e-9)
        assert same_angle(arc.start, start)
        assert same_angle(arc.sweep, theta) and abs(arc.sweep) <= np.pi
        assert f"{np.degrees(arc.sweep):.3g}" in arc.label


def test_triads_mark_the_axes_across_the_page():
    q = POSTURES[0]
    found = schematic.triads(rl.report_arm(), q)
    assert [t.name for t in found] == ["0", "1", "2", "3", "4", "5"]
    # z of the revolute joints points out of the page; frame 4's slide axis z4 lies in it, so
    # its y4 = z4 x x4 points into the page
    assert [t.across for t in found] == [("z", 1)] * 4 + [("y", -1), ("z", 1)]
    t1, t2, t3 = q[:3]
    np.testing.assert_allclose(found[4].arrows["z"], direction(t1 + t2 + t3 - np.pi / 2),
                               atol=1e-9)
    np.testing.assert_allclose(found[4].arrows["x"], direction(t1 + t2 + t3 + np.pi), atol=1e-9)


@pytest.mark.parametrize("dh_names", [False, True])
def test_no_label_lies_under_a_joint_marker(dh_names):
    q = POSTURES[0]
    ax = schematic.draw_schematic(rl.report_arm(), q, dh_names=dh_names)
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    markers = ax.transData.transform(np.array(by_hand(q)))
    radius = 8 * fig.dpi / 72  # half the largest marker (the 14-point slide guide) in pixels
    texts = [t for t in ax.texts if t.get_text() and t.get_transform() == ax.transData]
    assert len(texts) > 20
    for text in texts:
        box = text.get_window_extent(renderer).padded(radius)
        inside = [box.contains(*m) for m in markers]
        assert not any(inside), f"{text.get_text()!r} covers a joint marker"
    if dh_names:
        assert any("alpha_{3} = 90" in t.get_text() for t in ax.texts)


def test_the_schematic_refuses_arms_it_cannot_draw():
    _, standard = rl.report_arm().dh.to_standard()
    with pytest.raises(ValueError, match="modified"):
        schematic.dimensions(rl.SerialArm(standard), np.zeros(5))
    spatial = rl.SerialArm(rl.DHTable([rl.revolute(), rl.revolute(alpha=np.pi / 2, a=1),
                                       rl.revolute(a=1)]))
    with pytest.raises(ValueError, match="planar"):
        schematic.triads(spatial, [0.3, 0.4, 0.5])


@pytest.mark.parametrize("dh_names", [False, True])
def test_labels_keep_off_the_links_and_off_each_other(dh_names):
    """No label's box crosses the centre line of a link, and no two labels' boxes overlap."""
    q = POSTURES[0]
    arm = rl.report_arm()
    ax = schematic.draw_schematic(arm, q, dh_names=dh_names)
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    origins = np.asarray(arm.frames(q), dtype=float)[:, :2, 3]
    s = np.linspace(0, 1, 200)[:, None]
    links = ax.transData.transform(np.vstack([p + s * (r - p) for p, r in pairwise(origins)]))
    texts = [t for t in ax.texts if t.get_text() and t.get_transform() == ax.transData]
    boxes = [t.get_window_extent(renderer).padded(-1) for t in texts]
    for text, box in zip(texts, boxes, strict=True):
        assert not any(box.contains(*p) for p in links), f"{text.get_text()!r} is on a link"
    for i, j in combinations(range(len(texts)), 2):
        assert not boxes[i].overlaps(boxes[j]), \
            f"{texts[i].get_text()!r} overlaps {texts[j].get_text()!r}"
