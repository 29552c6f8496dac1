"""Check yourself, chapter 06 (statics)."""

from robotlab.quiz import Choice, Number, Option


def _l1_zero_posture() -> float:
    """l1 when the tool exerts 10 N along -y0 in the zero posture (robotlab's statics)."""
    from robotlab import report_arm

    return float(report_arm().joint_loads([0, 0, 0, 0, 0], [0, -10, 0], frame="base")[0])


QUESTIONS = (
    Choice("06.1", "Joint 3 is revolute. The recursion gives the frame-3 wrench "
           "$({}^3f_3, {}^3n_3)$, six numbers. Which of them does the drive of joint 3 have to "
           "supply?", (
               Option("all six: the drive holds link 3 in place",
                      "A motor turning about one axis can only push about that axis. The "
                      "bearings and the housing of the joint take the other five components."),
               Option(r"only $n_{3z}$, the moment about the joint axis $\hat z_3$",
                      r"$l_3 = {}^3n_3 \cdot \hat z_3 = n_{3z}$: the only component that would "
                      "turn the joint. The other five go through the bearings into the "
                      "structure.", right=True),
               Option(r"only $f_{3z}$, the force along the joint axis",
                      "That is what a prismatic joint's drive takes (the slide, joint 4: "
                      r"$l_4 = f_{4z}$). A revolute drive takes a moment."),
               Option(r"the length $|{}^3n_3|$ of the moment",
                      "Only the component about the axis turns the joint; a moment about x or "
                      "y bends the joint, and the bearings carry it."),
           )),
    Number("06.2", "The arm is in its zero posture (all joint values 0, the tool point at "
           "(7, 0) m, the tool frame turned by 180° about z). The tool presses on a surface "
           "with 10 N in the direction $-y_0$. What moment $l_1$ (in N·m) must the drive of "
           "joint 1, at the origin, apply?",
           value=-70.0, tolerance=0.05, unit="N·m",
           why="The force the tool exerts is (0, -10, 0) N at (7, 0): the drive must supply "
               "the moment of that force about joint 1's axis, r × f = 7 · (-10) = -70 N·m "
               "(τ = Jᵀ F, with the column of joint 1 equal to (0, 7, 0) for the linear part).",
           hint="A revolute drive supplies the z moment of the tool force about its own axis: "
                "lever arm (from the joint to the tool point) times the force, with its sign "
                "(anticlockwise positive).",
           mistakes=(
               (70.0, "The size is right, the sign is not: f6 is the force the tool exerts on "
                      "its environment (Craig's convention, the report's f6), and the drive "
                      "must supply its moment, r × f = 7 · (-10). A weight acting on the tool "
                      "would be the negative."),
               (-160.0, "16 m is where joint 3 is (L1 + L2). The lever arm is the distance "
                        "to the tool point, 8 + 8 - 5 - 4 = 7 m."),
               (-7.0, "That is for a 1 N force (the chapter's worked example); here it is "
                      "10 N."),
           ),
           computed=_l1_zero_posture),
    Choice("06.3", "Lay the arm's plane horizontal, gravity $g = (0, 0, -9.81)$ m/s² along "
           "$-z_0$. Which drives feel the weight of the links?", (
               Option("all five: every link has a weight",
                      "Every link's weight is carried, but by the bearings: a revolute drive "
                      "takes only the moment about its own axis, and a weight parallel to "
                      "that axis has no moment about it."),
               Option("only joint 1, which carries the whole arm",
                      "Joint 1's bearings carry the whole weight, and a bending moment that "
                      "grows with the reach; its drive feels none of it, because the weight is "
                      "parallel to its axis z1."),
               Option("none of them", "Joints 1, 2, 3 and 5 turn about vertical axes, "
                      "parallel to g, so the weights have no moment about them; the slide's "
                      "axis z4 lies in the horizontal plane, perpendicular to g, so no weight "
                      "pushes along it. The structure carries everything.", right=True),
               Option("only the slide, joint 4",
                      "The slide takes the force along its own axis z4, which lies in the "
                      "arm's plane: horizontal here, so the (vertical) weight has no component "
                      "along it."),
           )),
)
