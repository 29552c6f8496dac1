"""Drawing arms and trajectories with matplotlib (the XY plane, where the report's arm moves).

:class:`ArmDrawing` draws a kinematic diagram once and moves its artists in place on
``update(q)``, so widgets and animations redraw fast.

>>> from robotlab import report_arm
>>> drawing = ArmDrawing(report_arm(), [0, 0, 0, 0, 0])
>>> drawing.tool.get_xydata().tolist() == [[7.0, 0.0]]
True
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation

from .arm import SerialArm

LENGTH_UNIT = "m"  # the report labels d4 in metres (section 2.4)
LINK_COLOR, JOINT_COLOR, SLIDE_COLOR, TOOL_COLOR = "#1f4e79", "white", "#c55a11", "#2e7d32"


def joint_label(arm: SerialArm, i: int) -> str:
    """Axis label for joint i (0-based), with its unit: 'θ1 [deg]' or 'd4 [m]'."""
    name = str(arm.variables[i]).replace("theta", "θ")
    return f"{name} [deg]" if arm.dh.kinds[i] == "R" else f"{name} [{LENGTH_UNIT}]"


def joint_display_values(arm: SerialArm, Q) -> np.ndarray:  # noqa: N803
    """Joint values in display units: degrees for revolute joints, lengths as they are."""
    Q = np.asarray(Q, dtype=float)  # noqa: N806
    scale = np.where(np.array(list(arm.dh.kinds)) == "R", 180 / np.pi, 1.0)
    return Q * scale


class ArmDrawing:
    """The arm in the XY plane: links as lines, revolute joints as circles, prismatic joints
    as a square guide with the sliding rod, the tool as a triangle, optionally every frame's
    x (red) and y (green) axes."""

    def __init__(self, arm: SerialArm, q, ax=None, *, show_frames: bool = False,
                 label_frames: bool = True, color: str = LINK_COLOR, alpha: float = 1.0,
                 label: str | None = None, frame_scale: float | None = None):
        self.arm = arm
        self.ax = ax if ax is not None else plt.subplots(figsize=(6, 6), layout="constrained")[1]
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
                x_axis = self.ax.plot([], [], "-", color="#d62728", lw=1.2, alpha=alpha, zorder=4)
                y_axis = self.ax.plot([], [], "-", color="#2ca02c", lw=1.2, alpha=alpha, zorder=4)
                self.frame_axes.append((x_axis[0], y_axis[0]))
                if label_frames:
                    self.frame_labels.append(self.ax.annotate(
                        "", (0, 0), xytext=(4, -12), textcoords="offset points", fontsize=8,
                        color="0.25", alpha=alpha))
        self.ax.set_aspect("equal", adjustable="datalim")
        self.ax.set_xlabel(f"X0 [{LENGTH_UNIT}]")
        self.ax.set_ylabel(f"Y0 [{LENGTH_UNIT}]")
        self.ax.grid(True, alpha=0.3)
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


def reach(arm: SerialArm, Q) -> float:  # noqa: N803
    """Largest distance of any frame origin from the base over postures Q (for axis limits)."""
    frames = arm.frames(np.atleast_2d(Q))
    return float(np.linalg.norm(frames[..., :2, 3], axis=-1).max())


def set_limits(ax, extent: float, margin: float = 1.1) -> None:
    """Square limits +-extent around the base, equal scale on both axes."""
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlim(-extent * margin, extent * margin)
    ax.set_ylim(-extent * margin, extent * margin)


def plot_joints(arm: SerialArm, t, Q, axes=None, unwrap: bool = False, **line):  # noqa: N803
    """One subplot per joint against time, in degrees or length units (the report's Figure 2).

    ``unwrap=True`` removes the false 360-degree jumps of revolute angles that IK returns
    wrapped to (-180, 180].
    """
    Q = np.array(Q, dtype=float)  # noqa: N806
    if unwrap:
        revolute = np.array(list(arm.dh.kinds)) == "R"
        Q[:, revolute] = np.unwrap(Q[:, revolute], axis=0)
    labels = [joint_label(arm, i) for i in range(arm.n)]
    return _stacked(t, joint_display_values(arm, Q), labels, axes, **line)


def plot_joint_loads(arm: SerialArm, t, loads, axes=None, **line):
    """Drive loads against time: l_i in N·m for revolute joints, N for prismatic ones."""
    labels = [f"l{i + 1} [N·m]" if kind == "R" else f"l{i + 1} [N]"
              for i, kind in enumerate(arm.dh.kinds)]
    return _stacked(t, np.asarray(loads, dtype=float), labels, axes, **line)


def _stacked(t, columns: np.ndarray, labels: Sequence[str], axes=None, **line):
    if axes is None:
        _, axes = plt.subplots(len(labels), 1, figsize=(8, 1.7 * len(labels)), sharex=True,
                               layout="constrained")
    for i, ax in enumerate(axes):
        ax.plot(t, columns[:, i], **line)
        ax.set_ylabel(labels[i])
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    return axes[0].figure


def plot_path(points, ax=None, label: str | None = None, **line):
    """A path in the XY plane (the report's Figure 3): points of shape (N, 2) or (N, >=2)."""
    points = np.asarray(points, dtype=float)
    if ax is None:
        ax = plt.subplots(figsize=(6, 6), layout="constrained")[1]
    ax.plot(points[:, 0], points[:, 1], label=label, **line)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"X0 [{LENGTH_UNIT}]")
    ax.set_ylabel(f"Y0 [{LENGTH_UNIT}]")
    ax.grid(True, alpha=0.3)
    return ax


def plot_postures(arm: SerialArm, Q, labels: Sequence[str], ax=None, path=None):  # noqa: N803
    """Several postures drawn over each other, earlier ones fainter (the report's Figure 4)."""
    if ax is None:
        ax = plt.subplots(figsize=(7, 7), layout="constrained")[1]
    if path is not None:
        plot_path(path, ax, color="0.6", lw=1, ls="--", label="tool path")
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(Q)))
    for q, label, color in zip(Q, labels, colors, strict=True):
        ArmDrawing(arm, q, ax, color=color, label=label)
    ax.legend(loc="best", fontsize=8)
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


def plot_workspace(arm: SerialArm, low, high, samples: int = 20000, ax=None, seed: int = 0,
                   **scatter):
    """Tool positions for uniformly random joint values in [low, high] (a workspace picture)."""
    rng = np.random.default_rng(seed)
    Q = rng.uniform(low, high, size=(samples, arm.n))  # noqa: N806
    points = arm.fk(Q)[:, :2, 3]
    if ax is None:
        ax = plt.subplots(figsize=(6, 6), layout="constrained")[1]
    ax.scatter(points[:, 0], points[:, 1], s=scatter.pop("s", 1), alpha=scatter.pop("alpha", 0.3),
               **scatter)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"X0 [{LENGTH_UNIT}]")
    ax.set_ylabel(f"Y0 [{LENGTH_UNIT}]")
    ax.grid(True, alpha=0.3)
    return ax


def animate(arm: SerialArm, t, Q, frames: int = 50, interval: int = 100,  # noqa: N803
            figsize=(4.5, 4.5), dpi: int = 72) -> FuncAnimation:
    """An animation of the arm following Q(t), with the tool's trace; ``frames`` samples of t.

    In a notebook: ``IPython.display.HTML(animate(...).to_jshtml())`` works without a kernel.
    """
    fig, ax = plt.subplots(figsize=figsize, dpi=dpi, layout="constrained")
    index = np.linspace(0, len(t) - 1, frames).round().astype(int)
    tool = arm.fk(Q)[:, :2, 3]
    plot_path(tool, ax, color="0.7", lw=1, ls="--")
    drawing = ArmDrawing(arm, Q[0], ax)
    set_limits(ax, reach(arm, Q))
    (trace,) = ax.plot([], [], "-", color=TOOL_COLOR, lw=2)
    title = ax.set_title("")

    def step(k):
        i = index[k]
        drawing.update(Q[i])
        trace.set_data(tool[: i + 1, 0], tool[: i + 1, 1])
        title.set_text(f"t = {t[i]:.2f} s")
        return [*drawing.artists(), trace, title]

    anim = FuncAnimation(fig, step, frames=len(index), interval=interval, blit=False)
    plt.close(fig)
    return anim


def plot_frames_3d(transforms, labels: Sequence[str], ax=None, scale: float = 1.0):
    """Coordinate frames in 3D: x red, y green, z blue, each labelled at its origin."""
    if ax is None:
        ax = plt.figure(figsize=(6, 6), layout="constrained").add_subplot(projection="3d")
    for transform, label in zip(transforms, labels, strict=True):
        transform = np.asarray(transform, dtype=float)
        origin = transform[:3, 3]
        for axis, color, name in zip(transform[:3, :3].T, ("#d62728", "#2ca02c", "#1f77b4"), "xyz",
                                     strict=True):
            tip = origin + scale * axis
            ax.plot(*np.c_[origin, tip], color=color, lw=2)
            ax.text(*(origin + 1.12 * scale * axis), f"{name}{label}", color=color, fontsize=9)
        ax.scatter(*origin, color="k", s=15)
    ax.set_xlabel(f"x [{LENGTH_UNIT}]")
    ax.set_ylabel(f"y [{LENGTH_UNIT}]")
    ax.set_zlabel(f"z [{LENGTH_UNIT}]")
    return ax
