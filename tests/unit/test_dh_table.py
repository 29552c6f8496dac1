"""The DH table type: construction, validation, display."""

import numpy as np
import pytest
import sympy as sp

import robotlab as rl


def test_report_table_rows_match_table_1():
    t1, t2, t3, d4, t5 = rl.report_arm().variables
    rows = [rl.report_arm().dh.row(i) for i in range(1, 6)]
    assert rows == [(0, 0, 0, t1), (0, 8, 0, t2), (0, 8, 0, t3), (sp.pi / 2, 0, d4, sp.pi),
                    (sp.pi / 2, 5, 0, t5)]
    assert rl.report_arm().dh.kinds == "RRRPR"


def test_table_renders_like_table_1():
    table = rl.report_arm().dh
    text = str(table).splitlines()
    assert text[0].split() == ["i", "α_i-1", "a_i-1", "d_i", "θ_i", "joint"]
    assert text[4].split() == ["4", "90°", "0", "d₄", "180°", "prismatic"]
    html = table._repr_html_()
    assert html.count("<tr>") == 6 and "α<sub>i-1</sub>" in html and "θ₅" in html
    latex = table._repr_latex_()
    assert r"90^\circ & 0 & d_{4} & 180^\circ" in latex


def test_offsets_are_shown_in_degrees():
    table = rl.DHTable([rl.revolute(offset=rl.deg(-90)), rl.revolute(alpha=0.5)])
    assert str(table).splitlines()[1].split()[4:6] == ["θ₁", "-"]
    assert "θ₁ - 90°" in str(table)


def test_from_rows_detects_joint_types_and_offsets():
    t1, d2, t3 = sp.symbols("theta1 d2 theta3")
    table = rl.DHTable.from_rows([(0, 0, 0, t1 + sp.pi / 2), (sp.pi / 2, 1, d2 + 3, 0),
                                  (0, 0, 0, t3)], [t1, d2, t3])
    assert table.kinds == "RPR"
    assert table.joints[0].theta == sp.pi / 2
    assert table.joints[1].d == 3


T1, D1, T2 = sp.symbols("theta1 d1 theta2")


@pytest.mark.parametrize(("rows", "variables", "message"), [
    ([(0, 0, 0, 0)], [T1], "row 1 has no joint variable"),
    ([(0, 0, D1, T1), (0, 1, 0, 0)], [T1, D1], "more than one joint variable"),
    ([(T1, 0, 0, 0)], [T1], "cannot be in alpha"),
    ([(0, 0, 0, 2 * T1)], [T1], "is not 'theta1 \\+ constant'"),
    ([(0, 0, 0)], [T1], "a DH row has 4"),
    ([(0, 0, 0, T1)], [T1, T2], "1 rows but 2 joint variables"),
    ([(0, 0, 0, T1), (0, 1, 0, T1)], [T1, T2], "used more than once"),
])
def test_bad_rows_say_what_is_wrong(rows, variables, message):
    with pytest.raises(ValueError, match=message):
        rl.DHTable.from_rows(rows, variables)


def test_float_angles_become_exact():
    joint = rl.revolute(alpha=np.pi / 2, a=0.4318)
    assert joint.alpha == sp.pi / 2
    assert joint.a == sp.Rational(2159, 5000)


@pytest.mark.parametrize(("kwargs", "error"), [
    (dict(a=float("nan")), "must be finite"), (dict(limits=(1, -1)), "low < high"),
])
def test_bad_joint_parameters(kwargs, error):
    with pytest.raises(ValueError, match=error):
        rl.revolute(**kwargs)


def test_table_errors():
    with pytest.raises(ValueError, match="at least one joint"):
        rl.DHTable([])
    with pytest.raises(ValueError, match="unknown DH convention"):
        rl.DHTable([rl.revolute()], convention="craig")
    with pytest.raises(TypeError, match="must be a Joint"):
        rl.DHTable([(0, 0, 0, 0)])
    with pytest.raises(ValueError, match="distinct"):
        rl.DHTable([rl.revolute(name="q"), rl.revolute(name="q")])
