"""The report's figure code run as MATLAB runs it: which axes each ``plot`` lands in and what it
draws there.

MATLAB's graphics are a state machine: ``figure(2)`` makes figure 2 current, ``subplot(3,1,3)``
makes its third axes current, and a ``plot`` without ``hold on`` empties the current axes (the
labels too) and draws real parts only (MATLAB warns "Imaginary parts of complex X and/or Y
arguments ignored"; Octave drops them silently). :class:`MatlabGraphics` keeps that state;
:func:`chapter2_figures` and :func:`chapter3_figures` replay the report's figure calls on it,
and :func:`draw` renders a figure with matplotlib, so a notebook shows what the report's code
really draws. The tests compare these figures with the ones GNU Octave leaves behind when it
runs the listings (``robotlab_tools/report/octave.py``).

>>> figures = chapter3_figures()
>>> [axes.ylabel for axes in figures["Figure 6"].axes]
['theta1[rad]', 'theta2[rad]', 'theta3[rad]']
>>> [axes.ylabel for axes in figures["Figure 6, after the round trip"].axes]
['theta1[rad]', 'theta2[rad]', '']
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import matplotlib.pyplot as plt
import numpy as np

from . import report_code


@dataclass
class Line:
    """One line of a plot: the data MATLAB draws (real parts)."""

    x: np.ndarray
    y: np.ndarray


@dataclass
class Axes:
    """Axes of a figure: its subplot cell (m, n, k), or None for a whole-figure axes."""

    grid: tuple[int, int, int] | None
    lines: list[Line] = field(default_factory=list)
    xlabel: str = ""
    ylabel: str = ""


@dataclass
class Figure:
    number: int
    axes: list[Axes] = field(default_factory=list)


class MatlabGraphics:
    """``figure``, ``subplot``, ``plot``, ``xlabel``, ``ylabel`` with MATLAB's current-figure
    and current-axes rules (``NextPlot = 'replace'``: no ``hold on`` anywhere in the report).

    >>> g = MatlabGraphics()
    >>> g.subplot(2, 1, 1); g.plot([0, 1], [1 + 2j, 3]); g.xlabel("t")
    >>> g.plot([0, 1], [5, 6])   # replaces the line and clears the label
    >>> g.current_axes.xlabel, g.current_axes.lines[0].y.tolist()
    ('', [5.0, 6.0])
    """

    def __init__(self):
        self.figures: dict[int, Figure] = {}
        self.current_figure: Figure | None = None
        self.current_axes: Axes | None = None

    def figure(self, number: int | None = None) -> None:
        """``figure`` (a new figure) or ``figure(n)`` (make figure n current, creating it)."""
        if number is None:
            number = max(self.figures, default=0) + 1
        self.current_figure = self.figures.setdefault(number, Figure(number))
        self.current_axes = self.current_figure.axes[-1] if self.current_figure.axes else None

    def gcf(self) -> int:
        """``gcf``: the current figure's number (creating figure 1 if there is none)."""
        if self.current_figure is None:
            self.figure(1)
        return self.current_figure.number

    def subplot(self, m: int, n: int, k: int) -> None:
        """Axes k of an m-by-n grid; axes of another layout that it overlaps are deleted."""
        figure = self.figures[self.gcf()]
        for axes in figure.axes:
            if axes.grid == (m, n, k):
                self.current_axes = axes
                return
        figure.axes = [a for a in figure.axes if a.grid is not None and a.grid[:2] == (m, n)]
        self.current_axes = Axes((m, n, k))
        figure.axes.append(self.current_axes)

    def plot(self, *data) -> None:
        """``plot(Y)`` (columns of a matrix against the row number) or ``plot(X, Y)``."""
        figure = self.figures[self.gcf()]
        if self.current_axes is None:
            self.current_axes = Axes(None)
            figure.axes.append(self.current_axes)
        if len(data) == 1:
            columns = np.real(np.atleast_2d(np.asarray(data[0]).T)).astype(float)
            rows = np.arange(1, columns.shape[1] + 1, dtype=float)
            lines = [Line(rows, column) for column in columns]
        else:
            x, y = (np.real(np.asarray(v)).astype(float) for v in data)
            lines = [Line(x, y)]
        self.current_axes.lines = lines
        self.current_axes.xlabel = self.current_axes.ylabel = ""

    def xlabel(self, text: str) -> None:
        self.current_axes.xlabel = text

    def ylabel(self, text: str) -> None:
        self.current_axes.ylabel = text

    def snapshot(self, number: int) -> Figure:
        """A copy of figure ``number`` as it is now."""
        return copy.deepcopy(self.figures[number])


def chapter2_figures() -> dict[str, Figure]:
    """Section 2.3 in the report's order: the session's ``plot (T21, ...)``, the joint
    program's five subplots (Figure 2, drawn over the T21 plot), ``figure; plot(zz,xx)``
    (Figure 3). Keys: "T21 plot", "Figure 2", "Figure 3"."""
    g, pi = MatlabGraphics(), np.pi
    snapshots = {}
    g.plot(report_code.ma_trans(0, 8, 0, 0))
    g.figure(g.gcf())
    snapshots["T21 plot"] = g.snapshot(1)
    t = np.arange(2501) * 0.01  # t=0:0.01:25
    theta1, theta2, theta3, d4, theta5 = np.array([report_code.joint_ladder(ti) for ti in t]).T
    g.subplot(5, 1, 1), g.plot(t, theta1 * 180 / pi)
    g.subplot(5, 1, 2), g.plot(t, theta2 * 180 / pi)
    g.subplot(5, 1, 3), g.plot(t, theta3 * 180 / pi)
    g.subplot(5, 1, 4), g.plot(t, d4)
    g.subplot(5, 1, 5), g.plot(t, theta5 * 180 / pi)
    snapshots["Figure 2"] = g.snapshot(1)
    xx, zz = report_code.matlab_fk_path(theta1, theta2, theta3, d4, theta5)
    g.figure()
    g.plot(zz, xx)
    snapshots["Figure 3"] = g.snapshot(2)
    return snapshots


def chapter3_figures() -> dict[str, Figure]:
    """Section 3.3 in the report's order: Figure 5 (``figure(1)``), Figure 6 (``figure(2)``),
    then the round trip's ``plot(yy,xx)``, which has no ``figure`` call of its own and so
    lands in the current axes: the third panel of Figure 6. Keys: "Figure 5", "Figure 6",
    "Figure 6, after the round trip"."""
    g = MatlabGraphics()
    snapshots = {}
    t = np.arange(2001) * 0.01  # t=0:0.01:20
    x, y = np.array([report_code.rectangle_ladder(ti) for ti in t]).T
    g.figure(1)
    g.subplot(3, 1, 1), g.plot(t, x)
    g.subplot(3, 1, 2), g.plot(t, y)
    g.subplot(3, 1, 3), g.plot(y, x)
    snapshots["Figure 5"] = g.snapshot(1)
    th1, th2, th3 = report_code.matlab_ik(x, y, 0.0)
    g.figure(2)
    for k, (name, th) in enumerate([("theta1", th1), ("theta2", th2), ("theta3", th3)], 1):
        g.subplot(3, 1, k), g.plot(t, th)
        g.xlabel("t[s]"), g.ylabel(f"{name}[rad]")
    snapshots["Figure 6"] = g.snapshot(2)
    xx, yy = report_code.matlab_round_trip(th1, th2, th3)
    g.plot(yy, xx)
    snapshots["Figure 6, after the round trip"] = g.snapshot(2)
    return snapshots


def draw(figure: Figure, title: str = "", figsize=(8, 6)):
    """The figure with matplotlib, as MATLAB lays it out: subplots in their grid cells, the
    labels the code sets and nothing else (no titles, no legends)."""
    fig = plt.figure(figsize=figsize, layout="constrained")
    for axes in figure.axes:
        ax = fig.add_subplot(*axes.grid) if axes.grid else fig.add_subplot()
        for line in axes.lines:
            ax.plot(line.x, line.y)
        ax.set_xlabel(axes.xlabel)
        ax.set_ylabel(axes.ylabel)
    if title:
        fig.suptitle(title)
    return fig
