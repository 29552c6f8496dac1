"""Interactive widgets: joint sliders that move the arm, IK targets, tool forces, a player.

Every widget draws with matplotlib into an ``ipywidgets.Image``: the static parts of the
figure are rendered once and only the moving artists are redrawn on each change (blitting),
so an update costs a few milliseconds (``benchmarks/run.py`` measures it). Each widget also
carries a PNG of its current state and a one-line text summary in its display data, so a
notebook run without a widget manager (nbval, nbconvert, a static viewer) still shows the
picture, and the summary is what nbval compares.

:class:`Explorer` is what the widgets share (controls wired to one update, the figure, the
readout, the display data, ``fit`` and ``scale``); each widget adds what makes it different:
its drawing (``draw``), its readout and its summary. Every widget takes ``fit="arm"`` to zoom
to the drawn arm instead of showing the whole workspace, and ``scale`` to draw everything
(picture, fonts, lines, the sliders and the readout) larger, e.g. ``scale=1.6`` for a
projector.

>>> from robotlab import report_arm
>>> view = teach(report_arm())
>>> view.sliders[0].value = 90
>>> view.tool_xy().round(6).tolist()
[0.0, 7.0]
"""

from __future__ import annotations

import base64
import html
import io

import ipywidgets as widgets
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch
from PIL import Image

from robotlab.algorithms import ik
from robotlab.algorithms.dls import solve_ik
from robotlab.algorithms.statics import joint_loads
from robotlab.core.arm import SerialArm
from robotlab.core.errors import UnreachableError
from robotlab.core.poses import planar_angle, wrap
from robotlab.core.validation import fixed_vector, joint_array

from . import plotting

DPI = 80


class FigureView:
    """A matplotlib figure shown in an ``ipywidgets.Image``, redrawn by blitting; ``scale``
    multiplies its pixels (fonts and lines grow with it)."""

    def __init__(self, figsize=(5.0, 5.0), ncols: int = 1, width_ratios=None, scale: float = 1.0):
        self.figure = Figure(figsize=figsize, dpi=DPI * scale, layout="constrained")
        FigureCanvasAgg(self.figure)
        self.axes = self.figure.subplots(1, ncols, width_ratios=width_ratios, squeeze=False)[0]
        # Shown at its own pixel size (the widgets' CSS caps it at the cell's width), not
        # stretched to the width of the output area.
        self.image = widgets.Image(format="png", width=round(figsize[0] * DPI * scale))
        self._moving: list = []
        self._background = None
        self.png = b""

    def moving(self, artists) -> None:
        """Mark artists that change on updates; everything else is background."""
        for artist in artists:
            artist.set_animated(True)
            self._moving.append(artist)

    def invalidate(self) -> None:
        """Redraw the background on the next render (after changing limits or static parts)."""
        self._background = None

    def render(self) -> bytes:
        canvas = self.figure.canvas
        if self._background is None:
            canvas.draw()
            self._background = canvas.copy_from_bbox(self.figure.bbox)
        else:
            canvas.restore_region(self._background)
        for artist in self._moving:
            if artist.get_visible():
                artist.axes.draw_artist(artist)
        buffer = io.BytesIO()
        Image.fromarray(np.asarray(canvas.buffer_rgba())).save(buffer, format="png",
                                                               compress_level=1)
        self.png = buffer.getvalue()
        self.image.value = self.png
        return self.png


class Explorer:
    """What every widget shares: a figure view whose first axes shows the arm, controls wired to
    :meth:`update`, an HTML readout, and display data with a PNG and a text summary.

    A widget builds its drawing and controls, then calls :meth:`_show`. Each update runs the
    widget's :meth:`draw` (move the artists), keeps the arm in view (``fit="arm"``), renders and
    refreshes the readout.
    """

    widget: widgets.Widget

    def __init__(self, arm: SerialArm, *, fit: str = "workspace", scale: float = 1.0,
                 figsize=(5.0, 5.0), ncols: int = 1, width_ratios=None):
        self.arm, self.fit = arm, plotting.check_fit(fit)
        if not (np.isfinite(scale) and scale > 0):
            raise ValueError(f"scale must be a positive number (1 = the usual size); got {scale}")
        self.scale = float(scale)
        self.view = FigureView(figsize, ncols, width_ratios, scale)
        self.ax = self.view.axes[0]
        self.readout = widgets.HTML()
        self._box = None  # (centre, half width) of the zoomed view, fit="arm"

    def _show(self, controls, widget: widgets.Widget, extent: float | None = None) -> None:
        """Wire the controls to :meth:`update`, keep the layout, show the workspace +-extent
        around the base (if given), draw the first state."""
        if extent is not None:
            plotting.set_limits(self.ax, extent)
        for control in controls:
            control.observe(self._changed, names="value")
        self.widget = widget if self.scale == 1 else _projected(widget, self.scale)
        self.update()

    def _beside(self, controls) -> widgets.Widget:
        """The usual layout: the picture, and beside it the controls above the readout."""
        return widgets.HBox([self.view.image, widgets.VBox([*controls, self.readout])])

    def _changed(self, _change) -> None:
        self.update()

    def update(self) -> None:
        """Redraw for the controls' current values."""
        self.draw()
        points = self.focus() if self.fit == "arm" else None
        if points is not None:
            self._zoom(points)
        self.view.render()
        self.readout.value = self.readout_html()

    def _zoom(self, points: np.ndarray) -> None:
        # Refit only when the arm leaves the view or shrinks to a small part of it: a new view
        # redraws the background, which costs more than the blitted update.
        if self._box is not None:
            centre, half = self._box
            spread = np.ptp(points, axis=0).max() / 2
            if np.abs(points - centre).max() <= half and spread > 0.3 * half:
                return
        self._box = plotting.fit_view(self.ax, points)
        self.view.invalidate()

    def draw(self) -> None:
        """Move the artists to the controls' values (every widget defines its own)."""
        raise NotImplementedError

    def focus(self) -> np.ndarray | None:
        """Points that must stay in view with ``fit="arm"`` (shape (k, 2)); None where the
        limits already hold everything drawn."""
        return None

    def readout_html(self) -> str:
        """The numbers shown beside the picture (HTML)."""
        raise NotImplementedError

    def summary(self) -> str:
        """One line of text: what nbval compares and a viewer without widgets shows."""
        raise NotImplementedError

    def _repr_mimebundle_(self, **kwargs):
        bundle = self.widget._repr_mimebundle_(**kwargs)
        bundle["text/plain"] = self.summary()
        bundle["image/png"] = base64.b64encode(self.view.png).decode("ascii")
        return bundle


def _projected(widget: widgets.Widget, scale: float) -> widgets.Widget:
    """``widget`` with its controls' text and sizes ``scale`` times the usual (ipywidgets'
    CSS variables, set for this widget only), for a projector."""
    name = f"robotlab-scale-{round(scale * 100)}"
    sizes = {"font-size": 13, "inline-height": 28, "inline-width": 300,
             "inline-width-short": 148, "inline-label-width": 80, "slider-handle-size": 16}
    rules = "".join(f"--jp-widgets-{k}: {v * scale:.0f}px; " for k, v in sizes.items())
    css = widgets.HTML(f"<style>.{name} {{ {rules}}} .{name} .widget-html-content "
                       f"{{ font-size: {100 * scale:.0f}%; }}</style>")
    widget.add_class(name)
    return widgets.VBox([css, widget])


def _slider(name: str, unit: str, value: float, low: float, high: float, step: float,
            why: str = "the slider's range") -> widgets.FloatSlider:
    """A slider 'name [unit]' at ``value`` (degrees show whole numbers); a value outside
    [low, high] is an error, as a slider would clamp it."""
    shown = unit if unit == "°" else f" {unit}"
    if not low - 1e-9 <= value <= high + 1e-9:
        raise ValueError(f"{name} = {value:g}{shown} is outside {why} [{low:g}, {high:g}]{shown}")
    return widgets.FloatSlider(value=float(value), min=low, max=high, step=step,
                               description=f"{name} [{unit}]", continuous_update=True,
                               readout_format=".0f" if unit == "°" else ".2f")


def _joint_text(arm: SerialArm, i: int, value: float, degree_digits: int = 0) -> str:
    """'θ1 = 20°' or 'd4 = 3.00 m' for joint i at value (radians or length)."""
    if arm.dh.kinds[i] == "R":
        return f"{plotting.joint_name(arm, i)} = {np.degrees(value):.{degree_digits}f}°"
    return f"{plotting.joint_name(arm, i)} = {value:.2f} {plotting.LENGTH_UNIT}"


def _joint_slider(arm: SerialArm, i: int, value: float, reach: float) -> widgets.FloatSlider:
    joint = arm.dh.joints[i]
    name = plotting.joint_name(arm, i)
    if joint.kind == "revolute":
        if joint.limits:
            low, high = np.degrees(joint.limits)
            return _slider(name, "°", np.degrees(value), low, high, 1.0, "its joint limits")
        return _slider(name, "°", np.degrees(wrap(value)), -180.0, 180.0, 1.0)
    low, high = joint.limits if joint.limits else (-np.ceil(reach), np.ceil(reach))
    why = "its joint limits" if joint.limits else "the slider's range (the arm's reach)"
    return _slider(name, plotting.LENGTH_UNIT, value, low, high, 0.05, why)


def _slider_limit(default: float, values) -> float:
    """A symmetric slider range: ``default``, widened to a multiple of 5 that holds values."""
    needed = float(np.max(np.abs(values), initial=0.0))
    return max(default, 5.0 * np.ceil(needed * 1.2 / 5.0))


def _arm_extent(arm: SerialArm) -> float:
    rng = np.random.default_rng(0)
    Q = rng.uniform(-np.pi, np.pi, size=(400, arm.n))  # noqa: N806
    for i, joint in enumerate(arm.dh.joints):
        if joint.kind == "prismatic":
            low, high = joint.limits if joint.limits else (-1.0, 1.0)
            Q[:, i] = rng.uniform(low, high, 400)
    return max(plotting.reach(arm, Q), 1e-3)


def _matrix_html(T: np.ndarray) -> str:  # noqa: N803
    rows = "".join("<tr>" + "".join(f"<td style='padding:0 6px;text-align:right'>{v:.4f}</td>"
                                    for v in row) + "</tr>" for row in T + 0.0)
    return f"<table class='robotlab-transform'>{rows}</table>"


class Teach(Explorer):
    """One slider per joint; the arm, the tool pose and the base-to-tool transform follow."""

    def __init__(self, arm: SerialArm, q=None, *, fit: str = "workspace", scale: float = 1.0):
        q = np.zeros(arm.n) if q is None else joint_array(q, arm.variables)
        extent = _arm_extent(arm)
        super().__init__(arm, fit=fit, scale=scale)
        self.drawing = plotting.ArmDrawing(
            arm, q, self.ax, show_frames=True, label_frames=False,
            frame_scale=0.08 * extent if fit == "workspace" else None)
        self.ax.set_title(arm.name)
        self.view.moving(self.drawing.artists())
        self.sliders = [_joint_slider(arm, i, q[i], extent) for i in range(arm.n)]
        self._show(self.sliders, self._beside(self.sliders), extent)

    @property
    def q(self) -> np.ndarray:
        """Joint values in radians / length units, from the sliders."""
        return np.array([np.radians(s.value) if k == "R" else s.value
                         for s, k in zip(self.sliders, self.arm.dh.kinds, strict=True)])

    def set(self, q) -> None:
        """Move the sliders (and so the arm) to q."""
        for slider, value, kind in zip(self.sliders, q, self.arm.dh.kinds, strict=True):
            slider.value = float(np.degrees(value) if kind == "R" else value)

    def tool_xy(self) -> np.ndarray:
        """Where the tool is drawn (read back from the figure's artist)."""
        return self.drawing.tool.get_xydata()[0] + 0.0

    def draw(self) -> None:
        q = self.q
        self.drawing.update(q)
        self.T = self.arm.fk(q)

    def focus(self) -> np.ndarray:
        return self.drawing.points()

    def readout_html(self) -> str:
        x, y, z = self.T[:3, 3] + 0.0
        angle = np.degrees(planar_angle(self.T))
        drawn = self.tool_xy()
        return (f"<b>tool</b> at (<span class='tool-x'>{x:.4f}</span>, "
                f"<span class='tool-y'>{y:.4f}</span>, {z:.4f}) {plotting.LENGTH_UNIT}, "
                f"x axis at {angle:.2f}°<br><b>drawn</b> at "
                f"<span class='drawn-xy'>({drawn[0]:.4f}, {drawn[1]:.4f})</span><br>"
                f"<b>⁰T<sub>tool</sub></b>{_matrix_html(self.T)}")

    def summary(self) -> str:
        values = ", ".join(_joint_text(self.arm, i, v) for i, v in enumerate(self.q))
        x, y, z = self.T[:3, 3] + 0.0
        return f"teach({self.arm.name}): {values}; tool at ({x:.4f}, {y:.4f}, {z:.4f})"


class IKExplorer(Explorer):
    """Slide a target (x, y, phi) for frame 3; both closed-form branches are drawn (elbow down
    solid, elbow up dashed over it, named in a legend below the picture). Arms
    without a planar RRR start get one numerical (DLS) solution for the tool instead."""

    def __init__(self, arm: SerialArm, target=(8.0, 8.0, 0.0), rest=None, *,
                 fit: str = "workspace", scale: float = 1.0):
        try:
            ik.planar_links(arm)  # raises for arms without a planar RRR start
            self.closed_form = True
        except ValueError:
            self.closed_form = False
        after_frame3 = [str(v) for v in arm.variables[3:]]
        self.rest = (np.zeros(len(after_frame3)) if rest is None else
                     fixed_vector(rest, after_frame3, "rest (the joints after frame 3)"))
        x, y, phi = fixed_vector(target, ("x", "y", "phi"), "target")
        extent = _arm_extent(arm)
        super().__init__(arm, fit=fit, scale=scale)
        q0 = np.zeros(arm.n)
        colors = [plotting.PALETTE[1], plotting.PALETTE[0]] if self.closed_form else ["C0"]
        names = [f"branch {b:+d} ({ik.elbow_name(b)})" if self.closed_form else "DLS solution"
                 for b in (1, -1)]
        self.drawings = [plotting.ArmDrawing(arm, q0, self.ax, color=c, label=name)
                         for c, name in zip(colors, names, strict=False)]
        (self.marker,) = self.ax.plot([], [], "*", ms=16, color="k", zorder=5, label="target")
        if self.closed_form:  # branch -1 dashed over branch +1: both readable where they meet
            self.drawings[1].links.set_linestyle((0, (4, 2)))
            self.drawings[0].tool.set_label("tool")
            self.view.figure.legend(handles=[*(d.links for d in self.drawings),
                                             self.drawings[0].tool, self.marker], fontsize=8,
                                    loc="outside lower center", ncols=4, columnspacing=1.0,
                                    handlelength=1.6)
        self.ax.set_title(f"IK: {arm.name}")
        self.view.moving([a for d in self.drawings for a in d.artists()] + [self.marker])
        # Whole numbers, so 0.1 steps land on round values; widened for a target beyond reach.
        limit = max(float(np.ceil(extent * 1.05)), _slider_limit(0.0, (x, y)))
        unit = plotting.LENGTH_UNIT
        self.sliders = [_slider("x", unit, x, -limit, limit, 0.1),
                        _slider("y", unit, y, -limit, limit, 0.1),
                        _slider("φ", "°", np.degrees(wrap(phi)), -180, 180, 1)]
        self._last = q0
        self._show(self.sliders, self._beside(self.sliders), extent)

    @property
    def target(self) -> tuple[float, float, float]:
        x, y, phi = (s.value for s in self.sliders)
        return x, y, np.radians(phi)

    def solutions(self) -> list[np.ndarray]:
        """The joint vectors drawn now (raises UnreachableError for an unreachable target)."""
        x, y, phi = self.target
        if self.closed_form:
            return [np.r_[ik.ik_frame3(self.arm, x, y, phi, branch), self.rest]
                    for branch in (1, -1)]
        result = solve_ik(self.arm, (x, y, phi), q0=self._last, task="planar")
        if not result:
            raise UnreachableError(result.message)
        return [result.q]

    def draw(self) -> None:
        x, y, _ = self.target
        self.marker.set_data([x], [y])
        try:
            solutions = self.solutions()
            self.message = None
        except UnreachableError as error:
            solutions, self.message = [], str(error)
        for k, drawing in enumerate(self.drawings):
            visible = k < len(solutions)
            for artist in drawing.artists():
                artist.set_visible(visible)
            if visible:
                drawing.update(solutions[k])
        self.marker.set_color("k" if solutions else "C3")
        self.current = solutions
        if solutions:
            self._last = solutions[0]

    def focus(self) -> np.ndarray:
        # A hidden drawing keeps its last posture: an unreachable target is shown beside it.
        return np.vstack([*(d.points() for d in self.drawings), self.marker.get_xydata()])

    def readout_html(self) -> str:
        if self.message:
            return (f"<b style='color:#c62828' class='ik-unreachable'>unreachable</b>: "
                    f"{html.escape(self.message)}")
        lines = [f"branch {b:+d}: θ = ({', '.join(f'{v:.2f}' for v in np.degrees(q[:3]))})°"
                 for b, q in zip((1, -1), self.current, strict=False)]
        return "<span class='ik-solutions'>" + "<br>".join(lines) + "</span>"

    def summary(self) -> str:
        x, y, phi = self.target
        head = f"ik_explorer({self.arm.name}): target ({x:.2f}, {y:.2f}, {np.degrees(phi):.0f}°)"
        if self.message:
            return f"{head}: unreachable"
        angles = "; ".join(", ".join(f"{v:.2f}" for v in np.degrees(q[:3])) for q in self.current)
        return f"{head}: θ1..θ3 [deg] = {angles}"


class StaticsExplorer(Explorer):
    """Tool force sliders; the joint loads as a bar chart and the force drawn at the tool."""

    def __init__(self, arm: SerialArm, q, force=(0.0, 10.0, 0.0), frame: str = "base", *,
                 fit: str = "workspace", scale: float = 1.0):
        self.q = joint_array(q, arm.variables)
        force = fixed_vector(force, ("fx", "fy", "fz"), "force")
        if frame not in ("base", "tool"):
            raise ValueError(f"frame must be 'base' or 'tool'; got {frame!r}")
        extent = _arm_extent(arm)
        super().__init__(arm, fit=fit, scale=scale, figsize=(8.0, 4.2), ncols=2,
                         width_ratios=[1, 1])
        ax_bar = self.view.axes[1]
        self.drawing = plotting.ArmDrawing(arm, self.q, self.ax)
        self.ax.set_title("arm and tool force")
        self.arrow = self.ax.add_patch(FancyArrowPatch(
            (0, 0), (0, 0), arrowstyle="-|>", mutation_scale=22, lw=3.5,
            color=plotting.PALETTE[1], zorder=6, label="tool force"))
        self.arrow_scale = 0.4 * extent  # the length of the largest force the sliders allow
        labels = [f"l{i + 1}" for i in range(arm.n)]
        self.bars = ax_bar.bar(labels, np.zeros(arm.n), color="C0")
        ax_bar.axhline(0, color="k", lw=0.8)
        ax_bar.set_ylabel("drive load [N·m] (slides: [N])")
        ax_bar.set_title("joint loads")
        ax_bar.grid(True, axis="y", alpha=plotting.GRID_ALPHA)
        self.view.moving([*self.drawing.artists(), self.arrow, *self.bars])
        self.force_limit = _slider_limit(20.0, force)
        self.sliders = [_slider(f"f{axis}", "N", v, -self.force_limit, self.force_limit, 0.5)
                        for v, axis in zip(force, "xyz", strict=True)]
        self.frame = widgets.ToggleButtons(options=["base", "tool"], value=frame,
                                           description="frame")
        self._ylim = 0.0
        self._show([*self.sliders, self.frame], widgets.VBox([
            self.view.image, widgets.HBox([widgets.VBox(self.sliders),
                                           widgets.VBox([self.frame, self.readout])])]), extent)

    def draw(self) -> None:
        force = np.array([s.value for s in self.sliders])
        self.loads = joint_loads(self.arm, self.q, force, frame=self.frame.value)
        T = self.arm.fk(self.q)  # noqa: N806
        base_force = force if self.frame.value == "base" else T[:3, :3] @ force
        self._arrow_ends = np.array([T[:2, 3], T[:2, 3] + self.arrow_scale * base_force[:2] /
                                     self.force_limit])
        self.arrow.set_positions(*self._arrow_ends)
        for bar, value in zip(self.bars, self.loads, strict=True):
            bar.set_height(value)
        needed = max(1.0, float(np.abs(self.loads).max()) * 1.15)
        if needed > self._ylim or needed < self._ylim / 4:
            self._ylim = needed
            self.view.axes[1].set_ylim(-needed, needed)
            self.view.invalidate()

    def focus(self) -> np.ndarray:
        return np.vstack([self.drawing.points(), self._arrow_ends])

    def readout_html(self) -> str:
        return "<span class='joint-loads'>" + ", ".join(
            f"l{i + 1} = {v + 0.0:.3f}" for i, v in enumerate(self.loads)) + "</span>"

    def summary(self) -> str:
        force = ", ".join(f"{s.value:.1f}" for s in self.sliders)
        loads = ", ".join(f"{v + 0.0:.3f}" for v in self.loads)
        return (f"statics_explorer({self.arm.name}): force ({force}) N in the {self.frame.value} "
                f"frame; joint loads ({loads})")


class Player(Explorer):
    """A Play button and a time slider over a joint trajectory Q(t); the tool leaves a trace.
    The picture is :class:`robotlab.drawing.plotting.TrajectoryScene`, as in
    ``plotting.animate``."""

    def __init__(self, arm: SerialArm, t, Q, interval_ms: int = 50, *,  # noqa: N803
                 fit: str = "workspace", scale: float = 1.0):
        super().__init__(arm, fit=fit, scale=scale)
        scene = self.scene = plotting.TrajectoryScene(arm, t, Q, self.ax, fit)  # all in view
        self.t, self.Q, self.tool = scene.t, scene.Q, scene.tool
        self.drawing, self.trace, self.title = scene.drawing, scene.trace, scene.title
        self.view.moving(scene.artists())
        samples = len(self.t)
        self.play = widgets.Play(value=0, min=0, max=samples - 1, step=max(1, samples // 250),
                                 interval=interval_ms, description="play")
        self.slider = widgets.IntSlider(value=0, min=0, max=samples - 1, step=1,
                                        description="sample", continuous_update=True)
        widgets.jslink((self.play, "value"), (self.slider, "value"))
        self._show([self.slider], widgets.VBox([
            self.view.image, widgets.HBox([self.play, self.slider]), self.readout]))

    def draw(self) -> None:
        self.scene.show(self.slider.value)

    def readout_html(self) -> str:
        i = self.slider.value
        x, y = self.tool[i] + 0.0
        joints = ", ".join(_joint_text(self.arm, k, v, degree_digits=1)
                           for k, v in enumerate(self.Q[i]))
        return (f"t = <span class='player-time'>{self.t[i]:.2f}</span> s: {joints}; tool at "
                f"<span class='player-tool'>({x:.4f}, {y:.4f})</span> {plotting.LENGTH_UNIT}")

    def summary(self) -> str:
        i = self.slider.value
        x, y = self.tool[i] + 0.0
        return (f"player({self.arm.name}): {len(self.t)} samples over {self.t[-1] - self.t[0]:g} s;"
                f" at t = {self.t[i]:.2f} s the tool is at ({x:.4f}, {y:.4f})")


# The factories the course and graders' scripts call: each is its class (same signature, same
# docstring), so no signature is written twice.
teach = Teach
ik_explorer = IKExplorer
statics_explorer = StaticsExplorer
player = Player
