"""Inverse kinematics (*odwrotne zadanie kinematyki*) of the report's planar arm, in closed form.

- :func:`ik_frame3`: the report's problem, frame 3 of a planar RRR chain at (x, y) with x3 at
  angle phi, by the law of cosines and atan2 (:func:`planar_2r_expressions`);
- :func:`ik_tool`: the whole arm, the redundant joints after frame 3 (d4, theta5) given;
- :func:`ik_tool_auto`: the whole arm, the redundancy resolved by a policy, and searched over
  d4's stroke when the policy's choice is out of reach; :func:`tool_solutions`: all of them;
- :func:`frame3_pose`: frame 3's pose by forward kinematics, the inverse of :func:`ik_frame3`;
- :func:`half_angle_roots`: a cos(theta) + b sin(theta) = c solved symbolically by u = tan(theta/2),
  as the report does it.

Each closed form is written once, in sympy, and compiled by :mod:`robotlab.core.codegen`: Python's
``math`` for one target (a few microseconds), numpy for a batch. The numerical solver for any
arm is :mod:`robotlab.algorithms.dls` (``solve_ik``, ``track_path``).

>>> from robotlab import report_arm
>>> import numpy as np
>>> np.round(ik_frame3(report_arm(), 16, 0, 0), 12).tolist()  # the stretched arm
[0.0, 0.0, 0.0]
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, replace
from functools import cache, cached_property, reduce

import numpy as np
import sympy as sp

from robotlab.core.codegen import Angle, Hypot, Kernel, Largest, Smallest, Where, Wrap, clip
from robotlab.core.errors import UnreachableError
from robotlab.core.exact import simplify_kinematic
from robotlab.core.poses import planar_angle, wrap
from robotlab.core.validation import broadcast_numbers, plain_floats, plain_row

__all__ = [
    "ToolSolutions", "elbow_name", "frame3_branches_within_limits", "frame3_pose",
    "half_angle_roots", "ik_frame3", "ik_tool", "ik_tool_auto", "planar_2r_expressions",
    "planar_links", "tool_solutions",
]

BOUNDARY_TOL = 1e-12  # relative slack at the annulus' edges, for rounding in the target
TINY = sp.Float(1e-300)  # a divisor that is never 0, far below any product of lengths
# Frame n nearer the base than this (in metres) counts as at the base: below it xn^2 + yn^2 is
# subnormal or zero and its square root loses digits (and 1 / D overflows near 1e-308); there
# every theta_n reaches the pose to within that distance.
AT_BASE = 1e-150
TURNS = 4 * math.pi  # an angle further out is taken back to its principal value first


def principal(angle):
    """An angle more than two turns out as its principal value, 2 atan(tan(a / 2)) (the
    library's tan reduces its argument exactly), else as it is: the closed forms add the
    target's angle to others, and at 1e15 rad such a sum has 0.125 rad steps.

    >>> round(float(principal(1e15)), 6), bool(np.isclose(np.cos(principal(1e15)), np.cos(1e15)))
    (2.109698, True)
    """
    if type(angle) is float:
        return angle if -TURNS <= angle <= TURNS else 2 * math.atan(math.tan(angle / 2))
    far = np.abs(angle) > TURNS
    return np.where(far, 2 * np.arctan(np.tan(angle / 2)), angle) if far.any() else angle


def annulus_message(inner: float, outer: float, what: str = "frame 3") -> str:
    return (f"{what} reaches distances {inner:g} <= r <= {outer:g} from the base "
            f"(|L1 - L2| <= r <= L1 + L2)")


def exact_text(value) -> str:
    """A number as short as ``:g`` prints it when that is exact, else every digit it has.

    >>> exact_text(16.0), exact_text(16 + 1e-9)
    ('16', '16.000000001')
    """
    value = float(value)
    short = f"{value:g}"
    return short if float(short) == value else repr(value)


def distance_text(r, inner: float, outer: float) -> str:
    """A distance with the digits that show on which side of the annulus' edges it lies."""
    r = float(r)
    for digits in range(6, 18):
        text = f"{r:.{digits}g}"
        shown = float(text)
        if (shown > outer) == (r > outer) and (shown < inner) == (r < inner):
            return text
    return repr(r)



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




# --- the closed forms, in sympy ---------------------------------------------------------------


def planar_2r_expressions(x, y, branch, L1, L2):  # noqa: N803
    """theta1, theta2 putting the end of a planar 2R chain (links L1, L2) at (x, y), and the
    distance r of (x, y) from the base, as sympy expressions.

    By the law of cosines in its numerically stable half-angle form,
    tan(theta2 / 2) = sqrt(((L1 + L2)^2 - r^2) / (r^2 - (L1 - L2)^2)), the sign of theta2
    being ``branch``, so theta2 = atan2(+-2 sqrt(a b), b - a) with a = (L1 + L2)^2 - r^2 and
    b = r^2 - (L1 - L2)^2; then theta1 = atan2(y, x) - atan2(L2 sin theta2, L1 + L2 cos theta2),
    with sin and cos of theta2 from the same half angle: atan2(+-2 L2 sqrt(a b),
    (L1 + L2) b + (L1 - L2) a) (the common factor 1 / (a + b) dropped; for L1 = L2 it is
    exactly theta2 / 2), the difference of the two angles taken as one atan2 of (x, y)
    turned back by the second. (The textbook
    theta2 = atan2(+-sqrt(1 - k^2), k) loses all accuracy near the folded
    boundary, where k is within rounding of -1.) At the outer and inner boundaries both
    branches coincide (folded: theta2 = +pi for both); at the origin (reachable only when
    L1 = L2) theta1 is arbitrary and 0 is returned. Real only inside the annulus
    |L1 - L2| <= r <= L1 + L2: the callers check r.

    >>> x, y = sp.symbols("x y", real=True)
    >>> theta1, theta2, r = planar_2r_expressions(x, y, 1, 8, 8)
    >>> float(theta2.subs({x: 8, y: 8}))
    1.5707963267948966
    """
    outer, inner = L1 + L2, abs(L1 - L2)
    r = Hypot(x, y)
    to_outer = Largest((outer - r) * (outer + r), 0)
    to_inner = Largest((r - inner) * (r + inner), 0)
    half_sin, half_cos = sp.sqrt(to_outer), sp.sqrt(to_inner)  # (times sqrt(a + b))
    sin2 = branch * 2 * half_sin * half_cos  # sin and cos of theta2, times a + b
    theta2 = Wrap(sp.atan2(sin2, to_inner - to_outer))
    # the elbow's angle subtracted by rotating (x, y) back by it: one atan2, not two
    if L1 == L2:  # (the angle is theta2 / 2: the common factor 2 L1 half_cos >= 0 dropped)
        elbow_x, elbow_y = half_cos, branch * half_sin
    else:
        elbow_x, elbow_y = outer * to_inner + (L1 - L2) * to_outer, L2 * sin2
    theta1 = Angle(y * elbow_x - x * elbow_y, x * elbow_x + y * elbow_y)
    return theta1, theta2, r


def rigid_inverse(T: sp.Matrix) -> sp.Matrix:  # noqa: N803
    """[R p; 0 1]^-1 = [R^T, -R^T p; 0 1]."""
    R = T[:3, :3].T  # noqa: N806
    return sp.Matrix.vstack(sp.Matrix.hstack(R, -R * T[:3, 3]), sp.Matrix([[0, 0, 0, 1]]))


def planar_pose(x, y, psi) -> sp.Matrix:
    """The symbolic twin of :func:`robotlab.core.poses.planar_target`."""
    c, s = sp.cos(psi), sp.sin(psi)
    return sp.Matrix([[c, -s, 0, x], [s, c, 0, y], [0, 0, 1, 0], [0, 0, 0, 1]])


def angle_of(s: sp.Expr, c: sp.Expr) -> sp.Expr:
    """The angle whose sine and cosine are s and c, up to whole turns (for use inside
    :class:`~robotlab.core.codegen.Wrap` or a sine or cosine): u when (c, s) is (cos u, sin u)
    or (-cos u, -sin u) + pi, else atan2(s, c).

    >>> u = sp.Symbol("u")
    >>> angle_of(-sp.sin(u), -sp.cos(u)), angle_of(u, 1)
    (u + pi, atan2(u, 1))
    """
    for sign, turn in ((1, 0), (-1, sp.pi)):
        cosine, sine = sign * c, sign * s
        if isinstance(cosine, sp.cos) and isinstance(sine, sp.sin) and cosine.args == sine.args:
            return cosine.args[0] + turn
    return sp.atan2(s, c)


def _product(matrices) -> sp.Matrix:
    return reduce(lambda a, b: (a * b).applyfunc(simplify_kinematic), matrices, sp.eye(4))


def _planar_entries(T: sp.Matrix) -> list[sp.Expr]:  # noqa: N803
    """x, y, cos and sin of the angle of a planar pose, simplified (sin^2 + cos^2 = 1 too)."""
    return [simplify_kinematic(_pythagoras(simplify_kinematic(T[i, j])))
            for i, j in ((0, 3), (1, 3), (0, 0), (1, 0))]


def _pythagoras(expr: sp.Expr) -> sp.Expr:
    """sin(a)^2 written 1 - cos(a)^2, so that sin^2 + cos^2 cancels on expanding.

    >>> a = sp.Symbol("a")
    >>> simplify_kinematic(_pythagoras(3 * sp.sin(a)**2 + 3 * sp.cos(a)**2))
    3
    """
    return expr.replace(lambda e: e.is_Pow and e.exp == 2 and isinstance(e.base, sp.sin),
                        lambda e: 1 - sp.cos(e.base.args[0])**2)


def _band(quadratic, low, high, inside_low, inside_high):
    """Where in [low, high] is inside_low <= sqrt(A d^2 + B d + C) <= inside_high, for
    ``quadratic`` = (A, B, C) with A > 0: at most two intervals, as
    [(start, end, nonempty), (start, end, nonempty)] in sympy."""
    A, B, C = quadratic  # noqa: N806

    def roots(value):
        square = value.args[0]**2 if isinstance(value, sp.Abs) else value**2
        disc = (B / (2 * A))**2 - (C - square) / A  # (the discriminant over 4 A^2)
        half = sp.sqrt(Largest(disc, 0))
        return -B / (2 * A) - half, -B / (2 * A) + half, disc

    u1, u2, disc_high = roots(inside_high)  # sqrt(.) <= inside_high between u1 and u2
    v1, v2, _ = roots(inside_low)           # sqrt(.) >= inside_low outside (v1, v2)
    first = (Largest(low, u1), Smallest(high, v1))  # (v1 <= -B / 2A <= u2: u2 is no bound)
    second = (Largest(low, v2), Smallest(high, u2))  # (u1 <= -B / 2A <= v2)
    return [(*interval, (disc_high >= 0) & (interval[0] <= interval[1]))
            for interval in (first, second)]


def frame3_angles(x3, y3, phi3, branch, L1, L2) -> list[sp.Expr]:  # noqa: N803
    """theta1, theta2, theta3 and r putting frame 3 at (x3, y3) with x3 at angle phi3: the 2R
    angles, then theta1 + theta2 + theta3 = phi3 (section 3.2)."""
    theta1, theta2, r = planar_2r_expressions(x3, y3, branch, L1, L2)
    return [theta1, theta2, Wrap(phi3 - theta1 - theta2), r]


@cache
def _frame3_kernel() -> Kernel:
    """(x, y, phi, branch, L1, L2) -> theta1, theta2, theta3, r: one kernel for every arm."""
    x, y, phi, branch, L1, L2 = sp.symbols("x y phi branch L1 L2")  # noqa: N806
    return Kernel([sp.Matrix([frame3_angles(x, y, phi, branch, L1, L2)])],
                  [x, y, phi, branch, L1, L2])


class _Closed:
    """The closed forms of one arm, compiled on first use (arms are immutable). Each kernel is
    a program of small steps (symbol = expression), so sympy never builds the whole tree."""

    def __init__(self, arm):
        self.arm = arm
        self.L1, self.L2 = planar_links(arm)  # raises unless a planar RRR start
        self.outer, self.inner = self.L1 + self.L2, abs(self.L1 - self.L2)
        self.slack = BOUNDARY_TOL * self.outer
        self.x, self.y, self.psi, self.branch = sp.symbols("x y psi branch")
        self.limits = [j.limits or (-math.inf, math.inf) for j in arm.dh.joints]
        self.middle = [float(np.mean(j.limits)) if j.limits else 0.0 for j in arm.dh.joints[3:-1]]
        self.links = arm.dh.link_transforms()
        names = "x3 y3 phi3 xn yn cn sn psin ax ay D"
        self.at = dict(zip(names.split(), sp.symbols(names), strict=True))

    def frame3_angles(self, x3, y3, phi3) -> list[sp.Expr]:
        """theta1, theta2, theta3 and r for frame 3 at (x3, y3) with x3 at angle phi3."""
        return frame3_angles(x3, y3, phi3, self.branch, sp.Float(self.L1), sp.Float(self.L2))

    @cached_property
    def frame3_of_tool(self) -> list[tuple[sp.Symbol, sp.Expr]]:
        """Steps x3, y3, phi3 of frame 3 for the tool at (x, y, psi) and the joints after
        frame 3: T_03 = T_target (T_3,tool)^-1."""
        wrist = _product([*self.links[3:], self.arm.tool])
        if not (wrist[2, :] == sp.Matrix([[0, 0, 1, 0]]) and wrist[0, 2] == wrist[1, 2] == 0):
            raise ValueError(f"{self.arm.name}: the joints after frame 3 take the tool out of the "
                             "XY plane; ik_tool solves planar arms only")
        x3, y3, c, s = _planar_entries(planar_pose(self.x, self.y, self.psi)
                                       * rigid_inverse(wrist))
        at = self.at
        return [(at["x3"], x3), (at["y3"], y3), (at["phi3"], angle_of(s, c))]

    def tool_outputs(self) -> list[sp.Expr]:
        """theta1, theta2, theta3 and frame 3's x3, y3, r, after the frame3_of_tool steps."""
        at = self.at
        *angles, r = self.frame3_angles(at["x3"], at["y3"], at["phi3"])
        return [*angles, at["x3"], at["y3"], r]

    @cached_property
    def tool(self) -> Kernel:
        """(x, y, psi, joints after frame 3, branch) -> theta1..3, x3, y3, r3."""
        return Kernel([sp.Matrix([self.tool_outputs()])],
                      [self.x, self.y, self.psi, *self.arm.variables[3:], self.branch],
                      self.frame3_of_tool)

    # --- the redundancy: the last joint swings frame 3 on a circle around frame n ------------
    @cached_property
    def frame_n(self) -> list[tuple[sp.Symbol, sp.Expr]]:
        """Steps: frame n (xn, yn, its angle psin) for the tool pose, and its distance D from
        the base."""
        arm = self.arm
        if arm.n < 4 or arm.dh.kinds[-1] != "R":
            raise ValueError(f"{arm.name}: ik_tool_auto needs at least 4 joints, the last one "
                             "revolute")
        self.frame3_of_tool  # noqa: B018 - the planarity check
        xn, yn, c, s = _planar_entries(planar_pose(self.x, self.y, self.psi)
                                       * rigid_inverse(arm.tool))
        at = self.at
        return [(at["xn"], xn), (at["yn"], yn), (at["cn"], c), (at["sn"], s),
                (at["psin"], angle_of(s, c)), (at["D"], Hypot(at["xn"], at["yn"]))]

    @cached_property
    def seen_from_n(self) -> list[tuple[sp.Symbol, sp.Expr]]:
        """Steps: frame 3 seen from frame n at theta_n = 0 (ax, ay), in the joints between."""
        seen = rigid_inverse(_product(self.links[3:]).subs(self.arm.variables[-1], 0))
        return [(self.at["ax"], simplify_kinematic(seen[0, 3])),
                (self.at["ay"], simplify_kinematic(seen[1, 3]))]

    def circle_angle(self) -> sp.Expr:
        """The angle theta_n = offset - s turns frame 3 by s about frame n, off the ray from
        the base through frame n."""
        at = self.at
        return at["psin"] + sp.atan2(at["ay"], at["ax"]) - sp.atan2(at["yn"], at["xn"])

    def policy_steps(self) -> list[tuple[sp.Symbol, sp.Expr]]:
        """Steps: theta_n putting frame 3 at sqrt(L1^2 + L2^2) from the base (theta2 = +-90
        deg), or as close to it as the circle allows, and frame 3's x3, y3 there.

        Frame 3 lies at rho from frame n; at distance r from the base where
        r^2 = D^2 + rho^2 + 2 D rho k, k the cosine of the turn from frame n's direction
        (xn, yn) / D to the direction e from frame n to frame 3. So e is (xn, yn) / D turned
        by acos(k), (x3, y3) = (xn, yn) + rho e, and theta_n = psin + atan2(ay, ax) - angle(e),
        all three angles summed as one complex product: no trigonometry but the last atan2
        (the same joints as angles summed and wrapped, in less than half the time for a batch)."""
        at = self.at
        ax, ay, xn, yn, D = at["ax"], at["ay"], at["xn"], at["yn"], at["D"]  # noqa: N806
        rho2 = ax**2 + ay**2
        rho = sp.sqrt(rho2)
        num = self.L1**2 + self.L2**2 - D**2 - rho2
        den = 2 * D * rho
        cos_turn, sin_turn, lone, ex, ey = sp.symbols("cos_turn sin_turn lone ex ey")
        # Where frame n is at the base or frame 3 on its axis (den = 0) any turn does: k is
        # then +-1 or 0; at the base (D <= AT_BASE), frame n's direction is taken as x0
        # (lone = 1). No division by zero, as a guard would not keep it from one target's
        # shared terms.
        k = clip(num / Largest(den, TINY), -1, 1)
        arm_x, arm_y = at["cn"] * ax - at["sn"] * ay, at["sn"] * ax + at["cn"] * ay
        return [(cos_turn, k), (sin_turn, sp.sqrt((1 - cos_turn) * (1 + cos_turn))),
                (lone, Where(D > AT_BASE, 0, 1)),
                (ex, ((xn + lone) * cos_turn - yn * sin_turn) / (D + lone)),
                (ey, (yn * cos_turn + (xn + lone) * sin_turn) / (D + lone)),
                (at["x3"], xn + rho * ex), (at["y3"], yn + rho * ey),
                (self.arm.variables[-1], Wrap(sp.atan2(arm_y * ex - arm_x * ey,
                                                       arm_x * ex + arm_y * ey)))]

    def frame3_angle_step(self) -> tuple[sp.Symbol, sp.Expr]:
        """The step phi3 of frame3_of_tool (frame 3's angle for the tool pose and the joints
        after frame 3)."""
        return self.frame3_of_tool[-1]

    @cached_property
    def auto(self) -> Kernel:
        """(x, y, psi, joints between 3 and n, branch) -> theta1..3, theta_n, x3, y3, r3."""
        steps = [*self.frame_n, *self.seen_from_n, *self.policy_steps(), self.frame3_angle_step()]
        outputs = self.tool_outputs()
        return Kernel([sp.Matrix([[*outputs[:3], self.arm.variables[-1], *outputs[3:]]])],
                      [self.x, self.y, self.psi, *self.arm.variables[3:-1], self.branch], steps)

    @cached_property
    def stroke(self):
        """(d, (A, B, C), (low, high)) if one limited prismatic joint lies between frame 3 and
        the last one, rho^2 = A d^2 + B d + C with A > 0; else None (nothing to search)."""
        arm = self.arm
        if arm.n != 5 or arm.dh.kinds[3] != "P" or arm.dh.joints[3].limits is None:
            return None
        d = arm.variables[3]
        ax, ay = (e for _, e in self.seen_from_n)
        poly = sp.Poly(sp.expand(ax**2 + ay**2), d)
        A, B, C = (poly.coeff_monomial(d**k) for k in (2, 1, 0))  # noqa: N806
        if poly.degree() != 2 or not A > 0:
            return None
        return d, (A, B, C), tuple(sp.Float(v) for v in arm.dh.joints[3].limits)

    @cached_property
    def search(self) -> Kernel | None:
        """(x, y, psi, d wanted, branch) -> theta1..3, d, theta_n, x3, y3, r3 with d in its stroke
        bringing frame 3 closest to sqrt(L1^2 + L2^2) from the base, then closest to d wanted."""
        return self._stroke_kernel(keep_reaching=False)

    @cached_property
    def auto_searched(self) -> Kernel | None:
        """As :attr:`search`, but d is d wanted wherever the policy reaches the pose with it:
        :attr:`auto` and :attr:`search` in one pass over a batch (which poses the policy
        misses follows from frame n's distance alone, before any joint is solved)."""
        return self._stroke_kernel(keep_reaching=True)

    def _stroke_kernel(self, keep_reaching: bool) -> Kernel | None:
        if self.stroke is None:
            return None
        d, (A, B, C), (low, high) = self.stroke  # noqa: N806
        wanted, D = sp.Symbol("d_wanted"), self.at["D"]  # noqa: N806
        best = sp.sqrt(self.L1**2 + self.L2**2)
        bands = _band((A, B, C), low, high, sp.Abs(D - best), D + best)
        # The band on the vertex's side holds at most a stroke end when the vertex lies beyond
        # that end, and the other band holds it too (for the report's arm, d4 >= 0 = vertex).
        apex = -B / (2 * A)  # (a number: the d of the smallest rho)
        if apex <= low:
            bands = bands[1:]
        elif apex >= high:
            bands = bands[:1]
        vertex = clip(apex, low, high)

        def rho2(v):
            return A * v**2 + B * v + C

        farthest = Where(rho2(low) >= rho2(high), low, high)
        nothing = Where(rho2(vertex) > (D + best)**2, vertex, farthest)
        (near1, ok1), *other = [(clip(wanted, start, end), ok) for start, end, ok in bands]
        if other:  # the band whose nearest point is nearer wanted
            (near2, ok2), = other
            first = ok1 & (sp.Not(ok2) | (sp.Abs(near1 - wanted) <= sp.Abs(near2 - wanted)))
            chosen = Where(first, near1, Where(ok2, near2, nothing))
        else:
            chosen = Where(ok1, near1, nothing)
        if keep_reaching:  # the policy's frame 3: at best from the base, or as near as it gets
            rho = sp.sqrt(rho2(wanted))
            # (best < L1 + L2: only the circle's nearest point |D - rho| can be too far)
            reaches = sp.Abs(D - rho) <= self.outer + self.slack
            if self.inner > self.slack:  # (else frame 3 is never too near the base)
                reaches &= Largest(Smallest(best, D + rho), sp.Abs(D - rho)) >= (self.inner
                                                                                - self.slack)
            chosen = Where(reaches, wanted, chosen)
        steps = [*self.frame_n, (d, chosen),
                 *self.seen_from_n, *self.policy_steps(), self.frame3_angle_step()]
        outputs = self.tool_outputs()
        return Kernel([sp.Matrix([[*outputs[:3], d, self.arm.variables[-1], *outputs[3:]]])],
                      [self.x, self.y, self.psi, wanted, self.branch], steps)

    @cached_property
    def intervals(self) -> Kernel:
        """(x, y, psi) -> the d intervals of the stroke where some theta_n reaches the pose:
        start, end, nonempty, start, end, nonempty."""
        _, quadratic, (low, high) = self.stroke
        D = self.at["D"]  # noqa: N806
        band = _band(quadratic, low, high, Largest(D - self.outer, self.inner - D, 0),
                     D + self.outer)
        flags = [Where(ok, 1, 0) for *_, ok in band]
        return Kernel([sp.Matrix([[*band[0][:2], flags[0], *band[1][:2], flags[1]]])],
                      [self.x, self.y, self.psi], self.frame_n)

    @cached_property
    def arcs(self) -> Kernel:
        """(x, y, psi, joints between 3 and n) -> c, s_low, s_high, ok: theta_n = c -+ s with
        s_low <= s <= s_high puts frame 3 within the annulus (none unless ok = 1)."""
        at = self.at
        rho2 = at["ax"]**2 + at["ay"]**2
        den = 2 * at["D"] * sp.sqrt(rho2)
        outer, inner = self.outer, self.inner
        inside = (inner**2 <= rho2) & (rho2 <= outer**2)
        # (divided by max(den, tiny): where den = 0 the conditions below choose, and one
        # input's code evaluates the shared 1 / den whatever the condition says)
        k_out = (outer**2 - at["D"]**2 - rho2) / Largest(den, TINY)
        k_in = (inner**2 - at["D"]**2 - rho2) / Largest(den, TINY)
        s_low = Where(den > 0, sp.acos(clip(k_out, -1, 1)), 0)
        s_high = Where(den > 0, sp.acos(clip(k_in, -1, 1)), sp.pi)
        tangent = 1 + BOUNDARY_TOL  # a circle touching the annulus, to rounding, still counts
        ok = Where(((den > 0) & (k_out >= -tangent) & (k_in <= tangent)) | ((den <= 0) & inside),
                   1, 0)
        return Kernel([sp.Matrix([[self.circle_angle(), s_low, s_high, ok]])],
                      [self.x, self.y, self.psi, *self.arm.variables[3:-1]],
                      [*self.frame_n, *self.seen_from_n])


_CLOSED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _closed(arm) -> _Closed:
    closed = _CLOSED.get(arm)
    if closed is None:
        planar_links(arm)  # raises unless joints 1-3 are a planar RRR chain
        closed = _CLOSED[arm] = _Closed(arm)
    return closed


def _evaluate(kernel: Kernel, columns, one: bool) -> list:
    """The kernel's outputs: floats for ``one`` target (``columns`` floats), else arrays."""
    if one:
        return kernel.single(*columns)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        out = kernel.columns(*columns)
    shape = np.broadcast_shapes(*(getattr(c, "shape", ()) for c in columns))
    return [v if getattr(v, "shape", None) == shape else np.broadcast_to(v, shape) for v in out]


def _outside(r, closed: _Closed):
    """True where frame 3 at distance r from the base is out of reach (floats or arrays); a
    NaN (a target so far out that its squares overflow) too."""
    inside = (r <= closed.outer + closed.slack) & (r >= closed.inner - closed.slack)
    return not inside if type(inside) is bool else ~inside


def _any(mask) -> bool:
    return mask if type(mask) is bool else bool(np.any(mask))


def _result(columns, one: bool) -> np.ndarray:
    """The joint columns side by side: (n,) for one target, (..., n) for a batch."""
    if one:
        return np.array(columns)
    shapes = {getattr(c, "shape", ()) for c in columns}
    if len(shapes) == 1:  # (stacked as rows: a quarter of the time of filling columns)
        return np.moveaxis(np.array(columns, dtype=float), 0, -1)
    return np.stack(np.broadcast_arrays(*columns), axis=-1)


def _unreachable(x, y, r, closed: _Closed, what: str = "target") -> UnreachableError:
    x, y, r = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x, y, r)))
    bad = _outside(r, closed)
    r = np.where(np.isfinite(r), r, np.hypot(x, y))  # (a batch's x*x + y*y overflows at 1e154)
    inner, outer = closed.inner, closed.outer
    if x.ndim == 0:
        message = (f"{what} ({exact_text(x)}, {exact_text(y)}) is "
                   f"{distance_text(r, inner, outer)} from the base; "
                   + annulus_message(inner, outer))
    else:
        first = tuple(int(i) for i in np.argwhere(bad)[0])
        message = (f"{int(bad.sum())} of {bad.size} {what}s are unreachable (first at index "
                   f"{first}: {distance_text(r[first], inner, outer)} from the base); "
                   + annulus_message(inner, outer) + "; see .mask")
    return UnreachableError(message, mask=bad, distance=np.where(bad, r, np.nan))


ELBOWS = {1: "elbow down", -1: "elbow up"}


def elbow_name(branch: int) -> str:
    """What a branch looks like: -1 (theta2 < 0) puts the elbow on the left of the line from
    the base to the target, seen from the base ("elbow up" for a target to the right of the
    base), +1 on its right ("elbow down").

    >>> elbow_name(-1), elbow_name(+1)
    ('elbow up', 'elbow down')
    """
    _check_branch(branch)
    return ELBOWS[branch]


def _check_branch(branch) -> None:
    if branch not in (1, -1):
        raise ValueError(f"branch must be +1 or -1 (the sign of theta2), got {branch!r}")


# --- the arm: IK to frame 3, the whole arm, its redundancy --------------------------------------


def ik_frame3(arm, x, y=None, phi=None, branch: int = 1) -> np.ndarray:
    """[theta1, theta2, theta3] putting frame 3's origin at (x, y) with x3 at angle phi.

    The report's problem (section 3.2). ``branch`` is the sign of theta2 (+1 elbow one
    way, -1 the other). Vectorized: arrays broadcast, or one array of targets of shape
    (..., 3); the result has shape (..., 3). Unreachable targets raise
    :class:`~robotlab.UnreachableError` (its ``mask`` marks them).

    >>> from robotlab import report_arm
    >>> q = ik_frame3(report_arm(), 8, 8, np.pi / 2)
    >>> np.degrees(q).round(6).tolist()
    [0.0, 90.0, 0.0]
    """
    closed = _closed(arm)
    _check_branch(branch)
    pose = plain_floats(x, y, phi)
    one = pose is not None
    if not one:
        pose = broadcast_numbers(**_split_targets(x, y, phi))
    pose[2] = principal(pose[2])
    theta1, theta2, theta3, r = _evaluate(_frame3_kernel(), [*pose, float(branch), closed.L1,
                                                             closed.L2], one)
    if _any(_outside(r, closed)):
        raise _unreachable(pose[0], pose[1], r, closed)
    return _result([theta1, theta2, theta3], one)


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
    closed = _closed(arm)
    x, y, phi = broadcast_numbers(x=x, y=y, phi=phi)
    phi = principal(phi)
    within = []
    for branch in (1, -1):
        *angles, r = _evaluate(_frame3_kernel(), [x, y, phi, float(branch), closed.L1,
                                                  closed.L2], False)
        ok = ~_outside(r, closed)
        for (low, high), angle in zip(closed.limits[:3], angles, strict=True):
            ok &= (angle >= low) & (angle <= high)
        within.append(ok)
    return np.stack(within, axis=-1)


def _split_targets(x, y, phi) -> dict:
    """(x, y, phi) as three arguments, or one array of targets of shape (..., 3)."""
    if y is None and phi is None:
        (targets,) = broadcast_numbers(targets=x)
        if targets.shape[-1:] != (3,):
            raise ValueError("targets must have shape (..., 3) as (x, y, angle); "
                             f"got {targets.shape}")
        return {"x": targets[..., 0], "y": targets[..., 1], "phi": targets[..., 2]}
    if y is None or phi is None:
        raise ValueError("give x, y and the angle, or one array of targets of shape (..., 3)")
    return {"x": x, "y": y, "phi": phi}


def ik_tool(arm, x, y, psi, rest, branch: int = 1, *, check_limits: bool = True) -> np.ndarray:
    """All n joint values putting the tool at (x, y) with its x axis at angle ``psi``.

    The arm is redundant (n joints, 3 task coordinates), so the joints after frame 3
    (for the report's arm: d4, theta5) are given in ``rest``, shape (..., n - 3); joints
    1-3 then follow in closed form from frame 3's pose, T_03 = T_target (T_3,tool)^-1.
    ``rest`` outside the joint limits is an error unless ``check_limits=False``.

    >>> from robotlab import report_arm
    >>> arm = report_arm()
    >>> q = ik_tool(arm, 10.0, 5.0, 0.3, [2.0, 0.5])
    >>> bool(np.allclose(arm.fk(q)[:2, 3], [10, 5])), q[3:].tolist()
    (True, [2.0, 0.5])
    """
    closed = _closed(arm)
    kernel = closed.tool
    _check_branch(branch)
    pose, row = plain_floats(x, y, psi), plain_row(rest, arm.n - 3)
    one = pose is not None and row is not None
    if one:
        if check_limits and not _within(closed.limits[3:], row):
            require_within_limits(arm, np.array(row), 3, "rest")
        rest = row
    else:
        pose = broadcast_numbers(x=x, y=y, psi=psi)
        values = _joints_after(arm, rest, 3, "rest", pose[0].shape, check_limits)
        rest = [values[..., k] for k in range(arm.n - 3)]
    pose[2] = principal(pose[2])
    theta1, theta2, theta3, x3, y3, r3 = _evaluate(kernel, [*pose, *rest, float(branch)], one)
    if _any(_outside(r3, closed)):
        error = _unreachable(x3, y3, r3, closed)
        raise UnreachableError(f"tool target needs frame 3 out of reach for the chosen "
                               f"{', '.join(map(str, arm.variables[3:]))}: {error}",
                               error.mask, error.distance)
    return _result([theta1, theta2, theta3, *rest], one)


def ik_tool_auto(arm, x, y, psi, fixed=None, branch: int = 1, *,
                 check_limits: bool = True) -> np.ndarray:
    """All n joint values for the tool pose (x, y, psi), the redundancy resolved for you.

    The last joint, which must be revolute (theta5), swings frame 3 on a circle around
    frame n; it is chosen to put frame 3 at sqrt(L1^2 + L2^2) from the base, where the 2R
    chain is best conditioned (theta2 = +-90 deg), or as close to that as the circle allows.
    The joints between frame 3 and the last one are ``fixed`` (shape (..., n - 4)) if given.
    By default they are the middle of their limits (0 where unlimited; for the report's arm
    d4 = 2.5), and where that circle misses frame 3's reach, the slide (one limited
    prismatic joint, as the report's d4) is searched over its stroke: the d4 bringing frame 3
    closest to sqrt(L1^2 + L2^2), then closest to mid-stroke. So for the report's arm a pose
    is solved whenever any joints within the limits reach it; otherwise
    :class:`~robotlab.UnreachableError` says how close frame 3 can come.
    :func:`tool_solutions` gives every solution of one pose.

    >>> from robotlab import report_arm
    >>> arm = report_arm()
    >>> q = ik_tool_auto(arm, 10.0, 5.0, 0.3)
    >>> bool(np.allclose(arm.fk(q)[:2, 3], [10, 5])), float(q[3])
    (True, 2.5)
    >>> float(ik_tool_auto(arm, 26.0, 0.0, 0.0)[3])  # beyond reach with d4 = 2.5
    5.0
    """
    closed = _closed(arm)
    closed.auto  # noqa: B018 - raises unless the arm has 4 joints or more, the last revolute
    _check_branch(branch)
    search = fixed is None and closed.search is not None
    if fixed is None:
        fixed = closed.middle
    m = arm.n - 4
    pose, row = plain_floats(x, y, psi), plain_row(fixed, m)
    if pose is not None and row is not None:
        if check_limits and not _within(closed.limits[3:-1], row):
            require_within_limits(arm, np.array(row), 3, "fixed")
        x, y, psi = pose
        return _auto_one(closed, [x, y, principal(psi), *row, float(branch)], search,
                         check_limits)
    pose = broadcast_numbers(x=x, y=y, psi=psi)
    pose[2] = principal(pose[2])
    if not search:  # (the middle of the limits, the search's start, needs no check)
        values = _joints_after(arm, fixed, 3, "fixed", pose[0].shape, check_limits, m)
        fixed = [values[..., k] for k in range(m)]
    return _auto_batch(closed, [*pose, *fixed, float(branch)], search, check_limits)


def _auto_one(closed: _Closed, inputs: list[float], search: bool,
              check_limits: bool) -> np.ndarray:
    """ik_tool_auto for one pose: the policy, then (if it misses and ``search``) the stroke."""
    theta1, theta2, theta3, last, _, _, r3 = closed.auto.single(*inputs)
    fixed = inputs[3:-1]
    columns = [theta1, theta2, theta3, *fixed, last]
    if search and _outside(r3, closed):
        *columns, _, _, r3 = closed.search.single(*inputs)
    if _outside(r3, closed):
        raise _out_of_reach(closed, r3, searched=search)
    if check_limits and not _within(closed.limits, columns):
        require_within_limits(closed.arm, np.array(columns), 0, LIMITS_NOTE)
    return np.array(columns)


def _auto_batch(closed: _Closed, inputs: list, search: bool, check_limits: bool) -> np.ndarray:
    """ik_tool_auto for a batch in one pass: with ``search``, the policy where it reaches and
    the stroke searched elsewhere (which poses the policy misses follows from frame n's
    distance alone, before any joint is solved)."""
    if search:
        *columns, _, _, r3 = _evaluate(closed.auto_searched, inputs, False)
    else:
        theta1, theta2, theta3, last, _, _, r3 = _evaluate(closed.auto, inputs, False)
        columns = [theta1, theta2, theta3, *inputs[3:-1], last]
    if _outside(r3, closed).any():
        raise _out_of_reach(closed, r3, searched=search)
    result = _result(columns, False)
    if check_limits:
        require_within_limits(closed.arm, result, 0, LIMITS_NOTE)
    return result


LIMITS_NOTE = "the closed form's answer (solve_ik searches within the limits)"


def _out_of_reach(closed: _Closed, r3, searched: bool) -> UnreachableError:
    """Why no joints reach the pose: how near the base frame 3 can come (or how far from it)."""
    arm = closed.arm
    middle = ", ".join(map(str, arm.variables[3:-1]))
    r3 = np.asarray(r3, dtype=float)
    bad = _outside(r3, closed)
    if searched:
        low, high = arm.dh.joints[3].limits
        over = f"no joints within the limits reach the tool pose: over {middle} in [{low:g}, " \
               f"{high:g}] and every {arm.variables[-1]}"
    else:
        given = f" for the given {middle}" if middle else ""
        over = f"tool pose out of reach{given}: over every {arm.variables[-1]}"
    where = ""
    if r3.ndim:
        first = tuple(int(i) for i in np.argwhere(bad)[0])
        where, r3 = f" ({int(bad.sum())} of {bad.size} poses; first at index {first})", r3[first]
    if math.isfinite(r3):
        side = "nearer to" if r3 > closed.outer else "farther from"
        text = distance_text(r3, closed.inner, closed.outer)
        came = f"frame 3 comes no {side} the base than {text}"
    else:
        came = "the pose is too far out to compute (a coordinate beyond about 1e154)"
    return UnreachableError(f"{over}{where}, {came}; "
                            + annulus_message(closed.inner, closed.outer) + ("; see .mask"
                                                                             if where else ""),
                            mask=bad, distance=None)


def _within(limits, values) -> bool:
    return all(low <= v <= high for (low, high), v in zip(limits, values, strict=False))


def require_within_limits(arm, values, first: int, name: str) -> None:
    """Raise ValueError if ``values`` (..., k), joints first+1 .. first+k of ``arm``, leave
    their joint limits; the message names every such joint, its value and its limits."""
    broken = []
    for k, joint in enumerate(arm.dh.joints[first:first + values.shape[-1]]):
        if joint.limits is None:
            continue
        low, high = joint.limits
        column = values[..., k]
        outside = (column < low) | (column > high)
        if outside.any():
            where = tuple(int(i) for i in np.argwhere(outside)[0])
            at = f" (at index {where})" if where else ""
            broken.append(f"{arm.variables[first + k]} = {exact_text(column[where])}{at} is "
                          f"outside its joint limits [{low:g}, {high:g}]")
    if broken:
        raise ValueError(f"{name}: {' and '.join(broken)}; pass check_limits=False to solve "
                         "with it anyway")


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
        (so high may pass pi: the range goes on across -pi)."""
        (d,) = plain_floats(d) or broadcast_numbers(d=d)
        offset, s_low, s_high, ok = _closed(self.arm).arcs.single(*self.pose, float(d))
        if not ok:
            return ()
        if s_low <= 0.0 and s_high >= math.pi:
            arcs = [(offset - math.pi, 2 * math.pi)]
        elif s_low <= 0.0:  # the two mirror images meet at s = 0 ...
            arcs = [(offset - s_high, 2 * s_high)]
        elif s_high >= math.pi:  # ... or at s = pi
            arcs = [(offset + s_low, 2 * (math.pi - s_low))]
        else:
            arcs = [(offset - s_high, s_high - s_low), (offset + s_low, s_high - s_low)]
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
    closed = _closed(arm)
    if closed.stroke is None:
        raise ValueError(f"{arm.name}: tool_solutions needs joints like the report's arm: a "
                         "planar RRR start, one limited slide, a last revolute joint")
    pose = plain_floats(x, y, psi)
    if pose is None:
        values = broadcast_numbers(x=x, y=y, psi=psi)
        if values[0].ndim:
            raise ValueError(f"tool_solutions takes one pose: x, y, psi as numbers, got shape "
                             f"{values[0].shape}; call it once per pose")
        pose = [float(v) for v in values]
    pose[2] = principal(pose[2])
    s1, e1, ok1, s2, e2, ok2 = closed.intervals.single(*pose)
    found = [(s, e) for s, e, ok in ((s1, e1, ok1), (s2, e2, ok2)) if ok]
    if len(found) == 2 and found[0][1] >= found[1][0]:
        found = [(found[0][0], found[1][1])]
    solutions = ToolSolutions(arm, tuple(pose), str(arm.variables[3]), tuple(found))
    return replace(solutions, intervals=_snapped(solutions, arm.dh.joints[3].limits))


def _snapped(solutions: ToolSolutions, stroke) -> tuple[tuple[float, float], ...]:
    """The intervals with an end that misses a stroke limit by rounding moved onto it. An end
    is a root of a quadratic in d; at a double root (the elbow stretched with the slide at its
    limit) it is known only to about sqrt(machine epsilon) times the lengths, ~1e-7, and the
    pose's own slide value fell just outside (q = (1.5, 0, pi, 0, 0): (1.9e-7, 5.0)). The limit
    is kept only where some theta_n reaches the pose there."""
    low, high = stroke
    near = 1e-6 * max(1.0, high - low)
    snapped = []
    for start, end in solutions.intervals:
        if 0 < start - low <= near and solutions.theta_intervals(low):
            start = low
        if 0 < high - end <= near and solutions.theta_intervals(high):
            end = high
        snapped.append((start, end))
    return tuple(snapped)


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


def _joints_after(arm, values, first: int, name: str, shape, check: bool,
                  count: int | None = None) -> np.ndarray:
    """``values`` for the ``count`` joints after joint ``first`` (default: all of them),
    broadcast to targets of ``shape`` (..., count), within their limits if ``check``."""
    count = arm.n - first if count is None else count
    (values,) = broadcast_numbers(**{name: values})
    names = ", ".join(map(str, arm.variables[first:first + count]))
    if values.shape[-1:] != (count,):
        raise ValueError(f"{name} must hold the {count} joints after frame {first} ({names}); "
                         f"got shape {values.shape}")
    try:
        values = np.broadcast_to(values, (*shape, count))
    except ValueError:
        raise ValueError(f"{name} of shape {values.shape} does not fit targets of shape "
                         f"{shape} (one row of {names} per target, or one for all)") from None
    if check:
        require_within_limits(arm, values, first, name)
    return values


# --- symbolic: the report's tangent half-angle substitution -------------------------------------


@dataclass(frozen=True)
class HalfAngleSolution:
    """a cos(theta) + b sin(theta) = c with u = tan(theta/2): the quadratic in u and its roots."""

    quadratic: sp.Expr        # (a + c) u^2 - 2 b u + (c - a), equal to 0
    u_roots: tuple[sp.Expr, sp.Expr]
    theta_roots: tuple[sp.Expr, sp.Expr]
    discriminant: sp.Expr     # a^2 + b^2 - c^2: real roots need it >= 0


def half_angle_roots(a, b, c, u: sp.Symbol | None = None) -> HalfAngleSolution:
    """Solve a cos(theta) + b sin(theta) = c by the tangent half-angle substitution.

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


