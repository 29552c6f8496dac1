"""Chapter 02 (forward kinematics): the homogeneous coordinate, the tool position at a posture,
the report's singular starting posture, the velocity/force duality of the Jacobian. Vectors are
written as the report writes them in MATLAB, [4 0 0 1]' (the ' transposes)."""

from __future__ import annotations

import numpy as np

from robotlab.quiz import Choice, Number, Option


def _tool_x() -> float:
    from robotlab import report_arm

    return float(report_arm().fk([0, np.pi / 2, 0, 2, 0])[0, 3])


def _force_along_x() -> float:
    from robotlab.ellipses import force_ellipse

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
           mistakes=((6.0, "The slide moves along z4 = -y3, that is +X0 here (sin s123 = 1): "
                           "its term is +d4 s123, not -d4."),
                     (8.0, "That is link 1 alone: the slide's d4 s123 = 2 is missing."),
                     (7.0, "That is the tool in the zero posture; here θ2 = 90° turns links 2, "
                           "4 and the tool onto Y0, and the slide adds 2."))),
    Choice("02.3", "The report's arm starts its program at q = 0, a singular configuration. "
           "Why is it singular?", (
               Option("Because every joint variable is zero.",
                      "Zero is only where the encoders start counting: θ1 = 40° with the rest "
                      "zero is just as singular, while q = (0, 0, 0, 2 m, 0) is not."),
               Option("Because links 1 and 2 and the x axis of frame 3 lie on one line "
                      "through the base and the slide is retracted (d4 = 0): every joint moves "
                      "the tool across that line, none along it.",
                      "The condition is sin θ2 = sin θ3 = 0 and d4 = 0. The row v_x of J is "
                      "then zero: no joint rates move the tool along X0, and a force along X0 "
                      "loads no drive (the structure carries it).", right=True),
               Option("Because the slide is at the end of its stroke, d4 = 0.",
                      "A joint limit is not a singularity: with d4 = 0 but θ2 = 30° the "
                      "Jacobian has full rank. The singularity needs the links in line too."),
               Option("Because the tool is as far from the base as it can be.",
                      "At q = 0 the tool is 7 m from the base, far inside the reach of about "
                      "27 m: L4 and the tool fold back over link 2."),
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
