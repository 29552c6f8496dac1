"""Figures of Cartesian paths and the joint motions that follow them (chapter 05).

The chapter says what is drawn; the drawing is here: the desired path with its direction of
travel (:func:`task_path`), the report's round trip beside the correct one
(:func:`round_trip`), joint values on the joints' whole range, a joint the motion holds
constant said so and its limits shaded (:func:`joint_panels`), postures as small multiples
(:func:`posture_grid`) and tool paths side by side (:func:`tool_paths`).

>>> import numpy as np
>>> from robotlab import report_arm
>>> fig = joint_panels(report_arm(), [0, 1], np.array([[0, 0, 0, 2.5, 0], [1, 0, 0, 2.5, 0]]))
>>> [float(v) for v in fig.axes[3].get_ylim()]  # d4 held: its whole stroke, with a margin
[-0.5, 5.5]
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from robotlab.core.arm import SerialArm
from robotlab.drawing import plotting

ARROW_COLOR = "0.15"
HELD = 1e-9  # a joint that moves less than this (display units) is held constant
REVOLUTE_RANGE = (-180.0, 180.0)  # what an unlimited revolute joint can show [deg]
OUTSIDE_LIMITS = {"color": "0.5", "alpha": 0.18, "lw": 0}


def direction_arrows(ax, points, count: int = 4, color: str = ARROW_COLOR, size: float = 14):
    """Arrowheads along the path ``points`` (N, >=2) at ``count`` equal steps of its length,
    pointing the way it is travelled. Returns the annotations.

    >>> ax = plt.figure().add_subplot()
    >>> len(direction_arrows(ax, [[0, 0], [1, 0], [1, 1]], count=2))
    2
    """
    points = np.asarray(points, dtype=float)[:, :2]
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    length = np.concatenate([[0.0], np.cumsum(steps)])
    arrows = []
    for fraction in (np.arange(count) + 0.5) / count:
        k = int(np.clip(np.searchsorted(length, fraction * length[-1]), 1, len(points) - 1))
        tail, head = points[k - 1], points[k]
        if np.allclose(tail, head):
            continue
        arrows.append(ax.annotate("", xy=head, xytext=tail, zorder=6, arrowprops=dict(
            arrowstyle="-|>", color=color, lw=0, mutation_scale=size)))
    return arrows


def task_path(t, points, corners: Sequence[float] = (), title: str | None = None):
    """The desired path against time and in the plane (the report's Figure 5), with arrows
    for the direction of travel and the path's corners marked with their times."""
    fig = plotting.plot_task_path(t, points, title)
    path = next(ax for ax in fig.axes if ax.get_legend() is not None)
    points = np.asarray(points, dtype=float)
    direction_arrows(path, points, count=8)
    path.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)  # off the path
    middle = points[:, :2].mean(axis=0)
    path.set_ymargin(0.15)  # room for the labels
    path.autoscale_view()
    for instant in corners:
        k = int(np.argmin(np.abs(np.asarray(t) - instant)))
        outwards = np.sign(points[k, :2] - middle)  # the label outside the corner
        path.annotate(f"t = {instant:g} s", points[k, :2], xytext=tuple(8 * outwards),
                      textcoords="offset points", fontsize=9, color="0.1",
                      ha="left" if outwards[0] >= 0 else "right",
                      va="bottom" if outwards[1] >= 0 else "top")
    for ax in fig.axes:
        if ax is not path:
            for instant in corners[1:]:
                ax.axvline(instant, color="0.7", lw=0.8)
    return fig


def round_trip(report_xy, back, desired, title: str | None = None):
    """Two panels: the report's round trip as its ``plot(yy, xx)`` draws it (``report_xy``
    (N, 2): yy across, xx up), and forward kinematics of a correct IK (``back``) on the
    desired path."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained")
    report_xy = np.asarray(report_xy, dtype=float)
    plotting.plot_path(report_xy, left, color=plotting.PALETTE[1], lw=2,
                       xlabel=f"yy = P0(3) [{plotting.LENGTH_UNIT}]",
                       ylabel=f"xx = P0(1) [{plotting.LENGTH_UNIT}]",
                       title="the report's round trip: plot(yy, xx)")
    desired = np.asarray(desired, dtype=float)
    plotting.plot_path(desired, right, color="k", ls="--", lw=1, label="desired rectangle")
    plotting.plot_path(back, right, color=plotting.PALETTE[0], lw=5, alpha=0.45,
                       label="FK of the correct IK", title="the round trip done right")
    direction_arrows(right, desired, count=4)
    right.legend(loc="center", fontsize=8)
    if title is not None:
        fig.suptitle(title)
    return fig


def _joint_range(arm: SerialArm, i: int) -> tuple[float, float]:
    limits = arm.dh.joints[i].limits
    if limits is None:
        return REVOLUTE_RANGE if arm.dh.kinds[i] == "R" else (-1.0, 1.0)
    low, high = limits
    return (np.degrees(low), np.degrees(high)) if arm.dh.kinds[i] == "R" else (low, high)


def joint_panels(arm: SerialArm, t, Q, title: str | None = None, held_by: str = "the policy",  # noqa: N803
                 columns: int = 1):
    """One panel per joint against time, in degrees or length units. ``Q`` is an array
    (N, n) or {label: array} to compare motions.

    Revolute angles are unwrapped (no false 360-degree jumps). A joint's limits (the slide's
    stroke) are drawn as shaded bands outside them; a joint
    that no motion moves is drawn on its whole range (the stroke, or -180..180 deg) with a
    note that ``held_by`` keeps it constant, not as a flat line on a magnified scale.
    """
    curves = dict(Q) if isinstance(Q, Mapping) else {None: Q}
    revolute = np.array(list(arm.dh.kinds)) == "R"
    shown = {}
    for label, q in curves.items():
        q = np.array(q, dtype=float)
        q[:, revolute] = np.unwrap(q[:, revolute], axis=0)  # no false 360-degree jumps
        shown[label] = plotting.joint_display_values(arm, q)
    rows = -(-arm.n // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(8 if columns == 1 else 10, 1.4 * rows),
                             sharex=True, layout="constrained", squeeze=False)
    for i, ax in enumerate(axes.T.flat):
        if i >= arm.n:
            ax.set_visible(False)
            continue
        for k, (label, values) in enumerate(shown.items()):
            ax.plot(t, values[:, i], color=plotting.PALETTE[k],
                    ls=plotting.LINE_STYLES[k % len(plotting.LINE_STYLES)], lw=1.8, label=label)
        ax.set_ylabel(plotting.joint_label(arm, i))
        ax.grid(True, alpha=plotting.GRID_ALPHA)
        low, high = _joint_range(arm, i)
        if arm.dh.joints[i].limits is not None:
            margin = 0.1 * (high - low)
            ax.axhspan(low - margin, low, **OUTSIDE_LIMITS)
            ax.axhspan(high, high + margin, **OUTSIDE_LIMITS)
            ax.text(0.99, 0.02, "beyond the limit", transform=ax.transAxes, ha="right",
                    va="bottom", fontsize=7, color="0.35")
            ax.set_ylim(low - margin, high + margin)
        if all(np.ptp(values[:, i]) < HELD for values in shown.values()):
            value = next(iter(shown.values()))[0, i]
            unit = "°" if arm.dh.kinds[i] == "R" else f" {plotting.LENGTH_UNIT}"
            ax.text(0.02, 0.9, f"held at {plotting.joint_name(arm, i)} = {value:g}{unit} by "
                    f"{held_by} (whole range shown)", transform=ax.transAxes, va="top",
                    fontsize=8, color="0.25")
            if arm.dh.joints[i].limits is None:
                ax.set_ylim(low, high)
                ax.set_yticks(np.linspace(low, high, 5))
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    if None not in shown:
        axes.flat[0].legend(loc="upper right", fontsize=8)
    if title is not None:
        fig.suptitle(title)
    return fig


def _fit_all(arm: SerialArm, axes, Q, extra=None, margin: float = 0.12):  # noqa: N803
    points = arm.frames(np.atleast_2d(np.asarray(Q, dtype=float)))[..., :2, 3].reshape(-1, 2)
    if extra is not None:
        points = np.vstack([points, np.asarray(extra, dtype=float)[:, :2]])
    for ax in axes:
        plotting.fit_view(ax, points, margin=margin)


def arm_key(fig, path: bool = True):
    """A legend below ``fig`` naming what :class:`robotlab.drawing.plotting.ArmDrawing` draws: the
    links, the revolute joints, the slide's guide (a square at the origin of the frame before
    the slide, frame 3 on the report's arm), the tool, and the dashed ``path``.

    >>> len(arm_key(plt.figure()).get_texts())
    5
    """
    handles = [Line2D([], [], color=plotting.LINK_COLOR, lw=3, label="links"),
               Line2D([], [], ls="", marker="o", ms=8, mfc=plotting.JOINT_COLOR,
                      mec=plotting.LINK_COLOR, mew=2, label="revolute joint"),
               Line2D([], [], ls="", marker="s", ms=10, mfc="none", mec=plotting.SLIDE_COLOR,
                      mew=2.5, label="slide guide (frame 3's origin)"),
               Line2D([], [], ls="", marker="^", ms=9, color=plotting.TOOL_COLOR, label="tool")]
    if path:
        handles.append(Line2D([], [], color="0.7", lw=1, ls="--", label="tool path"))
    return fig.legend(handles=handles, loc="outside lower center", ncols=len(handles),
                      fontsize=8, frameon=False)


def posture_grid(arm: SerialArm, Q, titles: Sequence[str], path=None, columns: int = 4,  # noqa: N803
                 title: str | None = None):
    """Small multiples: one posture a panel, common limits fitted to the arm, the tool
    ``path`` dashed with arrows for the direction of travel and the tool's place on it, and
    a key to the drawing below (:func:`arm_key`)."""
    fig = plotting.posture_panels(arm, Q, titles, path=path, columns=columns,
                                  show_frames=False)
    panels = [ax for ax in fig.axes if ax.get_visible()]
    if path is not None:
        for ax in panels:
            direction_arrows(ax, path, count=4)
    _fit_all(arm, panels, Q, path)
    arm_key(fig, path=path is not None)
    if title is not None:
        fig.suptitle(title)
    return fig


def tool_paths(arm: SerialArm, motions: Mapping[str, np.ndarray], line=None, ghosts: int = 5,
               title: str | None = None):
    """Tool paths side by side, one panel a motion ({title: Q (N, n)}): the arm at the start
    and end, ``ghosts`` faint postures between, the tool path with arrows, and the straight
    ``line`` (two points, named A and B) dashed for comparison. Common limits fitted to the
    arms."""
    fig, axes = plt.subplots(1, len(motions), figsize=(5 * len(motions), 5),
                             layout="constrained", squeeze=False)
    axes = list(axes.flat)
    everything = []
    for k, (ax, (name, q)) in enumerate(zip(axes, motions.items(), strict=True)):
        q = np.asarray(q, dtype=float)
        tool = arm.fk(q)[:, :2, 3]
        for j in np.linspace(0, len(q) - 1, ghosts + 2).round().astype(int)[1:-1]:
            plotting.ArmDrawing(arm, q[j], ax, alpha=0.2)
        plotting.ArmDrawing(arm, q[0], ax, label="the arm at the start and at the end")
        plotting.ArmDrawing(arm, q[-1], ax)
        if line is not None:
            ends = np.asarray(line, dtype=float)[:, :2]
            ax.plot(*ends.T, color="k", ls="--", lw=1, label="the straight line")
            for name_of_end, end in zip("AB", ends, strict=False):
                ax.annotate(name_of_end, end, xytext=(8, 8), textcoords="offset points",
                            fontsize=11, fontweight="bold", zorder=7)
        ax.plot(*tool.T, color=plotting.PALETTE[1 + k], lw=2.5, label="tool path")
        direction_arrows(ax, tool, count=4)
        ax.set_title(name)
        ax.legend(loc="lower left", fontsize=8)
        everything.append(q)
    _fit_all(arm, axes, np.vstack(everything))
    if title is not None:
        fig.suptitle(title)
    return fig
