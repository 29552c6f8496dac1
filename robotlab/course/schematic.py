"""The kinematic schematic of a planar arm: the textbook figure of an arm in one posture, with
its lengths dimensioned, its joint angles drawn as arcs and its frames as triads.

The geometry comes from the arm's DH table and its forward kinematics (``arm.frames(q)``);
the picture is made of three kinds of annotation, each a small value object that tests can
check without looking at a single pixel:

- :func:`dimensions`: a dimension line (arrows at both ends, a label) for every nonzero
  link length a_{i-1} (called L_{i-1}, the report's names), every link offset d_i whose
  axis lies in the page, and the tool length L_n;
- :func:`arcs`: an arc from x_{i-1} to x_i for every revolute joint whose axis is
  perpendicular to the page; its sweep is the joint angle theta_i;
- :func:`triads`: every frame's x, y, z axes: in-page axes as arrows, the axis
  perpendicular to the page as a dot (out of the page) or a cross (into it).

:func:`draw_schematic` draws them all over :class:`robotlab.drawing.plotting.ArmDrawing`.

>>> import numpy as np
>>> from robotlab import report_arm
>>> arm, q = report_arm(), FIGURE_1_Q  # theta = 30, 50, 80 deg, d4 = 3, theta5 = -60 deg
>>> [d.label for d in dimensions(arm, q)]
['$L_{1} = 8$', '$L_{2} = 8$', '$d_{4} = 3$', '$L_{4} = 5$', '$L_{5} = 4$']
>>> [round(float(np.degrees(a.sweep))) for a in arcs(arm, q)]
[30, 50, 80, -60]
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Arc

from robotlab.core.arm import SerialArm
from robotlab.core.poses import wrap
from robotlab.drawing.plotting import (
    JOINT_COLOR,
    LINK_COLOR,
    PALETTE,
    SLIDE_COLOR,
    TOOL_COLOR,
    X_AXIS_COLOR,
    Y_AXIS_COLOR,
    ArmDrawing,
    fit_view,
)

# The posture of the course's Figure 1: no link crosses another, every angle is clear of 0.
FIGURE_1_Q = np.array([np.radians(30), np.radians(50), np.radians(80), 3.0, np.radians(-60)])
Z_AXIS_COLOR = PALETTE[0]
ANGLE_COLOR = PALETTE[5]  # sky blue: the tool is reddish purple
AXIS_COLORS = {"x": X_AXIS_COLOR, "y": Y_AXIS_COLOR, "z": Z_AXIS_COLOR}
DIMENSION_COLOR = "0.25"
TRIAD = 0.085  # arrow length of a frame's axes, of the arm's extent
IN_PAGE = 1e-9  # an axis with |z component| below this lies in the page, above 1 - this across it


@dataclass(frozen=True)
class Dimension:
    """A measured distance from ``start`` to ``end`` (points of the arm, XY), drawn as a line
    parallel to them, ``offset`` to their left (negative: to their right)."""

    label: str
    start: np.ndarray
    end: np.ndarray
    offset: float

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.start))

    @property
    def normal(self) -> np.ndarray:
        """The unit vector from the measured segment to the dimension line."""
        u = (self.end - self.start) / self.length
        return np.sign(self.offset) * np.array([-u[1], u[0]])

    @property
    def line(self) -> tuple[np.ndarray, np.ndarray]:
        """The end points of the drawn dimension line."""
        shift = abs(self.offset) * self.normal
        return self.start + shift, self.end + shift

    @property
    def label_point(self) -> np.ndarray:
        """Where the label is centred: beside the middle of the dimension line, outwards, far
        enough that the label's box (its size estimated from its text) clears the line."""
        p, r = self.line
        width, height = _text_size(self.label, abs(self.offset))
        reach = (width * abs(self.normal[0]) + height * abs(self.normal[1])) / 2
        return (p + r) / 2 + (0.3 * abs(self.offset) + reach) * self.normal


@dataclass(frozen=True)
class AngleArc:
    """A joint angle: an arc about ``centre`` from the direction ``start`` (radians, in the
    page, counter-clockwise from X0: the axis x_{i-1}) through ``sweep`` (the joint angle
    theta_i, positive counter-clockwise as the joint axis points out of the page)."""

    label: str
    centre: np.ndarray
    start: float
    sweep: float
    radius: float

    @property
    def label_point(self) -> np.ndarray:
        middle = self.start + self.sweep / 2
        return self.centre + 1.6 * self.radius * np.array([np.cos(middle), np.sin(middle)])


@dataclass(frozen=True)
class Triad:
    """Frame ``name``'s axes at ``origin``: ``arrows`` maps an in-page axis ('x', 'y' or 'z')
    to its unit direction; ``across`` is the axis perpendicular to the page and its sense
    (+1 out of the page, -1 into it)."""

    name: str
    origin: np.ndarray
    arrows: dict[str, np.ndarray]
    across: tuple[str, int]


def _text_size(label: str, unit: float) -> tuple[float, float]:
    """A label's box (width, height) in data units, estimated from its visible characters;
    ``unit`` is the dimension offset (0.06 of the arm's extent), the scale of the figure."""
    visible = label.replace("$", "").replace("_", "").replace("{", "").replace("}", "")
    visible = visible.replace("\\theta", "t").replace("^\\circ", "o")
    return 0.24 * unit * len(visible), 0.55 * unit


def _frames(arm: SerialArm, q) -> np.ndarray:
    if arm.dh.convention != "modified":
        raise ValueError("the schematic reads a modified (Craig) DH table; got a "
                         f"{arm.dh.convention} one")
    frames = np.asarray(arm.frames(np.asarray(q, dtype=float)), dtype=float)
    if np.abs(frames[:, 2, 3]).max() > 1e-9:
        raise ValueError("the schematic draws planar arms: a frame origin of this arm leaves the "
                         "XY plane at this q")
    return frames


def _size(frames: np.ndarray) -> float:
    """The arm's extent in the page (the scale of arrows, arcs and offsets)."""
    return max(float(np.ptp(frames[:, :2, 3], axis=0).max()), 1.0)


def _angle(v) -> float:
    return float(np.arctan2(v[1], v[0]))


def _number(value: float) -> str:
    return f"{value:.3g}"


def _sample(points: np.ndarray, per_segment: int = 8) -> np.ndarray:
    """Points along the polyline through ``points`` (what a label must keep clear of)."""
    s = np.linspace(0, 1, per_segment)[:, None]
    return np.vstack([p + s * (r - p) for p, r in pairwise(points)])


def _side(start, end, offset: float, avoid: np.ndarray) -> float:
    """``offset`` with the sign that puts the dimension line farther from the ``avoid`` points."""
    best = None
    for signed in (offset, -offset):
        label = Dimension("", start, end, signed).label_point
        clearance = np.linalg.norm(avoid - label, axis=1).min()
        if best is None or clearance > best[0] + 1e-9:
            best = (clearance, signed)
    return best[1]


def dimensions(arm: SerialArm, q, *, dh_names: bool = False) -> list[Dimension]:
    """The dimension lines of posture ``q``: L_{i-1} = a_{i-1} from origin i-1 along
    x_{i-1}, d_i along z_i (where z_i lies in the page) up to origin i, and the tool length
    L_n from origin n to the tool point. ``dh_names`` labels lengths as 'a_1 = L_1 = 8'."""
    frames = _frames(arm, q)
    origins = frames[:, :2, 3]
    size = _size(frames)
    tips = [t.origin + TRIAD * size * u for t in triads(arm, q) for u in t.arrows.values()]
    avoid = np.vstack([_sample(origins), *tips, *(a.label_point for a in arcs(arm, q))])
    offset = 0.06 * size
    found = []
    q = np.asarray(q, dtype=float)
    for i, joint in enumerate(arm.dh.joints, start=1):
        a = float(joint.a)
        d = float(joint.d) + (q[i - 1] if joint.kind == "prismatic" else 0.0)
        corner = origins[i - 1] + a * frames[i - 1, :2, 0]
        if abs(a) > 1e-12:
            name = f"a_{{{i - 1}}} = L_{{{i - 1}}}" if dh_names else f"L_{{{i - 1}}}"
            found.append((f"${name} = {_number(abs(a))}$", origins[i - 1], corner))
        if abs(d) > 1e-12 and abs(frames[i, 2, 2]) < IN_PAGE:  # d_i along an axis in the page
            found.append((f"$d_{{{i}}} = {_number(abs(d))}$", corner, origins[i]))
    tool = float(np.linalg.norm(origins[-1] - origins[-2]))
    if tool > 1e-12:
        found.append((f"$L_{{{arm.n}}} = {_number(tool)}$", origins[-2], origins[-1]))
    return [Dimension(label, p, r, _side(p, r, offset, avoid)) for label, p, r in found]


def arcs(arm: SerialArm, q) -> list[AngleArc]:
    """The joint-angle arcs of posture ``q``: for every revolute joint i whose axis z_i is
    perpendicular to the page, from x_{i-1} to x_i about origin i; the sweep is theta_i
    (negated where z_i points into the page, so that the arc is drawn the way it turns)."""
    frames = _frames(arm, q)
    q = np.asarray(q, dtype=float)
    radius = 0.12 * _size(frames)
    found = []
    for i, joint in enumerate(arm.dh.joints, start=1):
        z = frames[i, :3, 2]
        if joint.kind != "revolute" or abs(abs(z[2]) - 1) > IN_PAGE:
            continue
        theta = float(wrap(float(q[i - 1]) + float(joint.theta)))
        degrees = _number(np.degrees(theta))
        found.append(AngleArc(rf"$\theta_{{{i}}} = {degrees}^\circ$", frames[i, :2, 3],
                              _angle(frames[i - 1, :2, 0]), float(np.sign(z[2]) * theta),
                              radius * (1.4 if i == 1 else 1.0)))
    return found


def triads(arm: SerialArm, q) -> list[Triad]:
    """Frames 0 to n as triads (the tool frame is the last frame moved along its x axis)."""
    frames = _frames(arm, q)
    found = []
    for k, frame in enumerate(frames[:-1]):
        arrows, across = {}, None
        for name, axis in zip("xyz", frame[:3, :3].T, strict=True):
            if abs(axis[2]) < IN_PAGE:
                arrows[name] = axis[:2] / np.linalg.norm(axis[:2])
            elif abs(abs(axis[2]) - 1) < IN_PAGE:
                across = (name, int(np.sign(axis[2])))
            else:
                raise ValueError(f"frame {k}'s {name} axis is neither in the page nor "
                                 "perpendicular to it: not a planar arm")
        found.append(Triad(str(k), frame[:2, 3], arrows, across))
    return found


def fixed_parameters(arm: SerialArm) -> list[tuple[str, int]]:
    """The DH constants that no arc or dimension of the planar view shows, as (label, i)
    pairs: the twists alpha_{i-1} != 0 and a prismatic joint's fixed theta_i != 0 (row i).

    >>> from robotlab import report_arm
    >>> for label, _ in fixed_parameters(report_arm()):
    ...     print(label)
    $\\alpha_{3} = 90^\\circ,\\ \\theta_{4} = 180^\\circ$
    $\\alpha_{4} = 90^\\circ$
    """
    found = []
    for i, joint in enumerate(arm.dh.joints, start=1):
        parts = [rf"\alpha_{{{i - 1}}} = {_number(np.degrees(float(joint.alpha)))}^\circ"] \
            if float(joint.alpha) else []
        if joint.kind == "prismatic" and float(joint.theta):
            parts.append(rf"\theta_{{{i}}} = {_number(np.degrees(float(joint.theta)))}^\circ")
        if parts:
            found.append(("$" + r",\ ".join(parts) + "$", i))
    return found


def _axis_label(name: str, frames: list[str]) -> str:
    return "$" + ", ".join(f"{name}_{{{f}}}" for f in frames) + "$"


LABEL_BOX = dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.85)
ACROSS = {1: r"\odot", -1: r"\otimes"}  # an axis out of the page, into it


def _label(ax, at, text: str, color, **style) -> None:
    """A label over everything else (markers included), on a white ground."""
    ax.text(*at, text, ha=style.pop("ha", "center"), va=style.pop("va", "center"),
            fontsize=style.pop(
        "fontsize", 10), color=color, bbox=LABEL_BOX, zorder=7, **style)


def _draw_dimension(ax, dim: Dimension) -> None:
    p, r = dim.line
    reach = 1.25 * abs(dim.offset) * dim.normal
    for point in (dim.start, dim.end):  # extension lines, from the arm to just past the line
        ax.plot(*np.c_[point + 0.2 * reach, point + reach], color=DIMENSION_COLOR, lw=0.7,
                zorder=2)
    ax.annotate("", r, p, arrowprops=dict(arrowstyle="<|-|>", color=DIMENSION_COLOR, lw=1,
                                          shrinkA=0, shrinkB=0, mutation_scale=10), zorder=2)
    _label(ax, dim.label_point, dim.label, "0.1")


def _arc_points(arc: AngleArc, n: int = 12) -> np.ndarray:
    angles = arc.start + np.linspace(0, 1, n) * arc.sweep
    return arc.centre + arc.radius * np.c_[np.cos(angles), np.sin(angles)]


def _draw_arc(ax, arc: AngleArc) -> None:
    start, end = np.degrees(arc.start), np.degrees(arc.start + arc.sweep)
    ax.add_patch(Arc(arc.centre, 2 * arc.radius, 2 * arc.radius, theta1=min(start, end),
                     theta2=max(start, end), color=ANGLE_COLOR, lw=1.6, zorder=5))
    points = _arc_points(arc, 40)
    ax.annotate("", points[-1], points[-3], arrowprops=dict(
        arrowstyle="-|>", color=ANGLE_COLOR, lw=1.2, mutation_scale=12, shrinkA=0, shrinkB=0),
        zorder=5)
    reference = arc.centre + 1.2 * arc.radius * np.array([np.cos(arc.start), np.sin(arc.start)])
    ax.plot(*np.c_[arc.centre, reference], ls="--", color="0.45", lw=0.9, zorder=2)
    _label(ax, arc.label_point, arc.label, ANGLE_COLOR)


def _clear_spot(centre, distance: float, occupied: np.ndarray, width: float = 0.0) -> np.ndarray:
    """Of eight spots around ``centre``, the one whose label (``width`` long, running away
    from ``centre``) keeps farthest from every ``occupied`` point."""
    angles = np.radians(np.arange(8) * 45 + 22.5)
    spots = centre + distance * np.c_[np.cos(angles), np.sin(angles)]
    run = np.linspace(0, 1, 5)[:, None] * np.array([width, 0.0])
    clearance = [np.linalg.norm(occupied[:, None] - (spot + np.sign(spot - centre) * run),
                                axis=2).min() for spot in spots]
    return spots[int(np.argmax(clearance))]


def _arrow_label_spot(origin, u, length: float, occupied: np.ndarray) -> np.ndarray:
    """Where the label of the axis arrow from ``origin`` along ``u`` goes: past its tip or
    beside it, whichever spot is farthest from every ``occupied`` point (links, arcs, labels)."""
    side = np.array([-u[1], u[0]])
    tip = origin + length * u
    spots = [origin + 1.35 * length * u, tip + 0.45 * length * side, tip - 0.45 * length * side,
             origin + 0.6 * length * u + 0.5 * length * side,
             origin + 0.6 * length * u - 0.5 * length * side]
    clearance = [np.linalg.norm(occupied - spot, axis=1).min() for spot in spots]
    return spots[int(np.argmax(clearance))]


def _draw_triads(ax, found: list[Triad], length: float, occupied: list) -> list:
    """The triads' arrows and labels, each label where nothing else is, and the labels of
    axes across the page ('⊙ z_2') close to their origin. Returns the points taken."""
    taken = [triad.origin + s * length * u for triad in found for u in triad.arrows.values()
             for s in np.linspace(0, 1, 6)]
    groups: dict[tuple, list[Triad]] = {}  # frames at one point with one axis across: one label
    for triad in found:
        groups.setdefault((*np.round(triad.origin, 9), *triad.across), []).append(triad)
    for group in groups.values():  # first, as they must sit close to their origin
        name, sense = group[0].across
        origin = group[0].origin
        text = f"${ACROSS[sense]}$ " + _axis_label(name, [t.name for t in group])
        width = 0.35 * length * len(group) + 0.5 * length
        spot = _clear_spot(origin, 0.35 * length, np.array(occupied + taken), width=width)
        away = np.sign(spot - origin)  # the label starts at the spot and runs away from the origin
        _label(ax, spot, text, AXIS_COLORS[name], fontsize=9,
               ha="left" if away[0] > 0 else "right", va="bottom" if away[1] > 0 else "top")
        taken += [spot + away * (t * width, 0.2 * length) for t in np.linspace(0, 1, 6)]
    for triad in found:
        for name, u in triad.arrows.items():
            tip = triad.origin + length * u
            ax.annotate("", tip, triad.origin, arrowprops=dict(
                arrowstyle="-|>", color=AXIS_COLORS[name], lw=1.6, shrinkA=0, shrinkB=0,
                mutation_scale=11), zorder=6)
            at = _arrow_label_spot(triad.origin, u, length, np.array(occupied + taken))
            _label(ax, at, _axis_label(name, [triad.name]), AXIS_COLORS[name], fontsize=9)
            taken += [at + 0.25 * length * np.array(v) for v in
                      ((0, 0), (1, 0), (-1, 0), (0, 0.6), (0, -0.6))]
    return taken


def legend_handles(*, prismatic: bool = True, into_page: bool = True) -> list:
    """The schematic's legend: what the marks and colours mean (without the prismatic joint's
    guide or the into-the-page mark where an arm has none).

    >>> len(legend_handles()) - len(legend_handles(prismatic=False, into_page=False))
    2
    """
    def mark(**style):
        return Line2D([], [], ls="", **style)
    handles = [
        Line2D([], [], color=LINK_COLOR, lw=3, label="link"),
        mark(marker="o", ms=9, mfc=JOINT_COLOR, mec=LINK_COLOR, mew=2, label="revolute joint"),
        mark(marker="s", ms=11, mfc="none", mec=SLIDE_COLOR, mew=2.5,
             label="prismatic joint (guide)") if prismatic else None,
        mark(marker="^", ms=10, color=TOOL_COLOR, label="tool point"),
        Line2D([], [], color=X_AXIS_COLOR, lw=1.6, label="x axis"),
        Line2D([], [], color=Y_AXIS_COLOR, lw=1.6, label="y axis"),
        Line2D([], [], color=Z_AXIS_COLOR, lw=1.6, label="z axis (in the page)"),
        mark(marker="$\\odot$", ms=12, color="0.2", label="axis out of the page"),
        mark(marker="$\\otimes$", ms=12, color="0.2", label="axis into the page")
        if into_page else None,
        Line2D([], [], color=ANGLE_COLOR, lw=1.6,
               label=r"joint angle $\theta_i$ (from $x_{i-1}$ to $x_i$)"),
        Line2D([], [], color=DIMENSION_COLOR, lw=1, label="dimension (length)"),
    ]
    return [h for h in handles if h is not None]


def draw_schematic(arm: SerialArm, q, ax=None, *, dh_names: bool = False,
                   title: str | None = None, legend: bool = True):
    """The schematic of ``arm`` at ``q``: the arm (:class:`ArmDrawing`), its dimensions, joint
    arcs and frame triads, a legend beside it; returns the axes. ``dh_names`` names the
    lengths by their DH parameters too (a_1 = L_1) and writes the twists and fixed angles.

    >>> import numpy as np
    >>> from robotlab import report_arm
    >>> ax = draw_schematic(report_arm(), FIGURE_1_Q)
    >>> ax.get_xlabel()
    'X0 [m]'
    """
    if ax is None:
        ax = plt.subplots(figsize=(9.5, 6.5), layout="constrained")[1]
    drawing = ArmDrawing(arm, q, ax)
    size = _size(_frames(arm, q))
    found_arcs = arcs(arm, q)
    found_dims = dimensions(arm, q, dh_names=dh_names)
    for dim in found_dims:
        _draw_dimension(ax, dim)
    for arc in found_arcs:
        _draw_arc(ax, arc)
    occupied = [*_sample(drawing.points(), 40), *(d.label_point for d in found_dims),
                *(p for d in found_dims for p in _sample(np.array(d.line), 12)),
                *(a.label_point for a in found_arcs),
                *(p for a in found_arcs for p in _arc_points(a))]
    found_triads = triads(arm, q)
    taken = _draw_triads(ax, found_triads, TRIAD * size, occupied)
    fixed = fixed_parameters(arm) if dh_names else []
    if fixed:  # beside the legend: these turn frames about axes in the page, not drawable here
        lines = [f"row {i}: {label}" for label, i in fixed]
        ax.text(1.03, 0.6, "\n".join(["fixed, not seen in the page:", *lines]),
                transform=ax.transAxes, va="top", fontsize=9, color="0.1")
    fit_view(ax, np.array(occupied + taken), margin=0.08)
    if legend:
        into_page = any(t.across[1] < 0 for t in found_triads)
        handles = legend_handles(prismatic="P" in arm.dh.kinds, into_page=into_page)
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                  fontsize=9, frameon=False)
    if title is not None:
        ax.set_title(title)
    return ax


__all__ = ["FIGURE_1_Q", "AngleArc", "Dimension", "Triad", "arcs", "dimensions", "draw_schematic",
           "fixed_parameters", "legend_handles", "triads"]
