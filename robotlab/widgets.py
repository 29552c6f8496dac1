"""Interactive widgets: joint sliders that move the arm, IK targets, tool forces, a player.

Every widget draws with matplotlib into an ``ipywidgets.Image``: the static parts of the
figure are rendered once and only the moving artists are redrawn on each change (blitting),
so an update costs a few milliseconds (``benchmarks/run.py`` measures it). Each widget also
carries a PNG of its current state and a one-line text summary in its display data, so a
notebook run without a widget manager (nbval, nbconvert, a static viewer) still shows the
picture, and the summary is what nbval compares.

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
from PIL import Image

from . import plotting
from .arm import SerialArm
from .errors import UnreachableError
from .ik import planar_angle, solve_ik, wrap
from .validation import fixed_vector, joint_array

DPI = 80


class FigureView:
    """A matplotlib figure shown in an ``ipywidgets.Image``, redrawn by blitting."""

    def __init__(self, figsize=(5.0, 5.0), ncols: int = 1, width_ratios=None):
        self.figure = Figure(figsize=figsize, dpi=DPI, layout="constrained")
        FigureCanvasAgg(self.figure)
        self.axes = self.figure.subplots(1, ncols, width_ratios=width_ratios, squeeze=False)[0]
        # Shown at its own pixel size (the widgets' CSS caps it at the cell's width), not
        # stretched to the width of the output area.
        self.image = widgets.Image(format="png", width=round(figsize[0] * DPI))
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
    """Base of the widgets: an ipywidgets layout, a figure view and a text summary."""

    widget: widgets.Widget
    view: FigureView

    def summary(self) -> str:  # pragma: no cover - every widget defines its own
        raise NotImplementedError

    def _repr_mimebundle_(self, **kwargs):
        bundle = self.widget._repr_mimebundle_(**kwargs)
        bundle["text/plain"] = self.summary()
        bundle["image/png"] = base64.b64encode(self.view.png).decode("ascii")
        return bundle


def _joint_name(arm: SerialArm, i: int) -> str:
    return str(arm.variables[i]).replace("theta", "θ")


def _joint_text(arm: SerialArm, i: int, value: float, degree_digits: int = 0) -> str:
    """'θ1 = 20°' or 'd4 = 3.00 m' for joint i at value (radians or length)."""
    if arm.dh.kinds[i] == "R":
        return f"{_joint_name(arm, i)} = {np.degrees(value):.{degree_digits}f}°"
    return f"{_joint_name(arm, i)} = {value:.2f} {plotting.LENGTH_UNIT}"


def _within(value: float, low: float, high: float, name: str, unit: str, why: str) -> float:
    """``value`` for a slider over [low, high]; outside is an error (a slider would clamp it)."""
    if not low - 1e-9 <= value <= high + 1e-9:
        raise ValueError(f"{name} = {value:g}{unit} is outside {why} [{low:g}, {high:g}]{unit}")
    return float(value)


def _joint_slider(arm: SerialArm, i: int, value: float, reach: float) -> widgets.FloatSlider:
    joint = arm.dh.joints[i]
    name = _joint_name(arm, i)
    if joint.kind == "revolute":
        if joint.limits:
            low, high = np.degrees(joint.limits)
            degrees = _within(np.degrees(value), low, high, name, "°", "its joint limits")
        else:
            low, high, degrees = -180.0, 180.0, float(np.degrees(wrap(value)))
        return widgets.FloatSlider(value=degrees, min=low, max=high, step=1.0,
                                   description=f"{name} [°]", readout_format=".0f",
                                   continuous_update=True)
    low, high = joint.limits if joint.limits else (-np.ceil(reach), np.ceil(reach))
    why = "its joint limits" if joint.limits else "the slider's range (the arm's reach)"
    value = _within(value, low, high, name, f" {plotting.LENGTH_UNIT}", why)
    return widgets.FloatSlider(value=value, min=low, max=high, step=0.05,
                               description=f"{name} [{plotting.LENGTH_UNIT}]",
                               readout_format=".2f", continuous_update=True)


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

    def __init__(self, arm: SerialArm, q=None):
        self.arm = arm
        q = np.zeros(arm.n) if q is None else np.asarray(q, dtype=float)
        extent = _arm_extent(arm)
        self.view = FigureView()
        ax = self.view.axes[0]
        self.drawing = plotting.ArmDrawing(arm, q, ax, show_frames=True, label_frames=False,
                                           frame_scale=0.08 * extent)
        plotting.set_limits(ax, extent)
        ax.set_title(arm.name)
        self.view.moving(self.drawing.artists())
        self.sliders = [_joint_slider(arm, i, q[i], extent) for i in range(arm.n)]
        self.readout = widgets.HTML()
        for slider in self.sliders:
            slider.observe(self._changed, names="value")
        controls = widgets.VBox([*self.sliders, self.readout])
        self.widget = widgets.HBox([self.view.image, controls])
        self.update()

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

    def _changed(self, _change) -> None:
        self.update()

    def update(self) -> None:
        q = self.q
        self.drawing.update(q)
        self.T = self.arm.fk(q)
        self.view.render()
        x, y, z = self.T[:3, 3] + 0.0
        angle = np.degrees(planar_angle(self.T))
        drawn = self.tool_xy()
        self.readout.value = (
            f"<b>tool</b> at (<span class='tool-x'>{x:.4f}</span>, "
            f"<span class='tool-y'>{y:.4f}</span>, {z:.4f}) {plotting.LENGTH_UNIT}, "
            f"x axis at {angle:.2f}°<br><b>drawn</b> at "
            f"<span class='drawn-xy'>({drawn[0]:.4f}, {drawn[1]:.4f})</span><br>"
            f"<b>⁰T<sub>tool</sub></b>{_matrix_html(self.T)}")

    def summary(self) -> str:
        values = ", ".join(_joint_text(self.arm, i, v) for i, v in enumerate(self.q))
        x, y, z = self.T[:3, 3] + 0.0
        return f"teach({self.arm.name}): {values}; tool at ({x:.4f}, {y:.4f}, {z:.4f})"


def teach(arm: SerialArm, q=None) -> Teach:
    """Joint sliders that move a drawn arm; shows the tool pose and 0T_tool."""
    return Teach(arm, q)


class IKExplorer(Explorer):
    """Slide a target (x, y, phi) for frame 3; both closed-form branches are drawn. Arms
    without a planar RRR start get one numerical (DLS) solution for the tool instead."""

    def __init__(self, arm: SerialArm, target=(8.0, 8.0, 0.0), rest=None):
        self.arm = arm
        try:
            arm.planar_links  # noqa: B018 - raises for arms without a planar RRR start
            self.closed_form = True
        except ValueError:
            self.closed_form = False
        after_frame3 = [str(v) for v in arm.variables[3:]]
        self.rest = (np.zeros(len(after_frame3)) if rest is None else
                     fixed_vector(rest, after_frame3, "rest (the joints after frame 3)"))
        extent = _arm_extent(arm)
        self.view = FigureView()
        ax = self.view.axes[0]
        q0 = np.zeros(arm.n)
        colors = ["C0", "C1"] if self.closed_form else ["C0"]
        self.drawings = [plotting.ArmDrawing(arm, q0, ax, color=c, label=f"branch {b:+d}")
                         for c, b in zip(colors, (1, -1), strict=False)]
        (self.marker,) = ax.plot([], [], "*", ms=16, color="k", zorder=5)
        plotting.set_limits(ax, extent)
        ax.set_title(f"IK: {arm.name}")
        self.view.moving([a for d in self.drawings for a in d.artists()] + [self.marker])
        x, y, phi = fixed_vector(target, ("x", "y", "phi"), "target")
        # Whole numbers, so 0.1 steps land on round values; widened for a target beyond reach.
        limit = max(float(np.ceil(extent * 1.05)), _slider_limit(0.0, (x, y)))
        self.sliders = [
            widgets.FloatSlider(value=x, min=-limit, max=limit, step=0.1, description="x [m]"),
            widgets.FloatSlider(value=y, min=-limit, max=limit, step=0.1, description="y [m]"),
            widgets.FloatSlider(value=float(np.degrees(wrap(phi))), min=-180, max=180, step=1,
                                description="φ [°]", readout_format=".0f")]
        self.readout = widgets.HTML()
        for slider in self.sliders:
            slider.observe(self._changed, names="value")
        self.widget = widgets.HBox([self.view.image, widgets.VBox([*self.sliders, self.readout])])
        self._last = q0
        self.update()

    @property
    def target(self) -> tuple[float, float, float]:
        x, y, phi = (s.value for s in self.sliders)
        return x, y, np.radians(phi)

    def _changed(self, _change) -> None:
        self.update()

    def solutions(self) -> list[np.ndarray]:
        """The joint vectors drawn now (raises UnreachableError for an unreachable target)."""
        x, y, phi = self.target
        if self.closed_form:
            return [np.r_[self.arm.ik_frame3(x, y, phi, branch), self.rest] for branch in (1, -1)]
        result = solve_ik(self.arm, (x, y, phi), q0=self._last, task="planar")
        if not result:
            raise UnreachableError(result.message)
        return [result.q]

    def update(self) -> None:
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
        self.view.render()
        if self.message:
            self.readout.value = (f"<b style='color:#c62828' class='ik-unreachable'>unreachable"
                                  f"</b>: {html.escape(self.message)}")
        else:
            lines = [f"branch {b:+d}: θ = ({', '.join(f'{v:.2f}' for v in np.degrees(q[:3]))})°"
                     for b, q in zip((1, -1), solutions, strict=False)]
            self.readout.value = "<span class='ik-solutions'>" + "<br>".join(lines) + "</span>"

    def summary(self) -> str:
        x, y, phi = self.target
        head = f"ik_explorer({self.arm.name}): target ({x:.2f}, {y:.2f}, {np.degrees(phi):.0f}°)"
        if self.message:
            return f"{head}: unreachable"
        angles = "; ".join(", ".join(f"{v:.2f}" for v in np.degrees(q[:3])) for q in self.current)
        return f"{head}: θ1..θ3 [deg] = {angles}"


def ik_explorer(arm: SerialArm, target=(8.0, 8.0, 0.0), rest=None) -> IKExplorer:
    """Slide an IK target; both branches drawn; an unreachable target is said so."""
    return IKExplorer(arm, target, rest)


class StaticsExplorer(Explorer):
    """Tool force sliders; the joint loads as a bar chart and the force drawn at the tool."""

    def __init__(self, arm: SerialArm, q, force=(0.0, 10.0, 0.0), frame: str = "base"):
        self.arm, self.q = arm, joint_array(q, arm.variables)
        force = fixed_vector(force, ("fx", "fy", "fz"), "force")
        if frame not in ("base", "tool"):
            raise ValueError(f"frame must be 'base' or 'tool'; got {frame!r}")
        extent = _arm_extent(arm)
        self.view = FigureView(figsize=(8.0, 4.2), ncols=2, width_ratios=[1, 1])
        ax_arm, ax_bar = self.view.axes
        self.drawing = plotting.ArmDrawing(arm, self.q, ax_arm)
        plotting.set_limits(ax_arm, extent)
        ax_arm.set_title("arm and tool force")
        (self.arrow,) = ax_arm.plot([], [], "-", color="C3", lw=2.5, zorder=6)
        (self.arrow_head,) = ax_arm.plot([], [], ">", color="C3", ms=7, zorder=6)
        self.scale = 0.25 * extent
        labels = [f"l{i + 1}" for i in range(arm.n)]
        self.bars = ax_bar.bar(labels, np.zeros(arm.n), color="C0")
        ax_bar.axhline(0, color="k", lw=0.8)
        ax_bar.set_ylabel("drive load [N·m] (slides: [N])")
        ax_bar.set_title("joint loads")
        ax_bar.grid(True, axis="y", alpha=0.3)
        self.view.moving([*self.drawing.artists(), self.arrow, self.arrow_head, *self.bars])
        self.force_limit = _slider_limit(20.0, force)
        self.sliders = [widgets.FloatSlider(value=float(v), min=-self.force_limit,
                                            max=self.force_limit, step=0.5,
                                            description=f"f{axis} [N]")
                        for v, axis in zip(force, "xyz", strict=True)]
        self.frame = widgets.ToggleButtons(options=["base", "tool"], value=frame,
                                           description="frame")
        self.readout = widgets.HTML()
        for control in (*self.sliders, self.frame):
            control.observe(self._changed, names="value")
        self.widget = widgets.VBox([self.view.image,
                                    widgets.HBox([widgets.VBox(self.sliders),
                                                  widgets.VBox([self.frame, self.readout])])])
        self._ylim = 0.0
        self.update()

    def _changed(self, _change) -> None:
        self.update()

    def update(self) -> None:
        force = np.array([s.value for s in self.sliders])
        self.loads = self.arm.joint_loads(self.q, force, frame=self.frame.value)
        T = self.arm.fk(self.q)  # noqa: N806
        base_force = force if self.frame.value == "base" else T[:3, :3] @ force
        tip = T[:2, 3] + self.scale * base_force[:2] / self.force_limit
        self.arrow.set_data([T[0, 3], tip[0]], [T[1, 3], tip[1]])
        self.arrow_head.set_data([tip[0]], [tip[1]])
        self.arrow_head.set_marker((3, 0, np.degrees(np.arctan2(*base_force[1::-1])) - 90))
        for bar, value in zip(self.bars, self.loads, strict=True):
            bar.set_height(value)
        needed = max(1.0, float(np.abs(self.loads).max()) * 1.15)
        if needed > self._ylim or needed < self._ylim / 4:
            self._ylim = needed
            self.view.axes[1].set_ylim(-needed, needed)
            self.view.invalidate()
        self.view.render()
        self.readout.value = "<span class='joint-loads'>" + ", ".join(
            f"l{i + 1} = {v + 0.0:.3f}" for i, v in enumerate(self.loads)) + "</span>"

    def summary(self) -> str:
        force = ", ".join(f"{s.value:.1f}" for s in self.sliders)
        loads = ", ".join(f"{v + 0.0:.3f}" for v in self.loads)
        return (f"statics_explorer({self.arm.name}): force ({force}) N in the {self.frame.value} "
                f"frame; joint loads ({loads})")


def statics_explorer(arm: SerialArm, q, force=(0.0, 10.0, 0.0),
                     frame: str = "base") -> StaticsExplorer:
    """Tool force sliders; joint loads as bars and the force drawn on the arm."""
    return StaticsExplorer(arm, q, force, frame)


class Player(Explorer):
    """A Play button and a time slider over a joint trajectory Q(t); the tool leaves a trace."""

    def __init__(self, arm: SerialArm, t, Q, interval_ms: int = 50):  # noqa: N803
        self.arm, self.t, self.Q = arm, np.asarray(t, float), np.asarray(Q, float)
        if len(self.t) != len(self.Q):
            raise ValueError(f"t has {len(self.t)} samples but Q has {len(self.Q)}")
        self.tool = arm.fk(self.Q)[:, :2, 3]
        self.view = FigureView()
        ax = self.view.axes[0]
        plotting.plot_path(self.tool, ax, color="0.7", lw=1, ls="--")
        self.drawing = plotting.ArmDrawing(arm, self.Q[0], ax)
        plotting.set_limits(ax, plotting.reach(arm, self.Q))
        (self.trace,) = ax.plot([], [], "-", color=plotting.TOOL_COLOR, lw=2)
        self.title = ax.set_title("")
        self.view.moving([*self.drawing.artists(), self.trace, self.title])
        step = max(1, len(self.t) // 250)
        self.play = widgets.Play(value=0, min=0, max=len(self.t) - 1, step=step,
                                 interval=interval_ms, description="play")
        self.slider = widgets.IntSlider(value=0, min=0, max=len(self.t) - 1, step=1,
                                        description="sample", continuous_update=True)
        widgets.jslink((self.play, "value"), (self.slider, "value"))
        self.slider.observe(self._changed, names="value")
        self.readout = widgets.HTML()
        self.widget = widgets.VBox([self.view.image, widgets.HBox([self.play, self.slider]),
                                    self.readout])
        self.update()

    def _changed(self, _change) -> None:
        self.update()

    def update(self) -> None:
        i = self.slider.value
        self.drawing.update(self.Q[i])
        self.trace.set_data(self.tool[: i + 1, 0], self.tool[: i + 1, 1])
        self.title.set_text(f"t = {self.t[i]:.2f} s")
        self.view.render()
        x, y = self.tool[i] + 0.0
        joints = ", ".join(_joint_text(self.arm, k, v, degree_digits=1)
                           for k, v in enumerate(self.Q[i]))
        self.readout.value = (
            f"t = <span class='player-time'>{self.t[i]:.2f}</span> s: {joints}; tool at "
            f"<span class='player-tool'>({x:.4f}, {y:.4f})</span> {plotting.LENGTH_UNIT}")

    def summary(self) -> str:
        i = self.slider.value
        x, y = self.tool[i] + 0.0
        return (f"player({self.arm.name}): {len(self.t)} samples over {self.t[-1] - self.t[0]:g} s;"
                f" at t = {self.t[i]:.2f} s the tool is at ({x:.4f}, {y:.4f})")


def player(arm: SerialArm, t, Q, interval_ms: int = 50) -> Player:  # noqa: N803
    """Play any joint trajectory Q(t) (shape (N, n)) on the drawn arm."""
    return Player(arm, t, Q, interval_ms)
