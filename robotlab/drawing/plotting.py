"""Drawing arms and trajectories with matplotlib (the XY plane, where the report's arm moves).

:class:`ArmDrawing` draws a kinematic diagram once and moves its artists in place on
``update(q)``, so widgets and animations redraw fast. :func:`style_xy` is the one place that
styles an XY picture (equal scale, grid, labels with units, limits); the ``plot_*`` helpers draw
what the chapters show, each returning its axes (or figure) for a title or a legend.

>>> from robotlab import report_arm
>>> drawing = ArmDrawing(report_arm(), [0, 0, 0, 0, 0])
>>> drawing.tool.get_xydata().tolist() == [[7.0, 0.0]]
True
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from itertools import pairwise

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation

from robotlab.core.arm import SerialArm
from robotlab.core.transforms import link_transform, rot_x, trans_x

LENGTH_UNIT = "m"  # the report labels d4 in metres (section 2.4)
# Okabe and Ito's colour-blind-safe palette: the course's colours (the chapters' default
# colour cycle too, robotlab.course.notebook.FIGURE_STYLE); frame axes x vermillion, y bluish green.
PALETTE = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442",
           "#000000")
X_AXIS_COLOR, Y_AXIS_COLOR = PALETTE[1], PALETTE[2]
# (the tool reddish purple: a green tool beside the frames' bluish-green y axes read as one)
LINK_COLOR, JOINT_COLOR, SLIDE_COLOR, TOOL_COLOR = "#1f4e79", "white", "#c55a11", PALETTE[3]
GRID_ALPHA = 0.3
# a tool path: the whole of it thin grey dashed, the part travelled so far in the tool's colour
PATH_AHEAD = {"color": "0.6", "lw": 1, "ls": "--"}
PATH_TRAVELLED = {"color": TOOL_COLOR, "lw": 2, "ls": "-"}
LINE_STYLES = ("-", "--", ":", "-.")  # one per labelled curve, so curves differ without colour
FITS = ("workspace", "arm")  # limits: the whole reach around the base, or zoomed to the arm


def joint_name(arm: SerialArm, i: int) -> str:
    """Joint i's (0-based) name as printed: 'θ1', 'd4'."""
    return str(arm.variables[i]).replace("theta", "θ")


def joint_label(arm: SerialArm, i: int, derivative: int = 0) -> str:
    """Axis label for joint i (0-based) with its unit: 'θ1 [deg]', 'd4 [m]'; ``derivative`` 1
    or 2 for rates: 'θ1 [deg/s]', 'd4 [m/s²]'."""
    unit = "deg" if arm.dh.kinds[i] == "R" else LENGTH_UNIT
    return f"{joint_name(arm, i)} [{unit}{('', '/s', '/s²')[derivative]}]"


def joint_display_values(arm: SerialArm, Q) -> np.ndarray:  # noqa: N803
    """Joint values in display units: degrees for revolute joints, lengths as they are."""
    Q = np.asarray(Q, dtype=float)  # noqa: N806
    scale = np.where(np.array(list(arm.dh.kinds)) == "R", 180 / np.pi, 1.0)
    return Q * scale


# --- axes ------------------------------------------------------------------------------------


def _axes(ax, size: float = 6.0):
    return ax if ax is not None else plt.subplots(figsize=(size, size), layout="constrained")[1]


def style_xy(ax, extent: float | None = None, *, xlabel: str | None = None,
             ylabel: str | None = None, title: str | None = None):
    """The course's XY axes: equal scale, a light grid, X0/Y0 labels in metres (or the labels
    given), square limits +-``extent`` (times 1.1) around the base if given.

    >>> ax = style_xy(plt.figure().add_subplot(), extent=10)
    >>> ax.get_xlabel(), [float(v) for v in ax.get_xlim()]
    ('X0 [m]', [-11.0, 11.0])
    """
    ax.set_aspect("equal", adjustable="datalim" if extent is None else "box")
    ax.set_xlabel(xlabel or f"X0 [{LENGTH_UNIT}]")
    ax.set_ylabel(ylabel or f"Y0 [{LENGTH_UNIT}]")
    ax.grid(True, alpha=GRID_ALPHA)
    if extent is not None:
        set_limits(ax, extent)
    if title is not None:
        ax.set_title(title)
    return ax


def set_limits(ax, extent: float, margin: float = 1.1) -> None:
    """Square limits +-extent around the base, equal scale on both axes."""
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlim(-extent * margin, extent * margin)
    ax.set_ylim(-extent * margin, extent * margin)


def fit_view(ax, points, margin: float = 0.25, least: float = 1.0):
    """Square limits around ``points`` (shape (..., 2)), ``margin`` of their size added on
    each side, at least +-``least`` wide: the drawn arm fills the frame. Returns the box as
    (centre, half width).

    >>> ax = plt.figure().add_subplot()
    >>> fit_view(ax, [[0, 0], [8, 4]])
    (array([4., 2.]), 5.0)
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    low, high = points.min(axis=0), points.max(axis=0)
    centre = (low + high) / 2
    half = max(float((high - low).max()) / 2 * (1 + margin), least)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    return centre, half


def check_fit(fit: str) -> str:
    """``fit`` if it is one of :data:`FITS`, else a ValueError saying what they mean."""
    if fit not in FITS:
        raise ValueError(f"fit must be 'workspace' (the whole reach around the base) or 'arm' "
                         f"(zoomed to the drawn arm); got {fit!r}")
    return fit


def reach(arm: SerialArm, Q) -> float:  # noqa: N803
    """Largest distance of any frame origin from the base over postures Q (for axis limits)."""
    return float(np.linalg.norm(_origins(arm, Q), axis=-1).max())


def _origins(arm: SerialArm, Q) -> np.ndarray:  # noqa: N803
    """Every frame origin (XY) over postures Q: shape (len(Q), n + 2, 2)."""
    return arm.frames(np.atleast_2d(Q))[..., :2, 3]


# --- the arm ---------------------------------------------------------------------------------


class ArmDrawing:
    """The arm in the XY plane: links as lines, revolute joints as circles, prismatic joints
    as a square guide with the sliding rod, the tool as a triangle, optionally every frame's
    x (vermillion) and y (bluish green) axes."""

    def __init__(self, arm: SerialArm, q, ax=None, *, show_frames: bool = False,
                 label_frames: bool = True, color: str = LINK_COLOR, alpha: float = 1.0,
                 label: str | None = None, frame_scale: float | None = None,
                 frame_width: float = 1.2):
        self.arm = arm
        self.ax = _axes(ax)
        kinds = arm.dh.kinds
        self._revolute = [i + 1 for i, k in enumerate(kinds) if k == "R"]
        self._prismatic = [i for i, k in enumerate(kinds) if k == "P"]
        style = dict(alpha=alpha, zorder=3)
        (self.links,) = self.ax.plot([], [], "-", color=color, lw=3, label=label, **style)
        (self.joints,) = self.ax.plot([], [], "o", ms=9, mfc=JOINT_COLOR, mec=color, mew=2,
                                      **style)
        self.slides = [self.ax.plot([], [], ls="", marker="s", ms=14, mfc="none", mec=SLIDE_COLOR,
                                    mew=2.5, **style)[0] for _ in self._prismatic]
        (self.tool,) = self.ax.plot([], [], "^", ms=10, color=TOOL_COLOR, **style)
        self.frame_axes, self.frame_labels = [], []
        self._frame_scale = frame_scale
        if show_frames:
            for _ in range(arm.n + 2):
                axes = [self.ax.plot([], [], "-", color=c, lw=frame_width, alpha=alpha,
                                     zorder=4)[0]
                        for c in (X_AXIS_COLOR, Y_AXIS_COLOR)]
                self.frame_axes.append(tuple(axes))
                if label_frames:
                    self.frame_labels.append(self.ax.annotate(
                        "", (0, 0), xytext=(4, -12), textcoords="offset points", fontsize=8,
                        color="0.25", alpha=alpha))
        style_xy(self.ax)
        self.update(q)
        self.ax.relim()
        self.ax.autoscale_view()

    def update(self, q) -> None:
        """Move every artist to posture q (no new artists are made)."""
        frames = self.arm.frames(q)
        origins = frames[:, :2, 3]
        self.links.set_data(origins[:, 0], origins[:, 1])
        self.joints.set_data(origins[self._revolute, 0], origins[self._revolute, 1])
        for artist, i in zip(self.slides, self._prismatic, strict=True):
            axis = frames[i + 1, :2, 2]
            guide = origins[i + 1] - float(np.asarray(q)[i]) * axis
            angle = np.degrees(np.arctan2(axis[1], axis[0]))
            artist.set_data([guide[0]], [guide[1]])
            artist.set_marker((4, 0, angle + 45))
        self.tool.set_data([origins[-1, 0]], [origins[-1, 1]])
        if not self.frame_axes:
            return
        scale = self._frame_scale or 0.08 * max(np.ptp(origins, axis=0).max(), 1.0)
        names = ["0", *map(str, range(1, self.arm.n + 1)), "tool"]
        shown: dict[int, list[str]] = {}  # frames at one point share one label: "0,1"
        for k, ((x_axis, y_axis), frame) in enumerate(zip(self.frame_axes, frames, strict=True)):
            p = frame[:2, 3]
            x_axis.set_data(*np.c_[p, p + scale * frame[:2, 0]])
            y_axis.set_data(*np.c_[p, p + scale * frame[:2, 1]])
            first = next(j for j in range(k + 1) if np.allclose(origins[j], p, atol=1e-9))
            shown.setdefault(first, []).append(names[k])
        for k, text in enumerate(self.frame_labels):
            text.xy = tuple(origins[k])
            text.set_text(",".join(shown.get(k, [])))

    def artists(self) -> list:
        return [self.links, self.joints, *self.slides, self.tool,
                *[a for pair in self.frame_axes for a in pair], *self.frame_labels]

    def points(self) -> np.ndarray:
        """The frame origins as drawn now, shape (n + 2, 2): what must stay in view."""
        return self.links.get_xydata()


def plot_postures(arm: SerialArm, Q, labels: Sequence[str], ax=None, path=None,  # noqa: N803
                  *, colors: Sequence | None = None, target=None, target_label: str = "target",
                  title: str | None = None, legend_loc: str = "best"):
    """Several postures drawn over each other, earlier ones fainter (the report's Figure 4);
    ``colors`` instead of the default shades, the tool ``path`` dashed, a ``target`` (x, y)
    as a star."""
    ax = _axes(ax, 7.0)
    if path is not None:
        plot_path(path, ax, color="0.6", lw=1, ls="--", label="tool path")
    if colors is None:
        colors = plt.cm.viridis(np.linspace(0, 0.9, len(Q)))
    for q, label, color in zip(Q, labels, colors, strict=True):
        ArmDrawing(arm, q, ax, color=color, label=label)
    if target is not None:
        ax.plot(*target[:2], "*", ms=14, color="k", zorder=5, label=target_label)
    ax.legend(loc=legend_loc, fontsize=8)
    if title is not None:
        ax.set_title(title)
    return ax


def posture_panels(arm: SerialArm, Q, titles: Sequence[str], path=None, columns: int = 3,  # noqa: N803
                   show_frames: bool = True):
    """One panel per posture on common limits (the report's 'Ustawienie po czasie' sketches)."""
    rows = -(-len(Q) // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(4 * columns, 4 * rows), layout="constrained",
                             squeeze=False)
    extent = reach(arm, Q)
    for ax, q, title in zip(axes.flat, Q, titles, strict=False):
        if path is not None:
            plot_path(path, ax, color="0.7", lw=1, ls="--")
        ArmDrawing(arm, q, ax, show_frames=show_frames)
        ax.set_title(title, fontsize=10)
        set_limits(ax, extent)
    for ax in list(axes.flat)[len(Q):]:
        ax.set_visible(False)
    return fig


# --- paths and point sets in the plane -------------------------------------------------------


# The chain's arrows: Okabe-Ito hues far apart, so that no two arrows look alike
# (vermillion and orange do, blue and sky blue too).
CHAIN_COLORS = (PALETTE[0], PALETTE[1], PALETTE[2], PALETTE[3], PALETTE[7], PALETTE[4])


def _label_side(start, end, normal, segments, offset: float) -> np.ndarray:
    """The side (normal or -normal) of the arrow start-end whose label point, ``offset`` from
    the arrow's middle, is farther from the other arrows ``segments`` [(a, b), ...]."""
    def clearance(point):
        gaps = [np.linalg.norm(point - (a + np.clip((point - a) @ (b - a) / max((b - a) @ (b - a),
                1e-12), 0, 1) * (b - a))) for a, b in segments]
        return min(gaps, default=np.inf)

    middle = (start + end) / 2
    return max((normal, -normal), key=lambda side: clearance(middle + offset * side))


def plot_chain_vectors(arm: SerialArm, q, labels: Sequence[str], ax=None, *,
                       title: str | None = None, x_axes: Sequence[int] = ()):
    """The tool position as a sum of vectors: an arrow from each frame origin to the next
    (coincident origins skipped), labelled with ``labels`` in order, and their sum from the
    base to the tool, dashed. Each label sits on the side of its arrow clear of the others;
    ``x_axes`` draws the x axis of those frames (dotted, through their origins, labelled x_k).

    >>> from robotlab import report_arm
    >>> ax = plot_chain_vectors(report_arm(), [0, 1, 0, 2, 0], ["L1", "L2", "d4", "L4", "L5"],
    ...                         x_axes=[3])
    >>> [t.get_text() for t in ax.texts if t.get_text()]
    ['L1', 'L2', 'd4', 'L4', 'L5', '(X0, Y0)', 'x3']
    """
    frames = arm.frames(q)
    origins = frames[:, :2, 3]
    keep = [0] + [k for k in range(1, len(origins))
                  if not np.allclose(origins[k], origins[k - 1], atol=1e-9)]
    points = origins[keep]
    if len(labels) != len(points) - 1:
        raise ValueError(f"labels: one per vector, {len(points) - 1} at this posture; got "
                         f"{len(labels)}")
    ax = _axes(ax)
    style_xy(ax, title=title)
    size = max(float(np.ptp(points, axis=0).max()), 1.0)
    ends = [*zip(points[:-1], points[1:], labels, CHAIN_COLORS, strict=False),
            (points[0], points[-1], "(X0, Y0)", "0.35")]
    segments = [(start, end) for start, end, _, _ in ends]
    for k, (start, end, label, color) in enumerate(ends):
        total = k == len(ends) - 1
        ax.annotate("", end, start, arrowprops=dict(
            arrowstyle="-|>", color=color, lw=1.5 if total else 2.5, ls="--" if total else "-",
            shrinkA=0, shrinkB=0, mutation_scale=16))
        along = (end - start) / max(np.linalg.norm(end - start), 1e-12)
        others = segments[:k] + segments[k + 1:]
        normal = _label_side(start, end, np.array([-along[1], along[0]]), others, 0.05 * size)
        ha = "left" if normal[0] > 0.3 else "right" if normal[0] < -0.3 else "center"
        ax.text(*((start + end) / 2 + 0.03 * size * normal), label,
                color=color, ha=ha, va="center", fontsize=11,
                bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
    drawn = [points]
    for k in x_axes:  # frames(q) holds the base first, so frame k is row k
        origin, direction = frames[k, :2, 3], frames[k, :2, 0]
        line = origin + np.outer([-0.1 * size, 0.2 * size], direction)
        ax.plot(*line.T, ls=":", color="0.3", lw=1.5, zorder=1)
        ax.text(*line[1], f"x{k}", color="0.3", fontsize=11, ha="left", va="bottom")
        drawn.append(line)
    ax.plot(*points[0], "o", color="k", ms=5)
    fit_view(ax, np.vstack(drawn), margin=0.2)
    return ax


def plot_path(points, ax=None, label: str | None = None, *, xlabel: str | None = None,
              ylabel: str | None = None, title: str | None = None, arrows: int = 0, **line):
    """A path in the XY plane (the report's Figure 3): points of shape (N, >=2); the axes
    labels default to X0, Y0; ``arrows`` arrowheads spaced evenly along it show the direction
    of travel."""
    points = np.asarray(points, dtype=float)
    ax = _axes(ax)
    (drawn,) = ax.plot(points[:, 0], points[:, 1], label=label, **line)
    if arrows:
        path_arrows(ax, points, arrow_stops(points, arrows), color=drawn.get_color())
    return style_xy(ax, xlabel=xlabel, ylabel=ylabel, title=title)


def arrow_stops(points, count: int) -> np.ndarray:
    """Indices of ``count`` samples spaced evenly along the arc length of ``points`` (N, >=2),
    at the middles of ``count`` equal stretches.

    >>> arrow_stops([[0, 0], [1, 0], [2, 0], [3, 0], [4, 0]], 2).tolist()
    [1, 3]
    """
    points = np.asarray(points, dtype=float)[:, :2]
    length = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    if length[-1] == 0:
        return np.array([], dtype=int)
    wanted = (np.arange(count) + 0.5) / count * length[-1]
    return np.unique(np.searchsorted(length, wanted).clip(1, len(points) - 1))


def path_arrows(ax, points, at, size: float = 14, **style) -> None:
    """Arrowheads on the path ``points`` (N, >=2) at the sample indices ``at``, pointing the
    way the path goes there (along its local direction)."""
    points = np.asarray(points, dtype=float)[:, :2]
    for i in np.atleast_1d(at):
        before, after = points[max(i - 1, 0)], points[min(i + 1, len(points) - 1)]
        if np.allclose(before, after):
            continue
        ax.annotate("", xy=after, xytext=before, arrowprops=dict(
            arrowstyle="-|>", lw=0, mutation_scale=size, shrinkA=0, shrinkB=0,
            color=style.get("color", "k")), zorder=5)


def travel_panels(arm: SerialArm, Q, stops: Sequence[int], titles: Sequence[str],  # noqa: N803
                  columns: int = 3, show_frames: bool = True, frame_scale: float = 2.0):
    """Small multiples of a trajectory Q (N, n): one panel per sample index of ``stops``, the
    arm there (its frames' x and y axes ``frame_scale`` long), the tool's whole path dashed
    grey and the part travelled so far in the tool's colour (as :class:`TrajectoryScene` draws
    them), with an arrow on each stretch between stops; common limits fitted to the arm and
    one legend for the symbols under the panels."""
    Q = np.asarray(Q, dtype=float)  # noqa: N806
    tool = arm.fk(Q)[:, :2, 3]
    rows = -(-len(stops) // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(3.6 * columns, 3.6 * rows + 0.6),
                             layout="constrained", squeeze=False, sharex=True, sharey=True)
    for k, (ax, stop, title) in enumerate(zip(axes.flat, stops, titles, strict=False)):
        ax.plot(*tool.T, **PATH_AHEAD)
        ax.plot(*tool[: stop + 1].T, **PATH_TRAVELLED)
        middles = [(a + b) // 2 for a, b in pairwise(stops[:k + 1])]
        path_arrows(ax, tool, middles, color=TOOL_COLOR)
        ArmDrawing(arm, Q[stop], ax, show_frames=show_frames, label_frames=False,
                   frame_scale=frame_scale, frame_width=2.0)
        ax.set_title(title, fontsize=10)
        fit_view(ax, _origins(arm, Q), margin=0.08)
    for ax in list(axes.flat)[len(stops):]:
        ax.set_visible(False)
    for ax in axes.flat:
        ax.label_outer()
    fig.legend(handles=arm_legend(show_frames), loc="outside lower center", ncols=4, fontsize=9,
               frameon=False)
    return fig


def arm_legend(frames: bool = True) -> list:
    """Legend entries for the symbols of :class:`ArmDrawing` and a tool path: links, revolute
    joint, slide guide, tool, frame axes, the path travelled and still ahead."""
    from matplotlib.lines import Line2D

    entries = [Line2D([], [], color=LINK_COLOR, lw=3, label="link"),
               Line2D([], [], ls="", marker="o", ms=8, mfc=JOINT_COLOR, mec=LINK_COLOR, mew=2,
                      label="revolute joint"),
               Line2D([], [], ls="", marker="s", ms=9, mfc="none", mec=SLIDE_COLOR, mew=2,
                      label="slide guide (prismatic)"),
               Line2D([], [], ls="", marker="^", ms=9, color=TOOL_COLOR, label="tool point")]
    if frames:
        entries += [Line2D([], [], color=X_AXIS_COLOR, lw=2, label="frame x axis"),
                    Line2D([], [], color=Y_AXIS_COLOR, lw=2, label="frame y axis")]
    return [*entries, Line2D([], [], label="tool path travelled", **PATH_TRAVELLED),
            Line2D([], [], label="tool path ahead", **PATH_AHEAD)]


def label_points(points, labels: Sequence[str], ax, offset=(6, 6), **text) -> None:
    """Write ``labels`` beside ``points`` (N, >=2), e.g. the times at a path's waypoints."""
    for point, label in zip(np.asarray(points, dtype=float), labels, strict=True):
        ax.annotate(label, point[:2], xytext=offset, textcoords="offset points",
                    **{"fontsize": 8, **text})


def plot_points(points, ax=None, label: str | None = None, **scatter):
    """Points of shape (N, >=2) as small dots in the XY plane (workspaces, samples, marks)."""
    points = np.atleast_2d(np.asarray(points, dtype=float))
    ax = _axes(ax)
    ax.scatter(points[:, 0], points[:, 1], label=label, **{"s": 3, **scatter})
    return style_xy(ax)


def plot_circle(radius: float, ax=None, label: str | None = None, *, fill: bool = False,
                **style):
    """A circle of ``radius`` around the base (a reach bound, a reachable disc if ``fill``)."""
    ax = _axes(ax)
    angle = np.linspace(0, 2 * np.pi, 400)
    x, y = radius * np.cos(angle), radius * np.sin(angle)
    if fill:
        ax.fill(x, y, label=label, **{"color": "C0", "alpha": 0.12, **style})
    else:
        ax.plot(x, y, label=label, **{"color": "k", "ls": "--", "lw": 1, **style})
    return style_xy(ax)


def plot_workspace(arm: SerialArm, low, high, samples: int = 20000, ax=None, seed: int = 0,
                   **scatter):
    """Tool positions for uniformly random joint values in [low, high] (a workspace picture)."""
    rng = np.random.default_rng(seed)
    Q = rng.uniform(low, high, size=(samples, arm.n))  # noqa: N806
    return plot_points(arm.fk(Q)[:, :2, 3], ax, **{"s": 1, "alpha": 0.3, **scatter})


def plot_task_path(t, points, title: str | None = None):
    """A Cartesian path against time and in the plane (the report's Figure 5): x(t) and y(t)
    stacked on the left, the path with its start marked on the right."""
    points = np.asarray(points, dtype=float)
    fig, axes = plt.subplot_mosaic([["x", "path"], ["y", "path"]], figsize=(10, 4.5),
                                   layout="constrained")
    _stacked(t, points, [f"x [{LENGTH_UNIT}]", f"y [{LENGTH_UNIT}]"],
             [axes["x"], axes["y"]])
    plot_path(points, axes["path"])
    axes["path"].plot(*points[0, :2], "o", color="C3", label="start (t = 0)")
    axes["path"].legend(loc="center")
    if title is not None:
        fig.suptitle(title)
    return fig


# --- signals against time --------------------------------------------------------------------


def _curves(curves) -> list[tuple[str | None, np.ndarray, dict]]:
    """An array, or {label: array}: (label, values, line style) each; labelled curves get
    LINE_STYLES in turn."""
    if not isinstance(curves, Mapping):
        return [(None, np.asarray(curves, dtype=float), {})]
    return [(label, np.asarray(values), {"ls": LINE_STYLES[k % len(LINE_STYLES)]})
            for k, (label, values) in enumerate(curves.items())]


def plot_time(t, curves, ylabel: str, ax=None, title: str | None = None, **line):
    """Signals against time on one axes: an array, or {label: array} for several (legend)."""
    ax = ax if ax is not None else plt.subplots(figsize=(8, 3), layout="constrained")[1]
    drawn = _curves(curves)
    for label, values, style in drawn:
        ax.plot(t, values, **{"label": label, **style, **line})
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=GRID_ALPHA)
    if drawn[0][0] is not None:
        ax.legend(fontsize=8)
    if title is not None:
        ax.set_title(title)
    return ax


def plot_stacked(t, curves, ylabels: Sequence[str], axes=None, title: str | None = None,
                 instants: Sequence[float] = (), **line):
    """One subplot per column against time: ``curves`` an array (N, k), or {label: array (N, k)}
    drawn over each other (legend on top); thin vertical lines at ``instants``."""
    fig = _stacked(t, curves, ylabels, axes, **line)
    for ax in fig.axes:
        for instant in instants:
            ax.axvline(instant, color="0.7", lw=0.8)
    if title is not None:
        fig.suptitle(title)
    return fig


def _stacked(t, curves, labels: Sequence[str], axes=None, **line):
    if axes is None:
        _, axes = plt.subplots(len(labels), 1, figsize=(8, 1.7 * len(labels)), sharex=True,
                               layout="constrained")
    drawn = _curves(curves)
    for i, ax in enumerate(axes):
        for label, values, style in drawn:
            ax.plot(t, values[:, i], **{"label": label, **style, **line})
        ax.set_ylabel(labels[i])
        ax.grid(True, alpha=GRID_ALPHA)
    if drawn[0][0] is not None:
        axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("t [s]")
    return axes[0].figure


def mark_limits(ax, limit: float, label: str) -> None:
    """Dashed lines at +-``limit`` on a signal's axes (a velocity or acceleration limit), each
    labelled beside the axes' right edge, clear of the curves; room kept above the lines."""
    low, high = ax.get_ylim()
    ax.set_ylim(min(low, -1.2 * limit), max(high, 1.2 * limit))
    for value, sign in ((limit, ""), (-limit, "−")):
        ax.axhline(value, color="0.35", lw=1, ls=(0, (4, 3)), zorder=1)
        ax.annotate(sign + label, (1, value), xycoords=("axes fraction", "data"), xytext=(4, 0),
                    textcoords="offset points", ha="left", va="center", fontsize=10,
                    color="0.2")


def mark_impulses(ax, times: Sequence[float], label: str, up: Sequence[bool] = (),
                  headroom: float = 1.6) -> None:
    """Arrows at ``times`` from 0 to beyond the drawn values (the axes grow by ``headroom``),
    up or, where ``up`` is False, down, each tip marked "∞": impulses, infinite values (a
    velocity jump's acceleration), clipped at the edge of the axes so that no finite value
    drawn there is mistaken for their height."""
    low, high = (headroom * v for v in ax.get_ylim())
    for k, instant in enumerate(times):
        rising = up[k] if k < len(up) else True
        end = high if rising else low
        ax.annotate("", xy=(instant, end), xytext=(instant, 0.0),
                    arrowprops=dict(arrowstyle="-|>", color=PALETTE[0], lw=1.5))
        ax.annotate("∞", (instant, end), xytext=(5, -2 if rising else 2),
                    textcoords="offset points", ha="left", va="top" if rising else "bottom",
                    fontsize=11, color=PALETTE[0])
    ax.annotate(label, (float(np.mean(times)), high), xytext=(0, -4), textcoords="offset points",
                ha="center", va="top", fontsize=9, color=PALETTE[0])
    ax.set_ylim(low, high)


def plot_joints(arm: SerialArm, t, Q, axes=None, unwrap: bool = False,  # noqa: N803
                derivative: int = 0, title: str | None = None, **line):
    """One subplot per joint against time, in degrees or length units (the report's Figure 2).

    ``Q`` is an array (N, n), or {label: array} to compare several; ``derivative=1`` (or 2)
    labels them as rates (deg/s, m/s). ``unwrap=True`` removes the false 360-degree jumps of
    revolute angles that IK returns wrapped to (-180, 180].
    """
    def shown(values):
        values = np.array(values, dtype=float)
        if unwrap:
            revolute = np.array(list(arm.dh.kinds)) == "R"
            values[:, revolute] = np.unwrap(values[:, revolute], axis=0)
        return joint_display_values(arm, values)

    curves = ({k: shown(v) for k, v in Q.items()} if isinstance(Q, Mapping) else shown(Q))
    labels = [joint_label(arm, i, derivative) for i in range(arm.n)]
    return plot_stacked(t, curves, labels, axes, title, **line)


def plot_joint_loads(arm: SerialArm, t, loads, axes=None, title: str | None = None, **line):
    """Drive loads against time: l_i in N·m for revolute joints, N for prismatic ones."""
    labels = [f"l{i + 1} [N·m]" if kind == "R" else f"l{i + 1} [N]"
              for i, kind in enumerate(arm.dh.kinds)]
    return plot_stacked(t, np.asarray(loads, dtype=float), labels, axes, title, **line)


# --- a trajectory, played --------------------------------------------------------------------


class TrajectoryScene:
    """The arm following Q(t) on ``ax``: the whole tool path dashed, the trace so far, the time
    as the title. One scene for :func:`animate` and :func:`robotlab.drawing.widgets.player`.

    ``fit="workspace"`` shows the trajectory's whole reach around the base, ``"arm"`` zooms to
    the region the arm sweeps.
    """

    def __init__(self, arm: SerialArm, t, Q, ax, fit: str = "workspace"):  # noqa: N803
        self.t, self.Q = np.asarray(t, dtype=float), np.asarray(Q, dtype=float)
        if len(self.t) != len(self.Q):
            raise ValueError(f"t has {len(self.t)} samples but Q has {len(self.Q)}")
        self.tool = arm.fk(self.Q)[:, :2, 3]
        plot_path(self.tool, ax, **PATH_AHEAD)
        self.drawing = ArmDrawing(arm, self.Q[0], ax)
        if check_fit(fit) == "arm":
            fit_view(ax, _origins(arm, self.Q), margin=0.1)
        else:
            set_limits(ax, reach(arm, self.Q))
        (self.trace,) = ax.plot([], [], **PATH_TRAVELLED)
        self.title = ax.set_title("")

    def show(self, i: int) -> list:
        """Move the arm to sample i; returns the artists that changed."""
        self.drawing.update(self.Q[i])
        self.trace.set_data(self.tool[: i + 1, 0], self.tool[: i + 1, 1])
        self.title.set_text(f"t = {self.t[i]:.2f} s")
        return self.artists()

    def artists(self) -> list:
        return [*self.drawing.artists(), self.trace, self.title]


def animate(arm: SerialArm, t, Q, frames: int = 50, interval: int = 100,  # noqa: N803
            figsize=(4.5, 4.5), dpi: int = 72, *, fit: str = "workspace") -> FuncAnimation:
    """An animation of the arm following Q(t), with the tool's trace; ``frames`` samples of t.

    In a notebook: ``IPython.display.HTML(animate(...).to_jshtml())`` works without a kernel.
    """
    fig, ax = plt.subplots(figsize=figsize, dpi=dpi, layout="constrained")
    scene = TrajectoryScene(arm, t, Q, ax, fit)
    index = np.linspace(0, len(scene.t) - 1, frames).round().astype(int)
    anim = FuncAnimation(fig, lambda k: scene.show(index[k]), frames=len(index),
                         interval=interval, blit=False)
    plt.close(fig)
    return anim


# --- frames in space -------------------------------------------------------------------------


def plot_frames_3d(transforms, labels: Sequence[str], ax=None, scale: float = 1.0):
    """Coordinate frames in 3D: x vermillion, y bluish green, z blue (Okabe-Ito), each labelled
    at its origin."""
    if ax is None:
        ax = plt.figure(figsize=(6, 6), layout="constrained").add_subplot(projection="3d")
    for transform, label in zip(transforms, labels, strict=True):
        transform = np.asarray(transform, dtype=float)
        origin = transform[:3, 3]
        for axis, color, name in zip(transform[:3, :3].T, (X_AXIS_COLOR, Y_AXIS_COLOR, PALETTE[0]),
                                     "xyz", strict=True):
            tip = origin + scale * axis
            ax.plot(*np.c_[origin, tip], color=color, lw=2)
            ax.text(*(origin + 1.12 * scale * axis), f"{name}{label}", color=color, fontsize=9)
        ax.scatter(*origin, color="k", s=15)
    ax.set_xlabel(f"x [{LENGTH_UNIT}]")
    ax.set_ylabel(f"y [{LENGTH_UNIT}]")
    ax.set_zlabel(f"z [{LENGTH_UNIT}]")
    return ax


def _arc_3d(ax, centre, directions, label: str, **style) -> None:
    """An angle drawn in 3D: the arc through ``centre + directions`` (N x 3), an arrow head at
    its end and ``label`` beyond its middle (text ``style`` such as ha)."""
    points = centre + directions
    ax.plot(*points.T, color=PALETTE[3], lw=1.6)
    ax.quiver(*points[-2], *(points[-1] - points[-2]), color=PALETTE[3], arrow_length_ratio=3,
              lw=1.6)
    ax.text(*(centre + 1.35 * directions[len(directions) // 2]), label, color=PALETTE[3],
            fontsize=11, **style)


def plot_dh_link(alpha, a, d, theta, ax=None, scale: float = 1.2):
    """Frames i-1 and i of one modified DH link (angles in radians), with its four motions
    drawn: the twist alpha about x_{i-1} and the angle theta about z_i as arcs, the two moves
    a along x_{i-1} (dashed) and d along z_i (dotted), the last two lines drawn.

    >>> ax = plot_dh_link(0.0, 3.0, 1.5, 0.0)
    >>> ax.lines[-1].get_data_3d()[2].tolist()  # the d leg rises from z = 0 to 1.5
    [0.0, 1.5]
    """
    end = np.array(link_transform(alpha, a, d, theta), dtype=float)
    corner = np.array(rot_x(alpha) * trans_x(a), dtype=float)[:3, 3]
    ax = plot_frames_3d([np.eye(4), end], ["$_{i-1}$", "$_i$"], ax, scale)
    for text in ax.texts:  # x_{i-1} lies on the a leg: its label goes above the axis
        if text.get_text() == "x$_{i-1}$":
            text.set_position_3d((0.75 * scale, 0, 0.2 * scale))
    ax.text(*(end[:3, 3] + [0, 0, 0.25]), "origin $i$  ", fontsize=9, ha="right")
    turn = np.linspace(0, 1, 24)[:, None]
    radius = 0.7 * scale
    twist = turn * alpha  # z_{i-1} turned about x_{i-1}: (0, -sin t, cos t)
    _arc_3d(ax, corner, radius * np.c_[0 * twist, -np.sin(twist), np.cos(twist)],
            r"$\alpha_{i-1}$  ", ha="right")
    ax.plot(*np.c_[corner, corner + np.array([0, 0, scale])], color="0.5", ls="--", lw=0.8)
    rotation = np.array(rot_x(alpha), dtype=float)[:3, :3]
    sweep = turn * theta  # x_{i-1} turned about z_i
    _arc_3d(ax, end[:3, 3], radius * (np.c_[np.cos(sweep), np.sin(sweep), 0 * sweep]
                                      @ rotation.T), r"$\theta_i$")
    ax.plot(*np.c_[end[:3, 3], end[:3, 3] + [scale, 0, 0]], color="0.5", ls="--", lw=0.8)
    ax.plot(*np.c_[[0, 0, 0], corner], "k--", lw=1)
    ax.text(*(corner / 2 + [0, -0.6, -0.3]), "a (along $x_{i-1}$)", fontsize=9)
    ax.plot(*np.c_[corner, end[:3, 3]], "k:", lw=1.5)
    ax.text(*((corner + end[:3, 3]) / 2), "  d (along $z_i$)", fontsize=9)
    ax.view_init(elev=15, azim=-150)  # from behind x: y_i and z_i apart, both arcs seen
    ax.set_box_aspect(None, zoom=0.88)  # room for the z label
    return ax
