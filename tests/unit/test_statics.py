"""Statics: the recursion against J^T F, symbolic against numeric, a case checked by hand,
gravity against the gradient of the potential energy."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

import robotlab as rl
from robotlab.algorithms import statics
from robotlab.algorithms.statics import LinkMasses
from tests.unit.strategies import joint_values

ARMS = [rl.report_arm(), rl.scara(), rl.puma560(), rl.planar_3r(2, 1, 0.5)]
vectors = st.tuples(*[st.floats(-10, 10, allow_nan=False)] * 3).map(np.array)


def jt_f(arm, q, force, moment, frame):
    """Second method: tau = J^T [f; n], the wrench rotated into the base frame if needed."""
    R = arm.fk(q)[:3, :3] if frame == "tool" else np.eye(3)
    return arm.jacobian(q).T @ np.r_[R @ force, R @ moment]


@pytest.mark.parametrize("arm", ARMS, ids=lambda a: a.name)
@pytest.mark.parametrize("frame", ["tool", "base"])
def test_recursion_equals_jacobian_transpose(arm, frame):
    rng = np.random.default_rng(11)
    for _ in range(20):
        q = rng.uniform(-2, 2, arm.n)
        force, moment = rng.normal(size=3), rng.normal(size=3)
        np.testing.assert_allclose(rl.joint_loads(arm, q, force, moment, frame),
                                   jt_f(arm, q, force, moment, frame), atol=1e-9)


@given(joint_values("RRRPR"), vectors, vectors)
def test_report_arm_recursion_equals_jt_f_property(q, force, moment):
    arm = rl.report_arm()
    np.testing.assert_allclose(rl.joint_loads(arm, q, force, moment),
                               jt_f(arm, q, force, moment, "tool"), atol=1e-8)


def test_batched_loads():
    arm = rl.report_arm()
    Q = np.random.default_rng(1).uniform(-2, 2, size=(30, 5))
    batch = rl.joint_loads(arm, Q, [1.0, -2.0, 0.5])
    assert batch.shape == (30, 5)
    singles = [rl.joint_loads(arm, q, [1.0, -2.0, 0.5]) for q in Q]
    np.testing.assert_allclose(batch, singles, atol=1e-12)


def test_hand_checked_zero_posture_unit_force():
    """q = 0, unit force along y of the tool frame (= -y0: the tool frame is turned 180 deg).

    Worked by hand: joint axes are vertical; the force -y0 at the tool point (7, 0) gives
    tau_i = (x_tool - x_i) * (-1) for the revolute joints at x = 0, 8, 16, 11: -7, 1, 9, 4;
    the slide's axis z4 = -y3 = -y0, so its load is +1.
    """
    loads = rl.static_loads(rl.report_arm(), [0, 0, 0, 0, 0], force=[0, 1, 0])
    np.testing.assert_allclose(loads.joints, [-7, 1, 9, 1, 4], atol=1e-12)
    # The structure: at frame 5 the moment about x5 and y5 is zero, f5 = f6 (same orientation).
    np.testing.assert_allclose(loads.forces[4], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(loads.moments[4], [0, 0, 4], atol=1e-12)


def test_symbolic_equals_numeric_and_report_formulas_where_right():
    arm = rl.report_arm()
    symbolic = rl.statics_symbolic(arm)
    *_, d4, t5 = arm.variables
    f6x, f6y, f6z = sp.symbols("f6x f6y f6z", real=True)
    # The report's l5 = L5 f6y and l4 = s5 f6x + c5 f6y are right:
    assert sp.expand(symbolic.joints[4] - 4 * f6y) == 0
    assert sp.expand(symbolic.joints[3] - (sp.sin(t5) * f6x + sp.cos(t5) * f6y)) == 0
    # l3 = L5 f6y + L4 (s5 f6x + c5 f6y) - d4 (c5 f6x - s5 f6y), by hand from the recursion:
    hand_l3 = 4 * f6y + 5 * (sp.sin(t5) * f6x + sp.cos(t5) * f6y) - d4 * (sp.cos(t5) * f6x
                                                                        - sp.sin(t5) * f6y)
    assert sp.expand(symbolic.joints[2] - hand_l3) == 0
    rng = np.random.default_rng(3)
    for _ in range(5):
        q, force = rng.uniform(-2, 2, 5), rng.normal(size=3)
        values = {**dict(zip(arm.variables, q, strict=True)),
                  **dict(zip((f6x, f6y, f6z), force, strict=True))}
        np.testing.assert_allclose(np.array(symbolic.joints.subs(values), dtype=float).ravel(),
                                   rl.joint_loads(arm, q, force), atol=1e-10)
        numeric = rl.static_loads(arm, q, force)
        for i in range(5):
            expected = np.array(symbolic.forces[i].subs(values), dtype=float).ravel()
            np.testing.assert_allclose(expected, numeric.forces[i], atol=1e-10)


def test_gravity_is_the_gradient_of_potential_energy():
    """Holding torques against gravity = dV/dq, V = -sum m_i g . p_ci (finite differences)."""
    arm = rl.report_arm()
    masses = LinkMasses([4.0, 3.0, 2.0, 1.0, 0.5],
                        [[0, 0, 0], [4, 0, 0], [4, 0.3, 0], [0, 0, 0.5], [2, 0, 0]])
    g = np.array([0, -9.81, 0])  # the arm's plane stood up vertically

    def potential(q):
        frames = arm.frames(q)
        return -sum(m * g @ (F[:3, :3] @ c + F[:3, 3])
                    for m, c, F in zip(masses.masses, masses.centres, frames[1:-1], strict=True))

    q = np.array([0.3, -0.5, 0.9, 2.0, 0.4])
    h = 1e-6
    gradient = [(potential(q + h * e) - potential(q - h * e)) / (2 * h) for e in np.eye(5)]
    loads = rl.static_loads(arm, q, masses=masses, gravity=g)
    np.testing.assert_allclose(loads.joints, gradient, atol=1e-6)
    horizontal = rl.static_loads(arm, q, masses=masses)  # default gravity -z0: the plane is level
    np.testing.assert_allclose(horizontal.joints, 0, atol=1e-12)
    assert np.abs(horizontal.forces[:, 2]).max() > 0  # the structure carries the weight


@pytest.mark.parametrize(("kwargs", "message"), [
    (dict(force=[1, 2]), r"force must hold 3 components"),
    (dict(force=[1, 2, 3], moment=[0, 0]), r"moment must hold 3 components"),
    (dict(force=[np.nan, 0, 0]), "force must be finite"),
    (dict(force=[1, 0, 0], frame="world"), "frame must be 'tool' or 'base'"),
])
def test_bad_wrench(kwargs, message):
    with pytest.raises(ValueError, match=message):
        rl.joint_loads(rl.report_arm(), [0] * 5, **kwargs)


def test_bad_masses():
    with pytest.raises(ValueError, match="5 masses and 5 centres"):
        rl.static_loads(rl.report_arm(), [0] * 5, masses=LinkMasses([1, 2], [[0, 0, 0]] * 2))


def test_standard_tables_are_refused_with_the_way_out():
    """The recursion reads joint i on z_i (modified); a standard table would give wrong loads."""
    arm = rl.planar_2r(2, 1)
    base, table = arm.dh.to_standard()
    standard = rl.SerialArm(table, tool=arm.tool, base=base)
    for call in (lambda: rl.joint_loads(standard, [0.3, 0.4], [1, 0, 0]),
                 lambda: rl.statics_symbolic(standard)):
        with pytest.raises(ValueError, match=r"modified DH table.*jacobian\(q\)\.T"):
            call()
    # and the way out the message names gives the modified arm's loads
    q, wrench = [0.3, 0.4], np.array([1.0, 0, 0, 0, 0, 0])
    R = standard.fk(q)[:3, :3]
    np.testing.assert_allclose(standard.jacobian(q).T @ np.r_[R @ wrench[:3], R @ wrench[3:]],
                               rl.joint_loads(arm, q, wrench[:3]), atol=1e-12)


# --- issue 12: bad masses, gravity and wrenches are refused; overflowing loads raise -----------
ONES = [[0, 0, 0]] * 5
UNIT = LinkMasses([1] * 5, ONES)


@pytest.mark.parametrize(("masses", "gravity", "error", "message"), [
    (LinkMasses([np.nan] * 5, ONES), (0, 0, -9.81), ValueError,
     r"masses.masses must be finite; got nan at index \(0,\)"),
    (LinkMasses([1, np.inf, 1, 1, 1], ONES), (0, 0, -9.81), ValueError,
     r"masses.masses must be finite; got inf at index \(1,\)"),
    (LinkMasses([1, None, 1, 1, 1], ONES), (0, 0, -9.81), ValueError,
     r"masses.masses must be finite; got None at index \(1,\)"),
    (LinkMasses([10**400, 1, 1, 1, 1], ONES), (0, 0, -9.81), ValueError,
     "masses.masses must fit a float"),
    (LinkMasses([-1] * 5, ONES), (0, 0, -9.81), ValueError, "masses.masses must not be negative"),
    (LinkMasses([1] * 5, [[0, np.nan, 0]] * 5), (0, 0, -9.81), ValueError,
     r"masses.centres must be finite; got nan for y at index \(0, 1\)"),
    (UNIT, (0, 0, np.nan), ValueError, "gravity must be finite; got nan for gz"),
    (UNIT, (0, np.inf, 0), ValueError, "gravity must be finite; got inf for gy"),
    (UNIT, "down", TypeError, r"gravity must be numbers \(gx, gy, gz\)"),
    (UNIT, None, TypeError, "gravity must be numbers .*; got None"),
    ([1] * 5, (0, 0, -9.81), TypeError, "masses must be a LinkMasses.*; got list"),
])
@pytest.mark.filterwarnings("error")
def test_bad_masses_and_gravity_are_refused(masses, gravity, error, message):
    with pytest.raises(error, match=message):
        rl.static_loads(rl.report_arm(), [0.1, 0.2, 0.3, 1, 0.5], masses=masses, gravity=gravity)


@pytest.mark.filterwarnings("error")  # no overflow RuntimeWarning may leak
@pytest.mark.parametrize(("call", "message"), [
    (lambda arm: rl.joint_loads(arm, [0] * 5, [1e308, 1e308, 0]),
     r"the loads for force \[1e\+308, 1e\+308, 0.0\], moment \[0.0, 0.0, 0.0\] overflow the "
     r"float range \(a magnitude above 1.798e\+308\): scale"),
    (lambda arm: rl.joint_loads(arm, [0.3, 0.2, 0.1, 1, 0.5], [1e308, 0, 0], frame="base"),
     r"the loads for force \[1e\+308, 0.0, 0.0\].* overflow the float range"),
    (lambda arm: rl.joint_loads(arm, np.zeros((3, 5)), [[0, 1, 0], [0, 1, 0], [0, 1e308, 0]]),
     r"the loads for these forces and moments overflow the float range .* at sample \(2,\)"),
    (lambda arm: rl.static_loads(arm, [0.3, 0.2, 0.1, 1, 0.5], gravity=(0, -9.81, 0),
                                  masses=LinkMasses([1e308] * 5, [[1e5, 0, 0]] * 5)),
     "and these link weights overflow the float range"),
])
def test_loads_that_overflow_raise(call, message):
    with pytest.raises(ValueError, match=message):
        call(rl.report_arm())


def test_a_large_but_representable_wrench_is_fine():
    """1e300 N stays within the float range: the loads equal J^T F, no error."""
    arm, q = rl.report_arm(), np.array([0.3, 0.2, 0.1, 1, 0.5])
    force = np.array([1e300, -2e300, 0])
    np.testing.assert_allclose(rl.joint_loads(arm, q, force),
                               jt_f(arm, q, force, np.zeros(3), "tool"), rtol=1e-12)


@pytest.mark.parametrize(("kwargs", "error", "message"), [
    (dict(force="abc"), TypeError, r"force must be numbers \(x, y, z\); got 'abc'"),
    (dict(force=[0, None, 0]), ValueError, r"force must be finite; got None for y at index \(1,\)"),
    (dict(force=[10**400, 0, 0]), ValueError, "force must fit a float"),
    (dict(force=[1j, 0, 0]), ValueError, r"force must be real; got \[1j, 0, 0\]"),
    (dict(force=[1, 0, 0], moment="n"), TypeError, "moment must be numbers"),
    (dict(force=np.ones((3, 3)), q=np.zeros((2, 5))), ValueError,
     r"q \(shape \(2, 5\)\), force \(shape \(3, 3\)\) and moment \(shape \(3,\)\) do not "
     r"broadcast: give one wrench of shape \(3,\) or one per configuration, shape \(2, 3\)"),
])
def test_wrench_of_wrong_type(kwargs, error, message):
    kwargs = {"q": [0] * 5, **kwargs}
    with pytest.raises(error, match=message):
        rl.joint_loads(rl.report_arm(), **kwargs)


def test_forces_broadcast_against_one_posture():
    """Several forces at one q (was a raw einsum error): each row equals J^T F."""
    arm, q = rl.report_arm(), np.array([0.3, -0.4, 0.2, 2.0, 0.7])
    forces = np.random.default_rng(5).normal(size=(4, 3))
    loads = statics.joint_loads(arm, q, forces)
    assert loads.shape == (4, 5)
    for row, force in zip(loads, forces, strict=True):
        np.testing.assert_allclose(row, jt_f(arm, q, force, np.zeros(3), "tool"), atol=1e-12)


@pytest.mark.parametrize(("kwargs", "message"), [
    (dict(force="abc"), r"force must hold 3 components \(x, y, z\); got 'abc'"),
    (dict(force=[1, 2]), r"force must hold 3 components \(x, y, z\); got \[1, 2\]"),
    (dict(force=5), r"force must hold 3 components"),
    (dict(force=[np.nan, 0, 0]), r"force\[0\] must be finite; got nan"),
    (dict(force=[sp.oo, 0, 0]), r"force\[0\] must be finite; got oo"),
    (dict(moment=[1, 2]), r"moment must hold 3 components"),
])
def test_symbolic_statics_checks_the_wrench(kwargs, message):
    with pytest.raises(ValueError, match=message):
        rl.statics_symbolic(rl.planar_2r(), **kwargs)
