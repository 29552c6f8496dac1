"""Joint trajectories: point-to-point profiles and piecewise joint programs, vectorized.

A :class:`JointProgram` is the report's if/elif ladder (section 2.3) as data: a start
posture and a list of :class:`Segment` s, each lasting ``duration`` seconds and moving some
joints to new values while the others hold. Between waypoints every joint follows one
:class:`Profile` (linear, as in the report, or smooth).

>>> program = JointProgram([0.0, 0.0], [Segment(2.0, {"q2": 1.0})], names=["q1", "q2"])
>>> program.positions([0.0, 1.0, 2.0])[:, 1].tolist()
[0.0, 0.5, 1.0]
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from robotlab.core.arm import SerialArm

# --- point-to-point profiles, in normalized time s = t / T in [0, 1] --------------------------


@dataclass(frozen=True)
class Profile:
    """A rest-to-rest shape s -> (position, velocity, acceleration), all normalized:
    position goes 0 -> 1 as s goes 0 -> 1; velocity is d/ds, acceleration d2/ds2."""

    name: str
    blend: float = 0.25  # trapezoid only: fraction of the time spent accelerating

    def __call__(self, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = np.clip(np.asarray(s, dtype=float), 0.0, 1.0)
        if self.name == "linear":
            return s, np.ones_like(s), np.zeros_like(s)
        if self.name == "cubic":
            return 3 * s**2 - 2 * s**3, 6 * s - 6 * s**2, 6 - 12 * s
        if self.name == "quintic":
            return (10 * s**3 - 15 * s**4 + 6 * s**5, 30 * s**2 - 60 * s**3 + 30 * s**4,
                    60 * s - 180 * s**2 + 120 * s**3)
        if self.name == "trapezoid":
            return _trapezoid(s, self.blend)
        raise ValueError(f"unknown profile {self.name!r}; expected linear, cubic, quintic or "
                         "trapezoid")

    @property
    def peaks(self) -> tuple[float, float]:
        """(largest |velocity|, largest |acceleration|) of the normalized shape: a move of
        distance D in time T peaks at ``peaks[0]·D/T`` and ``peaks[1]·D/T²``. The linear shape's
        acceleration is infinite: its velocity jumps from 0 to D/T at the start and back at the end.

        >>> CUBIC.peaks
        (1.5, 6.0)
        """
        b = self.blend
        return {"linear": (1.0, np.inf), "cubic": (1.5, 6.0),
                "quintic": (15 / 8, 10 / np.sqrt(3)),
                "trapezoid": (1 / (1 - b), 1 / (b * (1 - b)))}[self.name]


def _trapezoid(s: np.ndarray, b: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    if not 0 < b <= 0.5:
        raise ValueError(f"trapezoid blend must be in (0, 0.5], got {b}")
    v = 1 / (1 - b)  # cruise velocity that covers the distance 1 in time 1
    a = v / b
    rising, falling = s < b, s > 1 - b
    pos = np.where(rising, a * s**2 / 2, np.where(falling, 1 - a * (1 - s) ** 2 / 2,
                                                   v * (s - b / 2)))
    vel = np.where(rising, a * s, np.where(falling, a * (1 - s), v))
    acc = np.where(rising, a, np.where(falling, -a, 0.0))
    return pos, vel, acc


LINEAR, CUBIC, QUINTIC = Profile("linear"), Profile("cubic"), Profile("quintic")


def trapezoid(blend: float = 0.25) -> Profile:
    """Trapezoidal velocity: constant acceleration for ``blend`` of the time, cruise, brake."""
    return Profile("trapezoid", blend)


# --- polynomials with boundary velocities (and accelerations) ---------------------------------


def cubic_coefficients(q0, q1, T: float, v0=0.0, v1=0.0) -> np.ndarray:  # noqa: N803
    """Coefficients c0..c3 of q(t) = sum c_k t^k with q(0)=q0, q(T)=q1, q'(0)=v0, q'(T)=v1.

    >>> cubic_coefficients(0, 1, 1).tolist()
    [0.0, 0.0, 3.0, -2.0]
    """
    q0, q1, v0, v1 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (q0, q1, v0, v1)))
    dq = q1 - q0
    return np.stack([q0, v0, (3 * dq - (2 * v0 + v1) * T) / T**2,
                     (-2 * dq + (v0 + v1) * T) / T**3], axis=-1)


def quintic_coefficients(q0, q1, T: float, v0=0.0, v1=0.0, a0=0.0, a1=0.0) -> np.ndarray:  # noqa: N803
    """Coefficients c0..c5 matching position, velocity and acceleration at t = 0 and t = T."""
    q0, q1, v0, v1, a0, a1 = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (q0, q1, v0, v1, a0, a1)))
    dq = q1 - q0
    c3 = (20 * dq - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T**2) / (2 * T**3)
    c4 = (-30 * dq + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T**2) / (2 * T**4)
    c5 = (12 * dq - 6 * (v1 + v0) * T + (a1 - a0) * T**2) / (2 * T**5)
    return np.stack([q0, v0, a0 / 2, c3, c4, c5], axis=-1)


def polyval(coefficients: np.ndarray, t, derivative: int = 0) -> np.ndarray:
    """Evaluate sum c_k t^k (or its ``derivative``) at times t; coefficients (..., K).

    >>> polyval(np.array([0.0, 0.0, 3.0, -2.0]), [0.5, 1.0]).tolist()
    [0.5, 1.0]
    """
    poly = np.polynomial.polynomial
    c = np.moveaxis(np.asarray(coefficients, dtype=float), -1, 0)
    for _ in range(derivative):
        c = poly.polyder(c, axis=0)
    return np.moveaxis(poly.polyval(np.asarray(t, dtype=float), c, tensor=True), -1, 0)


# --- piecewise joint programs ---------------------------------------------------------------


@dataclass(frozen=True)
class Segment:
    """``duration`` seconds in which the joints named in ``moves`` go to the given values.

    The values are in the units of the program's joints: :func:`report_program` and the arms
    of robotlab use radians for angles and the report's length unit for d4, so
    ``Segment(5, {"theta2": np.pi / 2})`` turns theta2 by 90 degrees; a program written in
    degrees (a one-joint example) gives its velocities in deg/s and accelerations in deg/s².
    """

    duration: float
    moves: Mapping[str, float]


class JointProgram:
    """A start posture and segments; sampled at any times, all at once.

    ``positions(t)``, ``velocities(t)`` and ``accelerations(t)`` return arrays of shape
    (len(t), n). Times before 0 or after the end hold the first or last posture.
    """

    def __init__(self, start: Sequence[float], segments: Sequence[Segment],
                 names: Sequence[str], profile: Profile = LINEAR):
        self.names = [str(n) for n in names]
        start = np.asarray(start, dtype=float)
        if start.shape != (len(self.names),):
            raise ValueError(f"start needs {len(self.names)} values ({', '.join(self.names)}), "
                             f"got shape {start.shape}")
        if not segments:
            raise ValueError("a joint program needs at least one segment")
        waypoints = [start]
        for k, seg in enumerate(segments, start=1):
            if not seg.duration > 0:
                raise ValueError(f"segment {k}: duration must be positive, got {seg.duration}")
            unknown = set(seg.moves) - set(self.names)
            if unknown:
                raise ValueError(f"segment {k} moves unknown joints {sorted(unknown)}; "
                                 f"joints are {self.names}")
            nxt = waypoints[-1].copy()
            for name, value in seg.moves.items():
                nxt[self.names.index(name)] = value
            waypoints.append(nxt)
        self.segments = list(segments)
        self.profile = profile
        self.waypoints = np.array(waypoints)  # (segments + 1, n)
        self.boundaries = np.concatenate([[0.0], np.cumsum([s.duration for s in segments])])

    @property
    def duration(self) -> float:
        return float(self.boundaries[-1])

    def with_profile(self, profile: Profile) -> JointProgram:
        """The same waypoints and timing, moved with another profile (e.g. QUINTIC)."""
        return JointProgram(self.waypoints[0], self.segments, self.names, profile)

    def _evaluate(self, t, which: int) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        last = len(self.segments) - 1
        k = np.clip(np.searchsorted(self.boundaries, t, side="right") - 1, 0, last)
        duration = np.diff(self.boundaries)[k]
        s = (t - self.boundaries[k]) / duration
        shape = self.profile(s)[which] / duration ** which
        if which:  # hold still outside the program
            shape = np.where((t < 0) | (t > self.duration), 0.0, shape)
        delta = self.waypoints[k + 1] - self.waypoints[k]
        base = self.waypoints[k] if which == 0 else 0.0
        return base + delta * shape[:, None]

    def positions(self, t) -> np.ndarray:
        """Joint values at times t: shape (len(t), n)."""
        return self._evaluate(t, 0)

    def velocities(self, t) -> np.ndarray:
        """Joint velocities at times t (per second)."""
        return self._evaluate(t, 1)

    def accelerations(self, t) -> np.ndarray:
        """Joint accelerations at times t (per second squared)."""
        return self._evaluate(t, 2)

    def motion(self, t, joint: int = 0) -> np.ndarray:
        """Position, velocity and acceleration of one joint at times t: shape (len(t), 3)."""
        return np.stack([self._evaluate(t, k)[:, joint] for k in range(3)], axis=-1)


def tool_speed(arm: SerialArm, program: JointProgram, t) -> np.ndarray:
    """Speed of the tool point along a joint program at times t: |J_v(q(t)) q'(t)|, with J_v
    the linear rows of the geometric Jacobian (length units per second).

    >>> from robotlab import report_arm
    >>> tool_speed(report_arm(), report_program(), [2.5]).round(6).tolist()  # d4: 5 m in 5 s
    [1.0]
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    linear = arm.jacobian(program.positions(t))[:, :3, :]
    return np.linalg.norm(np.einsum("nij,nj->ni", linear, program.velocities(t)), axis=-1)


def report_program(profile: Profile = LINEAR) -> JointProgram:
    """The report's joint program (section 2.3, Figure 2): five 5-second segments.

    0-5 s d4 0 -> 5; 5-10 s theta2 0 -> 90 deg; 10-15 s theta5 0 -> -90 deg;
    15-20 s theta3 0 -> 180 deg; 20-25 s theta1 0 -> -90 deg.

    >>> report_program().positions([25.0]).round(4).tolist()
    [[-1.5708, 1.5708, 3.1416, 5.0, -1.5708]]
    """
    half, full = np.pi / 2, np.pi
    segments = [Segment(5, {"d4": 5}), Segment(5, {"theta2": half}),
                Segment(5, {"theta5": -half}), Segment(5, {"theta3": full}),
                Segment(5, {"theta1": -half})]
    return JointProgram(np.zeros(5), segments, ["theta1", "theta2", "theta3", "d4", "theta5"],
                        profile)


def report_times(step: float = 0.01, end: float = 25.0) -> np.ndarray:
    """The report's time vector t = 0:0.01:25 (2501 samples)."""
    return np.linspace(0.0, end, round(end / step) + 1)


def report_rectangle() -> JointProgram:
    """The Cartesian rectangle of section 3.3 (Figure 5) over t = 0..20 s: x in [1, 6],
    y in [-5, 5], corners (1, 5) -> (1, -5) -> (6, -5) -> (6, 5) -> (1, 5), 5 s per side.

    >>> report_rectangle().positions([0.0, 7.5]).tolist()
    [[1.0, 5.0], [3.5, -5.0]]
    """
    sides = [Segment(5, {"y": -5}), Segment(5, {"x": 6}), Segment(5, {"y": 5}),
             Segment(5, {"x": 1})]
    return JointProgram([1.0, 5.0], sides, ["x", "y"])


# --- the fastest move within velocity and acceleration limits --------------------------------

SHAPES = ("trapezoid", "cubic", "quintic")


@dataclass(frozen=True)
class Timing:
    """The fastest rest-to-rest move of ``distance`` with one profile within |velocity| <=
    ``v_max`` and |acceleration| <= ``a_max``; ``binds`` says which limit sets ``duration``."""

    profile: Profile
    distance: float
    duration: float
    binds: str

    def program(self, name: str = "q") -> JointProgram:
        """The move as a one-joint program from 0 (sample it with ``motion(t)``)."""
        return JointProgram([0.0], [Segment(self.duration, {name: self.distance})], [name],
                            self.profile)


def fastest(distance: float, v_max: float, a_max: float, shape: str = "trapezoid") -> Timing:
    """The shortest duration of a rest-to-rest move of ``distance`` within the limits.

    A trapezoid accelerates at ``a_max`` for v_max/a_max seconds, cruises at ``v_max`` and
    brakes; if the move is too short to reach v_max (distance < v_max²/a_max) it is a triangle
    that only the acceleration limit shapes. A cubic or quintic of duration T peaks at
    ``peaks[0]·D/T`` and ``peaks[1]·D/T²``: T is the larger of the two times that meet a limit.

    >>> timing = fastest(90, 30, 60)          # 90 deg at 30 deg/s and 60 deg/s²
    >>> timing.duration, timing.binds, round(timing.profile.blend, 4)
    (3.5, 'velocity and acceleration', 0.1429)
    >>> fastest(90, 30, 60, "cubic").duration, fastest(90, 30, 60, "cubic").binds
    (4.5, 'velocity')
    """
    if shape not in SHAPES:
        raise ValueError(f"shape must be one of {', '.join(SHAPES)}, got {shape!r} (a linear "
                         "move's acceleration is infinite: no finite a_max can be met)")
    for name, value in (("distance", distance), ("v_max", v_max), ("a_max", a_max)):
        if not np.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value}")
    if not (v_max > 0 and a_max > 0):
        raise ValueError(f"v_max and a_max must be positive, got v_max={v_max}, a_max={a_max}")
    if distance == 0:
        raise ValueError("distance must be nonzero: a move of 0 takes no time with any profile")
    d = abs(float(distance))
    if shape == "trapezoid":
        if d >= v_max**2 / a_max:  # reaches v_max: ramp, cruise, ramp
            duration = d / v_max + v_max / a_max
            return Timing(trapezoid(v_max / a_max / duration), float(distance), duration,
                          "velocity and acceleration")
        return Timing(trapezoid(0.5), float(distance), float(2 * np.sqrt(d / a_max)),
                      "acceleration")
    profile = Profile(shape)
    peak_v, peak_a = profile.peaks
    by_velocity, by_acceleration = peak_v * d / v_max, float(np.sqrt(peak_a * d / a_max))
    binds = "velocity" if by_velocity >= by_acceleration else "acceleration"
    return Timing(profile, float(distance), max(by_velocity, by_acceleration), binds)


# --- the polynomials' coefficients, derived symbolically --------------------------------------


@dataclass(frozen=True)
class RestToRest:
    """A polynomial q(t) = a0 + a1 t + ... of ``degree`` 3 or 5 from q0 at rest to qf at rest in
    time T: its ``conditions`` (name as LaTeX, expression, value) and their ``solution``
    {a_k: expression}, written with the distance ``dq`` = qf - q0."""

    degree: int
    t: object
    T: object
    q0: object
    qf: object
    dq: object
    coefficients: tuple
    q: object
    conditions: tuple
    solution: dict

    @property
    def solved(self):
        """(s, shape): q(t) solved, as q0 + dq·shape(s) in normalized time s = t/T."""
        import sympy as sp

        s = sp.Symbol("s")
        return s, sp.expand((self.q.subs(self.solution).subs(self.t, s * self.T) - self.q0)
                            / self.dq)


def rest_to_rest(degree: int = 3) -> RestToRest:
    """The cubic (degree 3: position and velocity at both ends) or quintic (degree 5: also
    acceleration) solved from its boundary conditions with sympy.

    >>> cubic = rest_to_rest(3)
    >>> cubic.solution[cubic.coefficients[2]]
    3*Δq/T**2
    """
    import sympy as sp

    if degree not in (3, 5):
        raise ValueError(f"degree must be 3 (cubic) or 5 (quintic), got {degree}")
    t, T, q0, qf, dq = sp.symbols("t T q_0 q_f Δq", real=True)  # noqa: N806
    a = sp.symbols(f"a_0:{degree + 1}", real=True)
    q = sum(a_k * t**k for k, a_k in enumerate(a))
    orders = range(degree // 2 + 1)  # 0, 1 (cubic) or 0, 1, 2 (quintic)
    names = ("q", r"\dot q", r"\ddot q")
    conditions = tuple((f"{names[k]}({end})", sp.diff(q, t, k).subs(t, at), value)
                       for k in orders for end, at, value in
                       (("0", 0, q0 if k == 0 else 0), ("T", T, qf if k == 0 else 0)))
    solution = sp.solve([lhs - rhs for _, lhs, rhs in conditions], a, dict=True)[0]
    solution = {k: sp.factor(v.subs(qf, q0 + dq)) for k, v in solution.items()}
    return RestToRest(degree, t, T, q0, qf, dq, a, q, conditions, solution)
