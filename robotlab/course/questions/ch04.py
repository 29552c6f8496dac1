"""Chapter 04 (inverse kinematics to frame 3): how many solutions the 2R sub-chain has, which
branch sign is the elbow-up one, its theta2 for a target worked by hand, and what the
discriminant says outside the reach."""

from __future__ import annotations

import numpy as np

from robotlab.course.quiz import Choice, Number, Option


def _elbow_up_theta2() -> float:
    from robotlab import ik_frame3, report_arm

    return float(np.degrees(ik_frame3(report_arm(), 8.0, 8.0, 0.0, branch=-1)[1]))


QUESTIONS = (
    Choice("04.1", "Frame 3 of the report's arm (L1 = L2 = 8 m) is asked to go to a target at "
           "r = 16 m from the base, exactly on the outer circle of its annulus. How many "
           "(θ1, θ2) put it there?", (
               Option("Two, as everywhere in the reachable set: elbow up and elbow down.",
                      "Two solutions exist strictly inside the annulus. On its boundary the "
                      "discriminant is zero: the two roots of the quadratic meet."),
               Option("One: the arm is stretched out (θ2 = 0), and the two elbows have become "
                      "the same posture.",
                      "On the boundary cos θ2 = ±1, so √(1 - cos²θ2) = 0 and both signs give "
                      "the same θ2 (0 when stretched, 180° when folded): one solution, and a "
                      "singular configuration, since the arm cannot move radially.",
                      right=True),
               Option("None: r = L1 + L2 is just out of reach.",
                      "The annulus is closed: |L1 - L2| ≤ r ≤ L1 + L2. The stretched arm "
                      "reaches r = 16 exactly (its discriminant is zero, not negative)."),
               Option("Infinitely many, as at the base.",
                      "Every θ1 works only at the base itself (r = 0, possible because "
                      "L1 = L2, θ2 = 180°). At r = 16 the direction of the arm is fixed by "
                      "the target."),
           )),
    Choice("04.2", "robotlab's `ik_frame3(x, y, phi, branch)` takes the sign of θ2 as its "
           "branch. Which branch is *elbow up*, the elbow on the left of the line from the base "
           "to the target (seen from the base; above it for a target to the right)?", (
               Option("branch = +1 (θ2 > 0)",
                      "θ2 > 0 turns link 2 counter-clockwise from link 1, so link 1 must point "
                      "clockwise of the target: the elbow is on the right of the line, "
                      "elbow down."),
               Option("branch = -1 (θ2 < 0)",
                      "θ2 < 0 turns link 2 clockwise from link 1, so link 1 points "
                      "counter-clockwise of the target: θ1 = atan2(Y0, X0) + (a positive "
                      "angle), and the elbow lies on the left of the line: elbow up.",
                      right=True),
               Option("It depends on the quadrant of the target.",
                      "Left and right of the line from the base to the target do not depend "
                      "on the quadrant; only the words up and down do (they assume the "
                      "target to the right of the base)."),
           )),
    Number("04.3", "Frame 3 of the report's arm is to reach (X0, Y0) = (8, 8) m elbow up. "
           "What is θ2, in degrees? (Work it by the law of cosines, without code.)",
           value=-90.0, unit="degrees", tolerance=0.05, computed=_elbow_up_theta2,
           why="r² = 128, so cos θ2 = (r² - L1² - L2²)/(2 L1 L2) = (128 - 64 - 64)/128 = 0 and "
               "θ2 = ±90°; elbow up is the negative sign: θ2 = -90° (and then θ1 = 45° + 45° = "
               "90°: link 1 straight up, link 2 along X0 to the target).",
           hint="cos θ2 = (X0² + Y0² - L1² - L2²)/(2 L1 L2); the sign of θ2 is the branch, and "
                "elbow up is branch -1",
           mistakes=((90.0, "That is θ2 of the elbow-down branch (+1): elbow up has θ2 < 0."),
                     (-1.5708, "The angle is right but in radians; the question asks for "
                               "degrees."),
                     (0.0, "θ2 = 0 is the stretched arm, r = 16; here r = √128 ≈ 11.3 m."))),
    Choice("04.4", "For a target outside the reach, r > L1 + L2, what happens to the half-angle "
           "solution u = (b ± √(a² + b² - c²))/(a + c) of X0 cos θ1 + Y0 sin θ1 = c?", (
               Option("a² + b² - c² < 0: the square root is imaginary, and so are u and θ1; "
                      "no real posture exists.",
                      "a² + b² - c² = X0² + Y0² - c² = ((L1 + L2)² - r²)(r² - (L1 - L2)²) "
                      "/ (4 L1²): negative exactly outside the annulus, so any code built on "
                      "this formula gets complex angles (MATLAB) or NaN (numpy) there; robotlab "
                      "raises UnreachableError instead. (The report's complex angles, 3.M4, "
                      "have another cause: its wrong radicand b² - a² - c² goes negative "
                      "for many targets inside the reach, such as (6, 0).)", right=True),
               Option("a + c = 0, so u divides by zero.",
                      "a + c = 0 means θ1 = 180° is a root (u = tan 90° is infinite): a weak "
                      "point of the half-angle form anywhere in the reach, which atan2 avoids. "
                      "It does not say whether the target is reachable."),
               Option("Nothing special: the formula returns the nearest reachable posture.",
                      "No closed form clamps the target: it returns complex numbers (MATLAB) "
                      "or NaN (numpy), or, in robotlab, an error saying how far out the target "
                      "is."),
           )),
)
