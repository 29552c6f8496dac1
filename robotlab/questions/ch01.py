"""Chapter 01's check-yourself questions: reading and using a modified DH table."""

from robotlab.quiz import Choice, Number, Option


def _row5_a() -> float:
    import robotlab as rl

    return float(rl.report_arm().dh.row(5)[1])


def _t34_entry() -> float:
    import sympy as sp

    import robotlab as rl

    return float(rl.link_transform(sp.pi / 2, 0, sp.pi, 3)[1, 3])


QUESTIONS = (
    Choice("01.1", r"In a modified DH table (columns $\alpha_{i-1}$, $a_{i-1}$, $d_i$, "
                   r"$\theta_i$), which column holds the joint variable of a prismatic joint?", (
        Option(r"$\alpha_{i-1}$", r"$\alpha_{i-1}$ is the twist between two joint axes, a "
                                  "constant of the link's shape; no joint changes it"),
        Option("$a_{i-1}$", "$a_{i-1}$ is the length of the common normal of two axes, fixed "
                            "by the link's shape"),
        Option("$d_i$", "a slide moves frame i along its own axis $z_i$, and $d_i$ is exactly "
                        "that distance: the report's row 4 has $d_4(t)$", right=True),
        Option(r"$\theta_i$", r"$\theta_i$ is the variable of a revolute joint; in a prismatic "
                              "row it is a constant (180° in the report's row 4)"),
    )),
    Number("01.2", r"Table 1, row 5 reads $(90°, l_4, 0, \theta_5(t))$. For the report's arm "
                   "(L1 = L2 = 8, L4 = 5, L5 = 4), what is its $a_{i-1}$, that is $a_4$?",
           5.0, "$a_4 = L_4 = 5$: the distance from $z_4$ to $z_5$ along $x_4$, the link from "
                "the slide to the last joint.",
           "$a_{i-1}$ is measured along $x_{i-1}$ between the axes $z_{i-1}$ and $z_i$: which "
           "link joins joint 4 to joint 5?", tolerance=0.01, unit="m",
           mistakes=((4.0, "L5 = 4 is the tool link beyond frame 5; it is not in the table, "
                           "it is the tool transform"),
                     (0.0, "$a_3 = 0$ belongs to row 4; row 5 carries $a_4$"),
                     (7.0, "that is the number the report's example types in "
                           "ma_trans(pi/2,7,0,0) (erratum 2.M4); the program's L4 is 5")),
           computed=_row5_a),
    Number("01.3", r"Predict, without a computer: row 4 of Table 1 is $\alpha_3 = 90°$, "
                   r"$a_3 = 0$, $d_4$, $\theta_4 = 180°$. For $d_4 = 3$, what is the entry in "
                   "row 2, column 4 of the link transform ${}^3_4T$ (the y component of "
                   "frame 4's origin in frame 3)?",
           -3.0, r"the fourth column of the link transform is $(a, -s_\alpha d, c_\alpha d)$: "
                 r"with $\alpha = 90°$ it is $(0, -3, 0)$. Turning 90° about $x_3$ takes $z_4$ "
                 "to $-y_3$, and the slide moves along $z_4$.",
           r"Write the last column of $R_x(\alpha)\,T_x(a)\,R_z(\theta)\,T_z(d)$: $\theta$ "
           "does not enter it.", tolerance=0.01, unit="m",
           mistakes=((3.0, "mind the sign: $R_x(90°)$ turns z onto −y, so the origin moves to "
                           "y = −d"),
                     (0.0, r"the zero is the z entry, $\cos 90° \cdot d$; the y entry is "
                           r"$-\sin 90° \cdot d$")),
           computed=_t34_entry),
    Choice("01.4", r"A textbook lists a table with the columns $\theta_i$, $d_i$, $a_i$, "
                   r"$\alpha_i$ (Spong, Siciliano). You feed its rows, unchanged, to the "
                   r"report's ma_trans, which computes $R_x(\alpha)\,T_x(a)\,R_z(\theta)\,"
                   r"T_z(d)$. What do you get?", (
        Option("the same tool pose, as the four numbers of a row are the same",
               r"the numbers of a row are not the same: a standard row i holds $a_i$ and "
               r"$\alpha_i$ of the far end of link i, a modified row i holds $a_{i-1}$ and "
               r"$\alpha_{i-1}$"),
        Option("in general a wrong arm: that table is in the classic (standard) convention, "
               "and its rows must be converted (shifted by one) first",
               r"right: standard row i takes $\alpha$ and $a$ from modified row i+1; a table "
               "is meaningless without its convention", right=True),
        Option("the right pose, only expressed in a different base frame",
               "more than the base moves: every link gets a twist and a length meant for the "
               "next joint, so the arm itself changes"),
    )),
)
