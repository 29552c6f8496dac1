"""Bad input gets a clear error naming what was expected."""

import numpy as np
import pytest
import sympy as sp

import robotlab as rl


@pytest.mark.parametrize(("q", "message"), [
    ([0, 0, 0, 0], r"q must hold 5 joint values \(theta1, theta2, theta3, d4, theta5\)"),
    (np.zeros((3, 4)), r"got shape \(3, 4\)"),
    (0.0, r"got shape \(\)"),
    ([0, 0, np.nan, 0, 0], "finite; got nan for theta3"),
    ([[0, 0, 0, 0, 0], [0, 0, 0, np.inf, 0]], r"inf for d4 at index \(1, 3\)"),
])
def test_wrong_joint_values(q, message):
    arm = rl.report_arm()
    for method in (arm.fk, arm.frames, arm.jacobian):
        with pytest.raises(ValueError, match=message):
            method(q)


def test_non_numeric_joint_values():
    with pytest.raises(TypeError, match="must be numbers"):
        rl.report_arm().fk(["a", 0, 0, 0, 0])
    with pytest.raises(TypeError, match="fk_symbolic"):
        rl.report_arm().fk(list(rl.report_arm().variables))


def test_numeric_fk_of_symbolic_arm_says_how_to_fix():
    arm = rl.report_arm(L1=sp.Symbol("L1"))
    with pytest.raises(ValueError, match=r"symbolic parameters \(L1\).*arm.subs\(L1=...\)"):
        arm.fk([0] * 5)
    with pytest.raises(KeyError, match="no symbolic parameter named 'L9'"):
        arm.subs(L9=1)


def test_bad_tool():
    with pytest.raises(ValueError, match="4x4"):
        rl.SerialArm(rl.report_arm().dh, tool=sp.eye(3))


# --- issue 12: non-finite or wrong-type input is refused, naming the argument -------------------
T1 = sp.Symbol("theta1")


@pytest.mark.parametrize(("row", "error", "message"), [
    ((float("nan"), 0, 0, T1), ValueError, r"row 1: alpha_\{i-1\} must be finite; got nan"),
    ((0, float("inf"), 0, T1), ValueError, r"row 1: a_\{i-1\} must be finite; got inf"),
    ((0, sp.nan, 0, T1), ValueError, r"row 1: a_\{i-1\} must be finite; got nan"),
    ((0, 0, np.nan, T1), ValueError, r"row 1: d_i must be finite; got nan"),
    ((0, 0, 0, T1 + sp.oo), ValueError, r"row 1: theta_i must be finite; got theta1 \+ oo"),
    ((0, 1 + 2j, 0, T1), ValueError, r"row 1: a_\{i-1\} must be real; got \(1\+2j\)"),
    ((0, None, 0, T1), TypeError, r"row 1: a_\{i-1\} must be a real number or a sympy "
                                  "expression; got NoneType None"),
    ((0, "x", 0, T1), TypeError, r"row 1: a_\{i-1\} must be a real number .* got str 'x'"),
    ((0, 10**400, 0, T1), ValueError, r"a_\{i-1\} must fit a float .* an integer of 401 digits"),
])
def test_dh_rows_refuse_non_finite_and_wrong_types(row, error, message):
    with pytest.raises(error, match=message):
        rl.DHTable.from_rows([row], [T1])


@pytest.mark.parametrize(("rows", "variables", "convention", "error", "message"), [
    (None, [T1], "modified", TypeError, "rows must be a list, one entry per joint; got NoneType"),
    ([(0, 0, 0, T1)], None, "modified", TypeError, "variables must be a list"),
    ([(0, 0, 0, T1)], "theta1", "modified", TypeError, "variables must be a list.* got str"),
    ([(0, 0, 0, T1)], [1], "modified", TypeError, r"variables\[0\] must be a sympy Symbol"),
    ([None], [T1], "modified", TypeError, r"row 1 must be a sequence of 4 entries \(alpha_"),
    (["abcd"], [T1], "modified", TypeError, "row 1 must be a sequence of 4 entries.* str 'abcd'"),
    ([(0, 0, 0, T1)], [T1], "craig", ValueError, "unknown DH convention 'craig'"),
])
def test_from_rows_refuses_wrong_types(rows, variables, convention, error, message):
    with pytest.raises(error, match=message):
        rl.DHTable.from_rows(rows, variables, convention)


@pytest.mark.parametrize(("value", "message"), [
    (sp.nan, "must be finite; got nan"), (sp.zoo, "must be finite; got zoo"),
    (sp.oo, "must be finite; got oo"), (-sp.oo, "must be finite; got -oo"),
    (sp.Symbol("L") + sp.nan, "must be finite; got nan"), (sp.I, "must be real; got I"),
    (1 + 2j, r"must be real; got \(1\+2j\)"),
    pytest.param(10**400, r"must fit a float \(magnitude at most 1.798e\+308\); got an integer "
                 "of 401 digits", id="10**400"),
])
def test_joint_rows_refuse_non_finite_and_complex_parameters(value, message):
    with pytest.raises(ValueError, match=f"DH parameter a {message}"):
        rl.revolute(a=value)
    with pytest.raises(ValueError, match=f"a DH length {message}"):
        rl.report_arm(L5=value)  # the tool's length goes through the same check


@pytest.mark.parametrize(("kwargs", "error", "message"), [
    (dict(limits=(0, np.inf)), ValueError, "the limits pair must be finite; got inf for high"),
    (dict(limits="ab"), TypeError, r"the limits pair must be numbers \(low, high\); got 'ab'"),
    (dict(limits=(0, 1, 2)), ValueError, r"the limits pair needs 2 values \(low, high\)"),
    (dict(limits=5), ValueError, r"the limits pair needs 2 values \(low, high\); got 5"),
    (dict(name=5), TypeError, "joint name must be a string, got int"),
])
def test_joint_limits_and_names(kwargs, error, message):
    with pytest.raises(error, match=message):
        rl.revolute(**kwargs)


@pytest.mark.parametrize("joints", [None, rl.revolute()])
def test_table_of_no_sequence(joints):
    with pytest.raises(TypeError, match="joints must be a sequence of Joint rows"):
        rl.DHTable(joints)


@pytest.mark.parametrize(("kwargs", "error", "message"), [
    (dict(tool=np.diag([1.0, 1, 1, np.nan])), ValueError, r"tool\[3, 3\] must be finite; got nan"),
    (dict(tool=rl.translation(float("inf"))), ValueError, r"tool\[0, 3\] must be finite; got oo"),
    (dict(tool=rl.translation(sp.nan)), ValueError, r"tool\[0, 3\] must be finite; got nan"),
    (dict(base=rl.translation(0, sp.zoo)), ValueError, r"base\[1, 3\] must be finite; got zoo"),
    (dict(tool=rl.translation(10**400)), ValueError, r"tool\[0, 3\] must fit a float"),
    (dict(tool=rl.translation(1j)), ValueError, r"tool\[0, 3\] must be real"),
    (dict(tool=[[None] * 4] * 4), TypeError, r"tool\[0, 0\] must be a real number or a sympy"),
    (dict(tool="eye"), ValueError, "tool must be a 4x4 homogeneous transform; got 'eye'"),
    (dict(tool=5), ValueError, "tool must be a 4x4 homogeneous transform; got 5"),
    (dict(tool=[[1, 2], [3]]), ValueError, "tool must be a 4x4 homogeneous transform"),
    (dict(base=np.diag([2.0, 2, 2, 2])), ValueError, r"base must .* bottom row \[0, 0, 0, 1\]"),
])
def test_tool_and_base_transforms_are_checked(kwargs, error, message):
    with pytest.raises(error, match=message):
        rl.SerialArm(rl.report_arm().dh, **kwargs)


@pytest.mark.parametrize(("value", "error", "message"), [
    (float("nan"), ValueError, "L1 must be finite; got nan"),
    (sp.oo, ValueError, "L1 must be finite; got oo"),
    (None, TypeError, "L1 must be a real number or a sympy expression; got NoneType"),
    ("x", TypeError, "L1 must be a real number or a sympy expression; got str 'x'"),
])
def test_subs_checks_the_values(value, error, message):
    arm = rl.report_arm(L1=sp.Symbol("L1"))
    with pytest.raises(error, match=message):
        arm.subs(L1=value)


def test_table_subs_needs_a_dict():
    table = rl.report_arm(L1=sp.Symbol("L1")).dh
    with pytest.raises(TypeError, match="values must be a dict of parameter values"):
        table.subs(None)


@pytest.mark.parametrize(("q", "error", "message"), [
    (None, TypeError, r"q must be numbers \(theta1, theta2, theta3, d4, theta5\); got None"),
    ([0, None, 0, 0, 0], ValueError, r"q must be finite; got None for theta2 at index \(1,\)"),
    ([10**400, 0, 0, 0, 0], ValueError,
     r"q must fit a float .*; got \[an integer of 401 digits, 0, 0, 0, 0\]"),
    ([1j, 0, 0, 0, 0], ValueError, r"q must be real; got \[1j, 0, 0, 0, 0\]"),
    ([0, 0, 0, 0], ValueError,
     r"q must hold 5 joint values \(theta1, theta2, theta3, d4, theta5\) as shape \(5,\) or "
     r"\(N, 5\); got shape \(4,\)"),
])
def test_joint_values_of_wrong_type(q, error, message):
    arm = rl.report_arm()
    for call in (arm.fk, arm.frames, arm.jacobian, lambda q: rl.joint_loads(arm, q, [1, 0, 0])):
        with pytest.raises(error, match=message):
            call(q)


def test_float_transforms_are_accepted():
    """A numpy tool (floats 0.0 and 1.0 in its bottom row) is a valid transform: the identity
    tool puts the tool point at frame 5's origin."""
    arm = rl.report_arm()
    q = np.array([0.3, -0.2, 0.5, 1.5, 0.4])
    bare = rl.SerialArm(arm.dh, tool=np.eye(4), base=np.eye(4))
    np.testing.assert_allclose(bare.fk(q), arm.frames(q)[-2], atol=1e-12)
# --- inverse kinematics ------------------------------------------------------------------------
ARM = rl.report_arm()


@pytest.mark.parametrize("call", [
    lambda check: rl.ik_tool(ARM, 10.0, 5.0, 0.3, [9.0, 0.0], check_limits=check),
    lambda check: rl.ik_tool(ARM, 10.0, 5.0, 0.3, [-1.0, 0.0], check_limits=check),
    lambda check: rl.ik_tool(ARM, [10.0, 9.0], 5.0, 0.3, [[2.0, 0.0], [9.0, 0.0]],
                              check_limits=check),
    lambda check: rl.ik_tool_auto(ARM, 10.0, 5.0, 0.3, fixed=[9.0], check_limits=check),
])
def test_redundant_joints_outside_their_limits(call):
    with pytest.raises(ValueError, match=r"d4 = (9|-1)( \(at index \(1,\)\))? is outside its "
                                         r"joint limits \[0, 5\].*check_limits=False"):
        call(True)
    q = call(False)  # asked for: solved with the value given, and the pose is reached
    np.testing.assert_allclose(ARM.fk(q)[..., :2, 3], np.broadcast_to([10.0, 5.0], q[..., :2].shape)
                               if q.ndim == 1 else [[10.0, 5.0], [9.0, 5.0]], atol=1e-9)
    assert ((q[..., 3] < 0) | (q[..., 3] > 5)).any()


def test_solve_ik_refuses_a_non_rigid_target():
    with pytest.raises(ValueError, match=r"target is not a rigid transform.*not orthonormal"):
        rl.solve_ik(ARM, np.diag([5.0, 5.0, 1.0, 1.0]), task="planar")
    mirrored = np.diag([1.0, -1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match=r"reflection \(det R = -1\)"):
        rl.solve_ik(ARM, mirrored)
    skewed = np.eye(4)
    skewed[3, 0] = 1.0
    with pytest.raises(ValueError, match=r"last row is \[1.0, 0.0, 0.0, 1.0\]"):
        rl.solve_ik(ARM, skewed)


@pytest.mark.parametrize(("call", "error", "message"), [
    (lambda: rl.ik_frame3(ARM, "5", 0, 0), TypeError, "x must be numbers.*'5'"),
    (lambda: rl.ik_frame3(ARM, 5, [1, None], 0.1), ValueError, "y must be finite; got None"),
    (lambda: rl.ik_frame3(ARM, 5, 1, [0, None]), ValueError, "phi must be finite; got None"),
    (lambda: rl.ik_frame3(ARM, 10**400, 0, 0), ValueError, "x must fit a float"),
    (lambda: rl.ik_frame3(ARM, [1, 2, 3], [1, 2], 0), ValueError,
     r"x, y and phi must have shapes that broadcast together; got x \(3,\), y \(2,\)"),
    (lambda: rl.ik_frame3(ARM, [[1, 2, "a"]]), TypeError, "targets must be numbers"),
    (lambda: rl.ik_tool(ARM, 10, "5", 0, [1, 0]), TypeError, "y must be numbers"),
    (lambda: rl.ik_tool(ARM, 10, 5, 0, [1, None]), ValueError, "rest must be finite; got None"),
    (lambda: rl.ik_tool(ARM, 10, 5, 0, [10**400, 0]), ValueError, "rest must fit a float"),
    (lambda: rl.ik_tool(ARM, [10, 9, 8], 5, 0, [[1, 0], [2, 0]]), ValueError,
     r"rest of shape \(2, 2\) does not fit targets of shape \(3,\)"),
    (lambda: rl.ik_tool_auto(ARM, 10, 5, None), TypeError, "psi must be numbers"),
    (lambda: rl.ik_tool_auto(ARM, 10, 5, 0, fixed="2"), TypeError, "fixed must be numbers"),
    (lambda: rl.ik_tool_auto(ARM, 10, 5, 0, fixed=[1, 2]), ValueError,
     r"fixed must hold the 1 joints after frame 3 \(d4\)"),
    (lambda: rl.solve_ik(ARM, "pose"), TypeError, "target must be numbers"),
    (lambda: rl.solve_ik(ARM, (1, 2, 10**400), task="planar"), ValueError,
     "target must fit a float"),
    (lambda: rl.solve_ik(ARM, (1, 2, 0), q0=[0, 0, None, 0, 0], task="planar"), ValueError,
     "q0 must be finite; got None"),
    (lambda: rl.solve_ik(ARM, (1, 2, 0), q0=[0, 0, 0], task="planar"), ValueError,
     r"q0 must be one start posture, 5 joints \(theta1, theta2, theta3, d4, theta5\)"),
    (lambda: rl.solve_ik(ARM, (1, 2, 0), task="planar", damping="0.1"), ValueError,
     "damping must be a finite number >= 0; got '0.1'"),
    (lambda: rl.solve_ik(ARM, (1, 2, 0), task="planar", max_iter=None), ValueError,
     "max_iter must be a whole number"),
])
def test_ik_arguments_of_the_wrong_kind(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_out_of_reach_message_gives_the_exact_distance():
    with pytest.raises(rl.UnreachableError, match=r"target \(16.000000001, 0\) is 16.000000001 "
                                                  r"from the base.*0 <= r <= 16"):
        rl.ik_frame3(ARM, 16 + 1e-9, 0, 0)
    with pytest.raises(rl.UnreachableError, match=r"first at index \(1,\): 16.000000001 from"):
        rl.ik_frame3(ARM, [1, 16 + 1e-9], 0, 0)
    with pytest.raises(rl.UnreachableError, match=r"target \(12, 11\) is 16.2788 from the base"):
        rl.ik_frame3(ARM, 12, 11, 0)  # as many digits as it needs, and no more
