"""Chapter 02's small multiples of the velocity and force ellipses along a posture sequence.

>>> import robotlab as rl
>>> fig = plot_ellipses(rl.report_arm(), [[0, 1, -1, 2, 0], [0.5, 1, -1, 2, 0]], ["A", "B"])
>>> len([ax for ax in fig.axes if ax.get_visible()])
2
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from robotlab.algorithms.ellipses import tool_ellipses
from robotlab.core.arm import SerialArm
from robotlab.drawing import plotting


def plot_ellipses(arm: SerialArm, Q, titles, *, columns: int = 3,  # noqa: N803
                  velocity_scale: float | None = None, force_scale: float | None = None):
    """Small multiples along a posture sequence Q: in each panel the arm, its velocity ellipse
    (filled) and force ellipse (dashed) at the tool, and their shared axes (thin grey lines).
    Each kind is drawn at one scale over all panels (by default its largest semi-axis a third
    of the reach for the velocity ellipse, a quarter for the force ellipse), so the panels
    compare; the legend names the symbols and gives the scales. Returns the figure."""
    Q = np.atleast_2d(np.asarray(Q, dtype=float))  # noqa: N806
    pairs = [tool_ellipses(arm, q) for q in Q]
    reach = plotting.reach(arm, Q)
    if velocity_scale is None:
        velocity_scale = reach / 3 / max(v.lengths[0] for v, _ in pairs)
    if force_scale is None:
        force_scale = reach / 4 / max(f.lengths[0] for _, f in pairs)
    rows = -(-len(Q) // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(3.6 * columns, 3.6 * rows),
                             layout="constrained", squeeze=False)
    drawn = []
    for ax, q, (velocity, force), title in zip(axes.flat, Q, pairs, titles, strict=False):
        arm_drawing = plotting.ArmDrawing(arm, q, ax)
        v, f = velocity.scaled(velocity_scale), force.scaled(force_scale)
        half = max(v.lengths[0], f.lengths[0])
        for k in range(2):  # the shared axes, through the tool
            ends = v.centre + np.outer([-half, half], v.axes[:, k])
            ax.plot(*ends.T, color="0.55", lw=0.8, zorder=2,
                    label="axes shared by both ellipses" if k == 0 else None)
        ax.fill(*v.boundary().T, color=plotting.PALETTE[0], alpha=0.25, lw=1.5,
                ec=plotting.PALETTE[0], zorder=4, label="velocity ellipse")
        ax.plot(*f.boundary().T, color=plotting.PALETTE[1], lw=2, ls="--", zorder=5,
                label="force ellipse")
        ax.set_title(title, fontsize=10)
        drawn += [arm_drawing.points(), v.boundary(), f.boundary()]
    for k, ax in enumerate(axes.flat):  # one view for all panels, so they compare
        if k < len(Q):
            plotting.fit_view(ax, np.vstack(drawn), margin=0.1)
        else:
            ax.set_visible(False)
    handles, _ = axes.flat[0].get_legend_handles_labels()
    symbols = plotting.arm_legend(frames=False)[:4]  # link, joint, slide guide, tool point
    fig.legend(handles=[*handles, *symbols], loc="outside lower center", ncols=4,
               fontsize=9, title=f"drawn to scale: a velocity of 1 m/s as {velocity_scale:.2g} m "
               f"of the plot, a force of 1 N as {force_scale:.2g} m", title_fontsize=9)
    return fig
