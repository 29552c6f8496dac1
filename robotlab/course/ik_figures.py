"""The pictures of the inverse problem (chapter 04): the triangle behind the closed forms, the
two elbows of the 2R sub-chain, frame 3's reachable annulus with targets in and out of it,
tool positions of random postures, and the targets that joint limits take away. Each function
draws one figure and returns it; the solving is :mod:`robotlab.algorithms.ik`'s.

>>> from robotlab import report_arm
>>> solution_count(report_arm(), 16.0, 0.0), solution_count(report_arm(), 5.0, 9.0)
(1, 2)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.lines import Line2D
from matplotlib.patches import Arc, Patch, Polygon, Wedge

from robotlab.algorithms import ik
from robotlab.core.arm import SerialArm
from robotlab.core.arms import planar_2r
from robotlab.core.errors import UnreachableError
from robotlab.drawing.plotting import PALETTE, ArmDrawing, fit_view, set_limits, style_xy

BRANCH_COLORS = {-1: PALETTE[0], 1: PALETTE[1]}  # elbow up blue, elbow down vermillion
GHOST = "0.78"  # the other branch, drawn faintly for comparison
TARGET_STYLE = dict(marker="*", ms=17, color="k", mec="white", mew=1.2, ls="", zorder=7)
# How many solutions a frame-3 target has: marker, colour and legend text (shapes differ,
# so the picture reads without colour).
COUNT_STYLES = {
    2: ("o", PALETTE[0], "inside: two solutions (elbow up and down)"),
    1: ("D", PALETTE[4], "on a boundary circle: one solution"),
    math.inf: ("s", PALETTE[3], "the base (L1 = L2): every θ1"),
    0: ("X", PALETTE[1], "outside: no solution"),
}


def _reach(arm: SerialArm) -> tuple[float, float]:
    L1, L2 = ik.planar_links(arm)  # noqa: N806
    return abs(L1 - L2), L1 + L2


def solution_count(arm: SerialArm, x: float, y: float) -> float:
    """How many (theta1, theta2) put frame 3 at (x, y): 2 inside the annulus, 1 on a boundary
    circle (the two elbows coincide), 0 outside, ``math.inf`` at the base when L1 = L2."""
    try:
        up, down = (ik.ik_frame3(arm, x, y, 0.0, branch) for branch in (-1, 1))
    except UnreachableError:
        return 0
    if np.hypot(x, y) <= 1e-12 * sum(_reach(arm)):
        return math.inf
    return 1 if np.allclose(up[:2], down[:2], atol=1e-9) else 2


def _angle_mark(ax, centre, start: float, stop: float, radius: float, label: str, color,
                pad: float = 1.25, at: float = 0.5) -> None:
    """An arc at ``centre`` from angle ``start`` to ``stop`` (radians, counter-clockwise),
    labelled ``pad`` times the radius out, the fraction ``at`` of the way along the arc."""
    low, high = sorted((start, stop))
    ax.add_patch(Arc(centre, 2 * radius, 2 * radius, theta1=np.degrees(low),
                     theta2=np.degrees(high), color=color, lw=1.4, zorder=4))
    middle = low + at * (high - low)
    ax.text(*(np.asarray(centre) + pad * radius * np.array([np.cos(middle), np.sin(middle)])),
            label, color=color, fontsize=11, ha="center", va="center", zorder=6)


def plot_elbow_triangle(arm: SerialArm, target=(5.0, 12.0), *, size: float = 5.6):
    """The triangle base O, elbow E, frame 3's origin P of the elbow-down solution (branch
    +1) for ``target`` (x, y): sides L1, L2 and r, the interior angle pi - theta2 at the
    elbow (law of cosines) and theta2 outside it, and the right triangle over the line of link
    1 (legs L1 + L2 cos theta2 and L2 sin theta2) that gives beta, with theta1 = gamma - beta
    and gamma = atan2(Y0, X0)."""
    x, y = target
    L1, L2 = ik.planar_links(arm)  # noqa: N806
    theta1, theta2 = ik.ik_frame3(arm, x, y, 0.0, branch=1)[:2]
    gamma, beta = np.arctan2(y, x), np.arctan2(L2 * np.sin(theta2), L1 + L2 * np.cos(theta2))
    along = np.array([np.cos(theta1), np.sin(theta1)])
    base, elbow, end = np.zeros(2), L1 * along, np.array([x, y], dtype=float)
    foot = (L1 + L2 * np.cos(theta2)) * along  # P projected onto the line of link 1
    fig, ax = plt.subplots(figsize=(size, size), layout="constrained")
    link, build = BRANCH_COLORS[1], "0.45"
    ax.plot(*np.c_[base, elbow, end], "-o", color=link, lw=3, ms=7, mfc="white", zorder=3)
    ax.plot(*np.c_[base, end], ":", color="0.25", lw=1.5, zorder=2)
    ax.plot(*np.c_[elbow, foot, end], "--", color=build, lw=1.2, zorder=2)
    ax.plot([0, 1.05 * max(x, foot[0])], [0, 0], "-", color=build, lw=0.8, zorder=1)
    ax.plot([x], [y], **TARGET_STYLE)
    normal = np.array([-along[1], along[0]])  # from link 1 towards P
    ax.add_patch(Polygon([foot - 0.5 * along, foot - 0.5 * along + 0.5 * normal,
                          foot + 0.5 * normal], closed=False, fill=False, color=build, lw=1))
    text = dict(fontsize=11, ha="center", va="center", zorder=6)
    ax.text(*(elbow / 2 - 0.9 * normal), "$L_1$", color=link, **text)
    ax.text(*((elbow + end) / 2 + 0.8 * np.array([np.cos(theta1 + theta2 - np.pi / 2),
                                                   np.sin(theta1 + theta2 - np.pi / 2)])),
            "$L_2$", color=link, **text)
    ax.text(*(end / 2 + 0.9 * np.array([-np.sin(gamma), np.cos(gamma)])), "$r$", **text)
    ax.text(*((elbow + foot) / 2 - 1.3 * normal), r"$L_2\cos\theta_2$", color=build, **text)
    ax.text(*((foot + end) / 2 + 1.6 * along), r"$L_2\sin\theta_2$", color=build, **text)
    for point, name, offset in ((base, "O", (-14, -10)), (elbow, "E", (6, -14)),
                                (end, "P", (10, 6))):
        ax.annotate(name, point, xytext=offset, textcoords="offset points", fontsize=12,
                    fontweight="bold")
    _angle_mark(ax, base, 0, theta1, 2.2, r"$\theta_1$", PALETTE[0], pad=1.35)
    _angle_mark(ax, base, theta1, gamma, 3.6, r"$\beta$", PALETTE[2], pad=1.2)
    _angle_mark(ax, base, 0, gamma, 5.4, r"$\gamma$", "0.25", pad=1.1, at=0.2)
    _angle_mark(ax, elbow, theta1, theta1 + theta2, 1.5, r"$\theta_2$", PALETTE[0], pad=1.6)
    _angle_mark(ax, elbow, theta1 + theta2, theta1 + np.pi, 1.1, r"$\pi-\theta_2$",
                PALETTE[2], pad=2.3)
    style_xy(ax, title=f"elbow down, target ({x:g}, {y:g}) m: θ1 = γ − β\n"
                       f"γ = {np.degrees(gamma):.1f}°, β = {np.degrees(beta):.1f}°, "
                       f"θ1 = {np.degrees(theta1):.1f}°, θ2 = {np.degrees(theta2):.1f}°")
    fit_view(ax, [base, elbow, end, foot], margin=0.2)
    return fig


def plot_elbow_branches(arm: SerialArm, target, *, size: float = 4.3):
    """Both solutions of the 2R sub-chain (links L1, L2) for frame 3 at ``target`` (x, y,
    phi): one panel per elbow (left: up, branch -1; right: down, branch +1), the other elbow
    faint behind it, the line from the base to the target dotted (the elbow lies on its left
    or on its right), x3 at angle phi as an arrow, the target as a star on top."""
    x, y, phi = target
    L1, L2 = ik.planar_links(arm)  # noqa: N806
    chain = planar_2r(L1, L2)
    angles = {b: ik.ik_frame3(arm, *target, branch=b) for b in (-1, 1)}
    drawn = np.vstack([chain.frames(q[:2])[:, :2, 3] for q in angles.values()])
    fig, axes = plt.subplots(1, 2, figsize=(2 * size, size + 0.6), layout="constrained")
    arrow = 0.18 * (L1 + L2)
    for ax, branch in zip(axes, (-1, 1), strict=True):
        q = angles[branch]
        ArmDrawing(chain, angles[-branch][:2], ax, color=GHOST)
        ArmDrawing(chain, q[:2], ax, color=BRANCH_COLORS[branch])
        ax.plot([0, x], [0, y], ":", color="0.35", lw=1.2, zorder=2)
        ax.annotate("", (x + arrow * np.cos(phi), y + arrow * np.sin(phi)), (x, y), zorder=6,
                    arrowprops=dict(arrowstyle="-|>", color="0.2", lw=1.5))
        ax.annotate("$x_3$", (x + arrow * np.cos(phi), y + arrow * np.sin(phi)),
                    xytext=(4, 2), textcoords="offset points", fontsize=10)
        ax.plot([x], [y], **TARGET_STYLE)
        elbow = chain.frames(q[:2])[2, :2, 3]
        above = elbow[1] >= y / 2  # the label on the side away from the base-target line
        ax.annotate(f"elbow\nθ2 = {np.degrees(q[1]):+.1f}°", elbow, xytext=(0, 12 if above
                    else -12), textcoords="offset points", fontsize=9, ha="center",
                    va="bottom" if above else "top", color=BRANCH_COLORS[branch])
        fit_view(ax, np.vstack([drawn, [[0, 0]]]), margin=0.45)
        ax.set_title(f"{ik.elbow_name(branch)}: branch {branch:+d} (θ2 "
                     f"{'<' if branch < 0 else '>'} 0)", fontsize=11)
    handles = [Line2D([], [], color=BRANCH_COLORS[-1], lw=3, label="elbow up (branch -1)"),
               Line2D([], [], color=BRANCH_COLORS[1], lw=3, label="elbow down (branch +1)"),
               Line2D([], [], color=GHOST, lw=3, label="the other elbow"),
               Line2D([], [], color="0.35", ls=":", label="base to target"),
               Line2D([], [], **{**TARGET_STYLE, "ms": 12}, label="target of frame 3")]
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize=8)
    return fig


def plot_frame3_domain(panels: Mapping[str, tuple[SerialArm, Sequence]], *,
                       size: float = 4.3):
    """Frame 3's reachable set, |L1 - L2| <= r <= L1 + L2, one panel per arm
    (``{title: (arm, targets)}``), each target (x, y) marked by how many solutions it has
    (:func:`solution_count`) and labelled with its coordinates."""
    fig, axes = plt.subplots(1, len(panels), figsize=(len(panels) * size, size + 0.9),
                             layout="constrained", squeeze=False)
    seen = {}
    for ax, (title, (arm, targets)) in zip(axes[0], panels.items(), strict=True):
        inner, outer = _reach(arm)
        ax.add_patch(Wedge((0, 0), outer, 0, 360, width=outer - inner, color=PALETTE[5],
                           alpha=0.25, lw=0))
        for radius, style in ((outer, "-"), (inner, "--")):
            if radius > 0:
                ax.add_patch(plt.Circle((0, 0), radius, fill=False, ls=style, color="0.3"))
        for x, y in targets:
            count = solution_count(arm, x, y)
            marker, color, label = COUNT_STYLES[count]
            (seen[count],) = ax.plot([x], [y], marker=marker, color=color, ms=9, mec="k",
                                     mew=0.8, ls="", zorder=5, label=label)
            ax.annotate(f"({x:g}, {y:g})", (x, y), xytext=(6, 5), textcoords="offset points",
                        fontsize=8)
        style_xy(ax, extent=1.15 * max(outer, *np.abs(np.asarray(targets)).ravel()),
                 title=f"{title}\n{inner:g} m ≤ r ≤ {outer:g} m")
    reachable = Patch(color=PALETTE[5], alpha=0.4, label="reachable by frame 3")
    handles = [reachable, *(seen[k] for k in COUNT_STYLES if k in seen)]
    fig.legend(handles=handles, loc="outside lower center", ncols=2, fontsize=8)
    return fig


def plot_tool_samples(arm: SerialArm, samples, colliding, *, size: float = 4.3):
    """Tool positions of random postures ``samples`` (N, n), in two panels on common limits:
    the postures whose drawn links do not cross, and those whose links do (``colliding``, a
    boolean mask); frame 3's reach L1 + L2 dashed for comparison."""
    samples, colliding = np.asarray(samples, dtype=float), np.asarray(colliding, dtype=bool)
    tool = arm.fk(samples)[:, :2, 3]
    extent = float(np.abs(tool).max())
    outer = _reach(arm)[1]
    fig, axes = plt.subplots(1, 2, figsize=(2 * size, size + 0.3), layout="constrained")
    for ax, mask, color, marker, what in ((axes[0], ~colliding, PALETTE[0], "o",
                                           "links do not cross"),
                                          (axes[1], colliding, PALETTE[1], "^",
                                           "links cross (self-collision)")):
        ax.scatter(*tool[mask].T, s=6, color=color, marker=marker, alpha=0.6, lw=0)
        circle = np.linspace(0, 2 * np.pi, 400)
        ax.plot(outer * np.cos(circle), outer * np.sin(circle), "--", color="0.3", lw=1,
                label=f"frame 3's reach, r = {outer:g} m")
        style_xy(ax, extent=extent, title=f"tool, {what}: {mask.sum()} of {len(mask)}")
        ax.legend(loc="lower left", fontsize=8)
    return fig


def plot_limited_reach(cases: Mapping[str, SerialArm], phi: float = 0.0, *,
                       resolution: int = 241, size: float = 3.6):
    """Where frame 3 can go once joints are limited: one panel per arm (``{title: arm}``),
    every target of a grid shaded by how many elbow branches reach it within the arm's joint
    limits (:func:`robotlab.algorithms.ik.frame3_branches_within_limits`), x3 at angle ``phi``."""
    outer = max(_reach(arm)[1] for arm in cases.values())
    grid = np.linspace(-1.1 * outer, 1.1 * outer, resolution)
    x, y = np.meshgrid(grid, grid)
    shades = ListedColormap(["white", PALETTE[5], PALETTE[0]])
    fig, axes = plt.subplots(1, len(cases), figsize=(len(cases) * size, size + 0.9),
                             layout="constrained", squeeze=False)
    for ax, (title, arm) in zip(axes[0], cases.items(), strict=True):
        count = ik.frame3_branches_within_limits(arm, x, y, phi).sum(axis=-1)
        ax.imshow(count, origin="lower", extent=(grid[0], grid[-1], grid[0], grid[-1]),
                  cmap=shades, norm=BoundaryNorm([-0.5, 0.5, 1.5, 2.5], 3),
                  interpolation="nearest")
        ax.add_patch(plt.Circle((0, 0), outer, fill=False, ls="--", color="0.3", lw=0.8))
        style_xy(ax, title=title)
        set_limits(ax, outer)
    handles = [Patch(facecolor=c, edgecolor="0.5", label=label) for c, label in
               zip(shades.colors, ("no solution within the limits", "one branch",
                                   "both branches"), strict=True)]
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize=8)
    return fig
