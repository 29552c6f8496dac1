"""The proofs behind the audit of the report (``robotlab.course.errata``): one function per claim.

Each function computes the claim from something the claim did not produce: the report's own
printed numbers and formulas typed in, robotlab's kinematics (generated from sympy), forward
kinematics of an inverse solution, a second method (J^T F for the statics), or the report's
code run as written (``report_code``, whose results equal GNU Octave's). Each returns an
:class:`Evidence`: whether the claim holds, and the numbers that show it.

>>> proof = theta2_root_choice()
>>> proof.holds, proof.summary.split(";")[0]
(True, "with the discriminant corrected, th2's '+' root matches th1's elbow at 861 of 2001 samples")
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from robotlab.algorithms.ik import ik_frame3
from robotlab.algorithms.statics import joint_loads, propagate
from robotlab.core.arms import report_arm
from robotlab.core.poses import wrap
from robotlab.core.transforms import link_transform

from . import report_code, report_figures

L1 = L2 = 8.0
L4, L5 = 5.0, 4.0


@dataclass(frozen=True)
class Evidence:
    """What a proof found: ``holds`` (the claim is true) and a one-line ``summary``."""

    holds: bool
    summary: str

    def __repr__(self) -> str:
        return f"{'proven' if self.holds else 'NOT PROVEN'}: {self.summary}"

    def _repr_html_(self) -> str:
        mark = "✓ proven" if self.holds else "✗ NOT PROVEN"
        return f"<p><b>{mark}</b>: {self.summary}</p>"


def _evidence(holds, summary: str) -> Evidence:
    return Evidence(bool(holds), summary)


@cache
def _rectangle() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The report's t = 0:0.01:20 and its rectangle x(t), y(t) (section 3.3)."""
    t = np.arange(2001) * 0.01
    x, y = np.array([report_code.rectangle_ladder(ti) for ti in t]).T
    return t, x, y


@cache
def _report_angles():
    """th1, th2, th3 as the report's code computes them (MATLAB arithmetic)."""
    _, x, y = _rectangle()
    return report_code.matlab_ik(x, y, 0.0)


_chapter2_figures = cache(report_figures.chapter2_figures)  # the proofs only read them
_chapter3_figures = cache(report_figures.chapter3_figures)


@cache
def _program():
    t = np.arange(2501) * 0.01
    return t, np.array([report_code.joint_ladder(ti) for ti in t])


def _chain(rows, P5):  # noqa: N803
    """ma_trans of each DH row, multiplied in order, applied to P5 (the report's session)."""
    T = np.eye(4)  # noqa: N806
    for row in rows:
        T = T @ report_code.ma_trans(*row)  # noqa: N806
    return T @ np.asarray(P5, dtype=float)


def _session_rows(a4: float, d4: float = 0.0):
    return [(0, 0, 0, 0), (0, 8, 0, 0), (0, 8, 0, 0), (np.pi / 2, 0, d4, np.pi),
            (np.pi / 2, a4, 0, 0)]


# --- chapter 2 ----------------------------------------------------------------------------


def table1_is_the_arm() -> Evidence:
    """2.F1: Table 1's rows, multiplied as ma_trans matrices, are robotlab's FK."""
    rng = np.random.default_rng(1)
    q = rng.uniform(-np.pi, np.pi, (20, 5))
    q[:, 3] = rng.uniform(0, 5, 20)
    fk = report_arm().fk(q)[:, :, 3]
    worst = 0.0
    for qi, expected in zip(q, fk, strict=True):
        rows = [(0, 0, 0, qi[0]), (0, L1, 0, qi[1]), (0, L2, 0, qi[2]),
                (np.pi / 2, 0, qi[3], np.pi), (np.pi / 2, L4, 0, qi[4])]
        worst = max(worst, np.abs(_chain(rows, [L5, 0, 0, 1]) - expected).max())
    return _evidence(worst < 1e-12, f"tool point from Table 1 vs robotlab's FK at 20 random "
                                    f"postures: largest difference {worst:.1e}")


def ma_trans_is_the_link_transform() -> Evidence:
    """2.M1, 3.F1: ma_trans (and the matrix of section 3.1) is Craig's modified DH transform."""
    alpha, a, d, theta = sp.symbols("alpha a d theta", real=True)
    cA, sA, cQ, sQ = sp.cos(alpha), sp.sin(alpha), sp.cos(theta), sp.sin(theta)  # noqa: N806
    typed = sp.Matrix([[cQ, -sQ, 0, a], [sQ * cA, cQ * cA, -sA, -sA * d],
                       [sQ * sA, cQ * sA, cA, cA * d], [0, 0, 0, 1]])
    zero = sp.simplify(typed - link_transform(alpha, a, d, theta)) == sp.zeros(4, 4)
    return _evidence(zero, "ma_trans - Rx(alpha) Tx(a) Rz(theta) Tz(d) simplifies to the zero "
                           "matrix")


def printed_link_matrices() -> Evidence:
    """2.M2: T10, T21, T32 as printed (integers, no rounding)."""
    shift = np.eye(4)
    shift[0, 3] = 8
    same = all(np.array_equal(report_code.ma_trans(*row), printed) for row, printed in
               [((0, 0, 0, 0), np.eye(4)), ((0, 8, 0, 0), shift)])
    return _evidence(same, "ma_trans(0,0,0,0) = eye(4) and ma_trans(0,8,0,0) = eye(4) with 8 in "
                           "(1,4), exactly as printed")


def printed_t43() -> Evidence:
    """2.M3: the printed -0.0000/0.0000 entries of T43 are cos(pi/2) ~ 6e-17 and its products."""
    T = report_code.ma_trans(np.pi / 2, 0, 0, np.pi)  # noqa: N806
    printed = np.array([[-1, 0, 0, 0], [0, 0, -1, 0], [0, -1, 0, 0], [0, 0, 0, 1]])
    signs = {(0, 1): -1, (1, 0): 1, (1, 1): -1, (2, 0): 1, (2, 2): 1}  # -0.0000 / 0.0000
    tiny = all(0 < abs(T[k]) < 5e-5 and np.sign(T[k]) == s for k, s in signs.items())
    return _evidence(np.allclose(T, printed, atol=5e-5) and tiny,
                     f"T43 rounds to the printed matrix; the entries printed ±0.0000 are "
                     f"{', '.join(f'{T[k]:.1e}' for k in signs)}")


def example_link_length() -> Evidence:
    """2.M4: the printed P0 = [5 0 0 1]' needs a4 = 7; the program's L4 = 5 puts the point at 7."""
    with_7 = _chain(_session_rows(7), [4, 0, 0, 1])
    with_5 = _chain(_session_rows(L4), [4, 0, 0, 1])
    holds = np.allclose(with_7, [5, 0, 0, 1]) and np.allclose(with_5, [7, 0, 0, 1])
    return _evidence(holds, f"a4 = 7: P0 = {np.round(with_7, 12) + 0}; the program's L4 = 5: "
                            f"P0 = {np.round(with_5, 12) + 0}")


def direction_vector() -> Evidence:
    """2.M5: P5 = [4 0 0 0]' is a direction: the chain gives the printed [-4 0 0 0]' and no
    translation acts on it (sliding d4 out leaves it where it is)."""
    at_zero = _chain(_session_rows(7), [4, 0, 0, 0])
    slid = _chain(_session_rows(7, d4=3.0), [4, 0, 0, 0])
    point_slid = _chain(_session_rows(7, d4=3.0), [4, 0, 0, 1])
    holds = np.allclose(at_zero, [-4, 0, 0, 0]) and np.allclose(slid, at_zero) \
        and not np.allclose(point_slid, [5, 0, 0, 1])
    return _evidence(holds, f"w = 0: {np.round(at_zero, 12) + 0} at d4 = 0 and at d4 = 3; "
                            f"w = 1 at d4 = 3: {np.round(point_slid, 12) + 0}")


def tool_point_of_example() -> Evidence:
    """2.M6: P5 = [4 0 0 1]' is the tool point: 8 + 8 - 7 - 4 = 5 (the example's a4 = 7)."""
    point = _chain(_session_rows(7), [4, 0, 0, 1])
    return _evidence(np.allclose(point, [5, 0, 0, 1]) and 8 + 8 - 7 - 4 == 5,
                     f"P0 = {np.round(point, 12) + 0} = [8 + 8 - 7 - 4, 0, 0, 1]")


def t21_plot() -> Evidence:
    """2.G1: plot(T21, ...) draws T21's four columns against the row number; the joint
    program's subplot(5,1,1) then deletes those axes."""
    figures = _chapter2_figures()
    lines = figures["T21 plot"].axes[0].lines
    gone = all(axes.grid is not None for axes in figures["Figure 2"].axes)
    holds = len(lines) == 4 and all(len(line.y) == 4 for line in lines) and gone
    return _evidence(holds, f"{len(lines)} lines of 4 points (the columns of T21); Figure 2 has "
                            f"{len(figures['Figure 2'].axes)} axes, all subplots: the T21 plot "
                            f"is gone")


def joint_program() -> Evidence:
    """2.M7: the joint program is continuous at every segment boundary (the five segments meet)."""
    eps = 1e-9
    jumps = [np.abs(np.subtract(report_code.joint_ladder(b + eps),
                                report_code.joint_ladder(b - eps))).max()
             for b in (5, 10, 15, 20)]
    return _evidence(max(jumps) < 1e-6, f"largest jump across t = 5, 10, 15, 20 s: "
                                        f"{max(jumps):.1e}")


def figure2_unlabelled() -> Evidence:
    """2.G2: the code draws five unlabelled panels, angles in degrees (the text's q1..q5 labels
    are not in the code)."""
    axes = _chapter2_figures()["Figure 2"].axes
    labels = {(a.xlabel, a.ylabel) for a in axes}
    ranges = [f"[{a.lines[0].y.min():.0f}, {a.lines[0].y.max():.0f}]" for a in axes]
    return _evidence(len(axes) == 5 and labels == {("", "")},
                     f"5 panels, no labels; ranges θ1, θ2, θ3 [deg], d4, θ5 [deg]: "
                     f"{', '.join(ranges)}")


def fk_loop() -> Evidence:
    """2.M9: the FK loop computes the tool point: equal to robotlab's FK at all 2501 samples."""
    _, q = _program()
    line = _chapter2_figures()["Figure 3"].axes[0].lines[0]
    zz, xx = line.x, line.y  # what the loop computed and Figure 3 draws
    position = report_arm().fk(q)[:, :3, 3]
    worst = max(np.abs(xx - position[:, 0]).max(), np.abs(zz - position[:, 1]).max())
    return _evidence(worst < 1e-12, f"xx = X0 and zz = Y0 of robotlab's FK to {worst:.1e} at "
                                    f"all {len(q)} samples")


def zz_is_y() -> Evidence:
    """2.M10, 2.G3: zz = P0(2) is Y0 (Z0 is 0 throughout), so plot(zz,xx) draws the XY path
    with Y across and X up."""
    _, q = _program()
    position = report_arm().fk(q)[:, :3, 3]
    line = _chapter2_figures()["Figure 3"].axes[0].lines[0]
    holds = np.abs(position[:, 2]).max() == 0 and np.allclose(line.x, position[:, 1]) \
        and np.allclose(line.y, position[:, 0])
    return _evidence(holds, f"Z0 = 0 at every sample; Figure 3's line is (Y0, X0): across "
                            f"[{line.x.min():.2f}, {line.x.max():.2f}], up "
                            f"[{line.y.min():.2f}, {line.y.max():.2f}]")


def start_posture() -> Evidence:
    """2.F3: the table 'for t = 0' is the program at t = 0: every joint variable zero."""
    start = report_code.joint_ladder(0.0)
    return _evidence(start == [0, 0, 0, 0, 0], f"joint_ladder(0) = {start}")


# --- chapter 3: formulas --------------------------------------------------------------------

t1, t2, t3 = sp.symbols("theta1 theta2 theta3", real=True)
S1, C1, S2, C2, S3, C3 = (f(t) for t in (t1, t2, t3) for f in (sp.sin, sp.cos))
SYM_L1, SYM_L2, X0, Y0, PHI = sp.symbols("L1 L2 X0 Y0 phi", real=True)


def _planar(c, s, a):
    return sp.Matrix([[c, -s, 0, a], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def link_matrices() -> Evidence:
    """3.F2: 0T1, 1T2, 2T3 as printed are robotlab's link transforms of Table 1's first rows."""
    printed = [_planar(C1, S1, 0), _planar(C2, S2, SYM_L1), _planar(C3, S3, SYM_L2)]
    ours = [link_transform(0, a, 0, th) for a, th in [(0, t1), (SYM_L1, t2), (SYM_L2, t3)]]
    same = all(sp.simplify(p - o) == sp.zeros(4, 4) for p, o in zip(printed, ours, strict=True))
    return _evidence(same, "each printed matrix minus link_transform(0, a, 0, theta) is zero")


def _report_t03() -> sp.Matrix:
    """The report's final 0T3 (formula 5 of section 3.2), typed in."""
    return sp.Matrix([
        [(C1 * C2 - S1 * S2) * C3 + (-C1 * S2 - S1 * C2) * S3,
         (C1 * C2 - S1 * S2) * (-S3) + (-C1 * S2 - S1 * C2) * C3, 0,
         (C1 * C2 - S1 * S2) * SYM_L2 + C1 * SYM_L1],
        [(S1 * C2 + C1 * S2) * C3 + (-S1 * S2 + C1 * C2) * S3,
         (S1 * C2 + C1 * S2) * (-S3) + (-S1 * S2 + C1 * C2) * C3, 0,
         (S1 * C2 + C1 * S2) * SYM_L2 + S1 * SYM_L1],
        [0, 0, 1, 0], [0, 0, 0, 1]])


def intermediate_product() -> Evidence:
    """3.F3: in 0T1·1T2 the report prints C2*C2-S1*S2 and -S1*S2+C1*C1 where the product has
    C1*C2-S1*S2; its final 0T3 is right."""
    product = _planar(C1, S1, 0) * _planar(C2, S2, SYM_L1)
    wrong = [sp.simplify(product[0, 0] - (C2 * C2 - S1 * S2)),
             sp.simplify(product[1, 1] - (-S1 * S2 + C1 * C1))]
    final = sp.simplify(_report_t03() - product * _planar(C3, S3, SYM_L2)) == sp.zeros(4, 4)
    at = {t1: 0.4, t2: 1.1}
    values = [float(w.subs(at)) for w in wrong]
    return _evidence(all(w != 0 for w in wrong) and final,
                     f"printed minus true entries at θ1 = 0.4, θ2 = 1.1: {values[0]:.4f}, "
                     f"{values[1]:.4f}; the printed 0T3 equals the product exactly")


def system_of_equations() -> Evidence:
    """3.F4: the system is entries (1,4), (2,4), (1,1) of 0T3 = the desired pose."""
    T = link_transform(0, 0, 0, t1) * link_transform(0, SYM_L1, 0, t2) \
        * link_transform(0, SYM_L2, 0, t3)  # noqa: N806
    report = _report_t03()
    same = all(sp.simplify(T[i, j] - report[i, j]) == 0 for i, j in [(0, 3), (1, 3), (0, 0)])
    return _evidence(same, "X0, Y0 and cφ of the report equal entries (1,4), (2,4), (1,1) of "
                           "robotlab's 0T3")


def sum_formula() -> Evidence:
    """3.F5: c1c2 - s1s2 = cos(θ1 + θ2), not cos(θ1 - θ2)."""
    plus = sp.simplify(C1 * C2 - S1 * S2 - sp.cos(t1 + t2))
    at = {t1: 0.4, t2: 1.1}
    minus = float((C1 * C2 - S1 * S2 - sp.cos(t1 - t2)).subs(at))
    return _evidence(plus == 0 and abs(minus) > 0.1,
                     f"c1c2 - s1s2 - cos(θ1+θ2) = {plus}; - cos(θ1-θ2) = {minus:.4f} at "
                     f"θ1 = 0.4, θ2 = 1.1")


def squared_terms() -> Evidence:
    """3.F7: (c1 L2)^2 + (s1 L2)^2 has the value L2^2 but not the terms (c12 L2)^2, (s12 L2)^2."""
    at = {t1: 0.4, t2: 1.1}
    report = [float(((C1 * 8) ** 2).subs(at)), float(((S1 * 8) ** 2).subs(at))]
    right = [float(((sp.cos(t1 + t2) * 8) ** 2).subs(at)), float(((sp.sin(t1 + t2) * 8) ** 2)
                                                                 .subs(at))]
    return _evidence(abs(sum(report) - 64) < 1e-12 and abs(report[0] - right[0]) > 1,
                     f"(c1 L2)², (s1 L2)² = {report[0]:.4f}, {report[1]:.4f}; (c12 L2)², "
                     f"(s12 L2)² = {right[0]:.4f}, {right[1]:.4f}; both sums 64")


def elimination() -> Evidence:
    """3.F8: squaring, adding and the substitution: every step is an identity."""
    c1, s1 = sp.symbols("c1 s1", real=True)
    lhs = sp.expand((X0 - c1 * SYM_L1) ** 2 + (Y0 - s1 * SYM_L1) ** 2)
    step = lhs - (X0**2 - 2 * X0 * SYM_L1 * c1 + c1**2 * SYM_L1**2 + Y0**2
                  - 2 * Y0 * SYM_L1 * s1 + s1**2 * SYM_L1**2)
    final = sp.expand(((X0**2 + Y0**2 - SYM_L2**2 + SYM_L1**2) / (2 * SYM_L1)
                       - (X0 * c1 + Y0 * s1)) * 2 * SYM_L1
                      - (lhs - SYM_L2**2).subs(s1**2, 1 - c1**2))
    a, b, c, u = sp.symbols("a b c u", real=True)
    substituted = sp.expand(a * (1 - u**2) + 2 * b * u - c * (1 + u**2))
    quadratic = sp.expand((a + c) * u**2 - 2 * b * u + (c - a))
    holds = sp.expand(step) == 0 and final == 0 and sp.expand(substituted + quadratic) == 0
    return _evidence(holds, "expansion, collecting with c1² + s1² = 1 and the quadratic "
                            "(a+c)u² - 2bu + (c-a) = 0 all check symbolically")


def discriminant() -> Evidence:
    """3.F9: the roots of (a+c)u^2 - 2bu + (c-a) = 0 have a^2 + b^2 - c^2 under the root."""
    a, b, c, u = sp.symbols("a b c u", real=True)
    quadratic = (a + c) * u**2 - 2 * b * u + (c - a)
    disc = sp.expand((2 * b) ** 2 - 4 * (a + c) * (c - a)) / 4
    correct = sp.expand(disc - (a**2 + b**2 - c**2)) == 0
    values = {a: 3, b: -2, c: 1}
    residual = max(abs(float(quadratic.subs(values).subs(u, r))) for r in
                   sp.solve(quadratic.subs(values), u))
    report = complex(sp.sqrt(b**2 - a**2 - c**2).subs(values))
    return _evidence(correct and residual < 1e-12 and report.imag != 0,
                     f"b² - (a+c)(c-a) = a² + b² - c²; for a, b, c = 3, -2, 1 the true roots "
                     f"are real, the report's √(b² - a² - c²) = {report:.4f}")


def theta1_radicand() -> Evidence:
    """3.F11: for the reachable target (6, 0) the report's θ1 radicand is negative; with
    X0² + Y0² - c² the formula gives a θ1 that FK takes to the target."""
    x, y = 6.0, 0.0
    c = (x**2 + y**2 - L2**2 + L1**2) / (2 * L1)
    report, right = y**2 - x**2 - c**2, x**2 + y**2 - c**2
    th1 = 2 * np.arctan((y + np.sqrt(right)) / (x + c))
    elbow = np.array([L1 * np.cos(th1), L1 * np.sin(th1)])
    return _evidence(report < 0 < right and abs(np.hypot(*(elbow - [x, y])) - L2) < 1e-12,
                     f"radicand as printed {report:.4f}, corrected {right:.4f}; the corrected θ1 "
                     f"puts the elbow L2 = 8 from the target")


def theta2_formula() -> Evidence:
    """3.F13: θ2 from the Y equation: radicand s1² + c1² - k² = 1 - k² (not c1² - s1² - k²),
    and of its two roots only one satisfies the X equation too."""
    x, y = 5.0, 9.0
    th1 = ik_frame3(report_arm(), x, y, 0.0)[0]
    a, b, k = np.sin(th1), np.cos(th1), (y - np.sin(th1) * L1) / L2
    misses = []
    for sign in (1, -1):
        th2 = 2 * np.arctan((b + sign * np.sqrt(a**2 + b**2 - k**2)) / (a + k))
        X = L1 * np.cos(th1) + L2 * np.cos(th1 + th2)  # noqa: N806
        Y = L1 * np.sin(th1) + L2 * np.sin(th1 + th2)  # noqa: N806
        misses.append((abs(Y - y), abs(X - x)))
    report = b**2 - a**2 - k**2
    holds = all(m[0] < 1e-9 for m in misses) and sorted(m[1] < 1e-9 for m in misses) == \
        [False, True]
    return _evidence(holds, f"target (5, 9): both roots give Y = 9, X misses by "
                            f"{misses[0][1]:.4f} and {misses[1][1]:.4f}; the printed radicand "
                            f"c1² - s1² - w² = {report:.4f} instead of s1² + c1² - w² = "
                            f"{a**2 + b**2 - k**2:.4f} (w = (Y0 - s1·L1)/L2)")


def theta3_formula() -> Evidence:
    """3.F15: cos φ alone fixes θ1 + θ2 + θ3 only up to sign: both ±φ - θ1 - θ2 satisfy it;
    the radicand should be a² + b² - cφ² = sin²φ."""
    th1, th2, _ = ik_frame3(report_arm(), 5.0, 9.0, np.radians(30))
    phi = np.radians(30)
    sums = [wrap(th1 + th2 + (s * phi - th1 - th2)) for s in (1, -1)]
    cosines = [np.cos(s) for s in sums]
    a, b = np.cos(th1 + th2), -np.sin(th1 + th2)
    radicand = a**2 + b**2 - np.cos(phi) ** 2
    report = b**2 - a**2 - np.cos(phi) ** 2
    holds = np.allclose(cosines, np.cos(phi)) and not np.isclose(sums[0], sums[1]) \
        and np.isclose(radicand, np.sin(phi) ** 2)
    return _evidence(holds, f"θ3 = ±φ - θ1 - θ2 give x3 at {np.degrees(sums[0]):.1f}° and "
                            f"{np.degrees(sums[1]):.1f}°, both with cos = {cosines[0]:.4f}; "
                            f"radicand sin²φ = {radicand:.4f}, printed {report:.4f}")


# --- chapter 3: listings --------------------------------------------------------------------


def rectangle_path() -> Evidence:
    """3.M2: the ladder is a closed rectangle, x in [1, 6], y in [-5, 5], continuous."""
    _, x, y = _rectangle()
    steps = np.hypot(np.diff(x), np.diff(y)).max()
    holds = (x.min(), x.max(), y.min(), y.max()) == (1, 6, -5, 5) and steps < 0.021
    return _evidence(holds, f"x in [{x.min():g}, {x.max():g}], y in [{y.min():g}, {y.max():g}], "
                            f"largest step between samples {steps:.3f}")


def complex_and_wrong() -> Evidence:
    """3.M4: the th lines as written: complex where the printed radicand is negative, and wrong
    where it is not (θ1 at its real samples vs the corrected formula)."""
    _, x, y = _rectangle()
    th = _report_angles()
    counts = [int((np.imag(v) != 0).sum()) for v in th]
    c = (x**2 + y**2 - L2**2 + L1**2) / (2 * L1)
    right = 2 * np.arctan((y + np.sqrt(x**2 + y**2 - c**2)) / (x + c))
    real = np.imag(th[0]) == 0
    errors = np.degrees(np.abs(wrap(th[0].real[real] - right[real])))
    return _evidence(counts == [956, 1307, 2001] and errors.min() > 0.5,
                     f"complex at {counts[0]}, {counts[1]}, {counts[2]} of 2001 samples "
                     f"(th1, th2, th3); at th1's {real.sum()} real samples it is off by "
                     f"{errors.min():.2f}° to {errors.max():.1f}°")


def l2_for_l1() -> Evidence:
    """3.M5: (y - sin(th1)*L2)/L2 under th2's root vs (y - sin(th1)*L1)/L2 of the formula:
    equal for the report's L1 = L2, different as soon as they differ."""
    y, th1 = 4.0, 0.3
    same = (y - np.sin(th1) * L2) / L2 == (y - np.sin(th1) * L1) / L2
    written, derived = (y - np.sin(th1) * 8) / 8, (y - np.sin(th1) * 6) / 8
    return _evidence(same and written != derived,
                     f"L1 = L2 = 8: identical; L1 = 6, L2 = 8: {written:.4f} as written, "
                     f"{derived:.4f} as derived")


def _corrected_theta12():
    """th1 by the corrected radicand, th2's two roots of the Y equation (corrected radicand)."""
    _, x, y = _rectangle()
    c = (x**2 + y**2 - L2**2 + L1**2) / (2 * L1)
    th1 = 2 * np.arctan((y + np.sqrt(x**2 + y**2 - c**2)) / (x + c))
    s1, c1 = np.sin(th1), np.cos(th1)
    k = (y - s1 * L1) / L2
    root = np.sqrt(np.maximum(s1**2 + c1**2 - k**2, 0))
    with np.errstate(divide="ignore"):
        th2 = [2 * np.arctan((c1 + sign * root) / (s1 + k)) for sign in (1, -1)]
    return x, y, th1, th2


def theta2_root_choice() -> Evidence:
    """3.M6: th2 always takes the '+' root; even with the radicand corrected, that root is the
    elbow that goes with th1 at only some samples (FK decides)."""
    x, y, th1, th2 = _corrected_theta12()
    hits = []
    for candidate in th2:
        X = L1 * np.cos(th1) + L2 * np.cos(th1 + candidate)  # noqa: N806
        Y = L1 * np.sin(th1) + L2 * np.sin(th1 + candidate)  # noqa: N806
        hits.append((np.abs(X - x) < 1e-9) & (np.abs(Y - y) < 1e-9))
    plus, minus = (int(h.sum()) for h in hits)
    return _evidence(plus == 861 and minus == 1138,
                     f"with the discriminant corrected, th2's '+' root matches th1's elbow at "
                     f"{plus} of 2001 samples; the '-' root at {minus}")


def theta3_denominator() -> Evidence:
    """3.M7: sin(th2)*sin(th2) in th3's denominator instead of sin(th1)*sin(th2)."""
    th1, th2 = 0.4, 1.1
    written = np.cos(th1) * np.cos(th2) - np.sin(th2) * np.sin(th2)
    right = np.cos(th1) * np.cos(th2) - np.sin(th1) * np.sin(th2)
    return _evidence(abs(written - right) > 0.1 and np.isclose(right, np.cos(th1 + th2)),
                     f"at θ1 = 0.4, θ2 = 1.1: {written:.4f} as written, {right:.4f} = "
                     f"cos(θ1+θ2)")


def theta3_double_root() -> Evidence:
    """3.M8: at fi = 0 the half-angle step for θ3 is a double root: even with the radicand
    corrected (sin²φ = 0) rounding makes it negative, so th3 comes out complex; θ3 = φ - θ1 - θ2
    is exact."""
    x, y, th1, _ = _corrected_theta12()
    q = ik_frame3(report_arm(), x, y, 0.0, branch=-1)  # the elbow of th1's '+' root
    a, b = np.cos(q[:, 0] + q[:, 1]), -np.sin(q[:, 0] + q[:, 1])
    radicand = a**2 + b**2 - np.cos(0.0) ** 2
    negative = int((radicand < 0).sum())
    imaginary = np.sqrt(np.abs(radicand[radicand < 0])).max()
    same_branch = np.abs(wrap(q[:, 0] - th1)).max() < 1e-9
    return _evidence(negative > 0 and same_branch,
                     f"corrected radicand within ±{np.abs(radicand).max():.1e}, negative at "
                     f"{negative} of 2001 samples: imaginary parts up to {imaginary:.1e} rad")


def figure6_real_parts() -> Evidence:
    """3.G3: Figure 6's curves are the real parts of the complex th1..th3 (plot drops the
    imaginary parts), and no sample of them is a posture on the rectangle."""
    t, x, y = _rectangle()
    th = _report_angles()
    panels = _chapter3_figures()["Figure 6"].axes
    drawn = all(np.array_equal(a.lines[0].y, v.real) for a, v in zip(panels, th, strict=True))
    dropped = [float(np.abs(v.imag).max()) for v in th]
    q = np.column_stack([v.real for v in th] + [np.zeros_like(t)] * 2)
    reached = report_arm().frames(q)[:, 3, :2, 3]
    miss = np.hypot(reached[:, 0] - x, reached[:, 1] - y)
    return _evidence(drawn and miss.min() > 1e-3,
                     f"curves = real parts; imaginary parts up to {dropped[0]:.2f}, "
                     f"{dropped[1]:.2f}, {dropped[2]:.2f} rad not drawn; FK of the drawn angles "
                     f"misses the rectangle by {miss.min():.3f} to {miss.max():.2f} m")


def p3_point() -> Evidence:
    """3.M9: with correct angles, P3 = [5 0 0 1]' comes back 5 along x3 (the rectangle shifted
    by 5 for φ = 0); the origin [0 0 0 1]' gives the rectangle."""
    _, x, y = _rectangle()
    q = ik_frame3(report_arm(), x, y, 0.0)
    T = report_arm().frames(np.c_[q, np.zeros((len(x), 2))])[:, 3]  # noqa: N806
    five = T @ [5, 0, 0, 1]
    origin = T @ [0, 0, 0, 1]
    holds = np.allclose(five[:, 0], x + 5) and np.allclose(origin[:, :2], np.c_[x, y])
    return _evidence(holds, f"P3 = [5 0 0 1]': x from {five[:, 0].min():.0f} to "
                            f"{five[:, 0].max():.0f}; [0 0 0 1]': x from {origin[:, 0].min():.0f}"
                            f" to {origin[:, 0].max():.0f} (the rectangle)")


def round_trip_matrix() -> Evidence:
    """3.M10: the round trip's T is 0T3 (for real angles it equals robotlab's frame 3)."""
    rng = np.random.default_rng(2)
    q = rng.uniform(-np.pi, np.pi, (50, 3))
    xx, yy = report_code.matlab_round_trip(*q.T)
    T = report_arm().frames(np.c_[q, np.zeros((50, 2))])[:, 3]  # noqa: N806
    expected = T @ [5, 0, 0, 1]
    worst = max(np.abs(xx.real - expected[:, 0]).max(), np.abs(yy - expected[:, 2]).max())
    return _evidence(worst < 1e-12, f"P0(1), P0(3) of the loop vs robotlab's frame 3 times P3 at "
                                    f"50 random postures: {worst:.1e}")


def _matrix_rows(literal: str, continuation: bool) -> list[int]:
    """Elements per row of a MATLAB matrix literal: ';' ends a row, and so does a newline
    outside parentheses (without '...'); spaces separate elements at depth 0. ``continuation``:
    newlines inside parentheses continue the line (Octave) instead of being an error."""
    body = literal[literal.index("[") + 1:literal.rindex("]")]
    rows, row, token, depth = [], 0, "", 0
    for line in body.replace("...\n", " ").split("\n"):
        if depth > 0 and not continuation:
            return []  # MATLAB: a newline inside parentheses is a parse error
        for char in line + " ":
            depth += (char == "(") - (char == ")")
            if depth == 0 and char in " ;":
                row += bool(token.strip())
                token = ""
                if char == ";":
                    rows.append(row)
                    row = 0
            else:
                token += char
        if depth == 0 and row:
            rows.append(row)
            row = 0
    return rows


ROUND_TRIP_T = """T= [ (c1*c2-s1*s2)*c3+(-c1*s2-s1*c2)*s3  (c1*c2-s1*s2)*(-s3)+(-c1*s2-s1*c2)*c3  0  (c1*c2-
s1*s2)*L2+c1*L1 ;
      (s1*c2+c1*s2)*c3+(-s1*s2+c1*c2)*s3  (s1*c2+c1*s2)*(-s3)+(-s1*s2+c1*c2)*c3  0
(s1*c2+c1*s2)*L2+s1*L1 ;
      0  0  1  0 ;
      0  0  0  1 ];"""  # noqa: E501


def round_trip_syntax() -> Evidence:
    """3.M11: as printed, the matrix's second row ends after '0': the rows have 4, 3, 1, 4, 4
    elements (Octave: "vertical dimensions mismatch (1x4 vs 1x3)"); MATLAB stops even earlier,
    at the newline inside the parentheses of row 1. Joined with '...' it is 4 x 4."""
    octave = _matrix_rows(ROUND_TRIP_T, continuation=True)
    matlab = _matrix_rows(ROUND_TRIP_T, continuation=False)
    joined = ROUND_TRIP_T.replace("  0\n(s1*c2", "  0 ...\n(s1*c2")
    fixed = _matrix_rows(joined, continuation=True)
    return _evidence(octave == [4, 3, 1, 4, 4] and matlab == [] and fixed == [4, 4, 4, 4],
                     f"elements per row as printed: {octave} (Octave); MATLAB: parse error in "
                     f"row 1; with '...' after the second row's 0: {fixed}")


def yy_is_z() -> Evidence:
    """3.M12: yy = P0(3) is the z coordinate, 0 at every sample whatever the angles."""
    xx, yy = report_code.matlab_round_trip(*_report_angles())
    return _evidence(np.all(yy == 0), f"yy = 0 at all {len(yy)} samples; xx (real part) from "
                                      f"{xx.real.min():.2f} to {xx.real.max():.2f}")


def round_trip_in_figure6() -> Evidence:
    """3.G4: plot(yy,xx) has no figure call: it replaces the θ3 panel of Figure 6 (labels
    cleared) with a vertical line at yy = 0."""
    figures = _chapter3_figures()
    before, after = figures["Figure 6"].axes[2], figures["Figure 6, after the round trip"].axes[2]
    line = after.lines[0]
    holds = before.ylabel == "theta3[rad]" and (after.xlabel, after.ylabel) == ("", "") \
        and np.all(line.x == 0) and len(figures) == 3
    return _evidence(holds, f"Figure 6's third panel: before, θ3 labelled {before.ylabel!r}; "
                            f"after, a line at x = 0 from {line.y.min():.1f} to "
                            f"{line.y.max():.1f}, no labels")


# --- chapter 4 ------------------------------------------------------------------------------


def _links(q, R34=None):  # noqa: N803
    """(R, P) of frame i+1 in frame i for frames 2..5 and the tool, from the ma_trans rows."""
    _, t2_, t3_, d4, t5 = q
    rows = [(0, L1, 0, t2_), (0, L2, 0, t3_), (np.pi / 2, 0, d4, np.pi), (np.pi / 2, L4, 0, t5)]
    links = [(report_code.ma_trans(*row)[:3, :3], report_code.ma_trans(*row)[:3, 3])
             for row in rows]
    if R34 is not None:
        links[2] = (np.asarray(R34, dtype=float), links[2][1])
    return [*links, (np.eye(3), np.array([L5, 0, 0]))]


def _statics(q, f6, R34=None):  # noqa: N803
    return propagate(_links(q, R34), np.asarray(f6, float), np.zeros(3), "RRRPR",
                     matvec=lambda rotation, v: rotation @ v, cross=np.cross, z=lambda v: v[2])


REPORT_R34 = [[-1, 0, 0], [0, 0, -1], [0, 1, 0]]
STATICS_Q = np.array([np.radians(20), np.radians(40), np.radians(-30), 3.0, np.radians(50)])
STATICS_F = np.array([3.0, -2.0, 1.0])


def _j_transpose_f(q, f6):
    arm = report_arm()
    wrench = np.r_[arm.fk(q)[:3, :3] @ f6, np.zeros(3)]
    return arm.jacobian(q).T @ wrench


def frame6() -> Evidence:
    """4.T2: frame 6 has frame 5's orientation but its origin is L5 further along x5."""
    frames = report_arm().frames(STATICS_Q)
    apart = float(np.linalg.norm(frames[6][:3, 3] - frames[5][:3, 3]))
    return _evidence(np.allclose(frames[5][:3, :3], frames[6][:3, :3]) and np.isclose(apart, L5),
                     f"same orientation; origins {apart:.4f} apart (L5)")


def frames_5_and_4() -> Evidence:
    """4.F2, 4.F3: the report's formulas for frames 5 and 4, typed in, equal the recursion."""
    loads = _statics(STATICS_Q, STATICS_F)
    fx, fy, fz = STATICS_F
    c5, s5 = np.cos(STATICS_Q[4]), np.sin(STATICS_Q[4])
    n5 = np.array([0, -L5 * fz, L5 * fy])
    f4 = np.array([c5 * fx - s5 * fy, -fz, s5 * fx + c5 * fy])
    n4 = np.array([-s5 * n5[1], -n5[2] - L4 * f4[2], c5 * n5[1] + L4 * f4[1]])
    worst = max(np.abs(loads.moments[4] - n5).max(), np.abs(loads.forces[3] - f4).max(),
                np.abs(loads.moments[3] - n4).max(), abs(loads.joints[4] - n5[2]),
                abs(loads.joints[3] - f4[2]))
    return _evidence(worst < 1e-12, f"5n5, l5 = n5z, 4f4, 4n4, l4 = f4z as printed vs the "
                                    f"recursion: {worst:.1e}")


def r34() -> Evidence:
    """4.F4: the rotation of ma_trans(pi/2, 0, d4, pi) has third row [0 -1 0]."""
    R = report_code.ma_trans(np.pi / 2, 0, 3.0, np.pi)[:3, :3]  # noqa: N806
    return _evidence(np.allclose(R[2], [0, -1, 0]) and not np.allclose(R, REPORT_R34),
                     f"third row {np.round(R[2], 12) + 0}; the report prints [0 1 0]")


def f3_sign() -> Evidence:
    """4.F5: with the report's R34, f3z = +f4y instead of -f4y; it then reaches n3x, f2z, f1z."""
    right, report = _statics(STATICS_Q, STATICS_F), _statics(STATICS_Q, STATICS_F, REPORT_R34)
    f4y = right.forces[3][1]
    holds = np.isclose(report.forces[2][2], f4y) and np.isclose(right.forces[2][2], -f4y) \
        and not np.isclose(report.moments[2][0], right.moments[2][0])
    return _evidence(holds, f"f3z: report {report.forces[2][2]:.4f}, correct "
                            f"{right.forces[2][2]:.4f}; n3x: report {report.moments[2][0]:.4f}, "
                            f"correct {right.moments[2][0]:.4f}")


def n3_and_drive_loads() -> Evidence:
    """4.F7: n3z = n4y + d4 f3x (report) vs -n4y + d4 f3x: l1, l2, l3 off by the same 2 n4y,
    l4 and l5 right; the correct recursion equals J^T F."""
    right, report = _statics(STATICS_Q, STATICS_F), _statics(STATICS_Q, STATICS_F, REPORT_R34)
    diff = np.array(report.joints) - np.array(right.joints)
    n4y = right.moments[3][1]
    jtf = _j_transpose_f(STATICS_Q, STATICS_F)
    holds = np.allclose(diff[:3], 2 * n4y) and np.allclose(diff[3:], 0) \
        and np.allclose(right.joints, jtf)
    return _evidence(holds, f"report - correct drive loads l1..l5: "
                            f"{np.round(diff, 4) + 0}, = 2·n4y ({2 * n4y:.4f}) for l1..l3; "
                            "correct = J^T F")


def later_frames() -> Evidence:
    """4.F8: the report's formulas for frames 2 and 1 (and l3, l2, l1 = n_z), typed in and fed
    the correct frame-3 loads, are the recursion: only the inherited n3, f3 are wrong."""
    right = _statics(STATICS_Q, STATICS_F)
    f3, n3 = right.forces[2], right.moments[2]
    c3, s3 = np.cos(STATICS_Q[2]), np.sin(STATICS_Q[2])
    f2 = np.array([c3 * f3[0] - s3 * f3[1], s3 * f3[0] + c3 * f3[1], f3[2]])
    n2 = np.array([c3 * n3[0] - s3 * n3[1], s3 * n3[0] + c3 * n3[1] - L2 * f2[2],
                   n3[2] + L2 * f2[1]])
    c2, s2 = np.cos(STATICS_Q[1]), np.sin(STATICS_Q[1])
    f1 = np.array([c2 * f2[0] - s2 * f2[1], s2 * f2[0] + c2 * f2[1], f2[2]])
    n1 = np.array([c2 * n2[0] - s2 * n2[1], s2 * n2[0] + c2 * n2[1] - L1 * f1[2],
                   n2[2] + L1 * f1[1]])
    worst = max(np.abs(right.forces[1] - f2).max(), np.abs(right.moments[1] - n2).max(),
                np.abs(right.forces[0] - f1).max(), np.abs(right.moments[0] - n1).max(),
                abs(right.joints[2] - n3[2]), abs(right.joints[1] - n2[2]),
                abs(right.joints[0] - n1[2]))
    return _evidence(worst < 1e-12, f"2f2, 2n2, 1f1, 1n1 and l3, l2, l1 = n_z as printed vs the "
                                    f"recursion: {worst:.1e}")


def drive_2_is_a_moment() -> Evidence:
    """4.T4: joint 2 is revolute: its drive load l2 = n2z is a moment (it scales with the link
    lengths), not a force like the slide's l4 = f4z."""
    arm, long_arm = report_arm(), report_arm(L1=16, L2=16, L4=10, L5=8)
    q = STATICS_Q.copy()
    q3 = q.copy()
    q3[3] *= 2
    base, doubled = joint_loads(arm, q, STATICS_F), joint_loads(long_arm, q3, STATICS_F)
    holds = arm.dh.kinds[1] == "R" and np.isclose(doubled[1], 2 * base[1]) \
        and np.isclose(doubled[3], base[3])
    return _evidence(holds, f"joint 2 is {arm.dh.kinds[1]!r} (revolute); all lengths doubled: "
                            f"l2 {base[1]:.4f} -> {doubled[1]:.4f} N·m (a moment), l4 "
                            f"{base[3]:.4f} -> {doubled[3]:.4f} N (a force)")
