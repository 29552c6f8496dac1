"""Check yourself, chapter 06 (statics)."""

from robotlab.course.quiz import Choice, Number, Option


def _l1_slide_out() -> float:
    """l1 when the tool exerts 10 N along -y0 in the zero posture with d4 = 2 (robotlab)."""
    from robotlab import joint_loads, report_arm

    return float(joint_loads(report_arm(), [0, 0, 0, 2, 0], [0, -10, 0], frame="base")[0])


QUESTIONS = (
    Choice("06.1", "The posture of section 6, the tool force (3, -2, 1) N in the tool frame. At "
           "joint 3 the recursion gives ${}^3f_3 = (-3.46, -1.01, 1.00)$ N and "
           "${}^3n_3 = (-6.06, 7.57, -13.32)$ N·m. Joint 3 is revolute. What must its drive "
           "supply?", (
               Option("16.48 N·m, the size of ${}^3n_3$",
                      "A motor turning about one axis can only push about that axis. The "
                      "moment about x3 and y3 bends the joint; its bearings carry that part."),
               Option("-13.32 N·m, the component $n_{3z}$",
                      r"$l_3 = {}^3n_3 \cdot \hat z_3 = n_{3z}$: the only component that would "
                      "turn the joint. The other five numbers go through the bearings into the "
                      "structure.", right=True),
               Option("-6.06 N·m, the first component $n_{3x}$",
                      "The order of the components is not what matters, the axis is: joint 3 "
                      "turns about $z_3$, so its drive supplies $n_{3z}$."),
               Option("1.00 N, the force $f_{3z}$ along the axis",
                      "That is what a prismatic joint's drive takes (the slide, joint 4: "
                      "$l_4 = f_{4z}$). A revolute drive supplies a moment."),
           )),
    Number("06.2", "The zero posture again (tool point at (7, 0) m), but now extend the slide "
           "to $d_4 = 2$ m: in this posture the slide points along $-y_0$, so the tool point "
           "moves to (7, -2) m. The tool presses with 10 N along $-y_0$. What moment $l_1$ "
           "(in N·m) must the drive of joint 1, at the origin, supply now?",
           value=-70.0, tolerance=0.05, unit="N·m",
           why="The same as with the slide retracted. The moment of a force about a point is "
               "the force times its perpendicular distance from the point (the lever arm): "
               "r × f = 7 · (-10) - (-2) · 0 = -70 N·m. Moving the tool along the force's own "
               "line of action changes nothing; the slide's drive now takes l4 = 10 N.",
           hint="A revolute drive supplies the z moment of the tool force about its own axis: "
                "r × f with r from the joint to the tool point, z component "
                "r_x f_y - r_y f_x (anticlockwise positive).",
           mistakes=(
               (70.0, "The size is right, the sign is not: f6 is the force the tool exerts on "
                      "its environment (the convention of section 1), and the drive must "
                      "supply its moment, r × f = 7 · (-10). A weight acting on the tool "
                      "would be the negative."),
               (-90.0, "The 2 m of the slide are along the force, not across it: they add "
                       "nothing to the lever arm. Only the perpendicular distance, 7 m, "
                       "counts."),
               (-50.0, "The 2 m of the slide are along the force, not across it: they change "
                       "the lever arm neither way. Only the perpendicular distance, 7 m, "
                       "counts."),
               (-7.0, "That is for a 1 N force (the chapter's worked example); here it is "
                      "10 N."),
           ),
           computed=_l1_slide_out),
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
