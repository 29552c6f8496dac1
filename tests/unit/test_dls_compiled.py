"""solve_ik's compiled step against the numpy loop it replaced (issue 17), on every arm robotlab
describes; every answer checked by forward kinematics."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import example, given, settings
from hypothesis import strategies as st

import robotlab as rl
from robotlab.algorithms import dls
from robotlab.core.codegen import Kernel, Wrap, wrap_batch
from robotlab.core.poses import planar_error, planar_target, pose_error, wrap


def reference_solve(arm, target, q0, task, damping=1e-2, null_gain=0.1, tol=1e-10,
                    max_iter=200):
    """The numpy loop of solve_ik before the compiled step (robotlab 2026-12, issue 17), kept
    as the oracle: (q, converged, iterations, error)."""
    rows = dls.TASK_ROWS[task]
    if task == "planar":
        target = planar_target(*target) if np.shape(target) == (3,) else target

        def task_error(q):
            return planar_error(arm.fk(q), target)
    else:
        def task_error(q):
            return pose_error(arm.fk(q), target)[rows]
    limits = [j.limits or (-np.inf, np.inf) for j in arm.dh.joints]
    low, high = np.array(limits).T
    limited = np.array([j.limits is not None for j in arm.dh.joints])
    revolute = np.array([kind == "R" for kind in arm.dh.kinds])
    finite_low, finite_high = np.where(limited, low, 0.0), np.where(limited, high, 1.0)
    mid, span = (finite_low + finite_high) / 2, finite_high - finite_low

    def project(q):
        return np.clip(np.where(revolute & ~limited, wrap(q), q), low, high)

    q = project(np.asarray(q0, dtype=float))
    e = task_error(q)
    error, lam = float(np.linalg.norm(e)), damping
    for iteration in range(max_iter):
        if error < tol:
            return q, True, iteration, error
        J = arm.jacobian(q)[rows]
        free = np.ones(arm.n)
        for _ in range(arm.n):
            Jf = J * free
            step = Jf.T @ np.linalg.solve(Jf @ Jf.T + lam**2 * np.eye(len(rows)), e)
            blocked = limited & (free > 0) & (((q >= high - 1e-12) & (step > 0))
                                              | ((q <= low + 1e-12) & (step < 0)))
            if not blocked.any():
                break
            free[blocked] = 0.0
        candidates = [step]
        if error > dls.NULL_SPACE_UNTIL:
            grad_h = np.where(limited, -(q - mid) / span, 0.0) * free
            null_part = grad_h - np.linalg.pinv(Jf) @ (Jf @ grad_h)  # (I - J+ J) grad_h
            candidates.insert(0, step + null_gain * null_part)
        for candidate in candidates:
            trial = project(q + candidate)
            e_trial = task_error(trial)
            error_trial = float(np.linalg.norm(e_trial))
            if error_trial < error:
                q, e, error, lam = trial, e_trial, error_trial, max(lam / 3, 1e-6)
                break
        else:
            lam = min(lam * 3, 1e3)
    return q, False, max_iter, error


def random_joints(arm, rng, count):
    """Joint values within the limits (revolute joints over a full turn)."""
    bounds = [j.limits or (-np.pi, np.pi) for j in arm.dh.joints]
    return rng.uniform(*np.transpose(bounds), size=(count, arm.n))


REPORT = rl.report_arm()
CASES = {  # arm, task, how far the start is from the pose's own joints (None: a fixed start)
    "report arm, planar": (REPORT, "planar", None),
    "report arm, pose": (REPORT, "pose", 0.5),
    "report arm, position": (REPORT, "position", 1.0),
    "planar 2R, position": (rl.planar_2r(), "position", 1.0),
    "planar 3R, planar": (rl.planar_3r(), "planar", 1.0),
    "SCARA, pose": (rl.scara(), "pose", 0.4),
    "PUMA 560, pose": (rl.puma560(), "pose", 0.3),
}


def assert_reaches(arm, q, target, task, atol=1e-8):
    rows = dls.TASK_ROWS[task]
    assert np.abs(pose_error(arm.fk(q), target)[rows]).max() < atol
    for value, joint in zip(q, arm.dh.joints, strict=True):
        if joint.limits:
            assert joint.limits[0] <= value <= joint.limits[1]
        elif joint.kind == "revolute":
            assert -np.pi <= value <= np.pi


@pytest.mark.parametrize("case", CASES)
def test_same_iterations_and_joints_as_the_numpy_loop(case):
    """On random reachable targets: the same convergence, the same number of iterations and the
    same joints (to rounding) as the loop it replaced; converged answers reach the target."""
    arm, task, spread = CASES[case]
    rng = np.random.default_rng(17)
    truth = random_joints(arm, rng, 40)
    starts = (np.tile([0.1, 0.5, 0.3, 2.5, 0.0], (40, 1)) if spread is None
              else truth + rng.uniform(-spread, spread, truth.shape))
    for q_true, q0 in zip(truth, starts, strict=True):
        target = arm.fk(q_true)
        result = rl.solve_ik(arm, target, q0=q0, task=task)
        q, converged, iterations, error = reference_solve(arm, target, q0, task)
        assert (result.converged, result.iterations) == (converged, iterations), (q_true, q0)
        np.testing.assert_allclose(wrap(result.q - q), 0, atol=1e-8)
        if converged:
            assert result.error < 1e-10 and error < 1e-10
            assert_reaches(arm, result.q, target, task)
        else:
            assert result.error == pytest.approx(error, rel=1e-6, abs=1e-12)


@pytest.mark.parametrize("task, target, q0", [
    ("planar", (26.0, 0.0, 0.0), [0.1, 0.5, 0.3, 2.5, 0.0]),         # d4 pushed to its stroke's end
    ("planar", (40.0, 0.0, 0.0), [0.1, 0.5, 0.3, 4.9, 0.0]),         # out of reach, at the limit
    ("planar", (7.0, 0.0, 0.0), [0.0, 0.0, 0.0, 0.0, 0.0]),          # start stretched (singular)
    ("pose", planar_target(-7.0, 0.0, np.pi), [0.0, 0.0, 0.0, 0.0, 0.0]),  # a half turn away
])
def test_the_general_step_where_the_fused_one_does_not_apply(task, target, q0):
    """Joints blocked at a limit, singular Jacobians, a rotation error of a half turn: the
    fallbacks give the numpy loop's answer."""
    result = rl.solve_ik(REPORT, target, q0=q0, task=task, max_iter=60)
    q, converged, iterations, error = reference_solve(REPORT, target, q0, task, max_iter=60)
    assert (result.converged, result.iterations) == (converged, iterations)
    np.testing.assert_allclose(wrap(result.q - q), 0, atol=1e-8)
    assert result.error == pytest.approx(error, rel=1e-6, abs=1e-12)


def test_the_damped_step_and_the_null_space_part_equal_numpy():
    rng = np.random.default_rng(3)
    for m, n in ((2, 2), (3, 5), (6, 6)):
        J = rng.normal(size=(m, n))
        e, v, lam2 = rng.normal(size=m), rng.normal(size=n), 0.3
        step = dls._damped_kernel(m, n).single(*J.ravel(), *e, lam2)
        np.testing.assert_allclose(step, J.T @ np.linalg.solve(J @ J.T + lam2 * np.eye(m), e),
                                   atol=1e-12)
        null = dls._null_kernel(m, n).single(*J.ravel(), *v)
        np.testing.assert_allclose(null, v - np.linalg.pinv(J) @ (J @ v), atol=1e-10)
        np.testing.assert_allclose(J @ null, 0, atol=1e-10)  # it moves nothing of the task


@pytest.mark.parametrize("case", ["report arm, planar", "SCARA, pose", "PUMA 560, pose"])
@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_fk_of_the_answer_is_the_target(case, seed):
    """Converged means reached: FK of q is the target, the joints within their limits
    (started near the pose's own joints); not converged is said."""
    arm, task, _ = CASES[case]
    rng = np.random.default_rng(seed)
    q_true = random_joints(arm, rng, 1)[0]
    q0 = q_true + rng.uniform(-0.2, 0.2, arm.n)
    target = arm.fk(q_true)
    result = rl.solve_ik(arm, target, q0=q0, task=task)
    if result.converged:
        assert_reaches(arm, result.q, target, task)
    else:
        assert result.error >= 1e-10 and "did not converge" in result.message


def test_one_plain_target_and_an_array_give_the_same_answer():
    start = [0.1, 0.5, 0.3, 2.5, 0.0]
    plain = rl.solve_ik(REPORT, (10.0, 5.0, 0.3), q0=start, task="planar")
    array = rl.solve_ik(REPORT, np.array([10.0, 5.0, 0.3]), q0=np.array(start), task="planar")
    pose = rl.solve_ik(REPORT, planar_target(10.0, 5.0, 0.3), q0=start, task="planar")
    assert plain.iterations == array.iterations == pose.iterations
    np.testing.assert_allclose(plain.q, array.q, atol=1e-12)
    np.testing.assert_allclose(plain.q, pose.q, atol=1e-12)


@given(st.lists(st.floats(-1e6, 1e6, allow_nan=False), min_size=1, max_size=50))
@example([np.nextafter(np.pi, 4), np.nextafter(-np.pi, -4), 3 * np.pi, -np.pi, np.pi])
def test_the_batch_wrap_is_numpy_s_mod_and_the_one_input_wrap(angles):
    """codegen's Wrap: fmod made non-negative over a batch, Python's % for one input, both
    pi - ((pi - a) mod 2 pi) to the last digit, but -pi (the mod rounded up to 2 pi) made pi:
    always in (-pi, pi]."""
    a = np.array(angles)
    expected = np.pi - np.mod(np.pi - a, 2 * np.pi)
    expected[expected == -np.pi] = np.pi
    np.testing.assert_array_equal(wrap_batch(a), expected)
    assert np.all((-np.pi < expected) & (expected <= np.pi))
    x = sp.Symbol("x")
    kernel = Kernel([sp.Matrix([[Wrap(x)]])], [x])
    np.testing.assert_array_equal([kernel.single(v)[0] for v in angles], wrap_batch(a))
    np.testing.assert_array_equal(kernel(a[:, None])[:, 0, 0, 0], wrap_batch(a))


def test_an_arm_with_symbolic_lengths_is_refused_by_name():
    arm = rl.report_arm(L1=sp.Symbol("L1", positive=True))
    with pytest.raises(ValueError, match=r"symbolic parameters \(L1\).*arm.subs"):
        rl.solve_ik(arm, (5.0, 3.0, 0.4), task="planar")
