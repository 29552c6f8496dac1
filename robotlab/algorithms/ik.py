"""Inverse kinematics (*odwrotne zadanie kinematyki*) of the report's planar arm in closed form,
written as chapters 04 and 05 derive it.

Chapter 04 (the report's section 3.2) puts frame 3 at (x, y) with its x axis at angle phi. The
law of cosines in the triangle base, elbow, frame 3 gives r^2 = L1^2 + L2^2 + 2 L1 L2 c2, so
cos(theta2) = k and theta2 = atan2(+-sqrt(1 - k^2), k), the sign being the branch; theta1 is the
target's direction minus the angle the elbow adds, atan2(y, x) - atan2(L2 s2, L1 + L2 c2); and
theta3 = phi - theta1 - theta2. Chapter 05 solves the whole arm: frame 3 follows from the tool
pose once the joints after it are chosen, T_03 = T_target (T_3,tool)^-1; a policy chooses the
last joint, and where its choice misses, the slide is searched over its stroke.

Each formula is written here once, in sympy, in the chapters' symbols (the sections "Chapter
04" and "Chapter 05"). :mod:`robotlab.algorithms.ik_compiled` compiles them into kernels
(Python's ``math`` for one target, a few microseconds; numpy for a batch) and adds what a
derivation leaves out: forms of the same formulas that keep their digits at the edges of the
reach, guards (frame n at the base, targets 1e200 m out, angles of 1e15 rad), the numerics of
the search, the joint limits and the messages. The functions to call come last ("Solving").
The numerical solver for any arm is :mod:`robotlab.algorithms.dls`.

>>> from robotlab import report_arm
>>> import numpy as np
>>> np.round(ik_frame3(report_arm(), 16, 0, 0), 12).tolist()  # the stretched arm
[0.0, 0.0, 0.0]
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import reduce

import numpy as np
import sympy as sp

from robotlab.algorithms import ik_compiled as compiled
from robotlab.core.codegen import Angle, Largest, Wrap, clip
from robotlab.core.exact import simplify_kinematic
from robotlab.core.poses import planar_angle, wrap

__all__ = [
    "ToolSolutions", "elbow_name", "frame3_branches_within_limits", "frame3_pose",
    "half_angle_roots", "ik_frame3", "ik_tool", "ik_tool_auto", "planar_2r_expressions",
    "planar_links", "tool_solutions",
]


# --- chapter 04: frame 3 at (x, y), its x axis at angle phi ------------------------------------


def planar_2r_expressions(x, y, branch, L1, L2):  # noqa: N803
    """theta1, theta2 putting the end of a planar 2R chain (links L1, L2) at (x, y), and the
    distance r of (x, y) from the base, as sympy expressions: chapter 04's derivation.

    The base, the elbow and the end form a triangle with sides L1, L2 and r; its angle at the
    elbow is pi - theta2, and the law of cosines r^2 = L1^2 + L2^2 + 2 L1 L2 cos(theta2) gives
    the cosine k of theta2 and both roots of its sine, the sign of theta2 being ``branch``
    (+1 elbow down, -1 elbow up). theta1 = gamma - beta: the direction gamma of (x, y) minus
    the triangle's angle beta at the base, the direction of the end seen from link 1 (L1 + L2 c2
    along it, L2 s2 across). At the origin (reachable only when L1 = L2) every theta1 works
    and 0 is given. Real only inside the annulus |L1 - L2| <= r <= L1 + L2: the callers check r.

    >>> x, y = sp.symbols("x y", real=True)
    >>> theta1, theta2, r = planar_2r_expressions(x, y, 1, 8, 8)
    >>> float(theta2.subs({x: 8, y: 8}))
    1.5707963267948966
    """
    r = sp.sqrt(x**2 + y**2)                     # the distance of the target from the base
    k = (r**2 - L1**2 - L2**2) / (2 * L1 * L2)  # cos(theta2), by the law of cosines
    c2, s2 = k, branch * sp.sqrt(1 - k**2)      # the sine's two roots: the branch picks one
    theta2 = sp.atan2(s2, c2)
    gamma = Angle(y, x)                         # the target's direction (Angle: atan2, 0 at 0)
    beta = Angle(L2 * s2, L1 + L2 * c2)         # the triangle's angle at the base
    theta1 = Wrap(gamma - beta)                 # (Wrap: the angle in (-pi, pi])
    return theta1, theta2, r


def frame3_angles(x, y, phi, branch, L1, L2) -> list[sp.Expr]:  # noqa: N803
    """theta1, theta2, theta3 and r putting frame 3 at (x, y) with x3 at angle phi: the 2R
    angles, then theta1 + theta2 + theta3 = phi (the orientation entries c123 = cos phi and
    s123 = sin phi together)."""
    theta1, theta2, r = planar_2r_expressions(x, y, branch, L1, L2)
    return [theta1, theta2, Wrap(phi - theta1 - theta2), r]


def half_angle_roots(a, b, c, u: sp.Symbol | None = None) -> HalfAngleSolution:
    """Solve a cos(theta) + b sin(theta) = c by the tangent half-angle substitution, the
    report's route to theta1.

    cos = (1 - u^2)/(1 + u^2), sin = 2u/(1 + u^2) turn the equation into
    (a + c) u^2 - 2 b u + (c - a) = 0, so u = (b +- sqrt(a^2 + b^2 - c^2)) / (a + c).

    >>> a, b, c = sp.symbols("a b c")
    >>> half_angle_roots(a, b, c).discriminant
    a**2 + b**2 - c**2
    """
    u = u if u is not None else sp.Symbol("u")
    substituted = a * (1 - u**2) / (1 + u**2) + b * 2 * u / (1 + u**2) - c
    quadratic = sp.expand(sp.cancel(-substituted * (1 + u**2)))
    poly = sp.Poly(quadratic, u)
    A, B, C = (poly.coeff_monomial(u**k) for k in (2, 1, 0))  # noqa: N806
    disc = sp.expand((B**2 - 4 * A * C) / 4)
    roots = tuple(sp.simplify((-B / 2 + sign * sp.sqrt(disc)) / A) for sign in (1, -1))
    return HalfAngleSolution(quadratic, roots, tuple(2 * sp.atan(r) for r in roots), disc)


@dataclass(frozen=True)
class HalfAngleSolution:
    """a cos(theta) + b sin(theta) = c with u = tan(theta/2): the quadratic in u and its roots."""

    quadratic: sp.Expr        # (a + c) u^2 - 2 b u + (c - a), equal to 0
    u_roots: tuple[sp.Expr, sp.Expr]
    theta_roots: tuple[sp.Expr, sp.Expr]
    discriminant: sp.Expr     # a^2 + b^2 - c^2: real roots need it >= 0


ELBOWS = {1: "elbow down", -1: "elbow up"}


def elbow_name(branch: int) -> str:
    """What a branch looks like: -1 (theta2 < 0) puts the elbow on the left of the line from
    the base to the target, seen from the base ("elbow up" for a target to the right of the
    base), +1 on its right ("elbow down").

    >>> elbow_name(-1), elbow_name(+1)
    ('elbow up', 'elbow down')
    """
    compiled.check_branch(branch)
    return ELBOWS[branch]


# --- chapter 05: the whole arm, its redundancy resolved by a policy -----------------------------
#
# For given joints after frame 3 (for the report's arm d4 and theta5) the tool is fixed relative
# to frame 3, so frame 3 must be at T_03 = T_target (T_3,tool)^-1, and frame 3's closed form does
# the rest (ik_tool). ik_tool_auto chooses them: the last joint swings frame 3 on a circle around
# frame n (frame 5 for the report's arm), and the policy puts frame 3 at sqrt(L1^2 + L2^2) from
# the base whenever the circle passes there (theta2 = +-90 deg, the best-conditioned elbow of the
# 2R chain), otherwise at the circle's point nearest to that distance. The joints between frame 3
# and the last one are fixed: d4 at mid-stroke. Where that circle misses frame 3's reach, the
# slide is searched over its stroke: the circle's radius depends on d4 alone, and the d4 chosen
# is the one nearest mid-stroke whose circle passes sqrt(L1^2 + L2^2) (radii_reaching), else the
# one whose circle comes nearest to it. tool_solutions gives every solution of one pose.


def frame3_from_tool(arm, x, y, psi) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """x3, y3 and phi3 of frame 3 for the tool at (x, y) with its x axis at angle psi, in the
    joints after frame 3: T_03 = T_target (T_3,tool)^-1, and then x3 = T14, y3 = T24,
    phi3 = atan2(T21, T11) (chapter 05, section 4)."""
    T03 = planar_pose(x, y, psi) * rigid_inverse(wrist(arm))  # noqa: N806
    return T03[0, 3], T03[1, 3], sp.atan2(T03[1, 0], T03[0, 0])


def frame_n_from_tool(arm, x, y, psi) -> tuple[sp.Expr, ...]:
    """Frame n (the last joint's) for the tool pose, T_0n = T_target (T_n,tool)^-1: its origin
    (xn, yn) and the cosine and sine of the angle of its x axis."""
    T0n = planar_pose(x, y, psi) * rigid_inverse(arm.tool)  # noqa: N806
    return T0n[0, 3], T0n[1, 3], T0n[0, 0], T0n[1, 0]


def frame3_seen_from_n(arm) -> tuple[sp.Expr, sp.Expr]:
    """(ax, ay): frame 3's origin in frame n at theta_n = 0, in the joints between. Turning
    the last joint by theta_n turns it by -theta_n: frame 3 lies on a circle of radius
    rho = sqrt(ax^2 + ay^2) around frame n."""
    T3n = chain(arm.dh.link_transforms()[3:]).subs(arm.variables[-1], 0)  # noqa: N806
    seen = rigid_inverse(T3n)
    return seen[0, 3], seen[1, 3]


def cos_turn(r, D, rho):  # noqa: N803
    """The cosine of the turn at frame n, from the direction base -> frame n to the direction
    frame n -> frame 3, that puts frame 3 at r from the base: the law of cosines
    r^2 = D^2 + rho^2 + 2 D rho cos(turn) in the triangle base, frame n (D from the base),
    frame 3 (rho from frame n)."""
    return (r**2 - D**2 - rho**2) / (2 * D * rho)


def policy(L1, L2, xn, yn, cn, sn, ax, ay) -> tuple[sp.Expr, sp.Expr, sp.Expr]:  # noqa: N803
    """theta_n and frame 3's (x3, y3) for frame n at (xn, yn) with its x axis along (cn, sn):
    the last joint chosen to put frame 3 at sqrt(L1^2 + L2^2) from the base, or where its
    circle comes nearest to that.

    By the law of cosines (:func:`cos_turn`) frame 3 is sqrt(L1^2 + L2^2) from the base when
    it lies in the direction e from frame n: the direction from the base to frame n, turned by
    the angle whose cosine is k; where the circle does not pass that distance, k clipped to
    [-1, 1] gives its nearest point. At theta_n = 0 frame 3 would lie at a0
    (:func:`offset_at_zero`) from frame n, and the last joint turns that by -theta_n:
    theta_n = angle(a0) - angle(e)."""
    D = sp.sqrt(xn**2 + yn**2)                    # frame n's distance from the base  # noqa: N806
    rho = sp.sqrt(ax**2 + ay**2)                  # the circle's radius
    k = clip(cos_turn(sp.sqrt(L1**2 + L2**2), D, rho), -1, 1)  # clipped: the nearest point
    e = turned(sp.Matrix([xn, yn]), k, sp.sqrt(1 - k**2)) / D
    a0 = offset_at_zero(cn, sn, ax, ay)
    theta_n = Wrap(Angle(a0[1], a0[0]) - Angle(e[1], e[0]))
    return theta_n, xn + rho * e[0], yn + rho * e[1]


def circle_offset(xn, yn, cn, sn, ax, ay) -> sp.Expr:
    """The theta_n putting frame 3 on the ray from the base through frame n (farthest from
    the base); theta_n = offset - s turns frame 3 by s off that ray (as in :func:`policy`)."""
    a0 = offset_at_zero(cn, sn, ax, ay)
    return Wrap(Angle(a0[1], a0[0]) - Angle(yn, xn))


def radii_reaching(D, r_low, r_high):  # noqa: N803
    """The radii rho (low, high) of the circles around a point D from the base that meet the
    distances r_low <= r <= r_high from the base: such a circle spans |D - rho| <= r <= D + rho.

    The search of the slide's stroke rests on it: rho^2 is a quadratic in the slide's value
    (:func:`frame3_seen_from_n`), so the slide values whose circle passes sqrt(L1^2 + L2^2),
    and those whose circle reaches frame 3's annulus at all (:func:`tool_solutions`), are
    intervals bounded by its roots."""
    return Largest(r_low - D, D - r_high, 0), D + r_high


def offset_at_zero(cn, sn, ax, ay) -> sp.Matrix:
    """Frame 3 from frame n at theta_n = 0, in the base's axes: (ax, ay) turned by frame n's
    angle."""
    return turned(sp.Matrix([ax, ay]), cn, sn)


def turned(vector: sp.Matrix, cos, sin) -> sp.Matrix:
    """A planar vector turned by the angle with this cosine and sine."""
    return sp.Matrix([[cos, -sin], [sin, cos]]) * vector


def planar_pose(x, y, psi) -> sp.Matrix:
    """The pose at (x, y) with its x axis at angle psi, in sympy (the twin of
    :func:`robotlab.core.poses.planar_target`)."""
    c, s = sp.cos(psi), sp.sin(psi)
    return sp.Matrix([[c, -s, 0, x], [s, c, 0, y], [0, 0, 1, 0], [0, 0, 0, 1]])


def rigid_inverse(T: sp.Matrix) -> sp.Matrix:  # noqa: N803
    """[R p; 0 1]^-1 = [R^T, -R^T p; 0 1]."""
    R = T[:3, :3].T  # noqa: N806
    return sp.Matrix.vstack(sp.Matrix.hstack(R, -R * T[:3, 3]), sp.Matrix([[0, 0, 0, 1]]))


def chain(matrices) -> sp.Matrix:
    """The product of link matrices, simplified at each step as chapter 04 simplifies 0T3."""
    return reduce(lambda a, b: (a * b).applyfunc(simplify_kinematic), matrices, sp.eye(4))


def wrist(arm) -> sp.Matrix:
    """T_3,tool: the link matrices after frame 3 and the tool's, in the joints after frame 3."""
    return chain([*arm.dh.link_transforms()[3:], arm.tool])


# --- solving: the formulas above, compiled (robotlab.algorithms.ik_compiled) --------------------


def planar_links(arm) -> tuple[float, float]:
    """(L1, L2) if joints 1-3 of ``arm`` form a planar RRR chain (as in the report), else
    ValueError.

    >>> from robotlab import report_arm
    >>> planar_links(report_arm())
    (8.0, 8.0)
    """
    rows = arm.dh.joints[:3]
    planar = (arm.dh.convention == "modified" and len(rows) == 3
              and all(j.kind == "revolute" and j.alpha == 0 and j.d == 0 and j.theta == 0
                      for j in rows) and rows[0].a == 0 and arm.base == sp.eye(4))
    if not planar or arm.parameters:
        raise ValueError(f"{arm.name}: ik_frame3 needs joints 1-3 to be a planar RRR chain "
                         "(modified DH, alpha = d = 0, a0 = 0) with numeric lengths")
    L1, L2 = float(rows[1].a), float(rows[2].a)  # noqa: N806
    if not (L1 > 0 and L2 > 0):
        raise ValueError(f"{arm.name}: the closed form needs links of positive length, got "
                         f"L1 = {L1:g}, L2 = {L2:g} (a zero link leaves theta2 free or "
                         "undefined); solve_ik solves such an arm numerically")
    return L1, L2


DERIVATION = compiled.Derivation(
    planar_links=planar_links, frame3_angles=frame3_angles, wrist=wrist,
    frame3_from_tool=frame3_from_tool, frame_n_from_tool=frame_n_from_tool,
    frame3_seen_from_n=frame3_seen_from_n, policy=policy, circle_offset=circle_offset,
    cos_turn=cos_turn, radii_reaching=radii_reaching)


def _closed(arm) -> compiled.ClosedForms:
    """The arm's formulas compiled (once an arm; raises unless joints 1-3 are planar RRR)."""
    return compiled.CLOSED.get(arm) or compiled.closed_forms(arm, DERIVATION)


def ik_frame3(arm, x, y=None, phi=None, branch: int = 1) -> np.ndarray:
    """[theta1, theta2, theta3] putting frame 3's origin at (x, y) with x3 at angle phi.

    The report's problem (section 3.2), by :func:`frame3_angles`. ``branch`` is the sign of
    theta2 (+1 elbow one way, -1 the other). Vectorized: arrays broadcast, or one array of
    targets of shape (..., 3); the result has shape (..., 3). Unreachable targets raise
    :class:`~robotlab.UnreachableError` (its ``mask`` marks them).

    >>> from robotlab import report_arm
    >>> q = ik_frame3(report_arm(), 8, 8, np.pi / 2)
    >>> np.degrees(q).round(6).tolist()
    [0.0, 90.0, 0.0]
    """
    return compiled.frame3(_closed(arm), x, y, phi, branch)


def frame3_branches_within_limits(arm, x, y, phi) -> np.ndarray:
    """Which elbow branches put frame 3 at (x, y), x3 at angle phi, with theta1..theta3 inside
    the arm's joint limits (unlimited joints turn freely): shape (..., 2), column 0 branch +1,
    column 1 branch -1; False for both where the target is out of reach. Angles are wrapped
    to (-pi, pi] before the comparison, as :func:`ik_frame3` returns them.

    >>> from robotlab import report_arm
    >>> from robotlab.core.arms import with_joint_limits
    >>> one_elbow = with_joint_limits(report_arm(), theta2=(0.0, np.pi))
    >>> frame3_branches_within_limits(one_elbow, [8, 30], [8, 0], 0.0).tolist()
    [[True, False], [False, False]]
    """
    return compiled.frame3_branches_within_limits(_closed(arm), x, y, phi)


def ik_tool(arm, x, y, psi, rest, branch: int = 1, *, check_limits: bool = True) -> np.ndarray:
    """All n joint values putting the tool at (x, y) with its x axis at angle ``psi``.

    The arm is redundant (n joints, 3 task coordinates), so the joints after frame 3
    (for the report's arm: d4, theta5) are given in ``rest``, shape (..., n - 3); joints
    1-3 then follow in closed form from frame 3's pose (:func:`frame3_from_tool`).
    ``rest`` outside the joint limits is an error unless ``check_limits=False``.

    >>> from robotlab import report_arm
    >>> arm = report_arm()
    >>> q = ik_tool(arm, 10.0, 5.0, 0.3, [2.0, 0.5])
    >>> bool(np.allclose(arm.fk(q)[:2, 3], [10, 5])), q[3:].tolist()
    (True, [2.0, 0.5])
    """
    return compiled.tool(_closed(arm), x, y, psi, rest, branch, check_limits)


def ik_tool_auto(arm, x, y, psi, fixed=None, branch: int = 1, *,
                 check_limits: bool = True) -> np.ndarray:
    """All n joint values for the tool pose (x, y, psi), the redundancy resolved for you.

    The last joint, which must be revolute (theta5), swings frame 3 on a circle around
    frame n; it is chosen to put frame 3 at sqrt(L1^2 + L2^2) from the base, where the 2R
    chain is best conditioned (theta2 = +-90 deg), or as close to that as the circle allows
    (:func:`policy`). The joints between frame 3 and the last one are ``fixed`` (shape
    (..., n - 4)) if given. By default they are the middle of their limits (0 where
    unlimited; for the report's arm d4 = 2.5), and where that circle misses frame 3's reach,
    the slide (one limited prismatic joint, as the report's d4) is searched over its stroke:
    the d4 bringing frame 3 closest to sqrt(L1^2 + L2^2), then closest to mid-stroke
    (:func:`radii_reaching`). So for the report's arm a pose is solved whenever any joints
    within the limits reach it; otherwise :class:`~robotlab.UnreachableError` says how close
    frame 3 can come. :func:`tool_solutions` gives every solution of one pose.

    >>> from robotlab import report_arm
    >>> arm = report_arm()
    >>> q = ik_tool_auto(arm, 10.0, 5.0, 0.3)
    >>> bool(np.allclose(arm.fk(q)[:2, 3], [10, 5])), float(q[3])
    (True, 2.5)
    >>> float(ik_tool_auto(arm, 26.0, 0.0, 0.0)[3])  # beyond reach with d4 = 2.5
    5.0
    """
    return compiled.tool_auto(_closed(arm), x, y, psi, fixed, branch, check_limits)


@dataclass(frozen=True)
class ToolSolutions:
    """Every joint vector of the report's arm that puts the tool at one planar pose.

    ``intervals`` are the ranges of the slide (``joint``, e.g. d4) within its stroke for which
    some theta5 reaches the pose; for a slide value d, :meth:`theta_intervals` gives the
    theta5 ranges that work; each (d, theta5) has both elbow branches (``branches``), and
    :meth:`joints` gives the joint vector.
    """

    arm: object
    pose: tuple[float, float, float]
    joint: str
    intervals: tuple[tuple[float, float], ...]
    branches: tuple[int, int] = (1, -1)

    def __bool__(self) -> bool:
        return bool(self.intervals)

    def theta_intervals(self, d: float) -> tuple[tuple[float, float], ...]:
        """The theta5 ranges that reach the pose with slide value d: one range, two mirror
        images, or none; each (low, high) in radians, low in (-pi, pi] and high = low + width
        (so high may pass pi: the range goes on across -pi). Frame 3 at the turn s off the
        ray through frame n (:func:`circle_offset`) is r from the base with
        cos(s) = :func:`cos_turn` (r, D, rho): within the annulus from s at r = L1 + L2 to s
        at r = |L1 - L2|, on either side of the ray."""
        arcs = compiled.theta_arcs(_closed(self.arm), self.pose, d)
        starts = [(float(wrap(low)), width) for low, width in arcs]
        return tuple(sorted((low, low + width) for low, width in starts))

    def joints(self, d: float, theta: float, branch: int = 1) -> np.ndarray:
        """The joint vector for slide value d, theta5 = theta and the elbow ``branch``."""
        return ik_tool(self.arm, *self.pose, [d, theta], branch)


def tool_solutions(arm, x, y, psi) -> ToolSolutions:
    """The set of solutions for one tool pose (x, y, psi) of an arm like the report's (a
    planar RRR start, a limited slide, a last revolute joint): the slide's intervals, the
    theta5 intervals for each slide value, both branches.

    >>> from robotlab import report_arm
    >>> solutions = tool_solutions(report_arm(), 26.0, 0.0, 0.0)
    >>> [(round(a, 4), b) for a, b in solutions.intervals]  # rho = sqrt(25 + d4^2) >= 22 - 16
    [(3.3166, 5.0)]
    >>> len(solutions.theta_intervals(5.0)), solutions.theta_intervals(3.0)
    (1, ())
    """
    pose, found = compiled.solution_intervals(_closed(arm), x, y, psi)
    solutions = ToolSolutions(arm, tuple(pose), str(arm.variables[3]), tuple(found))
    return replace(solutions, intervals=compiled.snapped(
        found, arm.dh.joints[3].limits, lambda d: bool(solutions.theta_intervals(d))))


def frame3_pose(arm, q) -> np.ndarray:
    """(x, y, phi) of frame 3 by forward kinematics: the inverse of :func:`ik_frame3`.

    ``q`` holds all n joints or only theta1..theta3 (the others do not move frame 3), shape
    (..., n) or (..., 3); the result has shape (..., 3).

    >>> from robotlab import report_arm
    >>> frame3_pose(report_arm(), [0, np.pi / 2, 0]).round(6).tolist()
    [8.0, 8.0, 1.570796]
    """
    q = np.asarray(q, dtype=float)
    if q.shape[-1:] == (3,) and arm.n != 3:
        q = np.concatenate([q, np.zeros((*q.shape[:-1], arm.n - 3))], axis=-1)
    T3 = arm.frames(q)[..., 3, :, :]  # noqa: N806
    return np.stack([T3[..., 0, 3], T3[..., 1, 3], planar_angle(T3)], axis=-1)
