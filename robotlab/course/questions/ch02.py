"""Chapter 02 (forward kinematics): the homogeneous coordinate, the tool position at a posture,
what a singular posture loses, the velocity/force duality of the Jacobian. Vectors are
written as the report writes them in MATLAB, [4 0 0 1]' (the ' transposes)."""

from __future__ import annotations

import numpy as np

from robotlab.course.quiz import Choice, Number, Option


def _tool_x() -> float:
    from robotlab import report_arm

    return float(report_arm().fk([0, np.pi / 2, 0, 2, 0])[0, 3])


def _force_along_x() -> float:
    from robotlab.algorithms.ellipses import force_ellipse

    ellipse = force_ellipse(np.array([[0.5, 0.0], [0.0, 4.0]]))
    return float(ellipse.lengths[np.argmax(np.abs(ellipse.axes[0]))])


QUESTIONS = (
    Choice("02.1", "The report multiplies P5 = [4 0 0 0]' by the chain and gets "
           "P0 = [-4 0 0 0]'. What does the last coordinate, w = 0, make of the vector?", (
               Option("A point: the origin of frame 5, moved 4 along x5.",
                      "A point has w = 1, and then the translation column of the chain is "
                      "added: that is the report's second product, [5 0 0 1]'."),
               Option("A direction: only the rotation of the chain acts on it, so P0 says "
                      "which way (and how long) the tool link points in the base frame.",
                      "With w = 0 the translation column is multiplied by 0. [-4 0 0] is the "
                      "tool link, 4 long, pointing along -X0: a free vector, not a position.",
                      right=True),
               Option("A mistake: the fourth coordinate of a homogeneous vector must be 1.",
                      "w = 0 is legitimate and useful: axes, velocities and forces are "
                      "directions and are transformed exactly this way (erratum 2.M5 is 'odd "
                      "but correct')."),
               Option("The tool point, as the controller would report it.",
                      "The tool point is [5 0 0]' for the example (w = 1). [-4 0 0]' is "
                      "not where anything is; it is the direction of the last link."),
           )),
    Number("02.2", "The report's arm (L1 = L2 = 8, L4 = 5, L5 = 4) stands at θ1 = 0, "
           "θ2 = 90°, θ3 = 0, d4 = 2 m, θ5 = 0. Where is the tool along X0?",
           value=10.0, unit="m", tolerance=0.01, computed=_tool_x,
           why="X0 = L1 c1 + L2 c12 + d4 s123 - L4 c123 - L5 c1235 = 8 + 0 + 2·1 - 0 - 0 = 10: "
               "link 2, L4 and the tool link lie along Y0 and add nothing to X0; the slide, at "
               "a right angle to x3 (here link 2's direction), adds its 2 m.",
           hint="Write X0 term by term (one term a link) and evaluate each cosine and sine at "
                "θ1 = 0, θ12 = 90°, θ123 = 90°, θ1235 = 90°",
           mistakes=((6.0, "The slide moves along z4 = -y3, that is +X0 here (s123 = 1): "
                           "its term is +d4 s123, not -d4."),
                     (8.0, "That is link 1 alone: the slide's d4 s123 = 2 is missing."),
                     (7.0, "That is the tool in the zero posture; here θ2 = 90° turns links 2, "
                           "4 and the tool onto Y0, and the slide adds 2."),
                     (-1.0, "That is Y0: L2 s12 - L4 s123 - L5 s1235 = 8 - 5 - 4. The question "
                            "asks for X0, the first row of the last column."),
                     (25.0, "That is L1 + L2 + L4 + L5, every link laid along X0. θ2 = 90° "
                            "turns link 2, L4 and the tool onto Y0, and θ4 = 180° folds L4 and "
                            "the tool back; only link 1 and the slide are left along X0."))),
    Choice("02.3", "At q = (0, 0, 0, 0, 90°) the arm is singular: sin θ2 = sin θ3 = 0 and "
           "d4 = 0, so J_planar (rows v_x, v_y, ω_z) has rank 2, not 3. What can the tool no "
           "longer do?", (
               Option("Move along X0 at all: the row v_x of J_planar is zero.",
                      "That holds only when the tool lies on the line of the links too (θ5 = 0 "
                      "or 180°, as at the report's q = 0). Here θ5 = 90° puts the tool 4 m "
                      "below X0, and every revolute joint swings it along X0 at 4 m/rad: the "
                      "row v_x is [4 4 4 0 4]."),
               Option("Move along X0 without turning: whatever the joint rates, v_x = 4 ω_z.",
                      "Every revolute axis stands on X0 and the tool is 4 m below it, so each "
                      "revolute joint moves the tool along X0 at 4 m/s per rad/s of turning, "
                      "and the slide moves it along Y0 only: the rows v_x and 4 ω_z are equal. "
                      "What is lost is a combination of moving and turning, not a direction "
                      "of motion alone.", right=True),
               Option("Nothing: the tool point can still move in every direction of the plane, "
                      "so the posture is not really singular.",
                      "The tool point can indeed move every way (the rows v_x and v_y are "
                      "independent), but the task has three coordinates, (v_x, v_y, ω_z), and "
                      "rank 2 leaves one combination of them out of reach."),
               Option("Move along Y0: the slide is retracted, d4 = 0.",
                      "The end of a stroke is not a singularity, and the slide still moves the "
                      "tool along -Y0 here (its column is (0, -1, 0)); the row v_y, "
                      "[11 3 -5 -1 0], is far from zero."),
           )),
    Number("02.4", "At some posture the velocity ellipse of the tool has semi-axes 4 m/s along "
           "Y0 and 0.5 m/s along X0 (for joint rates of unit size). How long is the force "
           "ellipse's semi-axis along X0 (in N, for joint loads of unit size)?",
           value=2.0, unit="N", tolerance=0.01, computed=_force_along_x,
           why="The force ellipse has the velocity ellipse's axes and the inverse lengths "
               "($J J^T$ and its inverse): 1 / 0.5 = 2 N along X0, and 1/4 along Y0. Where the "
               "tool moves slowly, it pushes hard.",
           hint="The two ellipses share their axes, and along each axis their semi-axes are "
                "σ and 1/σ",
           mistakes=((0.5, "That is the velocity ellipse's semi-axis; the force ellipse's is "
                           "its inverse."),
                     (0.25, "That is the force semi-axis along Y0 (1/4): along X0 it is "
                            "1 / 0.5."),
                     (4.0, "That is the velocity ellipse's major semi-axis, along Y0."))),
)
