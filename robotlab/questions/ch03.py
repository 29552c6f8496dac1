"""Chapter 03's check-yourself questions: the report's Figure 2, the fastest trapezoid move, a
cubic's peak speed, and which profile keeps the jerk finite. Plain text, no $-math: the book
shows a question's Markdown output without typesetting it.

>>> [q.id for q in QUESTIONS]
['03.1', '03.2', '03.3', '03.4']
"""

from __future__ import annotations

from robotlab import trajectory as tr
from robotlab.quiz import Choice, Number, Option

QUESTIONS = (
    Choice(
        "03.1",
        "The report's text under Figure 2 says the axes of its five panels are labelled with "
        "other symbols, q1(t) … q5(t). What labels does the listing that draws Figure 2 "
        "put on the axes?",
        (
            Option("q1(t), q2(t), q3(t), d4(t), q5(t) on the vertical axes",
                   "Those are the names the text mentions (2.T1), but the listing has no "
                   "ylabel call at all: the q-labels were added to the figure outside the code "
                   "(2.G2)"),
            Option("θ1 … θ5 and d4 with their units, deg and m",
                   "That is how this chapter labels its Figure 2; the report's listing sets no "
                   "labels and no units"),
            Option("none: five unlabelled panels, angles in degrees, d4 in metres",
                   "The listing is five subplot(5,1,k),plot(...) calls and nothing else; the "
                   "replay of the code (robotlab.report_figures) draws exactly that (2.G2, odd "
                   "but correct)", right=True),
            Option("only t[s] under each panel",
                   "The xlabel('t[s]') calls are in the chapter 3 listing (Figure 6), not in "
                   "the joint program of section 2.3"),
        ),
    ),
    Number(
        "03.2",
        "A joint must turn 90° from rest to rest. Its drive allows at most 30 deg/s and "
        "60 deg/s². How long does the fastest trapezoidal move take?",
        3.5,
        "Accelerating to 30 deg/s at 60 deg/s² takes 0.5 s and covers 7.5°; braking the "
        "same. The 75° left are cruised at 30 deg/s in 2.5 s: 0.5 + 2.5 + 0.5 = 3.5 s, "
        "i.e. T = D/v_max + v_max/a_max. Both limits are reached.",
        "Check first whether 30 deg/s is reached at all (is 90° more than "
        "v_max²/a_max?), then add the ramp, cruise and brake times.",
        tolerance=0.01,
        unit="s",
        mistakes=(
            (3.0, "90/30 = 3 s would be cruising at full speed from the first instant: the "
                  "ramps cost v_max/a_max = 0.5 s extra in all (each ramp covers only half "
                  "the distance it would at full speed)."),
            (4.0, "The two ramps take 0.5 s each, but they are not added to the full 3 s of "
                  "cruising: they cover 15° of the 90° themselves, so the cruise is only "
                  "75°, 2.5 s."),
            (2.449, "2·√(D/a_max) is the triangle (no cruise), the answer only when the "
                    "move is too short to reach v_max; here it would peak at about 73 deg/s."),
        ),
        computed=lambda: tr.fastest(90, 30, 60).duration,
    ),
    Number(
        "03.3",
        "Segment 2 of the report's program turns θ2 by 90° in 5 s. If it were moved with the "
        "cubic q = q0 + Δq·(3s² − 2s³), s = t/T, instead of the report's straight line, what "
        "would its peak speed be?",
        27.0,
        "The velocity (Δq/T)·(6s − 6s²) peaks at s = 1/2 with 1.5·Δq/T = 1.5 · 90/5 = "
        "27 deg/s: "
        "50% more than the report's constant 18 deg/s, the price of starting and stopping "
        "at rest.",
        "Differentiate the cubic, find where its velocity is largest (by symmetry), and "
        "remember the chain rule: ds/dt = 1/T.",
        tolerance=0.05,
        unit="deg/s",
        mistakes=(
            (18.0, "18 deg/s = 90/5 is the report's linear segment, or the cubic's average "
                   "speed; the cubic starts at 0, so somewhere it must go faster."),
            (33.75, "33.75 = 1.875 · 18 is the quintic's peak, 30/16 of the average; the "
                    "cubic's is 6/4 = 1.5 of it."),
            (1.5, "1.5 is the peak of the normalized shape (per unit distance and time); "
                  "multiply by Δq/T = 18 deg/s."),
        ),
        computed=lambda: tr.CUBIC.peaks[0] * 90 / 5,
    ),
    Choice(
        "03.4",
        "Each profile moves a joint from rest to rest. Which one has a finite jerk (the rate "
        "of change of acceleration) at every instant, the start and the end included?",
        (
            Option("the report's linear ramp",
                   "Its velocity jumps at the corners, so its acceleration is infinite there "
                   "(an impulse), and the jerk worse still"),
            Option("the cubic 3s² − 2s³",
                   "Its velocity is continuous, but its acceleration is 6Δq/T² at the "
                   "start, jumping from 0 the instant before: an infinite jerk at both ends"),
            Option("the trapezoid",
                   "Its acceleration switches between +a_max, 0 and −a_max in steps: four "
                   "infinite jerks per move"),
            Option("the quintic 10s³ − 15s⁴ + 6s⁵",
                   "It matches position, velocity and acceleration (zero) at both ends, so "
                   "the acceleration is continuous everywhere and the jerk only steps, to a "
                   "finite 60Δq/T³", right=True),
        ),
    ),
)
