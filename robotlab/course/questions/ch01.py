"""Chapter 01's check-yourself questions: reading and using a modified DH table.

The texts are plain (θ4, a4, "the twist α"), no TeX: the book renders question outputs as
CommonMark, without mathematics."""

from robotlab.course.quiz import Choice, Number, Option


def _t34_entry() -> float:
    import sympy as sp

    import robotlab as rl

    return float(rl.link_transform(sp.pi / 2, 0, 3, sp.pi)[1, 3])


QUESTIONS = (
    Choice("01.1", "A modified DH row holds four numbers: the twist α and the length a of the "
                   "link before the joint, the offset d and the angle θ of the joint itself. "
                   "Which of them is the joint variable of a prismatic joint?", (
        Option("the twist α", "α is the angle between two joint axes, a constant of the "
                              "link's shape; no joint changes it."),
        Option("the link length a", "a is the length of the common normal of two axes, fixed "
                                    "by the link's shape."),
        Option("the offset d", "a slide moves frame i along its own z axis, and d is exactly "
                               "that distance: the report's row 4 has d4(t).", right=True),
        Option("the angle θ", "θ is the variable of a revolute joint; in a prismatic row it is a "
                              "constant (180° in the report's row 4)."),
    )),
    Choice("01.2", "Row 4 of Table 1 has a3 = 0, although joint 3 and the slide are different "
                   "joints. What does a3 = 0 say about the arm?", (
        Option("the slide's axis z4 meets joint 3's axis z3",
               "a3 is the length of the common normal from z3 to z4; the slide's axis passes "
               "through joint 3's axis, at frame 3's origin, so that length is 0.", right=True),
        Option("the slide is pulled all the way in",
               "How far the slide is out is d4, the joint variable of row 4; a3 is a constant "
               "of the arm's shape."),
        Option("joint 3 and the slide have parallel axes",
               "Parallel axes give a twist of 0; row 4's twist is α3 = 90°: z4 is at right "
               "angles to z3."),
        Option("the link L4 has no length",
               "L4 = 5 is in the next row, as a4: the length from the slide's axis to joint 5's "
               "axis."),
    )),
    Number("01.3", "Predict, without a computer: row 4 of Table 1 is α3 = 90°, a3 = 0, d4, "
                   "θ4 = 180°. For d4 = 3, what is the entry in row 2, column 4 of the link "
                   "transform from frame 4 to frame 3 (the y component of frame 4's origin in "
                   "frame 3)?",
           -3.0, "The fourth column of the link transform is (a, -sin α · d, cos α · d): with "
                 "α = 90° it is (0, -3, 0). Turning 90° about x3 takes z4 to -y3, and the slide "
                 "moves along z4.",
           "Write the last column of Rx(α) Tx(a) Rz(θ) Tz(d): θ does not enter it.",
           tolerance=0.01, unit="m",
           mistakes=((3.0, "Mind the sign: Rx(90°) turns z onto -y, so the origin moves to "
                           "y = -d."),
                     (0.0, "The zero is the z entry, cos 90° · d; the y entry is -sin 90° · d.")),
           computed=_t34_entry),
    Choice("01.4", "A textbook (Spong, Siciliano) lists an arm's table with the columns θ, d, "
                   "a, α in the classic convention. You feed its rows, unchanged, to the "
                   "report's ma_trans, which computes Rx(α) Tx(a) Rz(θ) Tz(d). What do you get?",
           (
        Option("the same tool pose, as the four numbers of a row are the same",
               "The numbers of a row are not the same: a classic row i holds a and α of the "
               "far end of link i, a modified row i those of link i-1."),
        Option("in general a wrong arm: the rows must be converted (a and α shifted by one "
               "row) first",
               "Classic row i takes α and a from modified row i+1; a table is "
               "meaningless without its convention.", right=True),
        Option("the right pose, only expressed in a different base frame",
               "More than the base moves: every link gets a twist and a length meant for the "
               "next joint, so the arm itself changes."),
    )),
)
