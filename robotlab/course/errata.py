"""The line-by-line audit of the report: its errata, and everything it checked and found right.

Every line of every MATLAB listing, every display formula and every figure call of the report
is accounted for by one :class:`Item` of ``AUDIT``, with a verdict:

- ``"mistake"``: the report is wrong; ``correct`` says what is right, ``proof`` demonstrates it;
- ``"correct"``: checked and right (``proof``, where there is something to compute);
- ``"odd"``: odd but correct; ``correct`` says why it is right, so that no one "fixes" it.

**Ids** say where an item is: ``<chapter>.<kind><number>``, the kinds being

=====  ==================================================================
``M``  a line (or lines) of a MATLAB listing or of the section 2.3 session
``G``  a figure call, and what the figure it draws really shows
``F``  a display formula (matrix, equation, table) of the report
``T``  the report's prose
=====  ==================================================================

numbered in the report's order within a chapter and kind. Ids are stable: an item keeps its id
when its verdict changes, a new item takes the next free number, and no id is reused.
``was`` names the course's old per-table numbers (E1-E17, S1-S5).

Listing lines are those of the transcriptions in ``robotlab_tools/report/listings/``
(``LISTINGS``), formulas are
numbered per section in the order of the report's display formulas (``REPORT_FORMULAS`` of
them per section); the tests check that the items cover every line and every formula.

>>> item("3.M6").where
'§3.3 IK listing, th2(j)=…, the root (lines 7-9)'
>>> [i.id for i in errata("4")]
['4.T2', '4.F4', '4.F5', '4.F7', '4.T4']
>>> prove("3.M6").holds
True
"""

from __future__ import annotations

import html
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from . import errata_proofs as p

VERDICTS = {"mistake": "mistake", "correct": "correct", "odd": "odd but correct"}

LISTINGS = {
    "ma_trans.m": "§2.3 ma_trans",
    "report_2_3_session.m": "§2.3 session",
    "report_2_3_joint_program.m": "§2.3 joint program",
    "report_2_3_fk_path.m": "§2.3 FK loop",
    "report_3_3_rectangle.m": "§3.3 rectangle listing",
    "report_3_3_ik.m": "§3.3 IK listing",
    "report_3_3_figure6.m": "§3.3 Figure 6 listing",
    "report_3_3_round_trip.m": "§3.3 round-trip listing",
}
REPORT_FORMULAS = {"2.3": 5, "3.1": 2, "3.2": 36, "4": 25}


@dataclass(frozen=True)
class Item:
    """One audited piece of the report. ``listing``/``lines`` or ``formulas`` = (section,
    numbers) say what it covers; ``quote`` is the report's words or code."""

    id: str
    verdict: str
    where: str
    quote: str
    correct: str
    why: str = ""
    proof: Callable[[], p.Evidence] | None = None
    listing: str | None = None
    lines: tuple[int, ...] = ()
    formulas: tuple[str, tuple[int, ...]] | None = None
    was: str = ""

    @property
    def chapter(self) -> str:
        return self.id.split(".")[0]


def _lines(first: int, last: int) -> tuple[int, ...]:
    return tuple(range(first, last + 1))


def _where(listing: str, what: str, lines: tuple[int, ...]) -> str:
    span = f"line {lines[0]}" if len(lines) == 1 else (
        f"lines {lines[0]}-{lines[-1]}" if lines == _lines(lines[0], lines[-1])
        else "lines " + ", ".join(map(str, lines)))
    return f"{LISTINGS[listing]}, {what} ({span})"


def _code(id_, verdict, listing, lines, what, quote, correct, why="", proof=None, was=""):
    return Item(id_, verdict, _where(listing, what, lines), quote, correct, why, proof,
                listing, lines, None, was)


def _formula(id_, verdict, section, numbers, what, quote, correct, why="", proof=None, was=""):
    span = f"formula {numbers[0]}" if len(numbers) == 1 else \
        f"formulas {numbers[0]}-{numbers[-1]}"
    return Item(id_, verdict, f"§{section} {what} ({span})", quote, correct, why, proof, None,
                (), (section, tuple(numbers)), was)


def _text(id_, verdict, where, quote, correct, why="", proof=None, was=""):
    return Item(id_, verdict, where, quote, correct, why, proof, was=was)


S, J, FK = "report_2_3_session.m", "report_2_3_joint_program.m", "report_2_3_fk_path.m"
RECT, IK, FIG6, RT = ("report_3_3_rectangle.m", "report_3_3_ik.m", "report_3_3_figure6.m",
                      "report_3_3_round_trip.m")

AUDIT: tuple[Item, ...] = (
    # --- chapter 1 ---------------------------------------------------------------------------
    _text("1.T1", "correct", "§1.1-1.3", "Dane: θ_i, d_i / Szukane: X_0, Y_0, Z_0 (and the "
          "reverse for IK; statics: drive loads at rest)",
          "the standard statements of forward kinematics, inverse kinematics and statics"),
    _text("1.T2", "odd", "§1, introduction", "W projekcie jest kompletny kod źródłowy za pomocą "
          "którego można wykonać obliczenia a następnie wykreślić wyniki symulacji",
          "complete, yes; runnable as printed, not quite: one statement must be joined (3.M11)"),
    # --- chapter 2 ---------------------------------------------------------------------------
    _text("2.F1", "correct", "§2.2 Table 1", "α: 0 0 0 90° 90°; a: 0 l1 l2 0 l4; d: 0 0 0 d4 0; "
          "θ: θ1 θ2 θ3 180° θ5",
          "the arm's modified-DH table: multiplied out it is robotlab's FK",
          proof=p.table1_is_the_arm),
    _code("2.M1", "correct", "ma_trans.m", _lines(1, 9), "function ma_trans",
          "T=[ cQ -sQ 0 a ; sQ*cA cQ*cA -sA -sA*d ; sQ*sA cQ*sA cA cA*d ; 0 0 0 1 ] ;",
          "Craig's modified DH link transform Rx(α) Tx(a) Rz(θ) Tz(d); inside brackets "
          "'cQ -sQ' is two elements, as intended", proof=p.ma_trans_is_the_link_transform),
    _code("2.M2", "correct", S, _lines(1, 3), "T10, T21, T32", "[T21]=ma_trans(0,8,0,0)",
          "rows 1-3 of Table 1 at θ = 0 with l1 = l2 = 8; printed as computed",
          proof=p.printed_link_matrices),
    _code("2.M3", "odd", S, (4,), "T43", "[T43]=ma_trans(pi/2,0,0,pi)",
          "right; the printed -0.0000 and 0.0000 are cos(π/2) ≈ 6e-17 and its products, "
          "MATLAB's four-decimal display of floating-point zeros", proof=p.printed_t43),
    _code("2.M4", "mistake", S, (5,), "T54", "[T54]=ma_trans(pi/2,7,0,0)",
          "a4 = 5, the L4 of the program (L4=5;) that draws Figure 3",
          "the example uses a4 = 7, so its P0 = [5 0 0 1]' is the tool point of another arm; "
          "with L4 = 5 it is [7 0 0 1]'. (Table 1 and chapter 4 keep l4 symbolic: only the "
          "program gives a number.)", p.example_link_length, was="E1 (narrowed)"),
    _code("2.M5", "odd", S, (6, 7), "P5=[4 0 0 0]' and its P0", "P5=[4 0 0 0]'",
          "right: with w = 0 the chain maps a direction, so P0 = [-4 0 0 0]' is the direction of "
          "the tool link, as printed; the report does not call it a position, and redoes the "
          "product with w = 1", proof=p.direction_vector, was="E2 (not a mistake)"),
    _code("2.G1", "odd", S, (8,), "plot of T21",
          "plot (T21, 'DisplayName','T21', 'YDataSource', 'T21'); figure(gcf)",
          "harmless: plots T21's four columns against the row number (no kinematic meaning); "
          "the joint program's subplot(5,1,1) deletes those axes, no figure of the report "
          "depends on it", proof=p.t21_plot),
    _code("2.M6", "correct", S, (9, 10), "P5=[4 0 0 1]' and its P0",
          "P0=T10*T21*T32*T43*T54*P5",
          "the tool point L5 = 4 along x5: 8 + 8 - 7 - 4 = 5 for the example's a4 = 7 (2.M4)",
          proof=p.tool_point_of_example),
    _code("2.M7", "correct", J, _lines(1, 35), "t and the joint ladder",
          "t=0:0.01:25; … theta2(i)=pi/10*t(i)-pi/2; … theta3(i)=pi/5*t(i)-3*pi; …",
          "five 5-second segments that meet continuously at t = 5, 10, 15, 20 s",
          proof=p.joint_program),
    _code("2.G2", "odd", J, _lines(36, 40), "Figure 2 (subplot(5,1,k),plot)",
          "subplot(5,1,1),plot(t,theta1*180/pi)",
          "right: five panels, angles in degrees, d4 in metres; the code sets no labels, so the "
          "q1(t)…q5(t) axis names the text mentions (2.F2, 2.T1) were added outside the listing",
          proof=p.figure2_unlabelled),
    _text("2.T1", "odd", "§2.3, after Figure 2", "Osie rzędnych przedstawionych powyżej wykresów "
          "opisane są innymi symbolami",
          "true of the lost figure; the listing itself draws no axis labels (2.G2)"),
    _text("2.T2", "correct", "§2.1, §2.4: Rysunek 1, Rysunek 4, 'Ustawienie po czasie t1…t4'",
          "captions of the robot model and of the postures along the program",
          "captions only: the pictures were lost in the text conversion (notebook 03 redraws the "
          "postures from the program)"),
    _formula("2.F2", "correct", "2.3", _lines(1, 5), "axis names", "q_1(t) → θ_1(t) … "
             "q_5(t) → θ_5(t)", "a renaming of the figure's axes"),
    _code("2.M8", "odd", FK, _lines(1, 6), "parameters", "L1=8; L2=8; L3=0; L4=5; L5=4;",
          "right; L3 is never used (Table 1 has a3 = 0, written as 0 in the a-row)"),
    _code("2.M9", "correct", FK, (*_lines(7, 27), 29), "the FK loop",
          "Tpom = Tpom * T; … P0 = Tpom * P5; … xx(j) = P0(1);",
          "the DH rows of Table 1 (ma_trans typed inline) multiplied in order; P5 = [L5,0,0,1]' is "
          "the tool point", proof=p.fk_loop),
    _code("2.M10", "odd", FK, (28,), "zz", "zz(j) = P0(2);",
          "right: the name says z, the value is Y0 (Z0 = 0 for this planar arm)",
          proof=p.zz_is_y),
    _code("2.G3", "odd", FK, (30, 31), "Figure 3", "figure; plot(zz,xx)",
          "right: the tool path in the XY plane, as the caption says, drawn with Y across and X "
          "up (a transposed view; the same choice as Figure 5)", proof=p.zz_is_y,
          was="E3 (a presentation choice)"),
    _text("2.F3", "correct", "§2.4, table 'dla t=0'", "all joint variables 0, θ4 = 180°",
          "the program at t = 0", proof=p.start_posture),
    # --- chapter 3: text and formulas --------------------------------------------------------
    _text("3.T1", "correct", "§3, introduction", "odwrotne zadanie kinematyki zostanie "
          "wyznaczone tylko do układu współrzędnych nr 3",
          "a choice: the arm is redundant (five joints, three planar task coordinates)"),
    _text("3.T2", "correct", "§3.2, text around the formulas", "W modelu manipulatora … ruch "
          "odbywa się w dwóch wymiarach; … porównanie indeksów tych macierzy",
          "the arm is planar (Z0 = 0, 2.M10), and equating entries of 0T3 and the desired pose "
          "is the method", proof=p.zz_is_y),
    _formula("3.F1", "correct", "3.1", (1, 2), "general link matrix", "^{i-1}_iT = [cθ -sθ 0 "
             "a; sθcα cθcα -sα -sα·d; …]", "the modified DH transform (= ma_trans)",
             proof=p.ma_trans_is_the_link_transform),
    _formula("3.F2", "correct", "3.2", _lines(1, 4), "0T1, 1T2, 2T3 and 0T3 = 0T1·1T2·2T3",
             "^1_2T = [C2 -S2 0 L1; S2 C2 0 0; …]", "rows 1-3 of Table 1",
             proof=p.link_matrices),
    _formula("3.F3", "mistake", "3.2", (5,), "the product 0T1·1T2", "C2*C2-S1*S2 … "
             "-S1*S2+C1*C1", "C1*C2-S1*S2 in both entries",
             "typos in the intermediate matrix; the next step (the full 0T3) is right",
             p.intermediate_product, was="E4"),
    _formula("3.F4", "correct", "3.2", _lines(6, 10), "desired pose and the system",
             "X0 = (c1·c2 - s1·s2)·L2 + c1·L1; Y0 = …; cφ = …",
             "entries (1,4), (2,4), (1,1) of 0T3 (c12, s12 meaning cos, sin of θ1 + θ2)",
             proof=p.system_of_equations),
    _formula("3.F5", "mistake", "3.2", (11,), "definition of s12, c12",
             "s12 = sin(θ1 - θ2), c12 = cos(θ1 - θ2)", "sin(θ1 + θ2), cos(θ1 + θ2)",
             "sum formula: c1c2 - s1s2 = cos(θ1 + θ2)", p.sum_formula, was="E5"),
    _formula("3.F6", "correct", "3.2", (12, 13), "moved and squared", "X0 - c1·L1 = c12·L2 …",
             "algebra"),
    _formula("3.F7", "mistake", "3.2", (14, 15), "sum of the squares",
             "= (c_1 L_2)^2 + (s_1 L_2)^2 = (c_1^2 + s_1^2)·L_2^2",
             "(c12·L2)² + (s12·L2)² = L2²", "wrong terms, right value L2²", p.squared_terms,
             was="E6"),
    _formula("3.F8", "correct", "3.2", _lines(16, 23), "expansion and the substitution",
             "(X0² + Y0² - L2² + L1²)/(2L1) = X0·c1 + Y0·s1; (a + c)u² - 2bu + (c - a) = 0",
             "every step an identity", proof=p.elimination),
    _formula("3.F9", "mistake", "3.2", (24, 25), "roots of the quadratic",
             "u = (b ± √(b² - a² - c²))/(a + c)", "u = (b ± √(a² + b² - c²))/(a + c)",
             "quadratic formula: b² - (a + c)(c - a) = a² + b² - c²", p.discriminant, was="E7"),
    _formula("3.F10", "correct", "3.2", _lines(26, 29), "a, b, c for θ1",
             "c = (X0² + Y0² - L2² + L1²)/(2·L1); a = X0; b = Y0", "matches formula 19"),
    _formula("3.F11", "mistake", "3.2", (30,), "θ1", "√(Y0² - X0² - (…)²)",
             "√(X0² + Y0² - c²)", "3.F9 applied; negative for reachable targets",
             p.theta1_radicand, was="E8"),
    _formula("3.F12", "correct", "3.2", (31, 32), "the Y equation", "(Y0 - s1·L1)/L2 = "
             "s1·c2 + c1·s2", "entry (2,4) of 0T3 rearranged"),
    _formula("3.F13", "mistake", "3.2", (33,), "θ2", "√(c1² - s1² - ((Y0 - s1·L1)/L2)²)",
             "θ2 = atan2(±√(1 - k²), k), k = (X0² + Y0² - L1² - L2²)/(2·L1·L2)",
             "3.F9 applied (s1² + c1² - …); and one equation's two roots cannot say which also "
             "satisfies the X equation", p.theta2_formula, was="E9"),
    _formula("3.F14", "correct", "3.2", (34,), "cφ equation", "c∅ = (c1·c2 - s1·s2)·c3 + "
             "(-c1·s2 - s1·c2)·s3", "entry (1,1) of 0T3"),
    _formula("3.F15", "mistake", "3.2", (35,), "θ3",
             "√((-c1·s2 - s1·c2)² - (c1·c2 - s1·s2)² - c∅²)", "θ3 = φ - θ1 - θ2",
             "3.F9 applied (the radicand is sin²φ); and cos φ alone gives θ3 = ±φ - θ1 - θ2: "
             "the sign of φ is lost", p.theta3_formula, was="E10"),
    _formula("3.F16", "correct", "3.2", (36,), "domain", "L1 > 0; L2 > 0; L4 > 0 … Dalsze "
             "wyznaczenie dziedziny pozostawiam czytelnikowi",
             "true, and incomplete by the report's own word (the rest is left to the reader; "
             "notebook 04 does it)", was="E11 (not a mistake)"),
    # --- chapter 3: listings -----------------------------------------------------------------
    _code("3.M1", "odd", RECT, _lines(1, 7), "set-up", "clear clc clear L1=8; L2=8; "
          "t=0:0.01:20; [m n]=size(t);", "right; the second clear is redundant"),
    _code("3.M2", "correct", RECT, _lines(8, 22), "the rectangle ladder",
          "y(i)=-2*t(i)+5; … x(i)=t(i)-4; … y(i)=2*t(i)-25; … x(i)=-t(i)+21;",
          "four 5-second sides of the rectangle x ∈ [1, 6], y ∈ [-5, 5]",
          proof=p.rectangle_path),
    _code("3.G1", "correct", RECT, _lines(23, 25), "Figure 5, x(t) and y(t)",
          "figure(1) subplot(3,1,1),plot(t,x) subplot(3,1,2),plot(t,y)", "the path's coordinates"),
    _code("3.G2", "odd", RECT, (26,), "Figure 5, the path", "subplot(3,1,3),plot(y,x)",
          "right: the rectangle with y across and x up, the choice of Figure 3 (2.G3)",
          was="E17 (a presentation choice)"),
    _code("3.M3", "odd", IK, (1, 2, 3, 4, 13), "set-up and loop",
          "fi=0; t=0:0.01:20;% vector of time [m n]=size(t); for j=1:1:n",
          "right; t and n are recomputed with the same values; fi enters only as cos(fi)"),
    _code("3.M4", "mistake", IK, _lines(5, 12), "the three square roots",
          "sqrt( y(j)^2-x(j)^2- ( (x(j)^2+y(j)^2-L2^2+L1^2)/(2*L1) )^2 )",
          "the radicands a² + b² - c² (3.F11, 3.F13; θ3 = fi - th1 - th2)",
          "the code inherits 3.F11, 3.F13, 3.F15: complex angles at about half (th1) to all (th3) "
          "of the samples, and wrong ones where they are real", p.complex_and_wrong,
          was="E14 (restated: 'most' overstated th1, and the real samples are wrong too)"),
    _code("3.M5", "mistake", IK, (7, 8), "th2(j)=…, under the root",
          "((y(j)- sin(th1(j))*L2)/(L2))",
          "(y(j)-sin(th1(j))*L1)/L2, as in the same line's denominator",
          "L2 for L1; invisible with the report's L1 = L2 = 8", p.l2_for_l1, was="E12"),
    _code("3.M6", "mistake", IK, _lines(7, 9), "th2(j)=…, the root", "2*atan((cos(th1(j))+sqrt(",
          "the root that also satisfies the X equation (or θ2 = atan2(±√(1 - k²), k) with the "
          "branch of θ1)",
          "a fixed '+' root of the Y equation is not tied to th1's elbow", p.theta2_root_choice,
          was="new"),
    _code("3.M7", "mistake", IK, (12,), "th3(j)=…, denominator",
          "(cos(th1(j))*cos(th2(j))-sin(th2(j))*sin(th2(j))+cos(fi) )",
          "cos(th1)*cos(th2) - sin(th1)*sin(th2) + cos(fi)", "typo", p.theta3_denominator,
          was="E13"),
    _code("3.M8", "mistake", IK, _lines(10, 12), "th3(j)=…, the half-angle step",
          "th3(j)=2*atan( (-cos(th1(j))*sin(th2(j))-sin(th1(j))*cos(th2(j))+sqrt(",
          "th3 = fi - th1 - th2",
          "at fi = 0 the quadratic has a double root: even the corrected radicand is zero up to "
          "rounding, and its square root turns rounding into complex angles", p.theta3_double_root,
          was="new"),
    _code("3.G3", "mistake", FIG6, _lines(1, 7), "Figure 6", "subplot(3,1,1),plot(t,th1)",
          "plot real angles (from correct formulas), or real and imaginary parts separately",
          "th1..th3 are complex (3.M4): plot draws their real parts only (MATLAB warns, Octave "
          "is silent), which are no joint angles of any posture on the rectangle",
          p.figure6_real_parts, was="new"),
    _code("3.M9", "mistake", RT, (1,), "P3", "P3 = [5 0 0 1]';",
          "[0 0 0 1]', the origin of frame 3 that the IK placed on the rectangle",
          "a point 5 along x3 comes back shifted, not on the rectangle", p.p3_point, was="E15"),
    _code("3.M10", "correct", RT, (2, 3, 4, 5, 6, 7, 8, 15, 16, 18), "the loop, P0 and xx",
          "c1=cos(th1(k)); … P0 = T*P3; xx(k)=P0(1);", "0T3 of §3.2 evaluated per sample",
          proof=p.round_trip_matrix),
    _code("3.M11", "mistake", RT, _lines(9, 14), "the matrix T", "T= [ (c1*c2-s1*s2)*c3+",
          "one statement: '...' after the second row's 0 (MATLAB: after every broken line); the "
          "entries themselves are 0T3",
          "as printed the second row ends after '0' and cannot run: Octave stops with "
          "'vertical dimensions mismatch (1x4 vs 1x3)', MATLAB already at the newline inside "
          "row 1's parentheses (Octave continues there, and in the th lines). Whether the "
          "breaks are the report's or its page's, the listing cannot be typed in as printed; "
          "robotlab_tools/report/listings/ joins this one row", p.round_trip_syntax, was="new"),
    _code("3.M12", "mistake", RT, (17,), "yy", "yy(k)=P0(3);", "yy(k)=P0(2);",
          "P0(3) is z, 0 for every planar posture: the 'path' collapses onto a line",
          p.yy_is_z, was="E16"),
    _code("3.G4", "mistake", RT, (19,), "the round trip's plot", "plot(yy,xx)",
          "figure; plot(xx,yy) in a figure of its own",
          "no figure call: it draws into the current axes, the θ3 panel of Figure 6, replacing "
          "its curve and labels by a vertical line at yy = 0", p.round_trip_in_figure6,
          was="new"),
    # --- chapter 4 ---------------------------------------------------------------------------
    _text("4.T1", "correct", "§4, goal", "Celem analizy statycznej jest uzyskanie informacji o "
          "siłach …", "the statics task"),
    _formula("4.F1", "odd", "4", (1,), "tool force", "^6f_6 = [f6x f6y f6z]ᵀ (n6 = 0)",
             "right, with a convention the report does not state: Craig's recursion makes f6 the "
             "force the tool exerts on its environment (the drive loads then equal Jᵀ F)",
             was="S5 (an omission, not a mistake)"),
    _text("4.T5", "correct", "§4, before each step", "Przejdźcie z siłą do układu i = 5; "
          "Obciążenia wyznaczone w układzie i = 5 będą występowały również w układzie i = 4 …",
          "the recursion carries each frame's load to the next frame towards the base"),
    _text("4.T2", "mistake", "§4, frame 5", "„wirtualny” układ nr 6 jest identyczny jak układ nr 5",
          "frame 6 has frame 5's orientation, its origin L5 along x5",
          "wording only: the formulas use ⁵P₆ = [L5, 0, 0] correctly", p.frame6, was="S4"),
    _formula("4.F2", "correct", "4", _lines(2, 5), "frame 5 and l5",
             "^5n_5 = [0, -L5·f5z, L5·f5y]ᵀ; l5 = n5z", "the recursion at frame 5",
             proof=p.frames_5_and_4),
    _formula("4.F3", "correct", "4", _lines(6, 10), "frame 4 and l4",
             "^4f_4 = [c5·f6x - s5·f6y, -f6z, s5·f6x + c5·f6y]ᵀ; l4 = f4z",
             "the recursion at frame 4", proof=p.frames_5_and_4),
    _formula("4.F4", "mistake", "4", (11,), "³₄R", "[-1 0 0; 0 0 -1; 0 1 0]",
             "[-1 0 0; 0 0 -1; 0 -1 0]", "the rotation of ma_trans(π/2, 0, d4, π): the report's "
             "own T43", p.r34, was="S1"),
    _formula("4.F5", "mistake", "4", (12,), "³f₃", "[-f4x, -f4z, f4y]ᵀ", "[-f4x, -f4z, -f4y]ᵀ",
             "4.F4; the wrong f3z also reaches n3x, f2z, n2y, f1z, n1y (loads on the structure)",
             p.f3_sign, was="S2 (consequences added)"),
    _formula("4.F6", "correct", "4", (13,), "the frame-3 moment equation",
             "^3n_3 = ³₄R·⁴n₄ + ³P₄ × ³f₃", "the recursion (³P₄ = [0, -d4, 0] is right)"),
    _formula("4.F7", "mistake", "4", (14,), "³n₃", "n3z = n4y + d4·f3x", "n3z = -n4y + d4·f3x",
             "4.F4; l3, l2, l1 are then all off by 2·n4y (l4, l5 are right)",
             p.n3_and_drive_loads, was="S3"),
    _formula("4.F8", "correct", "4", _lines(15, 25), "l3; frames 2 and 1; l2, l1",
             "^2n_2 = [c3·n3x - s3·n3y, s3·n3x + c3·n3y - L2·f2z, n3z + L2·f2y]ᵀ; l2 = n2z …",
             "the recursion; its values inherit 4.F5 and 4.F7", proof=p.later_frames),
    _text("4.T3", "correct", "§4, headings for i = 5, 4, 3, 1", "Wyznaczenie wartości momentu "
          "napędowego (i = 5, 3, 1) / siły napędowej (i = 4)",
          "revolute joints carry a moment, the slide (joint 4) a force"),
    _text("4.T4", "mistake", "§4, heading for i = 2", "Wyznaczenie wartości siły napędowej dla "
          "układu i = 2", "momentu napędowego: joint 2 is revolute, l2 = n2z is a moment",
          "the formula below it is right", p.drive_2_is_a_moment, was="new"),
)

_BY_ID = {entry.id: entry for entry in AUDIT}


def item(id_: str) -> Item:
    """The audit item with this id (KeyError naming the id if there is none)."""
    try:
        return _BY_ID[id_]
    except KeyError:
        raise KeyError(f"no audit item {id_!r}; ids are like '3.M4'") from None


def errata(chapter: str | None = None) -> list[Item]:
    """The mistakes, in the report's order (of one chapter: '2', '3', '4')."""
    return [i for i in AUDIT if i.verdict == "mistake" and chapter in (None, i.chapter)]


def checked(chapter: str | None = None) -> list[Item]:
    """What the audit found right (correct, or odd but correct)."""
    return [i for i in AUDIT if i.verdict != "mistake" and chapter in (None, i.chapter)]


def prove(id_: str) -> p.Evidence:
    """Run an item's proof."""
    proof = item(id_).proof
    if proof is None:
        raise ValueError(f"audit item {id_} has no proof to run (nothing to compute)")
    return proof()


@dataclass(frozen=True)
class AuditTable:
    """A table of audit items; renders as HTML in a notebook. The 'proven' column comes from
    running each proof now, so a broken proof shows as ✗."""

    items: tuple[Item, ...]
    columns: tuple[str, ...]

    def rows(self) -> list[list[str]]:
        out = []
        for entry in self.items:
            evidence = entry.proof() if entry.proof else None
            proven = (NOTHING_TO_COMPUTE if evidence is None
                      else ("✓" if evidence.holds else "✗ NOT PROVEN"))
            values = {"id": entry.id, "where": entry.where, "the report says": entry.quote,
                      "correct": entry.correct, "why": entry.why,
                      "verdict": VERDICTS[entry.verdict], "why it is right": entry.correct,
                      "proven": proven, "was": entry.was}
            out.append([values[c] for c in self.columns])
        return out

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{html.escape(c)}</th>" for c in self.columns)
        body = "".join("<tr>" + "".join(f"<td style='text-align:left'>{html.escape(v)}</td>"
                                        for v in row) + "</tr>" for row in self.rows())
        return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"

    def __repr__(self) -> str:
        proven = self.columns.index("proven")
        return "\n".join(f"{row[0]:6} {row[proven]:4} {row[1]}" for row in self.rows()) \
            or "(no items)"


# What a reader needs; the audit's bookkeeping (each item's "was": its number in earlier
# audits) stays in the registry (Item.was) and out of the chapters' tables.
# The 'proven' column of an item whose check is reading, not computing (wording, a convention).
NOTHING_TO_COMPUTE = "— (read, not computed)"
ERRATA_COLUMNS = ("id", "where", "the report says", "correct", "why", "proven")
CHECKED_COLUMNS = ("id", "where", "verdict", "the report says", "why it is right", "proven")


def _chosen(found: list[Item], ids: Sequence[str] | None, what: str) -> tuple[Item, ...]:
    if ids is None:
        return tuple(found)
    wrong = [i for i in ids if item(i) not in found]
    if wrong:
        raise ValueError(f"{', '.join(wrong)}: not among the {what} of that chapter")
    return tuple(item(i) for i in ids)


def errata_table(chapter: str | None = None, *, ids: Sequence[str] | None = None) -> AuditTable:
    """The errata of a report chapter ('2', '3', '4'; None: all), or only those of ``ids``
    (a notebook's share of them, in that order), proofs run.

    >>> [row[0] for row in errata_table(ids=["3.M9", "3.M12"]).rows()]
    ['3.M9', '3.M12']
    """
    return AuditTable(_chosen(errata(chapter), ids, "errata"), ERRATA_COLUMNS)


def checked_table(chapter: str | None = None, *, ids: Sequence[str] | None = None) -> AuditTable:
    """What the audit checked in a report chapter (or of ``ids``) and found right."""
    return AuditTable(_chosen(checked(chapter), ids, "checked items"), CHECKED_COLUMNS)
