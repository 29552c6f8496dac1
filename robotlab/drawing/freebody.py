"""Free-body diagrams: the wrenches that act on one link of an arm held at rest, and their
picture in the arm's plane.

Link i is cut free at its two ends. At frame i's origin link i-1 pushes on it with
(f_i, n_i); at frame i+1's origin link i+1 pushes back with (-f_{i+1}, -n_{i+1}) (for the
last link: the environment, at the tool point, with minus the tool's wrench); its weight acts
at its centre of mass. The recursion of :mod:`robotlab.algorithms.statics` chooses f_i, n_i so that
these balance: the drawing shows why it works.

>>> from robotlab import report_arm
>>> acting = link_wrenches(report_arm(), [0, 0, 0, 0, 0], 2, force=[0, 1, 0])
>>> [w.by for w in acting]
['link 1', 'link 3']
>>> acting[0].force.round(12).tolist(), acting[0].moment.round(12).tolist()
([0.0, -1.0, 0.0], [0.0, 0.0, 1.0])
"""

from __future__ import annotations

from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import FancyArrowPatch

from robotlab.algorithms.statics import LinkMasses, static_loads
from robotlab.core.arm import SerialArm

from . import plotting

# The wrenches at the link's two ends (gravity orange): neither the link's blue nor the tool's
# reddish purple.
WRENCH_COLORS = (plotting.PALETTE[1], plotting.PALETTE[5])


@dataclass(frozen=True)
class Wrench:
    """A force and a moment (base frame) acting on a link at ``point`` (base frame), and who
    exerts them."""

    point: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    by: str


def link_wrenches(arm: SerialArm, q, link: int, force=(0, 0, 0), moment=(0, 0, 0),
                  frame: str = "tool", masses: LinkMasses | None = None,
                  gravity=(0, 0, -9.81)) -> list[Wrench]:
    """The wrenches acting on ``link`` (1..n) of ``arm`` at rest at joint values ``q``, the
    tool exerting (force, moment) on its environment as in
    :func:`robotlab.algorithms.statics.static_loads`. Their sum (and the sum of their moments about
    any point) is zero."""
    if not isinstance(link, int | np.integer) or not 1 <= link <= arm.n:
        raise ValueError(f"link must be one of 1..{arm.n}; got {link!r}")
    frames = arm.frames(q)  # base, frames 1..n, the tool
    if np.ndim(frames) != 3:
        raise ValueError("link_wrenches draws one posture: q must be one set of joint values")
    loads = static_loads(arm, q, force, moment, frame, masses, gravity)

    def in_base(i, vector):  # a vector in frame i (1..n+1) as base-frame components
        return frames[i, :3, :3] @ vector

    acting = [Wrench(frames[link, :3, 3], in_base(link, loads.forces[link - 1]),
                     in_base(link, loads.moments[link - 1]),
                     f"link {link - 1}" if link > 1 else "the base")]
    if link < arm.n:
        f_next, n_next = loads.forces[link], loads.moments[link]
        acting.append(Wrench(frames[link + 1, :3, 3], -in_base(link + 1, f_next),
                             -in_base(link + 1, n_next), f"link {link + 1}"))
    else:
        tool_force, tool_moment = (np.asarray(force, float), np.asarray(moment, float))
        if frame == "tool":
            tool_force, tool_moment = in_base(-1, tool_force), in_base(-1, tool_moment)
        acting.append(Wrench(frames[-1, :3, 3], -tool_force, -tool_moment, "the environment"))
    if masses is not None:
        centre = frames[link] @ np.append(np.asarray(masses.centres[link - 1], float), 1.0)
        weight = float(masses.masses[link - 1]) * np.asarray(gravity, float)
        acting.append(Wrench(centre[:3], weight, np.zeros(3), "gravity"))
    return acting


def _moment_arc(ax, centre, radius: float, positive: bool, color) -> FancyArrowPatch:
    """A curved arrow around ``centre``: anticlockwise for a positive z moment."""
    start, end = (np.radians(-50), np.radians(50))
    if not positive:
        start, end = end, start
    a = centre + radius * np.array([np.cos(start), np.sin(start)])
    b = centre + radius * np.array([np.cos(end), np.sin(end)])
    arc = FancyArrowPatch(a, b, connectionstyle=f"arc3,rad={0.55 if positive else -0.55}",
                          arrowstyle="-|>", mutation_scale=14, lw=1.8, color=color, zorder=7)
    ax.add_patch(arc)
    return arc


def _symbol(link: int, w: Wrench, n: int) -> str:
    """The wrench's name in the course notation: f_i, n_i from link i-1; -f_{i+1} ... ."""
    if w.by == "gravity":
        return rf"$m_{{{link}}}g$"
    index = link if w.by in (f"link {link - 1}", "the base") else link + 1
    sign = "" if index == link else "-"
    return rf"${sign}f_{{{index}}}$" if index <= n else r"$-f_{tool}$"


def draw_free_body(arm: SerialArm, q, link: int, force=(0, 0, 0), moment=(0, 0, 0),
                   frame: str = "tool", masses: LinkMasses | None = None,
                   gravity=(0, 0, -9.81), ax=None, units: str = "N"):
    """Link ``link`` cut free, in the arm's plane: the link bold and the view fitted to it
    and its loads, the rest of the arm faded,
    each in-plane force an arrow at its point (length in proportion to its size) and each
    moment about the base z axis (the only one in the plane's picture) an arc (anticlockwise:
    positive; larger for a larger moment), listed in the legend with who exerts it and its
    values. Returns the axes.

    >>> ax = draw_free_body(__import__("robotlab").report_arm(), [0, 0, 0, 0, 0], 2, [0, 1, 0])
    >>> len(ax.patches)  # two forces, two moments
    4
    """
    acting = link_wrenches(arm, q, link, force, moment, frame, masses, gravity)
    ax = ax if ax is not None else plt.subplots(figsize=(7, 6))[1]
    plotting.ArmDrawing(arm, q, ax, color="0.8", alpha=0.7, label="the rest of the arm")
    origins = arm.frames(q)[:, :3, 3]
    end = origins[link + 1] if link < arm.n else origins[-1]
    ax.plot(*np.c_[origins[link, :2], end[:2]], "-", color=plotting.PALETTE[0], lw=7,
            solid_capstyle="round", zorder=5, label=f"link {link}, cut free")
    for marker, style, name in (("o", dict(mfc="white", mec="0.6"), "revolute joint"),
                                ("s", dict(mfc="none", mec=plotting.SLIDE_COLOR), "slide guide"),
                                ("^", dict(color=plotting.TOOL_COLOR), "tool point")):
        ax.plot([], [], marker, ls="", ms=8, label=name, **style)  # legend entries
    extent = max(np.ptp(origins[:, :2], axis=0).max(), 1.0)
    largest = max(np.linalg.norm(w.force[:2]) for w in acting) or 1.0
    scale = 0.3 * extent / largest
    strongest = max(abs(w.moment[2]) for w in acting) or 1.0
    shown = [origins[link, :2][None, :], end[None, :2]]  # the view holds the link, its loads
    for k, w in enumerate(acting):
        color = plotting.PALETTE[4] if w.by == "gravity" else WRENCH_COLORS[k % 2]
        tip = w.point[:2] + scale * w.force[:2]
        size = np.linalg.norm(w.force[:2])
        name = _symbol(link, w, arm.n)
        label = f"{name} from {w.by}: {size:.3g} {units}"
        if size > 1e-12:
            ax.add_patch(FancyArrowPatch(w.point[:2], tip, arrowstyle="-|>", mutation_scale=20,
                                         lw=2.5, color=color, zorder=8))
            ax.annotate(name, tip, xytext=(6, 6), textcoords="offset points", fontsize=12,
                        color=color, zorder=9)
        if abs(w.moment[2]) > 1e-12:
            size_of_moment = np.sqrt(abs(w.moment[2]) / strongest)  # arcs grow with |n_z|
            radius = (0.04 + 0.08 * size_of_moment) * extent
            _moment_arc(ax, w.point[:2], radius, w.moment[2] > 0, color)
            shown.append(w.point[:2] + 1.6 * radius * np.array([[1, 1], [-1, -1]]))
            label += f", moment about $z_0$: {w.moment[2]:+.3g} {units}·m"
        ax.plot([], [], "-", color=color, lw=2.5, label=label)  # its legend entry
        shown.append(tip[None, :])
    plotting.fit_view(ax, np.vstack(shown), margin=0.35)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), fontsize=9, frameon=False)
    return ax
