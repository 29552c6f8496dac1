"""The machinery behind :mod:`robotlab.algorithms.ik`: its formulas compiled into kernels.

:mod:`robotlab.algorithms.ik` writes the closed forms as chapters 04 and 05 derive them. This
module turns those sympy expressions into :class:`~robotlab.core.codegen.Kernel` programs
(Python's ``math`` for one target, numpy for a batch) and adds what a derivation leaves out:

- **rewrites** (:meth:`Program.stable` lists them in the order they apply), each an identity,
  so that the same formula keeps its digits and costs less: sqrt(x^2 + y^2) as a hypot, its
  own step; each clip a step of its own; a radicand as the product of its factors (sympy's
  ``factor``), so that 1 - k^2 is ((L1 + L2)^2 - r^2) (r^2 - (L1 - L2)^2) / (4 L1^2 L2^2) and
  near the folded or stretched arm no digit cancels; in a sum, the lengths' part factored
  (L1^2 - L2^2 as (L1 - L2)(L1 + L2), exactly 0 for equal links); for an atan2, the common
  positive factor of its two arguments dropped, a wrapped sum of angles as one atan2 of the
  product of their vectors, atan2(sin u, cos u) as u;
- **guards**: a radicand clamped at 0 against rounding; every angle in (-pi, pi] (atan2 gives
  -pi for -0.0); a quotient by a distance that may be 0 divided by max(d, 1e-300), so that a
  clip around it decides (frame n at the base, 0/0); a direction from a point within 1e-150 m
  of the base taken as x0; a target angle more than two turns out taken back to its principal
  value first (:func:`principal`); frame 3 at the annulus' edges within rounding counted as in
  reach;
- **numerics**: the search of the slide's stroke and the solution set's intervals (roots of
  quadratics in d), one target or a batch in one pass, the joint limits checked, and the
  messages that say why a pose is out of reach.

Nothing here is a formula of the chapters: a change to the closed forms is made in
:mod:`robotlab.algorithms.ik`; ``tests/unit/test_ik_compiled.py`` checks that the kernels
compute those formulas (in exact arithmetic, to the last digit).
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache, cached_property

import numpy as np
import sympy as sp

from robotlab.core.codegen import Angle, Hypot, Kernel, Largest, Smallest, Where, Wrap, clip
from robotlab.core.errors import UnreachableError
from robotlab.core.exact import simplify_kinematic
from robotlab.core.validation import broadcast_numbers, plain_floats, plain_row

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


# --- from a readable formula to a kernel's steps ------------------------------------------------


class Program:
    """A kernel's steps (symbol = expression, in order) built from readable formulas:
    :meth:`define` rewrites each (:meth:`stable`) before it becomes a step, and the rewrites
    add the steps they need (a distance, a clipped value).

    >>> x, y = sp.symbols("x y")
    >>> r = sp.sqrt(x**2 + y**2)
    >>> program = Program()
    >>> program.stable_all([r, sp.sqrt(1 - r**2 / 4)])  # sqrt(1 - r^2/4) = sqrt((2 - r)(2 + r))/2
    [_r0, sqrt(Largest(_s0, 0))/2]
    >>> program.steps
    [(_r0, Hypot(x, y)), (_s0, -(_r0 - 2)*(_r0 + 2))]
    """

    def __init__(self, constants=()):
        self.steps: list[tuple[sp.Symbol, sp.Expr]] = []
        self.constants = set(constants)  # symbols that stand for numbers (the lengths)
        self._distances: dict[tuple, sp.Symbol] = {}
        self._named: dict[sp.Expr, sp.Symbol] = {}  # steps made by the rewrites

    def define(self, symbol: sp.Symbol, expression: sp.Expr) -> sp.Symbol:
        self.steps.append((symbol, self.stable(expression)))
        return symbol

    def include(self, formula: tuple[list, list], numbers: dict) -> list[sp.Expr]:
        """A formula rewritten once (:func:`shared_formula`): its steps joined to these, its
        values returned, with ``numbers`` (the arm's lengths) put in."""
        steps, values = formula
        self.steps += [(s, e.xreplace(numbers)) for s, e in steps]
        return [v.xreplace(numbers) for v in values]

    def stable(self, expression: sp.Expr) -> sp.Expr:
        """``expression`` rewritten for the kernels: the same function, evaluated anywhere."""
        expression = self._with_distances(sp.sympify(expression))  # sqrt(a^2 + b^2): a hypot
        expression = self._clips_as_steps(expression)  # each clip a step
        expression = expression.replace(_is_radical, _factored_radical)  # radicands: factors
        expression = self._guarded_directions(expression)  # (a, b) / r: x0 at the base
        expression = expression.replace(_divides_by_a_distance, _guarded_quotient)  # / max(d, .)
        expression = _angles(expression)  # the atan2s
        expression = expression.replace(lambda e: e.is_Add, self._factored_constants)
        expression = self._squares_as_sums(expression)  # r^2, where it is left, as a^2 + b^2
        return self._guards_of_steps(expression)

    def stable_all(self, expressions) -> list[sp.Expr]:
        """:meth:`stable` for expressions that go together: a distance any of them takes the
        square root of is known to all (r^2 where one writes x^2 + y^2)."""
        expressions = [sp.sympify(e) for e in expressions]
        for expression in expressions:
            self._find_distances(expression)
        return [self.stable(e) for e in expressions]

    # sqrt(a^2 + b^2): one step (a hypot, no overflow), and a^2 + b^2 its square everywhere
    def _find_distances(self, expression) -> None:
        for power in sorted(expression.atoms(sp.Pow), key=sp.default_sort_key):
            terms = power.base.args if power.base.is_Add and (2 * power.exp).is_odd else ()
            if len(terms) == 2 and all(t.is_Pow and t.exp == 2 for t in terms):
                a, b = (t.base for t in terms)
                key = tuple(sorted((a, b), key=sp.default_sort_key))
                if key not in self._distances:
                    self._distances[key] = sp.Dummy(f"r{len(self._distances)}", nonnegative=True)
                    self.steps.append((self._distances[key], Hypot(a, b)))

    def _with_distances(self, expression):
        self._find_distances(expression)
        for (a, b), r in self._distances.items():
            expression = expression.replace(
                lambda e, a=a, b=b: e.is_Pow and e.base == a**2 + b**2 and (2 * e.exp).is_odd,
                lambda e, r=r: r**(2 * e.exp))
            expression = expression.replace(lambda e: e.is_Add, lambda e, a=a, b=b, r=r:
                                            _sum_of_squares(e, a, b, r))
        return expression

    # r^2 where it is left, as a^2 + b^2 again: one rounding, not hypot's and the square's
    def _squares_as_sums(self, expression):
        squares = {r: a**2 + b**2 for (a, b), r in self._distances.items()}
        return expression.replace(
            lambda e: e.is_Pow and e.base in squares and e.exp.is_even and e.exp > 0,
            lambda e: squares[e.base]**(e.exp // 2))

    # the constants' part of a sum factored: L1^2 - L2^2 as (L1 - L2)(L1 + L2), exactly 0 for
    # equal links (r^2 + L1^2 - L2^2 added in that order loses r^2 below 1e-16 L1^2)
    def _factored_constants(self, add):
        constant = [t for t in add.args if t.free_symbols and t.free_symbols <= self.constants]
        if len(constant) < 2 or sp.Poly(sp.Add(*constant)).total_degree() < 2:
            return add  # (a linear part has nothing to factor)
        return sp.Add(*(set(add.args) - set(constant))) + sp.factor(sp.Add(*constant))

    # a clipped value (or any largest or smallest), a step of its own: the rules below see
    # a symbol, and it is evaluated once
    def _clips_as_steps(self, expression):
        if isinstance(expression, Largest | Smallest) and not all(
                a.is_Atom for a in expression.args):
            if expression not in self._named:
                self._named[expression] = sp.Dummy(f"clip{len(self._named)}")
                self.steps.append((self._named[expression],
                                   expression.func(*map(self.stable, expression.args))))
            return self._named[expression]
        if expression.is_Atom:
            return expression
        return expression.func(*map(self._clips_as_steps, expression.args))

    # the arguments of a guard (largest, smallest, an angle), steps of their own: the same
    # numbers, and sympy's checks of the guard (is an argument 0?) stay cheap on a symbol
    def _guards_of_steps(self, expression):
        if expression.is_Atom:
            return expression
        args = [self._guards_of_steps(a) for a in expression.args]
        if isinstance(expression, Largest | Smallest | Angle):
            args = [a if a.is_Atom else self._step(a) for a in args]
        return expression.func(*args)

    def _step(self, expression) -> sp.Symbol:
        if expression not in self._named:
            self._named[expression] = sp.Dummy(f"s{len(self._named)}")
            self.steps.append((self._named[expression], expression))
        return self._named[expression]

    # (a, b) / r, the direction of a point r = |(a, b)| from the base: x0 where r <= AT_BASE
    def _guarded_directions(self, expression):
        for (a, b), r in self._distances.items():
            lone = Where(r > AT_BASE, 0, 1)  # (then (a + 1, b) / (r + 1) = (1, 0) to 1e-150)

            def linear(factor, a=a, b=b) -> bool:
                try:
                    poly = sp.Poly(factor, a, b)
                except sp.PolynomialError:
                    return False
                return poly.is_homogeneous and poly.total_degree() == 1

            def is_direction(e, a=a, b=b, r=r):  # (a, b) / r turned, scaled
                if not (e.is_Mul and 1 / r in e.args):
                    return False
                holding = [f for f in e.args if f.has(a, b)]
                return len(holding) == 1 and linear(holding[0])

            def guarded(term, a=a, b=b, r=r, lone=lone):
                return sp.Mul(*[1 / (r + lone) if f == 1 / r
                                else f.xreplace({a: a + lone}) if f.has(a, b) else f
                                for f in term.args])

            expression = expression.replace(is_direction, guarded)
        return expression


def _sum_of_squares(add, a, b, r):
    """``add`` with each pair of terms c a^2 + c b^2 written c r^2."""
    terms = list(add.args)
    for term in add.args:
        c = term / a**2
        if not c.has(a) and term in terms and c * b**2 in terms:
            terms.remove(term)
            terms.remove(c * b**2)
            terms.append(c * r**2)
    return sp.Add(*terms)


def _is_radical(e) -> bool:
    return e.is_Pow and e.exp == sp.S.Half and not e.base.is_nonnegative


@cache
def _factored_radical(root):
    """sqrt(E) as sqrt(max(N, 0)) / sqrt(M) with N / M = E factored: the product of E's factors
    loses no digits where one of them is near 0 (E = 1 - k^2 near k = +-1), and rounding that
    takes it below 0 gives 0."""
    numerator, denominator = sp.factor(root.base).as_numer_denom()
    if not denominator.is_positive:
        numerator, denominator = root.base, sp.S.One
    return sp.sqrt(Largest(numerator, 0)) / sp.sqrt(denominator)


def _may_vanish(d) -> bool:
    """d >= 0 and possibly 0: a distance, a product of distances."""
    return not d.is_number and d.is_nonnegative and not d.is_positive


def _divides_by_a_distance(e) -> bool:
    return e.is_Mul and any(f.is_Pow and f.exp.is_negative and _may_vanish(f.base)
                            for f in e.args)


def _guarded_quotient(quotient):
    """n / d with d >= 0 that may be 0 (not a direction's) as n / max(d, TINY): where d = 0 a
    clip around it decides (+-1, or 0 for 0 / 0), and no division by zero is evaluated."""
    numerator, denominator = sp.fraction(sp.together(quotient))
    factors = sp.Mul.make_args(denominator)
    guarded = [(f.is_number and f.is_positive) or _may_vanish(f) for f in factors]
    divisor = sp.Mul(*[f for f, g in zip(factors, guarded, strict=True) if g])
    rest = sp.Mul(*[f for f, g in zip(factors, guarded, strict=True) if not g])
    return numerator / rest / Largest(divisor, TINY)


def _angles(expression):
    """The angles of ``expression`` for the kernels: atan2(sin u, cos u) is u; an atan2's
    arguments lose their common positive factor; a wrapped sum of angles is one atan2 of
    the product of their vectors; and every atan2 gives (-pi, pi] (:class:`Wrap`)."""
    expression = expression.replace(lambda e: isinstance(e, sp.atan2), _angle_of)
    expression = expression.replace(lambda e: isinstance(e, sp.atan2 | Angle), _scaled)
    expression = expression.replace(lambda e: isinstance(e, Wrap), _summed)
    expression = expression.replace(lambda e: isinstance(e, sp.atan2), Wrap)
    return expression.replace(lambda e: isinstance(e, Wrap) and isinstance(e.args[0], Wrap | Angle),
                              lambda e: e.args[0])


def _angle_of(angle):
    """atan2(sin u, cos u) as u (and of -sin u, -cos u as u + pi), else the atan2 itself: for
    use where whole turns do not matter (inside a wrap, a sine or a cosine).

    >>> u = sp.Symbol("u")
    >>> _angle_of(sp.atan2(-sp.sin(u), -sp.cos(u))), _angle_of(sp.atan2(u, 1))
    (u + pi, atan2(u, 1))
    """
    s, c = angle.args
    for sign, turn in ((1, 0), (-1, sp.pi)):
        cosine, sine = sign * c, sign * s
        if isinstance(cosine, sp.cos) and isinstance(sine, sp.sin) and cosine.args == sine.args:
            return cosine.args[0] + turn
    return angle


def _scaled(angle):
    """atan2(l s, l c) = atan2(s, c) for l > 0: the common positive denominators dropped."""
    (ns, ds), (nc, dc) = (sp.fraction(sp.together(v)) for v in angle.args)
    if not (ds.is_positive and dc.is_positive) or ds == dc == 1:
        return angle
    common = sp.lcm(ds, dc)
    return angle.func(ns * sp.cancel(common / ds), nc * sp.cancel(common / dc))


def _summed(wrapped):
    """A wrapped sum of angles +-atan2(y_i, x_i) as one angle: that of the product of the
    vectors (x_i +- i y_i), no trigonometry but one atan2 (0 where a vector is 0)."""
    terms = sp.Add.make_args(wrapped.args[0])
    signed = []
    for term in terms:
        sign, angle = (-1, -term) if term.could_extract_minus_sign() else (1, term)
        if not isinstance(angle, sp.atan2 | Angle):
            return wrapped
        signed.append((sign, *angle.args))
    if len(signed) < 2:
        return wrapped
    sign, im, re = signed[0]
    im = sign * im
    for sign, y, x in signed[1:]:
        re, im = re * x - im * sign * y, im * x + re * sign * y
    return Angle(im, re)


def simplified(expression: sp.Expr) -> sp.Expr:
    """A pose entry simplified (sums of angles, sin^2 + cos^2 = 1), as sympy cannot alone."""
    return simplify_kinematic(_pythagoras(simplify_kinematic(expression)))


def _pythagoras(expr: sp.Expr) -> sp.Expr:
    """sin(a)^2 written 1 - cos(a)^2, so that sin^2 + cos^2 cancels on expanding.

    >>> a = sp.Symbol("a")
    >>> simplify_kinematic(_pythagoras(3 * sp.sin(a)**2 + 3 * sp.cos(a)**2))
    3
    """
    return expr.replace(lambda e: e.is_Pow and e.exp == 2 and isinstance(e.base, sp.sin),
                        lambda e: 1 - sp.cos(e.base.args[0])**2)


# --- the kernels ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Derivation:
    """The readable formulas the kernels are compiled from (those of :mod:`robotlab.algorithms.ik`,
    which passes them): each takes sympy symbols and gives sympy expressions."""

    planar_links: Callable        # arm -> (L1, L2), or ValueError
    frame3_angles: Callable       # x, y, phi, branch, L1, L2 -> theta1, theta2, theta3, r
    wrist: Callable               # arm -> T_3,tool in the joints after frame 3
    frame3_from_tool: Callable    # arm, x, y, psi -> x3, y3, phi3
    frame_n_from_tool: Callable   # arm, x, y, psi -> xn, yn, cos psi_n, sin psi_n
    frame3_seen_from_n: Callable  # arm -> ax, ay
    policy: Callable              # L1, L2, xn, yn, cn, sn, ax, ay -> theta_n, x3, y3
    circle_offset: Callable       # xn, yn, cn, sn, ax, ay -> theta_n with frame 3 beyond frame n
    cos_turn: Callable            # r, D, rho -> the cosine putting frame 3 at r from the base
    radii_reaching: Callable      # D, r_low, r_high -> the rho whose circle meets the annulus


# The symbols the shared formulas are written in: frame 3 (x3, y3, phi3), frame n (xn, yn and the
# cosine and sine of its angle), frame 3 seen from frame n (ax, ay), the branch, the lengths.
NAMES = ("x3", "y3", "phi3", "xn", "yn", "cn", "sn", "ax", "ay", "branch")
AT = dict(zip(NAMES, sp.symbols(NAMES), strict=True))
FRAME_N = ["xn", "yn", "cn", "sn", "ax", "ay"]  # the policy's inputs
LENGTHS = sp.symbols("L1 L2", positive=True)


@cache
def shared_formula(derivation: Derivation, name: str) -> tuple[list, list]:
    """A formula of ``derivation`` that every arm shares, rewritten once (sympy's factoring
    takes most of a kernel's compile time): the steps it needs and its values, in the
    symbols of :data:`AT` and the lengths as symbols. ``name`` is "frame3" (theta1, theta2,
    theta3, r for frame 3 at x3, y3, phi3) or "policy" (theta_n, x3, y3)."""
    at, program = AT, Program(LENGTHS)
    if name == "frame3":
        values = derivation.frame3_angles(at["x3"], at["y3"], at["phi3"], at["branch"], *LENGTHS)
    else:
        values = derivation.policy(*LENGTHS, *(at[k] for k in FRAME_N))
    return program.steps, program.stable_all(values)


@cache
def frame3_kernel(derivation: Derivation) -> Kernel:
    """(x3, y3, phi3, branch, L1, L2) -> theta1, theta2, theta3, r: one kernel for every arm."""
    steps, values = shared_formula(derivation, "frame3")
    at = AT
    return Kernel([sp.Matrix([values])], [at["x3"], at["y3"], at["phi3"], at["branch"], *LENGTHS],
                  steps)


class ClosedForms:
    """The closed forms of one arm, compiled on first use (arms are immutable). Each kernel is
    a program of small steps (symbol = expression), so sympy never builds the whole tree; the
    shared formulas are compiled with the lengths L1, L2 as symbols (> 0), the arm's numbers
    put in."""

    def __init__(self, arm, derivation: Derivation):
        self.arm, self.derivation = arm, derivation
        self.L1, self.L2 = derivation.planar_links(arm)  # raises unless a planar RRR start
        self.outer, self.inner = self.L1 + self.L2, abs(self.L1 - self.L2)
        self.slack = BOUNDARY_TOL * self.outer
        self.x, self.y, self.psi = sp.symbols("x y psi")
        self.limits = [j.limits or (-math.inf, math.inf) for j in arm.dh.joints]
        self.middle = [float(np.mean(j.limits)) if j.limits else 0.0 for j in arm.dh.joints[3:-1]]
        self.numbers = dict(zip(LENGTHS, (sp.Float(self.L1), sp.Float(self.L2)), strict=True))

    @cached_property
    def frame3(self) -> Kernel:
        """:func:`frame3_kernel`, the same for every arm (given the lengths)."""
        return frame3_kernel(self.derivation)

    def _frame3(self, program: Program) -> list[sp.Expr]:
        """theta1, theta2, theta3, r for frame 3 at the steps x3, y3, phi3."""
        return program.include(shared_formula(self.derivation, "frame3"), self.numbers)

    @cached_property
    def frame3_of_tool(self) -> list[sp.Expr]:
        """x3, y3, phi3 of frame 3 for the tool at (x, y, psi) and the joints after frame 3."""
        wrist = self.derivation.wrist(self.arm)
        if not (wrist[2, :] == sp.Matrix([[0, 0, 1, 0]]) and wrist[0, 2] == wrist[1, 2] == 0):
            raise ValueError(f"{self.arm.name}: the joints after frame 3 take the tool out of the "
                             "XY plane; ik_tool solves planar arms only")
        x3, y3, phi3 = self.derivation.frame3_from_tool(self.arm, self.x, self.y, self.psi)
        return [simplified(x3), simplified(y3), phi3.replace(
            lambda e: isinstance(e, sp.atan2), lambda e: sp.atan2(*map(simplified, e.args)))]

    @cached_property
    def tool(self) -> Kernel:
        """(x, y, psi, joints after frame 3, branch) -> theta1..3, x3, y3, r3."""
        program = Program()
        for name, value in zip(("x3", "y3", "phi3"), self.frame3_of_tool, strict=True):
            program.define(AT[name], value)
        *angles, r = self._frame3(program)
        return Kernel([sp.Matrix([[*angles, AT["x3"], AT["y3"], r]])],
                      [self.x, self.y, self.psi, *self.arm.variables[3:], AT["branch"]],
                      program.steps)

    # --- the redundancy: the last joint swings frame 3 on a circle around frame n ------------
    @cached_property
    def _frame_n_entries(self) -> list[sp.Expr]:
        arm = self.arm
        if arm.n < 4 or arm.dh.kinds[-1] != "R":
            raise ValueError(f"{arm.name}: ik_tool_auto needs at least 4 joints, the last one "
                             "revolute")
        self.frame3_of_tool  # noqa: B018 - the planarity check
        return [simplified(v) for v in self.derivation.frame_n_from_tool(arm, self.x, self.y,
                                                                         self.psi)]

    def _frame_n(self, program: Program) -> sp.Expr:
        """Steps xn, yn, cn, sn of frame n for the tool pose; its distance D from the base."""
        for name, value in zip(FRAME_N[:4], self._frame_n_entries, strict=True):
            program.define(AT[name], value)
        return program.stable(sp.sqrt(AT["xn"]**2 + AT["yn"]**2))

    @cached_property
    def _seen_from_n_entries(self) -> list[sp.Expr]:
        return [simplify_kinematic(v) for v in self.derivation.frame3_seen_from_n(self.arm)]

    def _seen_from_n(self, program: Program) -> None:
        """Steps ax, ay: frame 3 seen from frame n at theta_n = 0, in the joints between."""
        for name, value in zip(("ax", "ay"), self._seen_from_n_entries, strict=True):
            program.define(AT[name], value)

    def _policy(self, program: Program) -> sp.Symbol:
        """Steps theta_n, x3, y3 of the policy, then phi3."""
        theta_n = self.arm.variables[-1]
        values = program.include(shared_formula(self.derivation, "policy"), self.numbers)
        program.steps += list(zip((theta_n, AT["x3"], AT["y3"]), values, strict=True))
        program.define(AT["phi3"], self.frame3_of_tool[2])
        return theta_n

    @cached_property
    def auto(self) -> Kernel:
        """(x, y, psi, joints between 3 and n, branch) -> theta1..3, theta_n, x3, y3, r3."""
        program = Program()
        self._frame_n(program)
        self._seen_from_n(program)
        theta_n = self._policy(program)
        *angles, r = self._frame3(program)
        return Kernel([sp.Matrix([[*angles, theta_n, AT["x3"], AT["y3"], r]])],
                      [self.x, self.y, self.psi, *self.arm.variables[3:-1], AT["branch"]],
                      program.steps)

    @cached_property
    def stroke(self):
        """(d, (A, B, C), (low, high)) if one limited prismatic joint lies between frame 3 and
        the last one, rho^2 = A d^2 + B d + C with A > 0; else None (nothing to search)."""
        arm = self.arm
        if arm.n != 5 or arm.dh.kinds[3] != "P" or arm.dh.joints[3].limits is None:
            return None
        d = arm.variables[3]
        ax, ay = self._seen_from_n_entries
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
        program = Program()
        D = self._frame_n(program)  # noqa: N806
        wanted = sp.Symbol("d_wanted")
        best = sp.sqrt(self.L1**2 + self.L2**2)
        bands = _band((A, B, C), low, high, *self.derivation.radii_reaching(D, best, best))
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
        program.steps.append((d, chosen))
        self._seen_from_n(program)
        theta_n = self._policy(program)
        *angles, r = self._frame3(program)
        return Kernel([sp.Matrix([[*angles, d, theta_n, AT["x3"], AT["y3"], r]])],
                      [self.x, self.y, self.psi, wanted, AT["branch"]], program.steps)

    @cached_property
    def intervals(self) -> Kernel:
        """(x, y, psi) -> the d intervals of the stroke where some theta_n reaches the pose:
        start, end, nonempty, start, end, nonempty."""
        _, quadratic, (low, high) = self.stroke
        program = Program()
        D = self._frame_n(program)  # noqa: N806
        band = _band(quadratic, low, high,
                     *self.derivation.radii_reaching(D, self.inner, self.outer))
        flags = [Where(ok, 1, 0) for *_, ok in band]
        return Kernel([sp.Matrix([[*band[0][:2], flags[0], *band[1][:2], flags[1]]])],
                      [self.x, self.y, self.psi], program.steps)

    @cached_property
    def arcs(self) -> Kernel:
        """(x, y, psi, joints between 3 and n) -> c, s_low, s_high, ok: theta_n = c -+ s with
        s_low <= s <= s_high puts frame 3 within the annulus (none unless ok = 1)."""
        program = Program()
        D = self._frame_n(program)  # noqa: N806
        self._seen_from_n(program)
        rho = program.stable(sp.sqrt(AT["ax"]**2 + AT["ay"]**2))
        k_out, k_in = (program.stable(self.derivation.cos_turn(r, D, rho))
                       for r in (self.outer, self.inner))
        across = D * rho > 0  # (else frame 3 circles the base at rho: every s, or none)
        s_low = Where(across, sp.acos(clip(k_out, -1, 1)), 0)
        s_high = Where(across, sp.acos(clip(k_in, -1, 1)), sp.pi)
        tangent = 1 + BOUNDARY_TOL  # a circle touching the annulus, to rounding, still counts
        inside = (self.inner <= rho) & (rho <= self.outer)
        ok = Where((across & (k_out >= -tangent) & (k_in <= tangent)) | (~across & inside), 1, 0)
        offset = program.stable(self.derivation.circle_offset(
            *(AT[k] for k in FRAME_N)))
        return Kernel([sp.Matrix([[offset, s_low, s_high, ok]])],
                      [self.x, self.y, self.psi, *self.arm.variables[3:-1]], program.steps)


def _band(quadratic, low, high, inside_low, inside_high):
    """Where in [low, high] is inside_low <= sqrt(A d^2 + B d + C) <= inside_high, for
    ``quadratic`` = (A, B, C) with A > 0: at most two intervals, as
    [(start, end, nonempty), (start, end, nonempty)] in sympy."""
    A, B, C = quadratic  # noqa: N806

    def roots(value):
        disc = (B / (2 * A))**2 - (C - value**2) / A  # (the discriminant over 4 A^2)
        half = sp.sqrt(Largest(disc, 0))
        return -B / (2 * A) - half, -B / (2 * A) + half, disc

    u1, u2, disc_high = roots(inside_high)  # sqrt(.) <= inside_high between u1 and u2
    v1, v2, _ = roots(inside_low)           # sqrt(.) >= inside_low outside (v1, v2)
    first = (Largest(low, u1), Smallest(high, v1))  # (v1 <= -B / 2A <= u2: u2 is no bound)
    second = (Largest(low, v2), Smallest(high, u2))  # (u1 <= -B / 2A <= v2)
    return [(*interval, (disc_high >= 0) & (interval[0] <= interval[1]))
            for interval in (first, second)]


CLOSED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()  # arm -> its ClosedForms


def closed_forms(arm, derivation: Derivation) -> ClosedForms:
    """The arm's compiled closed forms (made once an arm, kept in :data:`CLOSED`)."""
    closed = CLOSED.get(arm)
    if closed is None:
        closed = CLOSED[arm] = ClosedForms(arm, derivation)
    return closed


# --- solving: one target or a batch, the reach and the limits checked ---------------------------


def frame3(closed: ClosedForms, x, y, phi, branch: int) -> np.ndarray:
    """:func:`robotlab.algorithms.ik.ik_frame3` for the arm of ``closed``."""
    check_branch(branch)
    pose = plain_floats(x, y, phi)
    one = pose is not None
    if not one:
        pose = broadcast_numbers(**_split_targets(x, y, phi))
    pose[2] = principal(pose[2])
    theta1, theta2, theta3, r = _evaluate(closed.frame3,
                                          [*pose, float(branch), closed.L1, closed.L2], one)
    if _any(_outside(r, closed)):
        raise _unreachable(pose[0], pose[1], r, closed)
    return _result([theta1, theta2, theta3], one)


def frame3_branches_within_limits(closed: ClosedForms, x, y, phi) -> np.ndarray:
    """:func:`robotlab.algorithms.ik.frame3_branches_within_limits` for the arm of ``closed``."""
    x, y, phi = broadcast_numbers(x=x, y=y, phi=phi)
    phi = principal(phi)
    within = []
    for branch in (1, -1):
        *angles, r = _evaluate(closed.frame3, [x, y, phi, float(branch), closed.L1, closed.L2],
                               False)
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


def tool(closed: ClosedForms, x, y, psi, rest, branch: int, check_limits: bool) -> np.ndarray:
    """:func:`robotlab.algorithms.ik.ik_tool` for the arm of ``closed``."""
    arm, kernel = closed.arm, closed.tool
    check_branch(branch)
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


def tool_auto(closed: ClosedForms, x, y, psi, fixed, branch: int,
              check_limits: bool) -> np.ndarray:
    """:func:`robotlab.algorithms.ik.ik_tool_auto` for the arm of ``closed``."""
    arm = closed.arm
    closed.auto  # noqa: B018 - raises unless the arm has 4 joints or more, the last revolute
    check_branch(branch)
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


def _auto_one(closed: ClosedForms, inputs: list[float], search: bool,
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


def _auto_batch(closed: ClosedForms, inputs: list, search: bool,
                check_limits: bool) -> np.ndarray:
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


def solution_intervals(closed: ClosedForms, x, y, psi) -> tuple[list[float], list[tuple]]:
    """The pose (its angle principal) and the slide's intervals for which some theta_n
    reaches it (merged where they touch), for :func:`robotlab.algorithms.ik.tool_solutions`."""
    arm = closed.arm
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
    return pose, found


def theta_arcs(closed: ClosedForms, pose, d) -> list[tuple[float, float]]:
    """(start, width) of the theta_n ranges reaching ``pose`` with slide value d: one range,
    two mirror images, or none."""
    (d,) = plain_floats(d) or broadcast_numbers(d=d)
    offset, s_low, s_high, ok = closed.arcs.single(*pose, float(d))
    if not ok:
        return []
    if s_low <= 0.0 and s_high >= math.pi:
        return [(offset - math.pi, 2 * math.pi)]
    if s_low <= 0.0:  # the two mirror images meet at s = 0 ...
        return [(offset - s_high, 2 * s_high)]
    if s_high >= math.pi:  # ... or at s = pi
        return [(offset + s_low, 2 * (math.pi - s_low))]
    return [(offset - s_high, s_high - s_low), (offset + s_low, s_high - s_low)]


def snapped(intervals, stroke, reaches: Callable) -> tuple[tuple[float, float], ...]:
    """The intervals with an end that misses a stroke limit by rounding moved onto it. An end
    is a root of a quadratic in d; at a double root (the elbow stretched with the slide at its
    limit) it is known only to about sqrt(machine epsilon) times the lengths, ~1e-7, and the
    pose's own slide value fell just outside (q = (1.5, 0, pi, 0, 0): (1.9e-7, 5.0)). The limit
    is kept only where some theta_n reaches the pose there (``reaches(d)``)."""
    low, high = stroke
    near = 1e-6 * max(1.0, high - low)
    moved = []
    for start, end in intervals:
        if 0 < start - low <= near and reaches(low):
            start = low
        if 0 < high - end <= near and reaches(high):
            end = high
        moved.append((start, end))
    return tuple(moved)


def _evaluate(kernel: Kernel, columns, one: bool) -> list:
    """The kernel's outputs: floats for ``one`` target (``columns`` floats), else arrays."""
    if one:
        return kernel.single(*columns)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        out = kernel.columns(*columns)
    shape = np.broadcast_shapes(*(getattr(c, "shape", ()) for c in columns))
    return [v if getattr(v, "shape", None) == shape else np.broadcast_to(v, shape) for v in out]


def _outside(r, closed: ClosedForms):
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


def check_branch(branch) -> None:
    if branch not in (1, -1):
        raise ValueError(f"branch must be +1 or -1 (the sign of theta2), got {branch!r}")


# --- limits and messages -------------------------------------------------------------------------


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


def _unreachable(x, y, r, closed: ClosedForms, what: str = "target") -> UnreachableError:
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


def _out_of_reach(closed: ClosedForms, r3, searched: bool) -> UnreachableError:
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
