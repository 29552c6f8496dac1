"""The course's one printer for symbolic results: the textbook shorthand (c1, s12, c123) and
matrices that never run wider than the page.

Every chapter shows sympy results through :func:`show` (one expression or an equation),
:func:`matrix` (a matrix, entry by entry when it is too wide for one line) and
:class:`Derivation` (a chain of equalities, one step a line). All three render as LaTeX in
JupyterLab and in the book, and as short plain text elsewhere.

>>> import sympy as sp
>>> t1, t2 = sp.symbols("theta1 theta2")
>>> print(latex(8 * sp.cos(t1) + 8 * sp.cos(t1 + t2)))
8 c_{1} + 8 c_{12}
>>> show(sp.Symbol("x"), 8 * sp.cos(t1) + 8 * sp.cos(t1 + t2))
x = 8 c1 + 8 c12
"""

from __future__ import annotations

import html
import re
from collections.abc import Iterable, Sequence

import numpy as np
import sympy as sp

# A matrix is printed as one bmatrix when its widest row, counted in plain-text characters of
# the shorthand, fits this budget; otherwise entry by entry.
ROW_BUDGET = 60
# A sum longer than this (plain-text characters) is broken over several lines.
LINE_BUDGET = 64

_INDEX = re.compile(r"^([A-Za-z]+)_?\{?(\d+)\}?$")
# Force and moment components named like f6x, n4y: typeset f_{6x}, n_{4y}.
_COMPONENT = re.compile(r"^([fn])(\d)([xyz])$")


def _index(symbol: sp.Symbol) -> str | None:
    """The joint index of a symbol named like theta1 / q_2 / theta_{3}; None otherwise."""
    match = _INDEX.match(symbol.name)
    return match.group(2) if match else None


def _angle_indices(argument) -> str | None:
    """'123' for theta1 + theta2 + theta3 (each with coefficient 1, one digit each)."""
    terms = sp.Add.make_args(sp.expand(argument))
    if not all(isinstance(t, sp.Symbol) for t in terms):
        return None
    indices = [_index(t) for t in terms]
    if None in indices or any(len(i) != 1 for i in indices):
        return None
    return "".join(sorted(indices))


def shorthand(expr):
    """``expr`` with every sin/cos of a sum of joint angles replaced by a symbol ``s12``/``c12``.

    >>> t1, t2, t3 = sp.symbols("theta1 theta2 theta3")
    >>> shorthand(sp.sin(t1 + t2 + t3) - sp.cos(t1))
    -c1 + s123
    """
    expr = sp.sympify(expr)
    replacements = _shorthand_symbols(expr)
    return expr.xreplace(replacements) if replacements else expr


def _shorthand_symbols(expr) -> dict:
    """{sin/cos call: its shorthand symbol} for every call in ``expr`` that has one."""
    replacements = {}
    for function, letter in ((sp.cos, "c"), (sp.sin, "s")):
        for call in expr.atoms(function):
            indices = _angle_indices(call.args[0])
            if indices:
                replacements[call] = sp.Symbol(f"{letter}{indices}")
    return replacements


def _short_latex(name: str) -> str:
    """c123 -> c_{123} (the shorthand symbols' LaTeX)."""
    return f"{name[0]}_{{{name[1:]}}}"


def latex(expr) -> str:
    """LaTeX of ``expr`` in the course notation (shorthand, subscripted joint names)."""
    short = shorthand(expr)
    names = {s: _short_latex(s.name) for s in short.free_symbols
             if re.fullmatch(r"[cs]\d+", s.name)}
    names.update({s: _COMPONENT.sub(r"\1_{\2\3}", s.name) for s in short.free_symbols
                  if _COMPONENT.match(s.name)})
    return sp.latex(short, symbol_names=names)


def latex_lines(expr, budget: int = LINE_BUDGET) -> list[str]:
    """The LaTeX of ``expr`` in pieces of at most about ``budget`` plain-text characters, cut
    between the terms of a sum (each piece after the first starts with its + or -).

    >>> x, y = sp.symbols("x y")
    >>> latex_lines(x + y, budget=3)
    ['x', '+ y']
    """
    short = shorthand(expr)
    if len(text(short)) <= budget or not isinstance(short, sp.Add):
        return [latex(short)]
    pieces, width = [], budget + 1
    for k, term in enumerate(short.as_ordered_terms()):
        tex = latex(term)
        signed = tex if k == 0 else (f"- {tex[1:].lstrip()}" if tex.startswith("-")
                                     else f"+ {tex}")
        size = len(text(term)) + 3
        if pieces and width + size <= budget:
            pieces[-1] += " " + signed
            width += size
        else:
            pieces.append(signed)
            width = size
    return pieces


def _aligned(lhs_tex: str, expr) -> str:
    """``lhs = expr`` as aligned lines when ``expr`` is too long for one."""
    lines = latex_lines(expr)
    if len(lines) == 1:
        return f"{lhs_tex} = {lines[0]}"
    body = r" \\ &\quad ".join(lines)
    return rf"\begin{{aligned}} {lhs_tex} &= {body} \end{{aligned}}"


def text(expr) -> str:
    """Plain text of ``expr`` in the course notation: ``8 c1 + 8 c12``."""
    return sp.sstr(shorthand(expr)).replace("**", "^").replace("*", " ")


def _label(name) -> tuple[str, str]:
    r"""(LaTeX, text) of a side given as a string of LaTeX, a sympy expression or a number.

    >>> _label(r"{}^0_{\mathrm{tool}}T\,(q)")[1]
    '^0_toolT (q)'
    """
    if isinstance(name, str):
        plain = re.sub(r"\\(mathrm|text|operatorname)\b", "", name)
        plain = re.sub(r"\\[,;: ]|\\q?quad\b", " ", plain)
        return name, re.sub(r"[\\{}]", "", plain)
    return latex(name), text(name)


class Display:
    """Something shown as LaTeX in a notebook and as plain text in a console or a test."""

    def __init__(self, tex: str, plain: str):
        self.tex, self.plain = tex, plain

    def _repr_latex_(self) -> str:
        return f"$\\displaystyle {self.tex}$"

    def __repr__(self) -> str:
        return self.plain


def show(lhs, rhs=None) -> Display:
    """One expression, or the equation ``lhs = rhs``, in the course notation.

    ``lhs`` may be LaTeX (a string) or a sympy expression."""
    if rhs is None:
        return Display(latex(lhs), text(lhs))
    tex, plain = _label(lhs)
    return Display(_aligned(tex, rhs), f"{plain} = {text(rhs)}")


def numeric(values, digits: int = 4):
    """A sympy matrix of numbers as the course prints them: whole numbers exact, others with
    ``digits`` decimals (MATLAB's ``format short``), float noise and -0 gone.

    >>> numeric([[1.0, -2e-17], [0.5, 7.423612]])
    Matrix([
    [  1,      0],
    [0.5, 7.4236]])
    """
    def number(x: float):
        if abs(x - round(x)) < 10.0 ** -(digits + 6):
            return sp.Integer(round(x))
        written = f"{x:.{digits}f}".rstrip("0")
        return sp.Float(written, len(written.lstrip("-").replace(".", "").lstrip("0")) or 1)

    return sp.Matrix(np.asarray(values, dtype=float)).applyfunc(lambda e: number(float(e)))


def _width(entries: Iterable) -> int:
    return sum(len(text(e)) + 2 for e in entries)


def matrix(name, M, entry: str | None = None) -> Display:  # noqa: N803
    """The matrix ``M`` as ``name = [...]``. When a row would be wider than
    :data:`ROW_BUDGET` characters, its long entries are named (``entry`` with the row and
    column, by default the name's first capital in lower case: ``t_{14}``; for a 3-vector
    ``entry`` with x, y or z: ``entry="n3"`` names ``n_{3z}``) and written out one a line
    below the matrix. Numbers from numpy: ``matrix(name, numeric(M))``.

    >>> t1 = sp.Symbol("theta1")
    >>> matrix("R", sp.Matrix([[sp.cos(t1), -sp.sin(t1)], [sp.sin(t1), sp.cos(t1)]]))
    R = [[c1, -s1], [s1, c1]]
    >>> x = sp.Symbol("x")
    >>> matrix("T", sp.Matrix([[1, sp.expand((x + 1) ** 7)]]))
    T = [[1, t12]]
      t12 = x^7 + 7 x^6 + 21 x^5 + 35 x^4 + 35 x^3 + 21 x^2 + 7 x + 1
    """
    M = sp.Matrix(M)  # noqa: N806
    tex, plain = _label(name)
    capitals = re.findall(r"[A-Z]", plain) or re.findall(r"[A-Za-z]", plain) or ["m"]
    letter = entry or capitals[0].lower()
    shown, named = sp.Matrix(M), []
    vector = M.shape == (3, 1)  # a force or moment: entries named x, y, z (n1x, n1y, ...)
    if max(_width(M.row(i)) for i in range(M.rows)) > ROW_BUDGET:
        longest = ROW_BUDGET // M.cols
        for i in range(M.rows):
            for j in range(M.cols):
                if len(text(M[i, j])) > longest:
                    symbol = sp.Symbol(f"{letter}{'xyz'[i] if vector else f'{i + 1}{j + 1}'}")
                    shown[i, j] = symbol
                    named.append((symbol, M[i, j]))
    names = {s: _COMPONENT.sub(r"\1_{\2\3}", s.name) if _COMPONENT.match(s.name)
             else f"{letter}_{{{s.name[len(letter):]}}}" for s, _ in named}

    def tex_of(e):
        return names[e] if e in names else latex(e)

    body = r" \\ ".join(" & ".join(tex_of(e) for e in shown.row(i)) for i in range(M.rows))
    rows = ", ".join("[" + ", ".join(text(e) for e in shown.row(i)) + "]"
                     for i in range(M.rows))
    tex_out = rf"{tex} = \begin{{bmatrix}} {body} \end{{bmatrix}}"
    plain_out = [f"{plain} = [{rows}]"]
    if named:
        lines = r" \\ ".join(_aligned(names[s], e).removeprefix(r"\begin{aligned} ")
                              .removesuffix(r" \end{aligned}") if len(latex_lines(e)) > 1
                              else f"{names[s]} &= {latex(e)}" for s, e in named)
        tex_out = (rf"\begin{{gathered}} {tex_out} \\ \text{{where}} \\ "
                   rf"\begin{{aligned}} {lines} \end{{aligned}} \end{{gathered}}")
        plain_out += [f"  {s.name} = {text(e)}" for s, e in named]
    return Display(tex_out, "\n".join(plain_out))


def system(equations: Sequence[Sequence[object]]) -> Display:
    """Several equations aligned at their first equals sign, one a line (a set of conditions,
    or what solving them gives). Each equation is a sequence of sides, ``(lhs, rhs)`` or a
    chain ``(lhs, middle, rhs)``; a side is LaTeX (a string), sympy or a number. A long last
    side is broken over several lines.

    >>> a0, a1, T = sp.symbols("a_0 a_1 T")
    >>> system([("q(0)", a0, 1), ("q(T)", a0 + a1 * T, 2)])
    q(0) = a_0 = 1
    q(T) = T a_1 + a_0 = 2
    """
    if not equations or any(len(sides) < 2 for sides in equations):
        raise ValueError("a system needs at least one equation, each of two or more sides")
    rows, plain = [], []
    for sides in equations:
        labels = [_label(side) for side in sides]
        last = sides[-1]
        pieces = [labels[-1][0]] if isinstance(last, str) else latex_lines(last)
        head = f"{labels[0][0]} &= " + "".join(f"{tex} = " for tex, _ in labels[1:-1])
        rows.append(r" \\ &\quad ".join([head + pieces[0], *pieces[1:]]))
        plain.append(" = ".join(label for _, label in labels))
    return Display(r"\begin{aligned} " + r" \\ ".join(rows) + r" \end{aligned}",
                   "\n".join(plain))


def beside(*shown: Display | Derivation) -> Display:
    """Several displays on one line (LaTeX) with a gap between them, e.g. the report's matrix
    and the corrected one; one below the other as plain text.

    >>> beside(show("a", sp.Integer(1)), show("b", sp.Integer(2)))
    a = 1
    b = 2
    """
    if not shown:
        raise ValueError("beside needs at least one display")
    return Display(r" \qquad ".join(d.tex for d in shown), "\n".join(d.plain for d in shown))


def below(*shown: Display | Derivation) -> Display:
    r"""Several displays one below the other, centred: for what :func:`beside` would make
    wider than the page.

    >>> print(below(show("a", sp.Integer(1)), show("b", sp.Integer(2))).tex)
    \begin{gathered} a = 1 \\[1ex] b = 2 \end{gathered}
    """
    if not shown:
        raise ValueError("below needs at least one display")
    tex = r" \\[1ex] ".join(d.tex for d in shown)
    return Display(rf"\begin{{gathered}} {tex} \end{{gathered}}",
                   "\n".join(d.plain for d in shown))


class Derivation:
    """A chain of equalities typeset one step a line, each with an optional reason.

    >>> x = sp.Symbol("x")
    >>> Derivation("y", [(x**2 - 1, ""), ((x - 1) * (x + 1), "difference of squares")])
    y = x^2 - 1
      = (x - 1) (x + 1)    (difference of squares)
    """

    def __init__(self, lhs, steps: Sequence[tuple[object, str]]):
        if not steps:
            raise ValueError("a derivation needs at least one step")
        self.lhs, self.steps = _label(lhs), list(steps)

    @property
    def tex(self) -> str:
        """The LaTeX of the chain (an aligned block, no math delimiters)."""
        tex = self.lhs[0]
        lines = []
        for k, (expr, why) in enumerate(self.steps):
            body = expr if isinstance(expr, str) else latex(expr)
            note = rf" && \text{{({why})}}" if why else ""
            lines.append(f"{tex if k == 0 else ''} &= {body}{note}")
        return r"\begin{aligned} " + r" \\ ".join(lines) + r" \end{aligned}"

    @property
    def plain(self) -> str:
        """The chain as plain text, one step a line."""
        plain = self.lhs[1]
        out = []
        for k, (expr, why) in enumerate(self.steps):
            body = expr if isinstance(expr, str) else text(expr)
            start = f"{plain} = " if k == 0 else " " * len(plain) + " = "
            out.append(start + body + (f"    ({why})" if why else ""))
        return "\n".join(out)

    def _repr_latex_(self) -> str:
        return rf"$\displaystyle {self.tex}$"

    def __repr__(self) -> str:
        return self.plain


def worked(lhs, expr, values, digits: int = 4) -> Derivation:
    """``lhs = expr`` worked out with numbers: the expression in the course notation, each of
    its terms evaluated at ``values`` ({symbol: number}, angles in radians), and their sum.

    >>> t1, d = sp.symbols("theta1 d")
    >>> worked("x", 8 * sp.cos(t1) - d, {t1: 0.0, d: 0.25})
    x = 8 c1 - d
      = 8.0000 - 0.2500
      = 7.7500
    """
    expr = sp.sympify(expr)
    inverse = {short: call for call, short in _shorthand_symbols(expr).items()}
    numbers = [float(term.xreplace(inverse).subs(values))
               for term in shorthand(expr).as_ordered_terms()]
    numbers = [0.0 if abs(v) < 1e-12 else v for v in numbers]  # float noise: cos(pi/2)
    line = f"{numbers[0]:.{digits}f}" + "".join(
        f" {'-' if v < 0 else '+'} {abs(v):.{digits}f}" for v in numbers[1:])
    return Derivation(lhs, [(expr, ""), (line, ""), (f"{sum(numbers):.{digits}f}", "")])


class Table:
    """A small table of numbers or text: HTML in a notebook, aligned columns as text.

    >>> Table(["joint", "load [N·m]"], [[1, -7.0], [2, 1.0]])
    joint  load [N·m]
        1     -7.0000
        2      1.0000
    """

    def __init__(self, header: Sequence[str], rows: Sequence[Sequence], digits: int = 4):
        self.header = [str(h) for h in header]
        self.rows = [[self._cell(v, digits) for v in row] for row in rows]
        if any(len(row) != len(self.header) for row in self.rows):
            raise ValueError(f"every row needs {len(self.header)} entries, one per column")

    @staticmethod
    def _cell(value, digits: int) -> str:
        if isinstance(value, float | np.floating):
            return f"{float(value) + 0.0:.{digits}f}"
        return str(value)

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{html.escape(h)}</th>" for h in self.header)
        body = "".join("<tr>" + "".join(f"<td>{html.escape(v)}</td>" for v in row) + "</tr>"
                       for row in self.rows)
        return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"

    def __repr__(self) -> str:
        widths = [max(len(r[k]) for r in [self.header, *self.rows])
                  for k in range(len(self.header))]
        return "\n".join("  ".join(v.rjust(w) for v, w in zip(r, widths, strict=True))
                         for r in [self.header, *self.rows])
