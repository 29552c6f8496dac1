"""Chapter 03's check-yourself questions, in reading order, each asked before the text gives its
answer: the acceleration at a corner of the report's program, a cubic's peak speed, a
trapezoid's cruise speed, and which limit sets the fastest cubic move. Plain text, no $-math.

>>> [q.id for q in QUESTIONS]
['03.1', '03.2', '03.3', '03.4']
"""

from __future__ import annotations

from robotlab.algorithms import trajectory as tr
from robotlab.course.quiz import Choice, Number, Option

SEGMENT_2 = tr.JointProgram([0.0], [tr.Segment(5, {"theta2": 90})], ["theta2"])  # in degrees

QUESTIONS = (
    Choice(
        "03.1",
        "In the report's program θ2 stands still until t = 5 s, then turns at a constant "
        "18 deg/s (90° in 5 s). What acceleration does that ask of θ2's drive at t = 5 s?",
        (
            Option("0: the velocity is constant, so nothing accelerates",
                   "Constant on each side, but not the same constant: 0 deg/s before t = 5 s, "
                   "18 deg/s after. Acceleration measures that change."),
            Option("3.6 deg/s², the 18 deg/s gained over the 5 s of the segment",
                   "That would be a steady ramp-up lasting the whole segment; here the full "
                   "18 deg/s is there from the first instant, so the change takes no time."),
            Option("18 deg/s², the speed gained in one second",
                   "The 18 deg/s is gained in no time at all, not in one second: the shorter "
                   "the time, the larger the rate."),
            Option("unbounded: the velocity jumps from 0 to 18 deg/s in no time",
                   "The change of velocity divided by an interval that shrinks to 0 grows "
                   "without bound: an infinitely tall, infinitely short acceleration spike "
                   "whose area is the 18 deg/s step. No drive can deliver it.", right=True),
        ),
    ),
    Number(
        "03.2",
        "Segment 2 of the report's program turns θ2 by 90° in 5 s. If it were moved with the "
        "cubic q = q0 + Δq·(3s² − 2s³), s = t/T, instead of the report's straight line, what "
        "would its peak speed be?",
        27.0,
        "The velocity (Δq/T)·(6s − 6s²) peaks at s = 1/2 with 1.5·Δq/T = 1.5 · 90/5 = "
        "27 deg/s: 50% more than the report's constant 18 deg/s, the price of starting and "
        "stopping at rest.",
        "Differentiate the cubic, find where its velocity is largest (by symmetry), and "
        "remember the chain rule: ds/dt = 1/T.",
        tolerance=0.05,
        unit="deg/s",
        mistakes=(
            (18.0, "18 deg/s = 90/5 is the report's linear segment, or the cubic's average "
                   "speed; the cubic starts at 0, so somewhere it must go faster."),
            (33.75, "33.75 = 1.875 · 18 is the quintic's peak, 15/8 of the average; the "
                    "cubic's is 6/4 = 1.5 of it."),
            (1.5, "1.5 is the peak of the normalized shape (per unit distance and time); "
                  "multiply by Δq/T = 18 deg/s."),
            (135.0, "135 = 1.5 · 90 forgets the chain rule: d/dt = (1/T)·d/ds, so divide by "
                    "T = 5 s."),
        ),
        computed=lambda: tr.CUBIC.peaks[0] * 90 / 5,
    ),
    Number(
        "03.3",
        "A trapezoid moves segment 2 (θ2 by 90° in 5 s) and spends a quarter of the time, "
        "1.25 s, on each ramp: it accelerates steadily from rest to its cruise speed, cruises, "
        "and brakes the same way. What is its cruise speed?",
        24.0,
        "On each ramp the speed averages half the cruise speed v, so the two ramps cover "
        "v·1.25 together, as much as cruising for 1.25 s. The distance is v·(5 − 1.25) = 90°, "
        "so v = 90/3.75 = 24 deg/s: 1/(1 − 0.25) = 4/3 times the average 18 deg/s.",
        "The distance is the area under the velocity: a rectangle (the cruise) and two "
        "triangles (the ramps). Write it with the unknown cruise speed and solve.",
        tolerance=0.05,
        unit="deg/s",
        mistakes=(
            (18.0, "18 deg/s is the average speed; the ramps start and end below it, so the "
                   "cruise must be faster."),
            (36.0, "90/2.5 = 36 deg/s counts only the 2.5 s of cruise and forgets that the "
                   "ramps cover distance too (half of what a full-speed second would)."),
            (27.0, "27 deg/s is the cubic's peak speed (1.5 times the average); this "
                   "trapezoid needs only 4/3 of it."),
        ),
        computed=lambda: SEGMENT_2.with_profile(tr.trapezoid(0.25)).velocities([2.5])[0, 0],
    ),
    Choice(
        "03.4",
        "A cubic moves a joint 30° from rest to rest; the drive allows at most 60 deg/s and "
        "60 deg/s². Which limit sets the duration of the fastest such move?",
        (
            Option("the velocity limit: T = 1.5 · 30/60 = 0.75 s",
                   "0.75 s keeps the speed at 60 deg/s, but the acceleration would then be "
                   "6 · 30/0.75² = 320 deg/s², far above 60: the move must be slower."),
            Option("the acceleration limit: T = √(6 · 30/60) ≈ 1.73 s",
                   "The acceleration bound is the longer of the two times, so it is the one "
                   "the move touches; at 1.73 s the peak speed is only 1.5 · 30/1.73 ≈ 26 "
                   "deg/s, well inside 60. Short moves are acceleration-limited.", right=True),
            Option("both at once, as the cubic always meets both limits",
                   "The two bounds are equal only for one distance (here D = 2.67 v_max²/a_max "
                   "= 160°); for 30° they are 0.75 s and 1.73 s."),
            Option("neither: a cubic cannot stay within 60 deg/s² for so short a move",
                   "Any acceleration limit can be met by moving more slowly: the peak "
                   "acceleration 6·D/T² falls as T grows."),
        ),
    ),
)
