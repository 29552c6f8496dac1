"""Classic arms against published or hand-derived closed forms, and the two DH conventions."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

import robotlab as rl
from tests.unit.strategies import joint_values

CATALOGUE = [rl.report_arm(), rl.planar_2r(), rl.planar_3r(2, 1.5, 0.5), rl.scara(), rl.puma560()]


def craig_puma_fk(q, a2=0.4318, a3=0.02032, d3=0.14909, d4=0.43307):
    """Craig, Introduction to Robotics, eq. (3.14): 0T6 of the PUMA 560."""
    t1, t2, t3, t4, t5, t6 = q
    c1, s1, c2, s2 = np.cos(t1), np.sin(t1), np.cos(t2), np.sin(t2)
    c4, s4, c5, s5, c6, s6 = np.cos(t4), np.sin(t4), np.cos(t5), np.sin(t5), np.cos(t6), np.sin(t6)
    c23, s23 = np.cos(t2 + t3), np.sin(t2 + t3)
    r11 = c1 * (c23 * (c4 * c5 * c6 - s4 * s6) - s23 * s5 * c6) + s1 * (s4 * c5 * c6 + c4 * s6)
    r21 = s1 * (c23 * (c4 * c5 * c6 - s4 * s6) - s23 * s5 * c6) - c1 * (s4 * c5 * c6 + c4 * s6)
    r31 = -s23 * (c4 * c5 * c6 - s4 * s6) - c23 * s5 * c6
    r12 = c1 * (c23 * (-c4 * c5 * s6 - s4 * c6) + s23 * s5 * s6) + s1 * (c4 * c6 - s4 * c5 * s6)
    r22 = s1 * (c23 * (-c4 * c5 * s6 - s4 * c6) + s23 * s5 * s6) - c1 * (c4 * c6 - s4 * c5 * s6)
    r32 = -s23 * (-c4 * c5 * s6 - s4 * c6) + c23 * s5 * s6
    r13 = -c1 * (c23 * c4 * s5 + s23 * c5) - s1 * s4 * s5
    r23 = -s1 * (c23 * c4 * s5 + s23 * c5) + c1 * s4 * s5
    r33 = s23 * c4 * s5 - c23 * c5
    reach = a2 * c2 + a3 * c23 - d4 * s23
    px, py = c1 * reach - d3 * s1, s1 * reach + d3 * c1
    pz = -a3 * s23 - a2 * s2 - d4 * c23
    return np.array([[r11, r12, r13, px], [r21, r22, r23, py], [r31, r32, r33, pz], [0, 0, 0, 1]])


@given(joint_values("RRRRRR"))
def test_puma560_matches_craig(q):
    np.testing.assert_allclose(rl.puma560().fk(q), craig_puma_fk(q), atol=1e-12)


@given(joint_values("RR"))
def test_planar_2r(q):
    t1, t2 = q
    T = rl.planar_2r(2, 1).fk(q)
    np.testing.assert_allclose(T[:2, 3], [2 * np.cos(t1) + np.cos(t1 + t2),
                                          2 * np.sin(t1) + np.sin(t1 + t2)], atol=1e-12)


@given(joint_values("RRPR"))
def test_scara(q):
    """x, y from the two arm links; z = h - d3 (the quill moves down); yaw = t1 + t2 - t4."""
    t1, t2, d3, t4 = q
    T = rl.scara(L1=0.4, L2=0.25, h=0.5).fk(q)
    np.testing.assert_allclose(T[:3, 3], [0.4 * np.cos(t1) + 0.25 * np.cos(t1 + t2),
                                          0.4 * np.sin(t1) + 0.25 * np.sin(t1 + t2), 0.5 - d3],
                               atol=1e-12)
    yaw = t1 + t2 - t4
    np.testing.assert_allclose(T[:2, 0], [np.cos(yaw), np.sin(yaw)], atol=1e-12)
    np.testing.assert_allclose(T[:3, 2], [0, 0, -1], atol=1e-12)


def test_standard_table_written_by_hand_equals_modified():
    """Planar 2R in the standard convention: rows (theta_i, d_i, a_i, alpha_i)."""
    t1, t2 = sp.symbols("theta1 theta2")
    standard = rl.SerialArm(rl.DHTable.from_rows([(t1, 0, 2, 0), (t2, 0, 1, 0)], [t1, t2],
                                                 convention="standard"))
    modified = rl.planar_2r(2, 1)
    for q in np.random.default_rng(0).uniform(-3, 3, size=(20, 2)):
        np.testing.assert_allclose(standard.fk(q), modified.fk(q), atol=1e-12)


@pytest.mark.parametrize("arm", CATALOGUE, ids=lambda a: a.name)
def test_modified_and_standard_describe_the_same_arm(arm):
    base, table = arm.dh.to_standard()
    standard = rl.SerialArm(table, tool=arm.tool, base=base)
    assert standard.dh.convention == "standard"
    Q = np.random.default_rng(2).uniform(-2, 2, size=(30, arm.n))
    np.testing.assert_allclose(standard.fk(Q), arm.fk(Q), atol=1e-12)
    np.testing.assert_allclose(standard.jacobian(Q), arm.jacobian(Q), atol=1e-12)
    # Modified frame i+1 and standard frame i both have joint i+1's axis as their z axis
    # (S_i = M_{i+1} Rz(-theta_{i+1}) Tz(-d_{i+1})): same z, origins apart along that z.
    S, M = standard.frames(Q)[:, 1:-2], arm.frames(Q)[:, 2:-1]
    np.testing.assert_allclose(S[..., :3, 2], M[..., :3, 2], atol=1e-12)
    offset = S[..., :3, 3] - M[..., :3, 3]
    np.testing.assert_allclose(np.cross(offset, M[..., :3, 2]), 0, atol=1e-12)


def fd_jacobian(arm, q, h=1e-6):
    """Central differences of FK: v from the tool position, omega from dR R^T."""
    q = np.asarray(q, dtype=float)
    J = np.zeros((6, arm.n))
    for i in range(arm.n):
        dq = np.zeros(arm.n)
        dq[i] = h
        Tp, Tm = arm.fk(q + dq), arm.fk(q - dq)
        J[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ arm.fk(q)[:3, :3].T
        J[3:, i] = [W[2, 1], W[0, 2], W[1, 0]]
    return J


@pytest.mark.parametrize("arm", CATALOGUE, ids=lambda a: a.name)
def test_jacobian_matches_finite_differences(arm):
    for q in np.random.default_rng(3).uniform(-2, 2, size=(10, arm.n)):
        np.testing.assert_allclose(arm.jacobian(q), fd_jacobian(arm, q), atol=1e-6)


def test_report_jacobian_symbolic_equals_numeric_and_hand_form():
    arm = rl.report_arm()
    J = arm.jacobian_symbolic()
    t1, t2, t3, _, _ = arm.variables
    # d4 slides along z4 = -y3 = (sin s3, -cos s3, 0), s3 = t1 + t2 + t3: derived by hand.
    assert list(J[:, 3]) == [sp.sin(t1 + t2 + t3), -sp.cos(t1 + t2 + t3), 0, 0, 0, 0]
    assert list(J[3:, :].row(2)) == [1, 1, 1, 0, 1]  # every revolute axis is z0
    for q in np.random.default_rng(4).uniform(-2, 2, size=(5, 5)):
        values = dict(zip(arm.variables, q, strict=True))
        np.testing.assert_allclose(np.array(J.subs(values), dtype=float), arm.jacobian(q),
                                   atol=1e-12)


@given(st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi), st.sampled_from([0.0, np.pi]),
       st.sampled_from([0.0, np.pi]))
def test_report_arm_is_singular_exactly_where_the_minors_say(t1, t5, t2, t3):
    """Hand analysis (notebook 02): the planar rows (x, y, psi) of J lose rank iff
    sin t2 = sin t3 = 0 and d4 = 0 -- links 1, 2 and x3 on one line, the slide retracted."""
    arm = rl.report_arm()

    def smallest_singular_value(q):
        return np.linalg.svd(arm.jacobian(q)[[0, 1, 5]], compute_uv=False)[-1]

    assert smallest_singular_value([t1, t2, t3, 0.0, t5]) < 1e-12
    for joint, nudge in ((1, 0.05), (2, 0.05), (3, 0.05)):  # leave the set: rank 3 again
        q = np.array([t1, t2, t3, 0.0, t5])
        q[joint] += nudge
        assert smallest_singular_value(q) > 1e-3
