"""What chapter 01 states about the modified DH link transform and the report's frames, checked
here rather than printed in the chapter."""

import sympy as sp

import robotlab as rl

alpha, a, theta, d = sp.symbols("alpha a theta d", real=True)


def test_a_rotation_and_a_translation_commute_along_one_axis_only():
    assert rl.rot_x(alpha) * rl.trans_x(a) == rl.trans_x(a) * rl.rot_x(alpha)
    assert rl.rot_z(theta) * rl.trans_z(d) == rl.trans_z(d) * rl.rot_z(theta)
    assert rl.rot_z(theta) * rl.trans_x(a) != rl.trans_x(a) * rl.rot_z(theta)


def test_the_link_transforms_last_column_is_the_origin_a_minus_s_alpha_d_c_alpha_d():
    column = rl.link_transform(alpha, a, d, theta)[:3, 3]
    assert sp.simplify(column - sp.Matrix([a, -sp.sin(alpha) * d, sp.cos(alpha) * d])) == \
        sp.zeros(3, 1)


def test_the_report_arms_joint_axes_and_planarity_as_chapter_01_derives_them():
    L1, L2, L4, L5 = sp.symbols("L1 L2 L4 L5", positive=True)
    frames = rl.report_arm(L1=L1, L2=L2, L4=L4, L5=L5).frames_symbolic()
    t1, t2, t3 = sp.symbols("theta1 theta2 theta3", real=True)
    for i in (1, 2, 3, 5):  # revolute axes straight out of the page
        assert sp.simplify(frames[i][:3, 2] - sp.Matrix([0, 0, 1])) == sp.zeros(3, 1)
    z4, x3 = frames[4][:3, 2], frames[3][:3, 0]
    s, c = sp.sin(t1 + t2 + t3), sp.cos(t1 + t2 + t3)
    assert sp.simplify(z4 - sp.Matrix([s, -c, 0])) == sp.zeros(3, 1)  # the slide: along -y3
    assert sp.simplify(x3.dot(z4)) == 0
    assert sp.simplify(x3.cross(z4) - sp.Matrix([0, 0, -1])) == sp.zeros(3, 1)
    assert all(sp.simplify(f[2, 3]) == 0 for f in frames)  # no origin leaves the plane
