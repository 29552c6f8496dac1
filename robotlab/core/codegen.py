"""Numeric kernels generated from symbolic matrices: one formula, two evaluators.

A :class:`Kernel` turns a stack of sympy matrices in the joint variables (and, for an algorithm
in stages, a list of intermediate definitions) into fast numpy code: common subexpressions are
shared (``sympy.cse``), a 1-D input is evaluated with the
``math`` module (a few microseconds), and a batch of shape (..., n) is evaluated with numpy
operations over the whole batch at once (no Python loop over samples).

>>> import sympy as sp
>>> x = sp.Symbol("x")
>>> kernel = Kernel([sp.Matrix([[sp.cos(x), 2 * x]])], [x])
>>> kernel([0.0]).tolist()
[[[1.0, 0.0]]]
>>> kernel([[0.0], [1.0]]).shape
(2, 1, 1, 2)
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from functools import reduce

import numpy as np
import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.pycode import PythonCodePrinter

MATH_NAMES = {name: getattr(math, name) for name in dir(math) if not name.startswith("_")}


class MathPrinter(PythonCodePrinter):
    """Python's ``math`` code for the one-input evaluator, in the cheapest form CPython runs:
    ``math``'s functions by their bare names (:data:`MATH_NAMES`, no attribute lookup), pi
    and integers as floats (CPython specializes float-with-float arithmetic), squares as
    products (x*x costs a third of x**2)."""

    def _module_format(self, fqn, register=True):
        return fqn.removeprefix("math.") if fqn.startswith("math.") else super()._module_format(
            fqn, register)

    def _print_Pi(self, expr) -> str:  # noqa: N802
        return repr(math.pi)

    def _print_Integer(self, expr) -> str:  # noqa: N802 - float arithmetic is specialized
        return repr(float(expr))

    def _print_Pow(self, expr, rational=False):  # noqa: N802 - sympy's printer protocol
        if expr.exp == 2:
            base = self.parenthesize(expr.base, PRECEDENCE["Pow"], strict=False)
            return f"{base}*{base}"
        return super()._print_Pow(expr, rational=rational)


class BatchPrinter(NumPyPrinter):
    """numpy code for a batch; a conjunction (disjunction) as nested ``logical_and``
    (``logical_or``): numpy's ``reduce`` of a tuple first stacks its operands into a new array."""

    def _print_Pow(self, expr, rational=False):  # noqa: N802 - sympy's printer protocol
        if expr.exp == -1:  # (numpy's power by -1.0 takes twice a division's time)
            return f"1.0/{self.parenthesize(expr.base, PRECEDENCE['Pow'], strict=False)}"
        return super()._print_Pow(expr, rational=rational)

    def _print_And(self, expr) -> str:  # noqa: N802
        return reduce(lambda a, b: f"numpy.logical_and({a}, {b})", map(self._print, expr.args))

    def _print_Or(self, expr) -> str:  # noqa: N802
        return reduce(lambda a, b: f"numpy.logical_or({a}, {b})", map(self._print, expr.args))

    def _as_ordered_terms(self, expr, order=None):
        """A sum's numbers first (added to what follows as one operation), then its positive
        terms, then those it subtracts: 128 - a**2 - b, not -a**2 - b + 128 (one negation
        and one addition over the batch fewer)."""
        terms = super()._as_ordered_terms(expr, order=order)
        if not expr.is_Add:
            return terms
        return sorted(terms, key=lambda t: 0 if t.is_number else 1 + t.could_extract_minus_sign())


class Kernel:
    """Evaluate ``matrices`` (all of one shape) at joint values q.

    q of shape (n,) gives (K, r, c); q of shape (..., n) gives (..., K, r, c).
    ``kernel.single(*q)`` is the generated function itself: the entries for one input, row
    by row, as a list of floats (the fastest call, no array).
    """

    def __init__(self, matrices: Sequence[sp.Matrix], variables: Sequence[sp.Symbol],
                 steps: Sequence[tuple] = ()):
        shapes = {m.shape for m in matrices}
        if len(shapes) != 1:
            raise ValueError(f"a kernel's matrices must share one shape, got {sorted(shapes)}")
        (rows, cols), = shapes
        self.shape = (len(matrices), rows, cols)
        self.n = len(variables)
        inputs = sp.symbols(f"_q0:{self.n}") if self.n else ()
        rename = dict(zip(variables, inputs, strict=True))
        # Steps (symbol = expression, in order) keep each expression small: an algorithm in
        # stages compiles without sympy ever building (or simplifying) the whole tree. Common
        # subexpressions are shared across all steps and outputs.
        known, defined, expressions = set(inputs), [], []
        for symbol, expression in steps:
            # A step defines one symbol, or several at once (a tuple).
            group = isinstance(symbol, tuple)
            symbols, values = (symbol, expression) if group else ((symbol,), (expression,))
            values = [sp.sympify(e).xreplace(rename) for e in values]
            _check_known(set().union(*(e.free_symbols for e in values)), known)
            for s in symbols:
                rename[s] = sp.Symbol(f"_s{len(known) - len(inputs)}")
                known |= {rename[s]}
                defined.append(rename[s])
            expressions += values
        entries = [e.xreplace(rename) for m in matrices for e in m]
        _check_known(set().union(*(e.free_symbols for e in entries)), known)
        shared, reduced = sp.cse([*expressions, *entries], symbols=sp.numbered_symbols("_t"))
        program = _in_order(shared, list(zip(defined, reduced, strict=False)), set(inputs))
        program, reduced = _without_aliases(program, reduced[len(defined):])
        self.single = _compile(_source(inputs, program, reduced, MathPrinter()),
                                MATH_NAMES)
        self._program = inputs, program, reduced

    @functools.cached_property
    def _batch(self):
        """The numpy evaluator, compiled on the first batch (many kernels only see one input)."""
        inputs, program, reduced = self._program
        program, reduced = _from_half_tangents(program, reduced)
        return _compile(_source(inputs, program, reduced, BatchPrinter()),
                        {"numpy": np, "functools": functools, "wrap_batch": wrap_batch,
                         "up_to_pi": up_to_pi})

    def inline(self, inputs: Sequence[str], outputs: Sequence[str], indent: str) -> list[str]:
        """The one-input evaluator as lines of Python to paste into generated code: the inputs
        are the named variables, the entries are assigned to ``outputs`` (for an algorithm
        whose loop is generated too, with no call per step)."""
        names, program, reduced = self._program
        rename = {s: sp.Symbol(v) for s, v in zip(names, inputs, strict=True)}
        printer = MathPrinter()
        lines = [f"{indent}{s} = {printer.doprint(e.xreplace(rename))}" for s, e in program]
        return lines + [f"{indent}{v} = {printer.doprint(e.xreplace(rename))}"
                        for v, e in zip(outputs, reduced, strict=True)]

    def columns(self, *values) -> list:
        """The entries for a batch given as one array (or number) per input, broadcasting
        together: one array per entry, row by row (an entry that depends on numbers only may
        stay a number). Inputs shared by the whole batch cost nothing per sample."""
        return self._batch(*values)

    def __call__(self, q) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.ndim == 1:
            return np.array(self.single(*q.tolist()), dtype=float).reshape(self.shape)
        out = np.empty(q.shape[:-1] + self.shape)
        flat = out.reshape(*q.shape[:-1], -1)
        for k, value in enumerate(self._batch(*(q[..., i] for i in range(self.n)))):
            flat[..., k] = value
        return out


class Wrap(sp.Function):
    """An angle wrapped to (-pi, pi], as pi - ((pi - a) mod 2 pi), a result of -pi (the mod
    rounded up to 2 pi, for a a hair above pi) made +pi: no branch on the input, so one
    formula serves one target and a batch. Printed for Python's ``math`` and for numpy; of
    an atan2, atan2 itself (in [-pi, pi] already; two to five times cheaper than the wrap)."""

    @classmethod
    def eval(cls, angle):
        if angle.is_number:
            return sp.pi - sp.Mod(sp.pi - angle, 2 * sp.pi)
        return None

    def _pythoncode(self, printer) -> str:
        if isinstance(self.args[0], sp.atan2):
            return _atan2_code(*self.args[0].args, printer)
        pi, tau = printer._print(sp.pi), printer._print(2 * sp.pi)
        return _up_to_pi_code(f"{pi} - ({pi} - ({printer._print(self.args[0])})) % ({tau})",
                              printer)

    def _numpycode(self, printer) -> str:
        if isinstance(self.args[0], sp.atan2):
            return _atan2_code(*self.args[0].args, printer)
        if isinstance(printer, BatchPrinter):
            return f"wrap_batch({printer._print(self.args[0])})"
        return _up_to_pi_code(f"numpy.pi - numpy.mod(numpy.pi - ({printer._print(self.args[0])}),"
                              " 2*numpy.pi)", printer)


class Angle(sp.Function):
    """atan2(y, x) in (-pi, pi], and 0 where x = y = 0 (of either sign): the atan2 of
    (y + 0.0, x + 0.0), since adding 0.0 turns -0.0 into +0.0 and changes nothing else. A
    guard against the origin at the cost of two additions.

    >>> Kernel([sp.Matrix([[Angle(*sp.symbols("y x"))]])], sp.symbols("y x")).single(-0.0, -0.0)
    [0.0]
    """

    @classmethod
    def eval(cls, y, x):
        if y.is_zero and x.is_zero:
            return sp.S.Zero
        return sp.atan2(y, x) if y.is_number and x.is_number else None

    def _pythoncode(self, printer) -> str:
        return _atan2_code(*self.args, printer, plus_zero=True)

    def _numpycode(self, printer) -> str:
        return _atan2_code(*self.args, printer, plus_zero=True)


def _atan2_code(y, x, printer, plus_zero: bool = False) -> str:
    """atan2 with its -pi made +pi (atan2 gives -pi for y = -0.0 or a y < 0 within rounding
    of the negative x axis)."""
    y, x = (printer._print(v) + (" + 0.0" if plus_zero else "") for v in (y, x))
    function = "numpy.arctan2" if isinstance(printer, NumPyPrinter) else "math.atan2"
    return _up_to_pi_code(f"{printer._module_format(function)}({y}, {x})", printer)


def _up_to_pi_code(code: str, printer) -> str:
    """``code``, an angle in [-pi, pi], with -pi made +pi: for one input Python's conditional
    expression (on a name bound by :=, used at once, so nested uses cannot clash), for a
    batch :func:`up_to_pi`, for any other numpy printer (sympy's lambdify) an expression that
    needs no name of ours."""
    if isinstance(printer, BatchPrinter):
        return f"up_to_pi({code})"
    if isinstance(printer, NumPyPrinter):
        return f"(lambda a: numpy.where(a == -numpy.pi, numpy.pi, a))({code})"
    pi = printer._print(sp.pi)
    return f"({pi} if (_angle := {code}) == -{pi} else _angle)"


def up_to_pi(angle):
    """Angles in [-pi, pi] with -pi made +pi, in place for an array (a third of a where's
    time).

    >>> up_to_pi(np.arctan2(np.array([-0.0, -1e-300]), -1.0)).tolist()
    [3.141592653589793, 3.141592653589793]
    """
    if np.ndim(angle):
        np.copyto(angle, np.pi, where=angle == -np.pi)
        return angle
    return np.float64(np.pi) if angle == -np.pi else angle


def wrap_batch(angle: np.ndarray) -> np.ndarray:
    """:class:`Wrap` over a batch: pi - ((pi - a) mod 2 pi), the mod as C's fmod made
    non-negative (the same numbers as numpy.mod, in two thirds of its time), -pi made +pi.

    >>> wrap_batch(np.array([np.pi, -np.pi, 4.0, np.nextafter(np.pi, 4)])).round(6).tolist()
    [3.141593, 3.141593, -2.283185, 3.141593]
    """
    rest = np.fmod(np.pi - angle, 2 * np.pi)
    return up_to_pi(np.pi - np.where(rest < 0, rest + 2 * np.pi, rest))


class Where(sp.Function):
    """``a`` where ``condition`` holds, else ``b``; left unevaluated (sympy's Piecewise
    simplifies its conditions at every rebuild). Python's conditional expression for one
    target, ``numpy.where`` for a batch."""

    @classmethod
    def eval(cls, condition, a, b):
        return a if condition is sp.true else b if condition is sp.false else None

    def _pythoncode(self, printer) -> str:
        condition, a, b = (printer._print(v) for v in self.args)
        return f"(({a}) if ({condition}) else ({b}))"

    def _numpycode(self, printer) -> str:
        condition, a, b = (printer._print(v) for v in self.args)
        return f"numpy.where({condition}, {a}, {b})"


class _Extreme(sp.Function):
    """The largest or smallest argument, unevaluated (sympy's Max and Min search for zeros at
    every rebuild): Python's max/min, numpy's maximum/minimum."""

    evaluated, python, numpy = sp.Max, "max", "numpy.maximum"

    @classmethod
    def eval(cls, *args):
        return cls.evaluated(*args) if all(a.is_number for a in args) else None

    def _pythoncode(self, printer) -> str:
        return f"{self.python}({', '.join(printer._print(v) for v in self.args)})"

    def _numpycode(self, printer) -> str:
        return reduce(lambda a, b: f"{self.numpy}({a}, {b})", map(printer._print, self.args))


class Largest(_Extreme):
    """The largest argument; Largest(a, 0) is a where a is known to be nonnegative.

    >>> Largest(Hypot(sp.Symbol("x"), sp.Symbol("y"))**2, 0)
    Hypot(x, y)**2
    """

    @classmethod
    def eval(cls, *args):
        if len(args) == 2:
            for zero, other in (args, args[::-1]):
                if zero.is_zero and other.is_nonnegative:
                    return other
        return super().eval(*args)

    def _eval_is_nonnegative(self):
        return True if any(a.is_nonnegative for a in self.args) else None


class Smallest(_Extreme):
    """The smallest argument."""

    evaluated, python, numpy = sp.Min, "min", "numpy.minimum"


class Hypot(sp.Function):
    """sqrt(x^2 + y^2), nonnegative: ``math.hypot`` for one input (no overflow, no lost
    digits); for a batch of symbols numpy.sqrt(x*x + y*y) (a third of numpy.hypot's time;
    within an ulp or two of it, and infinite only beyond 1e154)."""

    is_nonnegative = True

    @classmethod
    def eval(cls, x, y):
        return sp.sqrt(x**2 + y**2) if x.is_number and y.is_number else None

    def _pythoncode(self, printer) -> str:
        hypot = printer._module_format("math.hypot")
        return f"{hypot}({', '.join(map(printer._print, self.args))})"

    def _numpycode(self, printer) -> str:
        x, y = (printer._print(v) for v in self.args)
        if all(v.is_Symbol for v in self.args):
            return f"numpy.sqrt({x}*{x} + {y}*{y})"
        return f"numpy.hypot({x}, {y})"


def clip(value, low, high):
    """value limited to [low, high], unevaluated."""
    return Smallest(Largest(value, low), high)


def ldl_solve(A: sp.Matrix, b: Sequence[sp.Expr]) -> tuple[list, list[sp.Symbol]]:  # noqa: N803
    """Steps (symbol = expression) solving A x = b for a symmetric m x m ``A`` by its
    factorization A = L D L^T (L unit lower triangular, D diagonal, no pivoting), unrolled (no
    loop, no array at run time); and the symbols of x. As LAPACK's LU, it stops only at an
    exactly zero pivot: for one input, with ZeroDivisionError.

    >>> a, b = sp.symbols("a b")
    >>> steps, x = ldl_solve(sp.Matrix([[4, 2], [2, 5]]), [a, b])
    >>> Kernel([sp.Matrix([x])], [a, b], steps).single(6.0, 7.0)
    [1.0, 1.0]
    """
    m = A.shape[0]
    steps: list[tuple[sp.Symbol, sp.Expr]] = []
    L: dict[tuple[int, int], sp.Symbol] = {}  # noqa: N806
    E: dict[tuple[int, int], sp.Symbol] = {}  # L_ij d_j  # noqa: N806
    inverse = []
    for j in range(m):
        pivot = sp.Dummy(f"d{j}")
        steps.append((pivot, A[j, j] - sum(E[j, k] * L[j, k] for k in range(j))))
        inverse.append(sp.Dummy(f"inv{j}"))
        steps.append((inverse[j], 1 / pivot))
        for i in range(j + 1, m):
            E[i, j], L[i, j] = sp.Dummy(f"E{i}{j}"), sp.Dummy(f"L{i}{j}")
            steps += [(E[i, j], A[i, j] - sum(E[i, k] * L[j, k] for k in range(j))),
                      (L[i, j], E[i, j] * inverse[j])]
    z = []
    for i in range(m):  # L z = b
        z.append(sp.Dummy(f"z{i}"))
        steps.append((z[i], b[i] - sum(L[i, k] * z[k] for k in range(i))))
    x: list[sp.Symbol] = [None] * m
    for i in reversed(range(m)):  # D L^T x = z
        x[i] = sp.Dummy(f"x{i}")
        steps.append((x[i], z[i] * inverse[i] - sum(L[k, i] * x[k] for k in range(i + 1, m))))
    return steps, x


def _in_order(shared, steps, known) -> list:
    """The steps in their order, each shared subexpression placed as soon as what it uses is
    defined (cse lists them in an order where each uses only those before it)."""
    program, pending = [], [(s, e, e.free_symbols) for s, e in shared]

    def place():
        nonlocal pending
        waiting = []
        for s, e, uses in pending:
            if uses <= known:
                program.append((s, e))
                known.add(s)
            else:
                waiting.append((s, e, uses))
        pending = waiting

    place()
    for symbol, expression in steps:
        place()
        program.append((symbol, expression))
        known.add(symbol)
    place()
    if pending:
        raise AssertionError(f"cannot order the kernel's subexpressions: {pending[:3]}")
    return program


def _without_aliases(program, outputs):
    """The program without its assignments of one symbol to another (a step that is only a
    shared subexpression): later uses read the original."""
    alias, kept = {}, []
    for symbol, expression in program:
        expression = expression.xreplace(alias)
        if expression.is_Symbol:
            alias[symbol] = expression
        else:
            kept.append((symbol, expression))
    return kept, [e.xreplace(alias) for e in outputs]


def _from_half_tangents(program, outputs):
    """The program with each sine and cosine of one argument, where it needs both, taken from
    one tangent of the half angle: t = tan(a / 2), cos a = (1 - t^2) / (1 + t^2),
    sin a = 2 t / (1 + t^2), within 2.2e-16 of numpy's sin and cos (absolute: a cosine near
    +-pi/2 keeps its absolute, not its relative accuracy; lengths times them make positions).
    For a batch: numpy's tan is vectorized, a third of the time of its sin or of its cos.
    (|t| stays below ~1e19 for every double, as no double is an odd multiple of pi/2.)"""
    expressions = [e for _, e in program] + list(outputs)
    found = set().union(*(e.atoms(sp.sin, sp.cos) for e in expressions))
    pairs = [f.args[0] for f in found if isinstance(f, sp.cos) and sp.sin(f.args[0]) in found]
    for k, angle in enumerate(sorted(pairs, key=sp.default_sort_key)):
        t, tt, h, c, s = sp.symbols(f"_tan{k} _tan{k}_2 _den{k} _cos{k} _sin{k}")
        steps = [(t, sp.tan(angle / 2)), (tt, t * t), (h, 1 / (1 + tt)), (c, (1 - tt) * h),
                 (s, 2 * t * h)]
        uses = {sp.sin(angle): s, sp.cos(angle): c}
        first = next((i for i, (_, e) in enumerate(program) if e.has(*uses)), len(program))
        program = program[:first] + steps + [(v, e.xreplace(uses)) for v, e in program[first:]]
        outputs = [e.xreplace(uses) for e in outputs]
    return _without_aliases(program, outputs)


def _check_known(symbols, known) -> None:
    stray = set(symbols) - set(known)
    if stray:
        raise ValueError(f"cannot compile: symbols {sorted(map(str, stray))} have no numeric value")


def _source(inputs, shared, reduced, printer) -> str:
    lines = [f"def kernel({', '.join(map(str, inputs))}):"]
    lines += [f"    {s} = {printer.doprint(e)}" for s, e in shared]
    lines.append(f"    return [{', '.join(printer.doprint(e) for e in reduced)}]")
    return "\n".join(lines)


def _compile(source: str, namespace: dict):
    scope = dict(namespace)
    exec(compile(source, "<robotlab kernel>", "exec"), scope)
    return scope["kernel"]
