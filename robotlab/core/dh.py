"""Denavit-Hartenberg tables: rows, joint variables, both conventions, notebook display.

A table is a list of :class:`Joint` rows. Each row has exactly one joint variable: theta_i
for a revolute joint, d_i for a prismatic one; the other three parameters are constants
(numbers or sympy symbols such as ``L1``).

>>> table = DHTable([revolute(), revolute(a=8)])
>>> table.variables
(theta1, theta2)
>>> table.row(2)
(0, 8, 0, theta2)
"""

from __future__ import annotations

import html
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np
import sympy as sp

from .exact import exact_angle, exact_length
from .transforms import CONVENTIONS, Convention, link_transform, rot_x, trans_x
from .validation import fixed_vector, real_parameter, symbols_by_name

JointKind = Literal["revolute", "prismatic"]


@dataclass(frozen=True)
class Joint:
    """One DH row. For a revolute joint ``theta`` is the offset added to the joint variable,
    for a prismatic joint ``d`` is. ``limits`` are (low, high) in radians or length units."""

    kind: JointKind
    alpha: Any = 0
    a: Any = 0
    d: Any = 0
    theta: Any = 0
    name: str | None = None
    limits: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if self.kind not in ("revolute", "prismatic"):
            raise ValueError(f"joint kind must be 'revolute' or 'prismatic', got {self.kind!r}")
        for attr, convert in (("alpha", exact_angle), ("a", exact_length), ("d", exact_length),
                              ("theta", exact_angle)):
            object.__setattr__(self, attr, convert(getattr(self, attr), f"DH parameter {attr}"))
        if self.name is not None and not isinstance(self.name, str):
            raise TypeError(f"joint name must be a string, got {type(self.name).__name__}")
        if self.limits is not None:
            limits = fixed_vector(self.limits, ("low", "high"), "the limits pair")
            low, high = limits.tolist()
            if not low < high:
                raise ValueError(f"joint limits must satisfy low < high, got {self.limits}")
            object.__setattr__(self, "limits", (low, high))

    @property
    def symbol_prefix(self) -> str:
        return "theta" if self.kind == "revolute" else "d"


def revolute(*, alpha=0, a=0, d=0, offset=0, name: str | None = None,
             limits: tuple[float, float] | None = None) -> Joint:
    """A revolute row: theta_i = variable + offset.

    >>> revolute(a=8).kind
    'revolute'
    """
    return Joint("revolute", alpha, a, d, offset, name, limits)


def prismatic(*, alpha=0, a=0, theta=0, offset=0, name: str | None = None,
              limits: tuple[float, float] | None = None) -> Joint:
    """A prismatic row: d_i = variable + offset, theta_i fixed (e.g. the report's 180 deg)."""
    return Joint("prismatic", alpha, a, offset, theta, name, limits)


@dataclass(frozen=True)
class DHTable:
    """A DH table in the ``modified`` (Craig) or ``standard`` (distal) convention.

    Modified rows read (alpha_{i-1}, a_{i-1}, d_i, theta_i), as in the report's Table 1;
    standard rows read (theta_i, d_i, a_i, alpha_i).
    """

    joints: tuple[Joint, ...]
    convention: Convention = "modified"
    variables: tuple[sp.Symbol, ...] = field(init=False)

    def __init__(self, joints: Iterable[Joint], convention: Convention = "modified"):
        if isinstance(joints, Joint) or not isinstance(joints, Iterable):
            raise TypeError("joints must be a sequence of Joint rows (revolute(), prismatic()), "
                            f"got {type(joints).__name__}")
        joints = tuple(joints)
        if not joints:
            raise ValueError("a DH table needs at least one joint row")
        for i, joint in enumerate(joints, start=1):
            if not isinstance(joint, Joint):
                raise TypeError(f"row {i} must be a Joint (use revolute() or prismatic()), "
                                f"got {type(joint).__name__}")
        if convention not in CONVENTIONS:
            raise ValueError(f"unknown DH convention {convention!r}; expected one of {CONVENTIONS}")
        names = [j.name or f"{j.symbol_prefix}{i}" for i, j in enumerate(joints, start=1)]
        if len(set(names)) != len(names):
            raise ValueError(f"joint variable names must be distinct, got {names}")
        object.__setattr__(self, "joints", joints)
        object.__setattr__(self, "convention", convention)
        object.__setattr__(self, "variables", tuple(sp.Symbol(n, real=True) for n in names))
        clash = self.parameters & set(self.variables)
        if clash:
            raise ValueError(f"{sorted(map(str, clash))} appear both as joint variables and as "
                             "constant DH parameters")

    @classmethod
    def from_rows(cls, rows: Sequence[Sequence], variables: Sequence[sp.Symbol],
                  convention: Convention = "modified") -> DHTable:
        """Build a table from rows as printed in a book, naming the joint variables.

        Modified rows are (alpha_{i-1}, a_{i-1}, d_i, theta_i), standard rows
        (theta_i, d_i, a_i, alpha_i). Each row must hold exactly one of ``variables``,
        in d_i or theta_i, as ``variable + constant``.

        >>> t1, d2 = sp.symbols("theta1 d2")
        >>> DHTable.from_rows([(0, 0, 0, t1), (sp.pi / 2, 0, d2, 0)], [t1, d2]).kinds
        'RP'
        """
        if convention not in CONVENTIONS:
            raise ValueError(f"unknown DH convention {convention!r}; expected one of {CONVENTIONS}")
        for what, items in (("rows", rows), ("variables", variables)):
            if isinstance(items, str) or not isinstance(items, Sequence | np.ndarray):
                raise TypeError(f"{what} must be a list, one entry per joint; got "
                                f"{type(items).__name__} {items!r}")
        variables = tuple(variables)
        for k, q in enumerate(variables):
            if not isinstance(q, sp.Symbol):
                raise TypeError(f"variables[{k}] must be a sympy Symbol (a joint variable such as "
                                f"theta1); got {type(q).__name__} {q!r}")
        if len(rows) != len(variables):
            raise ValueError(f"{len(rows)} rows but {len(variables)} joint variables; "
                             "each row needs exactly one joint variable")
        joints = []
        columns = _column_names(convention).split(", ")
        for i, row in enumerate(rows, start=1):
            if isinstance(row, str) or not isinstance(row, Sequence | np.ndarray):
                raise TypeError(f"row {i} must be a sequence of 4 entries ({', '.join(columns)}); "
                                f"got {type(row).__name__} {row!r}")
            if len(row) != 4:
                raise ValueError(f"row {i} has {len(row)} entries; a DH row has 4 "
                                 f"({', '.join(columns)})")
            values = [real_parameter(v, f"row {i}: {c}") for v, c in zip(row, columns, strict=True)]
            if convention == "modified":
                alpha, a, d, theta = values
            else:
                theta, d, a, alpha = values
            joints.append(_joint_from_row(i, alpha, a, d, theta, variables))
        found = [j.name for j in joints]
        if len(set(found)) != len(found):
            raise ValueError(f"joint variables {found} used more than once")
        return cls(joints, convention)

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.joints)

    @property
    def kinds(self) -> str:
        """Joint types as letters, e.g. ``'RRRPR'`` for the report's arm."""
        return "".join("R" if j.kind == "revolute" else "P" for j in self.joints)

    @property
    def parameters(self) -> set[sp.Symbol]:
        """Symbolic constants (such as link lengths) in the table."""
        out: set[sp.Symbol] = set()
        for j in self.joints:
            for value in (j.alpha, j.a, j.d, j.theta):
                out |= value.free_symbols
        return out

    def row(self, i: int) -> tuple[sp.Expr, sp.Expr, sp.Expr, sp.Expr]:
        """Row i (1-based) with the joint variable in place, in the convention's column order."""
        alpha, a, d, theta = self._params(i - 1)
        if self.convention == "modified":
            return alpha, a, d, theta
        return theta, d, a, alpha

    def _params(self, k: int) -> tuple[sp.Expr, sp.Expr, sp.Expr, sp.Expr]:
        j, q = self.joints[k], self.variables[k]
        if j.kind == "revolute":
            return j.alpha, j.a, j.d, q + j.theta
        return j.alpha, j.a, q + j.d, j.theta

    def link_transforms(self) -> list[sp.Matrix]:
        """The symbolic transforms (i-1)T(i) of every row, in the table's convention."""
        transforms = []
        for k in range(self.n):
            alpha, a, d, theta = self._params(k)
            transforms.append(link_transform(alpha=alpha, a=a, theta=theta, d=d,
                                             convention=self.convention))
        return transforms

    def subs(self, values: dict) -> DHTable:
        """A copy with symbolic parameters replaced, e.g. ``table.subs({"L1": 8})``."""
        values = symbols_by_name(self.parameters, values)
        joints = [replace(j, **{attr: getattr(j, attr).subs(values)
                                for attr in ("alpha", "a", "d", "theta")},
                          name=str(q))
                  for j, q in zip(self.joints, self.variables, strict=True)]
        return DHTable(joints, self.convention)

    def to_standard(self) -> tuple[sp.Matrix, DHTable]:
        """The same arm in the standard convention: ``(base, table)``.

        Modified: prod Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i). Since Rx and Tx
        commute, regrouping gives Rx(alpha_0) Tx(a_0) * prod Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)
        with alpha_n = a_n = 0: the standard rows take alpha and a from the next modified row.
        The last frame is the same in both, so base * standard FK equals modified FK.
        """
        if self.convention != "modified":
            raise ValueError("to_standard() converts a modified table; this one is standard")
        shifted = [(nxt.alpha, nxt.a) for nxt in self.joints[1:]] + [(sp.Integer(0), sp.Integer(0))]
        joints = [replace(j, alpha=alpha, a=a, name=str(q))
                  for j, (alpha, a), q in zip(self.joints, shifted, self.variables, strict=True)]
        first = self.joints[0]
        return rot_x(first.alpha) * trans_x(first.a), DHTable(joints, "standard")

    # --- display -------------------------------------------------------------------------
    def _headers(self) -> list[tuple[str, str]]:
        """(html, latex) column headers."""
        if self.convention == "modified":
            return [("α<sub>i-1</sub>", r"\alpha_{i-1}"), ("a<sub>i-1</sub>", "a_{i-1}"),
                    ("d<sub>i</sub>", "d_i"), ("θ<sub>i</sub>", r"\theta_i")]
        return [("θ<sub>i</sub>", r"\theta_i"), ("d<sub>i</sub>", "d_i"),
                ("a<sub>i</sub>", "a_i"), ("α<sub>i</sub>", r"\alpha_i")]

    def _cells(self, i: int) -> list[tuple[str, str]]:
        """(text, latex) of row i's entries; angles shown in degrees like Table 1."""
        q = self.variables[i - 1]
        angle_cols = (0, 3) if self.convention == "modified" else (3, 0)
        return [_angle_cell(v, q) if c in angle_cols else _plain_cell(v)
                for c, v in enumerate(self.row(i))]

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{h}</th>" for h, _ in self._headers())
        body = "".join(
            "<tr><td>{}</td>{}<td>{}</td></tr>".format(
                i, "".join(f"<td>{html.escape(text)}</td>" for text, _ in self._cells(i)),
                self.joints[i - 1].kind)
            for i in range(1, self.n + 1))
        return (f'<table class="robotlab-dh"><caption>DH table ({self.convention} convention)'
                f"</caption><thead><tr><th>i</th>{head}<th>joint</th></tr></thead>"
                f"<tbody>{body}</tbody></table>")

    def _repr_latex_(self) -> str:
        head = " & ".join(["i"] + [t for _, t in self._headers()])
        body = r" \\ ".join(
            " & ".join([str(i)] + [tex for _, tex in self._cells(i)])
            for i in range(1, self.n + 1))
        return rf"$\begin{{array}}{{c|cccc}} {head} \\ \hline {body} \end{{array}}$"

    def __str__(self) -> str:
        heads = ["i"] + [h.replace("<sub>", "_").replace("</sub>", "")
                         for h, _ in self._headers()] + ["joint"]
        rows = [[str(i)] + [text for text, _ in self._cells(i)] + [self.joints[i - 1].kind]
                for i in range(1, self.n + 1)]
        widths = [max(len(r[c]) for r in [heads, *rows]) for c in range(len(heads))]
        lines = ("  ".join(cell.ljust(w) for cell, w in zip(r, widths, strict=True)).rstrip()
                 for r in [heads, *rows])
        return "\n".join(lines)

    def __repr__(self) -> str:
        return f"DHTable({self.kinds}, {self.convention})\n{self}"


def _column_names(convention: Convention) -> str:
    return ("alpha_{i-1}, a_{i-1}, d_i, theta_i" if convention == "modified"
            else "theta_i, d_i, a_i, alpha_i")


def _joint_from_row(i: int, alpha, a, d, theta, variables: tuple[sp.Symbol, ...]) -> Joint:
    wanted = set(variables)
    for name, value in (("alpha", alpha), ("a", a)):
        if value.free_symbols & wanted:
            raise ValueError(f"row {i}: the joint variable cannot be in {name}; it belongs "
                             "in theta_i (revolute) or d_i (prismatic)")
    in_d, in_theta = d.free_symbols & wanted, theta.free_symbols & wanted
    if len(in_d) + len(in_theta) == 0:
        raise ValueError(f"row {i} has no joint variable: exactly one of d_i (prismatic) or "
                         f"theta_i (revolute) must contain one of {list(variables)}")
    if len(in_d) + len(in_theta) > 1:
        raise ValueError(f"row {i} has more than one joint variable "
                         f"({sorted(map(str, in_d | in_theta))}); a DH row has exactly one")
    (q,) = in_d | in_theta
    value = d if in_d else theta
    offset = sp.expand(value - q)
    if offset.has(q):
        raise ValueError(f"row {i}: {value} is not '{q} + constant'")
    common = dict(alpha=alpha, a=a, name=str(q))
    if in_d:
        return prismatic(theta=theta, offset=offset, **common)
    return revolute(d=d, offset=offset, **common)


def _plain_cell(value: sp.Expr) -> tuple[str, str]:
    return sp.pretty(value, use_unicode=True).replace("⋅", "·"), sp.latex(value)


def _angle_cell(angle: sp.Expr, variable: sp.Symbol) -> tuple[str, str]:
    """An angle with its constant part in degrees: '90°', 'θ₁', 'θ₁ + 90°'."""
    var_part = variable if angle.has(variable) else sp.Integer(0)
    const = sp.expand(angle - var_part)
    degrees = sp.nsimplify(const * 180 / sp.pi)
    if const.free_symbols or not degrees.is_Rational:
        return _plain_cell(angle)
    deg_text, deg_tex = f"{degrees}°", rf"{sp.latex(degrees)}^\circ"
    if var_part == 0:
        return deg_text, deg_tex
    var_text, var_tex = _plain_cell(var_part)
    if degrees == 0:
        return var_text, var_tex
    sign = "-" if degrees < 0 else "+"
    return (f"{var_text} {sign} {abs(degrees)}°",
            rf"{var_tex} {sign} {sp.latex(abs(degrees))}^\circ")
