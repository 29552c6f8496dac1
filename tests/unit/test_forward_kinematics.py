"""Forward kinematics against hand derivations, symbolic vs numeric, batched vs single."""

import itertools

import numpy as np
import pytest
import sympy as sp
from hypothesis import given

import robotlab as rl
from tests.unit.strategies import joint_values


def report_hand_fk(q, L1=8, L2=8, L4=5, L5=4):
    """Derived by hand from the geometry (notebook 02 derives it again in sympy).

    Frame 3 sits at the end of the planar 2R chain with x3 at angle s3 = t1 + t2 + t3;
    d4 slides along z4 = -y3; x4 = -x3 (theta4 = 180 deg); L4 runs along x4; z5 = z0, so
    x5 is at angle s3 + pi + t5 and the tool is L5 along x5.
    """
    t1, t2, t3, d4, t5 = q
    s3, s5 = t1 + t2 + t3, t1 + t2 + t3 + t5
    x = L1 * np.cos(t1) + L2 * np.cos(t1 + t2) + d4 * np.sin(s3) - L4 * np.cos(s3) - L5 * np.cos(s5)
    y = L1 * np.sin(t1) + L2 * np.sin(t1 + t2) - d4 * np.cos(s3) - L4 * np.sin(s3) - L5 * np.sin(s5)
    c, s = np.cos(s5 + np.pi), np.sin(s5 + np.pi)
    return np.array([[c, -s, 0, x], [s, c, 0, y], [0, 0, 1, 0], [0, 0, 0, 1]])


@given(joint_values("RRRPR"))
def test_report_arm_matches_hand_derivation(q):
    np.testing.assert_allclose(rl.report_arm().fk(q), report_hand_fk(q), atol=1e-12)


def test_report_arm_other_lengths():
    q = [0.3, -0.7, 1.1, 2.5, -0.4]
    arm = rl.report_arm(L1=3, L2=2, L4=1.5, L5=0.5)
    np.testing.assert_allclose(arm.fk(q), report_hand_fk(q, 3, 2, 1.5, 0.5), atol=1e-12)


def test_batched_equals_single_and_has_right_shape():
    arm = rl.report_arm()
    Q = np.random.default_rng(1).uniform(-3, 3, size=(50, 5))
    batch = arm.fk(Q)
    assert batch.shape == (50, 4, 4)
    np.testing.assert_allclose(batch, np.array([arm.fk(q) for q in Q]), atol=1e-12)
    assert arm.fk(Q.reshape(5, 10, 5)).shape == (5, 10, 4, 4)
    assert arm.frames(Q).shape == (50, 7, 4, 4)


def test_symbolic_fk_is_exact_and_simplified():
    T = rl.report_arm().fk_symbolic()
    assert not T.atoms(sp.Float)
    t1, t2, t3, d4, t5 = rl.report_arm().variables
    s3 = t1 + t2 + t3
    expected_x = (8 * sp.cos(t1) + 8 * sp.cos(t1 + t2) + d4 * sp.sin(s3) - 5 * sp.cos(s3)
                  - 4 * sp.cos(s3 + t5))
    assert sp.expand(T[0, 3] - expected_x) == 0  # identical expression, not just equal
    assert T[0, 0] == -sp.cos(s3 + t5)
    assert list(T[2, :]) == [0, 0, 1, 0]


def test_symbolic_lengths_and_subs():
    L1, L2, L4, L5 = sp.symbols("L1 L2 L4 L5", positive=True)
    arm = rl.report_arm(L1=L1, L2=L2, L4=L4, L5=L5)
    assert arm.parameters == {L1, L2, L4, L5}
    numeric = arm.subs(L1=8, L2=8, L4=5, L5=4)
    q = [0.2, 0.4, -0.3, 1.0, 0.9]
    np.testing.assert_allclose(numeric.fk(q), report_hand_fk(q), atol=1e-12)
    at_q = arm.fk_symbolic().subs(dict(zip(arm.variables, q, strict=True)))
    at_q = at_q.subs({L1: 8, L2: 8, L4: 5, L5: 4})
    np.testing.assert_allclose(np.array(at_q, dtype=float), report_hand_fk(q), atol=1e-12)


@given(joint_values("RRRPR"))
def test_frames_chain_link_by_link(q):
    """Each frame is the previous one times its link transform, evaluated independently."""
    arm = rl.report_arm()
    frames = arm.frames(q)
    for k, link in enumerate(arm.dh.link_transforms()):
        numeric_link = np.array(link.subs(dict(zip(arm.variables, q, strict=True))), dtype=float)
        np.testing.assert_allclose(frames[k + 1], frames[k] @ numeric_link, atol=1e-9)
    np.testing.assert_allclose(frames[-1], arm.fk(q), atol=1e-12)


def planar_jacobian_by_finite_differences(q, h=1e-6):
    """Rows x, y and the tool angle of report_hand_fk, differentiated numerically."""
    def pose(q):
        T = report_hand_fk(q)
        return np.array([T[0, 3], T[1, 3], np.arctan2(T[1, 0], T[0, 0])])

    columns = []
    for dq in h * np.eye(5):
        step = pose(np.add(q, dq)) - pose(np.subtract(q, dq))
        step[2] = (step[2] + np.pi) % (2 * np.pi) - np.pi  # the angle may wrap across +-pi
        columns.append(step / (2 * h))
    return np.array(columns).T


@given(joint_values("RRRPR"))
def test_smallest_singular_value_of_the_planar_jacobian(q):
    expected = np.linalg.svd(planar_jacobian_by_finite_differences(q), compute_uv=False)[-1]
    assert rl.smallest_singular_value(rl.report_arm(), q) == pytest.approx(expected, abs=1e-6)


def test_smallest_singular_value_by_hand_and_batched():
    # A 2R arm with unit links, elbow at 90 deg: J = [[-1, -1], [1, 0]] (rows x, y); J J^T has
    # eigenvalues (3 -+ sqrt 5) / 2, so sigma_min = sqrt((3 - sqrt 5) / 2) = (sqrt 5 - 1) / 2.
    two_link = rl.planar_2r(1, 1)
    assert rl.smallest_singular_value(two_link, [0.7, np.pi / 2], task="position") == (
        pytest.approx((np.sqrt(5) - 1) / 2, abs=1e-12))
    # The report's arm is singular where sin(theta2) = sin(theta3) = 0 and d4 = 0 (notebook 02).
    arm = rl.report_arm()
    Q = np.array([[0.4, 0, 0, 0, 1.0], [0.4, np.pi, 0, 0, -2.0], [0.4, 0, np.pi, 0, 0.3],
                  [0.4, 0, 0, 2.0, 1.0]])
    sigma = rl.smallest_singular_value(arm, Q)
    assert sigma.shape == (4,)
    np.testing.assert_allclose(sigma[:3], 0, atol=1e-12)
    assert sigma[3] > 0.1
    with pytest.raises(ValueError, match="task must be one of"):
        rl.smallest_singular_value(arm, Q, task="planer")


def test_jacobian_linear_rows_are_the_derivative_of_the_symbolic_fk():
    """Notebook 02: the geometric Jacobian's v rows are d(X0, Y0, Z0)/dq (a second method: the
    Jacobian is built from joint axes, not by differentiating), and v_z, w_x, w_y vanish."""
    L1, L2, L4, L5 = sp.symbols("L1 L2 L4 L5", positive=True)
    arm = rl.report_arm(L1=L1, L2=L2, L4=L4, L5=L5)
    J = arm.jacobian_symbolic()
    derivative = arm.fk_symbolic()[:3, 3].jacobian(arm.variables)
    assert (derivative - J[:3, :]).applyfunc(sp.simplify).is_zero_matrix
    assert J[2:5, :].is_zero_matrix


def test_planar_minors_vanish_exactly_on_the_singular_set():
    """Notebook 02: three of the ten 3x3 minors of J's rows (x, y, psi) are L1 L2 s2, L2 s3 and
    -d4, so sin t2 = sin t3 = d4 = 0 is necessary; there all ten vanish. At q = 0 (the report's
    start) the v_x row is zero and a tool force along X0 loads no drive (tau = J^T F)."""
    L1, L2, L4, L5 = sp.symbols("L1 L2 L4 L5", positive=True)
    arm = rl.report_arm(L1=L1, L2=L2, L4=L4, L5=L5)
    _, t2, t3, d4, _ = arm.variables
    planar = arm.jacobian_symbolic()[[0, 1, 5], :]

    def minor(columns):
        return sp.factor(sp.trigsimp(planar[:, list(columns)].det()))

    assert sp.simplify(minor((0, 1, 2)) - L1 * L2 * sp.sin(t2)) == 0
    assert sp.simplify(minor((1, 2, 3)) - L2 * sp.sin(t3)) == 0
    assert sp.simplify(minor((2, 3, 4)) + d4) == 0
    for columns in itertools.combinations(range(5), 3):
        at_d4_zero = planar[:, list(columns)].subs(d4, 0)
        for a2, a3 in itertools.product((0, sp.pi), repeat=2):
            assert sp.simplify(at_d4_zero.subs({t2: a2, t3: a3}).det()) == 0
    J0 = rl.report_arm().jacobian(np.zeros(5))
    np.testing.assert_allclose(J0[0], 0, atol=1e-12)
    np.testing.assert_allclose(J0.T @ [10, 0, 0, 0, 0, 0], 0, atol=1e-12)


def test_at_a_singular_posture_a_combination_of_moving_and_turning_is_lost():
    """Notebook 02's argument: with sin t2 = sin t3 = d4 = 0 every revolute axis stands on the
    line l through the base at theta1, the tool a distance h = -L5 sin(t2 + t3 + t5) off it, so
    each revolute joint moves the tool along l at -h per unit of turning and the slide moves it
    across l: the rows satisfy v_l + h w_z = 0 (rank 2). At q = (0, 0, 0, 0, 90 deg) that is
    v_x = 4 w_z: the v_x row [4 4 4 0 4] is not zero (theta5 moves the tool along X0), the
    tool point moves every way (mu = sqrt(det J_v J_v^T) > 0), only not along X0 without
    turning. mu = 0 needs the tool on l too (sin theta5 = 0), as at the report's q = 0."""
    from robotlab.algorithms import ellipses

    arm = rl.report_arm()
    planar = arm.jacobian(np.array([0, 0, 0, 0, np.pi / 2]))[[0, 1, 5]]
    np.testing.assert_allclose(planar, [[4, 4, 4, 0, 4], [11, 3, -5, -1, 0], [1, 1, 1, 0, 1]],
                               atol=1e-12)
    assert np.linalg.matrix_rank(planar, tol=1e-9) == 2
    np.testing.assert_allclose([1, 0, -4] @ planar, 0, atol=1e-12)
    assert ellipses.manipulability(planar[:2]) == pytest.approx(93.2094, abs=1e-4)
    rng = np.random.default_rng(7)
    for t1, t5 in rng.uniform(-np.pi, np.pi, size=(20, 2)):
        for t2, t3 in itertools.product((0.0, np.pi), repeat=2):
            q = np.array([t1, t2, t3, 0.0, t5])
            J = arm.jacobian(q)[[0, 1, 5]]
            h = -4 * np.sin(t2 + t3 + t5)  # L5 = 4
            np.testing.assert_allclose([np.cos(t1), np.sin(t1), h] @ J, 0, atol=1e-9)
            line = np.array([-np.sin(t1), np.cos(t1)])  # normal to l: h is the tool's offset
            assert line @ arm.fk(q)[:2, 3] == pytest.approx(h, abs=1e-9)
            mu = ellipses.manipulability(J[:2])
            assert mu > 1e-6  # sin t5 != 0: the tool point still moves every way
    q = np.array([0, 0, 0, 0, np.pi])  # theta5 = 180 deg: the tool on l, mu = 0
    assert ellipses.manipulability(arm.jacobian(q)[:2]) == pytest.approx(0, abs=1e-9)


def test_the_reach_bound_is_reached():
    """Notebook 02: |p_tool| <= L1 + L2 + sqrt(d4^2 + L4^2) + L5 = 16 + sqrt 50 + 4 for d4 in
    [0, 5], and q = (0, 0, 135 deg, 5, 45 deg) puts the tool there, on X0 (slide and L4
    together along X0, the tool link too)."""
    arm = rl.report_arm()
    bound = 16 + np.sqrt(50) + 4
    np.testing.assert_allclose(arm.fk([0, 0, np.radians(135), 5, np.radians(45)])[:2, 3],
                               [bound, 0], atol=1e-12)
    Q = np.random.default_rng(3).uniform([-np.pi] * 3 + [0, -np.pi], [np.pi] * 3 + [5, np.pi],
                                         size=(2000, 5))
    assert np.linalg.norm(arm.fk(Q)[:, :2, 3], axis=1).max() <= bound + 1e-12
