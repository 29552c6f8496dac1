"""Chapter 05 (the IK trajectory, resolved-rate motion): check-yourself questions."""

from __future__ import annotations

import numpy as np

from robotlab.quiz import Choice, Number, Option


def _null_space_dimension() -> int:
    """5 joints minus the rank of the planar task Jacobian at a regular posture."""
    from robotlab import report_arm
    from robotlab.resolved_rate import PLANAR_ROWS

    J = report_arm().jacobian([0.5, 1.0, 1.0, 2.5, 0.3])[PLANAR_ROWS]  # noqa: N806
    return J.shape[1] - np.linalg.matrix_rank(J)


def _report_yy() -> float:
    """The largest |yy| of the report's round trip (yy = P0(3))."""
    from robotlab import report_code
    from robotlab import trajectory as tr

    t = np.linspace(0, 20, 2001)
    xy = tr.report_rectangle().positions(t)
    _, yy = report_code.matlab_round_trip(*report_code.matlab_ik(xy[:, 0], xy[:, 1], 0.0))
    return float(np.abs(yy).max())


QUESTIONS = (
    Number(
        "05.1",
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
    Choice(
        "05.2",
        "Damped least squares minimises |J dq − dx|² + λ² |dq|². What does a larger damping "
        "λ buy, and what does it cost?",
        (Option("Smaller, bounded joint steps near a singularity, paid for by a tool that "
                "lags behind the commanded dx (a tracking error).",
                "Right: each singular value σ of J gets the gain σ/(σ² + λ²) instead of 1/σ. "
                "Far from singularities (σ ≫ λ) nothing changes; near one the step stays "
                "bounded by 1/(2λ) instead of blowing up, and the tool does not quite do what "
                "was asked.", right=True),
         Option("Exact tracking of dx at every posture, paid for by more computation.",
                "The damped step is never exact when λ > 0: it trades some accuracy for "
                "bounded joint speed. The cost is the same 3 × 3 solve whatever λ is."),
         Option("It keeps d4 within its stroke [0, 5] m.",
                "Damping shrinks every joint step alike; it knows nothing about limits. "
                "Keeping d4 away from its ends is the job of the null-space objective (or "
                "of a solver that projects onto the limits)."),
         Option("Nothing: λ only matters when J is square.",
                "It matters most for a redundant arm near a singularity, where J J^T is "
                "nearly singular; for a square J the same damping applies."))),
    Choice(
        "05.3",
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
                "Right: it inverts J along the path, so the tool is on the line at every "
                "step (up to a small integration error); joint-space interpolation only "
                "meets the line at its ends.", right=True))),
    Number(
        "05.4",
        "The report's round trip keeps yy(k) = P0(3) of P0 = ⁰₃T · [5 0 0 1]ᵀ. What is the "
        "largest |yy| over the whole rectangle, whatever angles the IK gave?",
        0, why="P0(3) is the z coordinate, and every posture of this planar arm has z = 0 "
               "(the third row of ⁰₃T is [0 0 1 0]): the report's 'path' is the line yy = 0 "
               "(erratum 3.M12). The y coordinate is P0(2).",
        hint="Which coordinate is the third entry of a homogeneous point, and what is it for "
             "a planar arm?",
        tolerance=1e-6, mistakes=(
            (5, "5 is the x offset of the point P3 = [5 0 0 1]ᵀ in frame 3 (erratum 3.M9); "
                "the third entry of P0 is z, not a length along x3."),
            (10, "10 is the y extent of the rectangle; the report's yy is not y but z.")),
        computed=_report_yy),
)
