"""The report's listings as GNU Octave runs them (``tests/fixtures/octave/``, written by
``robotlab_tools/report/octave.py``) against their numpy transcription
``robotlab.course.report_code``, the figure replay ``robotlab.course.report_figures`` and
robotlab's own kinematics.

The fixture tests run everywhere. ``test_octave_reproduces_the_fixtures`` runs the listings
in Octave again; it skips where Octave is not installed, except under CI (CI=true), where it
must run (``.ci/run`` installs Debian's ``octave``).
"""

from __future__ import annotations

import os
import shutil
import subprocess

import numpy as np
import pytest

import robotlab as rl
from robotlab.algorithms import trajectory as tr
from robotlab.course import errata_proofs, report_code, report_figures
from robotlab_tools.report import octave as octave_report

ARRAYS, FIGURES = octave_report.load_fixtures()
JOINTS = ["theta1", "theta2", "theta3", "d4", "theta5"]


def assert_same(ours, octave, atol=1e-9):
    """Real and imaginary parts separately, NaN where Octave has NaN."""
    ours, octave = np.asarray(ours), np.asarray(octave)
    assert ours.shape == octave.shape
    np.testing.assert_allclose(np.real(ours), np.real(octave), rtol=0, atol=atol)
    np.testing.assert_allclose(np.imag(ours), np.imag(octave), rtol=0, atol=atol)


@pytest.mark.parametrize(("name", "row"), [
    ("T10", (0, 0, 0, 0)), ("T21", (0, 8, 0, 0)), ("T32", (0, 8, 0, 0)),
    ("T43", (np.pi / 2, 0, 0, np.pi)), ("T54", (np.pi / 2, 7, 0, 0)),
])
def test_session_link_matrices(name, row):
    assert_same(report_code.ma_trans(*row), ARRAYS[name], atol=1e-15)


def test_session_printed_numbers_are_octaves_to_four_decimals():
    """The report's printed T43 and both P0 (typed in) are Octave's values, rounded."""
    printed_t43 = [[-1, 0, 0, 0], [0, 0, -1, 0], [0, -1, 0, 0], [0, 0, 0, 1]]
    np.testing.assert_allclose(ARRAYS["T43"], printed_t43, atol=5e-5)
    np.testing.assert_allclose(ARRAYS["P0_direction"], [-4, 0, 0, 0], atol=5e-5)
    np.testing.assert_allclose(ARRAYS["P0_point"], [5, 0, 0, 1], atol=5e-5)


def test_joint_program_and_fk_path():
    t = ARRAYS["fk_t"]
    np.testing.assert_array_equal(t, tr.report_times())
    ladder = np.array([report_code.joint_ladder(ti) for ti in t])
    octave_q = np.column_stack([ARRAYS[f"fk_{name}"] for name in JOINTS])
    assert_same(ladder, octave_q, atol=1e-12)
    xx, zz = report_code.matlab_fk_path(*octave_q.T)
    assert_same(xx, ARRAYS["fk_xx"], atol=1e-12)
    assert_same(zz, ARRAYS["fk_zz"], atol=1e-12)


def test_fk_path_is_robotlabs_tool_position():
    """A second method: robotlab's FK (generated from sympy) gives Octave's xx = X0, zz = Y0."""
    q = np.column_stack([ARRAYS[f"fk_{name}"] for name in JOINTS])
    position = rl.report_arm().fk(q)[:, :3, 3]
    assert_same(position[:, 0], ARRAYS["fk_xx"], atol=1e-12)
    assert_same(position[:, 1], ARRAYS["fk_zz"], atol=1e-12)


def test_rectangle():
    t = ARRAYS["ik_t"]
    np.testing.assert_array_equal(t, np.linspace(0, 20, 2001))
    xy = np.array([report_code.rectangle_ladder(ti) for ti in t])
    assert_same(xy, np.column_stack([ARRAYS["ik_x"], ARRAYS["ik_y"]]), atol=0)
    assert_same(tr.report_rectangle().positions(t), xy, atol=1e-12)


def test_ik_lines_real_and_imaginary_parts():
    th = report_code.matlab_ik(ARRAYS["ik_x"], ARRAYS["ik_y"], 0.0)
    for name, ours in zip(["th1", "th2", "th3"], th, strict=True):
        assert_same(ours, ARRAYS[f"ik_{name}"])
    complex_samples = [int((np.imag(ARRAYS[f"ik_{name}"]) != 0).sum()) for name in
                       ["th1", "th2", "th3"]]
    assert complex_samples == [956, 1307, 2001]


def test_plain_numpy_complex_arithmetic_flips_imaginary_parts():
    """Why MatlabArray exists: numpy's signed zeros put sqrt on the other side of its branch
    cut wherever y < 0 (-0 imaginary part of y**2), and the sign carries on from there."""
    x, y = ARRAYS["ik_x"].astype(complex), ARRAYS["ik_y"].astype(complex)
    c = (x**2 + y**2) / 16
    th1 = 2 * np.arctan((y + np.sqrt(y**2 - x**2 - c**2)) / (x + c))
    flipped = np.abs(th1.imag - ARRAYS["ik_th1"].imag) > 1e-9
    assert flipped.sum() == 477
    np.testing.assert_allclose(th1.imag[flipped], -ARRAYS["ik_th1"].imag[flipped], atol=1e-12)
    assert (y.real[flipped] < 0).all()


def test_round_trip():
    xx, yy = report_code.matlab_round_trip(*(ARRAYS[f"ik_{name}"] for name in
                                             ["th1", "th2", "th3"]))
    assert_same(xx, ARRAYS["rt_xx"])
    assert_same(yy, ARRAYS["rt_yy"], atol=0)


def _summary(figure: report_figures.Figure) -> list:
    return [(axes.xlabel, axes.ylabel,
             [(len(line.y), [line.x.min(), line.x.max()], [line.y.min(), line.y.max()],
               line.y.sum()) for line in axes.lines]) for axes in figure.axes]


def _octave_summary(figure: dict) -> list:
    return [(axes["xlabel"], axes["ylabel"],
             [(line["n"], line["x_range"], line["y_range"], line["y_sum"])
              for line in axes["lines"]]) for axes in figure["axes"]]


@pytest.mark.parametrize(("chapter", "replay", "last_states"), [
    ("chapter2", report_figures.chapter2_figures, ["Figure 2", "Figure 3"]),
    ("chapter3", report_figures.chapter3_figures, ["Figure 5", "Figure 6, after the round trip"]),
])
def test_figures_are_what_octave_draws(chapter, replay, last_states):
    """Every figure the code leaves behind, axes by axes: labels, lines, data ranges."""
    figures = replay()
    ours = [_summary(figures[name]) for name in last_states]
    octave = [_octave_summary(figure) for figure in FIGURES[chapter]]
    assert len(ours) == len(octave)
    for our_figure, octave_figure in zip(ours, octave, strict=True):
        assert len(our_figure) == len(octave_figure)
        for (xl, yl, lines), (oxl, oyl, olines) in zip(our_figure, octave_figure, strict=True):
            assert (xl, yl) == (oxl, oyl)
            assert len(lines) == len(olines)
            for line, oline in zip(lines, olines, strict=True):
                assert line[0] == oline[0]
                np.testing.assert_allclose(np.hstack(line[1:]), np.hstack(oline[1:]),
                                           rtol=1e-12, atol=1e-9)


def require_octave() -> None:
    """Skip where GNU Octave is missing, except under CI, where it must be there."""
    if shutil.which("octave") is None:
        if os.environ.get("CI"):
            pytest.fail("CI needs GNU Octave for the report's listings (apt-get install octave)",
                        pytrace=False)
        pytest.skip("no GNU Octave on this machine: the listings are not re-run (they are in CI)")


def test_octave_reproduces_the_fixtures():
    require_octave()
    arrays, figures = octave_report.run_octave()
    assert arrays.keys() == ARRAYS.keys()
    for name, value in arrays.items():
        assert_same(value, ARRAYS[name], atol=0)
    assert figures == FIGURES


def test_octave_rejects_the_printed_matrix():
    """Erratum 3.M11, in Octave itself: the round trip's matrix as printed does not run."""
    require_octave()
    script = ("c1=1; s1=0; c2=1; s2=0; c3=1; s3=0; L1=8; L2=8;\n"
              + errata_proofs.ROUND_TRIP_T + "\n")
    done = subprocess.run([octave_report.octave_executable(), "--no-gui", "--norc", "--quiet",
                           "--eval", script], capture_output=True, text=True, timeout=120)
    assert done.returncode != 0
    assert "vertical dimensions mismatch (1x4 vs 1x3)" in done.stderr
