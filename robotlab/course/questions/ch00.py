"""Chapter 00's check-yourself questions: the three problems of the course, and the arm."""

from robotlab.course.quiz import Choice, Number, Option


def _zero_posture_tool_x() -> float:
    import robotlab as rl

    return float(rl.report_arm().fk([0, 0, 0, 0, 0])[0, 3])


QUESTIONS = (
    Choice("00.2", "A painting robot reads its five joint encoders and must report where the "
                   "spray nozzle is, in the base frame. Which problem does it solve?", (
        Option("forward kinematics (proste zadanie kinematyki)",
               "The joint values are given and the tool position is wanted: that is forward "
               "kinematics, report section 1.1 (Dane: θ_i, d_i; Szukane: X0, Y0, Z0).",
               right=True),
        Option("inverse kinematics (odwrotne zadanie kinematyki)",
               "Inverse kinematics goes the other way: a desired tool position is given and "
               "the joint values that reach it are wanted (section 1.2)."),
        Option("statics (analiza statyczna)",
               "Statics asks for forces and torques at rest, not for positions (section 1.3); "
               "it needs the posture, which forward kinematics gives."),
    )),
    Number("00.1", "In the zero posture every joint variable is 0: θ1 = θ2 = θ3 = θ5 = 0 and "
                   "d4 = 0 (θ4 = 180° is not a variable but a constant of the arm). With "
                   "L1 = L2 = 8, L4 = 5, L5 = 4, what is the tool's X0?",
           7.0, "8 + 8 = 16 out to frame 3, then back 5 (θ4 = 180° turns frame 4 around) and "
                "back 4 more along the tool link: 16 - 5 - 4 = 7.",
           "Follow the chain: out along L1 and L2, then note which way L4 and L5 point when "
           "θ4 = 180°.", tolerance=0.01, unit="m",
           mistakes=((25.0, "That adds every length, as if the arm were stretched out; "
                            "θ4 = 180° turns the last two links back towards the base."),
                     (16.0, "That is frame 3, the end of link 2; the tool is two more links on."),
                     (11.0, "That is frame 5; the tool point is L5 = 4 further along x5."),
                     (15.0, "L4 points back, but so does the tool link (x5 = x4 when θ5 = 0): "
                            "subtract L5 as well.")),
           computed=_zero_posture_tool_x),
    Choice("00.3", "In the posture of Figure 0.1 the tool presses down on a part with 20 N. "
                   "What does static analysis (analiza statyczna) give you?", (
        Option("the joint angles that put the tool on the part",
               "That is inverse kinematics; statics takes the posture as given."),
        Option("how hard each motor and the slide must push so that the arm stays where it "
               "is under that load",
               "Statics turns the load on the tool into one number a joint, τ1, τ2, τ3, f4, τ5 "
               "(report section 1.3); the motors and the slide's actuator are chosen to "
               "deliver them.", right=True),
        Option("the accelerations of the joints when the tool stops pressing",
               "Motion under forces is dynamics, which the report leaves out on purpose: "
               "statics is the arm at rest."),
    )),
)
