"""Free-body diagrams: the wrenches on a link cut free act where the kinematics puts the link's
ends, and they balance (forces and moments), with and without gravity."""

import matplotlib.pyplot as plt
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import robotlab as rl
from robotlab.algorithms.statics import LinkMasses
from robotlab.drawing import freebody
from tests.unit.strategies import joint_values

ARM = rl.report_arm()
MASSES = LinkMasses(masses=[5.0, 4.0, 3.0, 1.5, 1.0],
                    centres=[[0, 0, 0], [4, 0, 0], [4, 0, 0], [0, 0, -1], [2, 0, 0]])
wrenches = st.tuples(*[st.floats(-20, 20, allow_nan=False)] * 3).map(list)


def balance(acting, about):
    force = sum(w.force for w in acting)
    moment = sum(w.moment + np.cross(w.point - about, w.force) for w in acting)
    return force, moment


@settings(max_examples=40, deadline=None)
@given(q=joint_values("RRRPR"), link=st.integers(1, 5), force=wrenches, moment=wrenches,
       frame=st.sampled_from(["tool", "base"]), gravity=st.booleans())
def test_the_wrenches_on_a_link_balance(q, link, force, moment, frame, gravity):
    masses = MASSES if gravity else None
    acting = freebody.link_wrenches(ARM, q, link, force, moment, frame, masses,
                                    gravity=(0, -9.81, 0))
    frames = ARM.frames(q)
    assert np.allclose(acting[0].point, frames[link, :3, 3])  # where the joint is
    assert np.allclose(acting[1].point, frames[link + 1, :3, 3])  # the next joint / the tool
    for about in (np.zeros(3), acting[1].point):  # any point will do when forces balance
        f, n = balance(acting, about)
        assert np.allclose(f, 0, atol=1e-8) and np.allclose(n, 0, atol=1e-7)


def test_the_last_link_meets_the_environment_at_the_tool_point():
    # Zero posture: the tool exerts 1 N along y_tool = -y0 on its environment at (7, 0);
    # the environment pushes back with +1 N along y0 at that point (a hand derivation).
    acting = freebody.link_wrenches(ARM, [0, 0, 0, 0, 0], 5, force=[0, 1, 0])
    assert acting[-1].by == "the environment"
    assert np.allclose(acting[-1].point, [7, 0, 0]) and np.allclose(acting[-1].force, [0, 1, 0])
    # joint 5 sits at x = 11: the moment its drive applies is 4 N·m (statics doctest: l5 = 4)
    assert np.isclose(acting[0].moment[2], 4.0)


def test_a_drawing_has_an_arrow_per_force_and_an_arc_per_moment():
    ax = freebody.draw_free_body(ARM, [0.3, 0.7, -0.5, 3, 0.9], 3, [0, 10, 0], frame="base",
                                 masses=MASSES, gravity=(0, -9.81, 0))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "link 3, cut free" in labels and any(lab.startswith("$m_{3}g$") for lab in labels)
    assert len(ax.patches) == 3 + 2  # three forces (two ends, the weight), two z moments
    plt.close(ax.figure)


@pytest.mark.parametrize("link", [0, 6, 2.0, "2"])
def test_a_link_that_the_arm_does_not_have_is_refused(link):
    with pytest.raises(ValueError, match=r"link must be one of 1\.\.5"):
        freebody.link_wrenches(ARM, [0, 0, 0, 0, 0], link)


def test_a_batch_of_postures_is_refused():
    with pytest.raises(ValueError, match="one posture"):
        freebody.link_wrenches(ARM, np.zeros((3, 5)), 2)
