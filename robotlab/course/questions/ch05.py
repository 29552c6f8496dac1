"""Chapter 05 (the IK trajectory, resolved-rate motion): check-yourself questions."""

from __future__ import annotations

import numpy as np

from robotlab.course.quiz import Choice, Number, Option


def _null_space_dimension() -> int:
    """5 joints minus the rank of the planar task Jacobian at a regular posture."""
    from robotlab import report_arm
    from robotlab.algorithms.resolved_rate import PLANAR_ROWS

    J = report_arm().jacobian([0.5, 1.0, 1.0, 2.5, 0.3])[PLANAR_ROWS]  # noqa: N806
    return J.shape[1] - np.linalg.matrix_rank(J)


def _damping_shrink() -> float:
    """How many times shorter the damped step is than the pseudo-inverse step along a direction
    of singular value 0.001, with damping 0.01 (J diagonal: its singular values are its entries)."""
    from robotlab.algorithms.resolved_rate import dls_step

    J = np.diag([1.0, 0.001])  # noqa: N806
    dx = np.array([0.0, 1.0])
    return float(dls_step(J, dx, 0.0)[1] / dls_step(J, dx, 0.01)[1])


def _report_yy() -> float:
    """The largest |yy| of the report's round trip (yy = P0(3))."""
    from robotlab.algorithms import trajectory as tr
    from robotlab.course import report_code

    t = np.linspace(0, 20, 2001)
    xy = tr.report_rectangle().positions(t)
    _, yy = report_code.matlab_round_trip(*report_code.matlab_ik(xy[:, 0], xy[:, 1], 0.0))
    return float(np.abs(yy).max())


QUESTIONS = (
    Number(
        "05.1",
        r"The report's round trip computes P0 = T · P3 with T the matrix ${}^0_3T$ (listing "
        "line 9) and P3 = [5 0 0 1]' (line 1), and keeps yy(k) = P0(3) (line 17). Before you read "
        "on: what is the largest |yy| over the whole rectangle, whatever angles the IK gave?",
        0, why="P0(3) is the z coordinate, and every posture of this planar arm has z = 0 "
               r"(the third row of ${}^0_3T$ is [0 0 1 0]): the report's 'path' is the line "
               "yy = 0 (erratum 3.M12). The y coordinate is P0(2).",
        hint="Which coordinate is the third entry of a homogeneous point [x y z 1]', and what "
             "is it for a planar arm?",
        tolerance=1e-6, mistakes=(
            (5, "5 is the x offset of the point P3 = [5 0 0 1]' in frame 3 (erratum 3.M9); "
                "the third entry of P0 is z, not a length along x3."),
            (10, "10 is the y extent of the rectangle; the report's yy is not y but z.")),
        computed=_report_yy),
    Number(
        "05.2",
        "The planar task of the report's arm has three coordinates (x, y, ψ) and the arm five "
        "joints. At a posture where the 3 × 5 task Jacobian J has full rank, how many "
        "dimensions has its null space, the joint velocities that leave the tool at rest?",
        2, why="dim null(J) = n − rank J = 5 − 3 = 2: two independent ways to move the joints "
               "(for instance d4 and θ5, with θ1-θ3 compensating) without moving the tool. "
               "That is the room a secondary objective has.",
        hint="Rank-nullity: the null space of an m × n matrix of rank r has n − r dimensions.",
        tolerance=0.1, mistakes=(
            (3, "3 is the rank of J, the number of task coordinates the joints can move; the "
                "null space is what is left of the 5 joint directions."),
            (5, "5 is the number of joints. Three of those directions are used up by moving "
                "the tool; only the rest leaves it still."),
            (0, "That would be a non-redundant arm (as many joints as task coordinates, as "
                "the report's 3-joint problem to frame 3). Here there are two joints more.")),
        computed=_null_space_dimension),
    Number(
        "05.3",
        "Near a singular posture one singular value of J has dropped to σ = 0.001, and the "
        "damping is λ = 0.01. Along that direction, how many times smaller is the damped "
        "least-squares joint step than the pseudo-inverse (least-norm) step?",
        101, why="The pseudo-inverse's gain is 1/σ, the damped one σ/(σ² + λ²); their ratio "
                 "is (σ² + λ²)/σ² = 1 + (λ/σ)² = 1 + 10² = 101. The joint step stays "
                 "bounded, and the price is that the tool moves only 1/101 of what was asked "
                 "in that direction: a tracking error, which the next step feeds back.",
        hint="Divide the two gains, 1/σ and σ/(σ² + λ²), and simplify before you put numbers "
             "in.",
        tolerance=0.5, mistakes=(
            (10, "10 is λ/σ; the ratio of the gains is 1 + (λ/σ)², with the square."),
            (100, "Close: (λ/σ)² is 100, but the ratio is (σ² + λ²)/σ² = 1 + (λ/σ)²."),
            (1, "That would hold for σ ≫ λ, far from a singularity; here σ is ten times "
                "smaller than λ."),
            (50, "50 = 1/(2λ) is the largest gain the damped step ever has (at σ = λ), not "
                 "the ratio of the two gains at σ = 0.001.")),
        computed=_damping_shrink),
    Choice(
        "05.4",
        "The tool is to go from pose A to pose B. One controller interpolates the joints "
        "linearly from IK(A) to IK(B); the other steps the tool along the line A-B by "
        "resolved rates. Which gives a straight tool path?",
        (Option("Both: they start and end at the same poses.",
                "Same ends, different paths: forward kinematics is nonlinear, so a straight "
                "line in joint space maps to a curve in the plane."),
         Option("Joint-space interpolation, because every joint moves at constant speed.",
                "Constant joint speeds make the tool sweep arcs (θ1 alone turns the tool on "
                "a circle about the base); their sum is a curve, not a line."),
         Option("Resolved-rate motion: it computes the joint step for each small piece of "
                "the line.",
                "It inverts J along the path, so the tool is on the line at every step (up "
                "to a small integration error); joint-space interpolation only meets the "
                "line at its ends.", right=True))),
)
