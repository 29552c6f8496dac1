"""A serial arm: a DH table, a tool transform, and its kinematics.

Symbolic and numeric results come from one definition: the chain of link transforms of
:mod:`robotlab.transforms`. The numeric methods evaluate kernels generated from those same
symbolic matrices (:mod:`robotlab.codegen`).

>>> from robotlab import report_arm
>>> arm = report_arm()
>>> arm.fk([0, 0, 0, 0, 0])[:3, 3].tolist()
[7.0, 0.0, 0.0]
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property

import numpy as np
import sympy as sp

from . import ik, statics
from .codegen import Kernel
from .dh import DHTable
from .dls import TASK_ROWS
from .exact import simplify_kinematic
from .validation import joint_array, symbols_by_name, transform_matrix


class SerialArm:
    """An open kinematic chain described by a DH table.

    ``tool`` is the transform from the last frame to the tool frame (default: identity);
    ``base`` the transform from the world to the table's frame 0 (default: identity).
    """

    def __init__(self, dh: DHTable, tool: sp.Matrix | None = None,
                 base: sp.Matrix | None = None, name: str = "arm"):
        if not isinstance(dh, DHTable):
            raise TypeError(f"dh must be a DHTable, got {type(dh).__name__}")
        self.dh = dh
        self.tool = transform_matrix(tool, "tool")
        self.base = transform_matrix(base, "base")
        self.name = name

    @property
    def n(self) -> int:
        """Number of joints."""
        return self.dh.n

    @property
    def variables(self) -> tuple[sp.Symbol, ...]:
        """The joint symbols, e.g. (theta1, theta2, theta3, d4, theta5)."""
        return self.dh.variables

    @property
    def parameters(self) -> set[sp.Symbol]:
        """Symbolic constants (link lengths left as symbols)."""
        return self.dh.parameters | self.tool.free_symbols | self.base.free_symbols

    def subs(self, **values) -> SerialArm:
        """The same arm with symbolic lengths given values, e.g. ``arm.subs(L1=8)``."""
        mapping = symbols_by_name(self.parameters, values)
        table = self.dh.subs({k: v for k, v in mapping.items() if k in self.dh.parameters})
        return SerialArm(table, self.tool.subs(mapping), self.base.subs(mapping), self.name)

    def __reduce__(self):
        """Pickled as its definition; the numeric kernels are generated again when needed.

        >>> import pickle, robotlab as rl
        >>> arm = rl.report_arm(); _ = arm.fk([0, 0, 0, 0, 0])
        >>> pickle.loads(pickle.dumps(arm)).fk([0, 0, 0, 0, 0])[:3, 3].tolist()
        [7.0, 0.0, 0.0]
        """
        return (SerialArm, (self.dh, self.tool, self.base, self.name))

    def __repr__(self) -> str:
        return f"SerialArm({self.name!r}, {self.n} joints {self.dh.kinds}, {self.dh.convention} DH)"

    def _repr_html_(self) -> str:
        title = f"<p><b>{self.name}</b>: {self.n} joints ({self.dh.kinds})</p>"
        return title + self.dh._repr_html_()

    # --- symbolic ----------------------------------------------------------------------------
    @cached_property
    def _chain(self) -> list[sp.Matrix]:
        """World transforms of base, frames 1..n and the tool, simplified link by link
        (which keeps every intermediate expression small)."""
        frames = [self.base.applyfunc(simplify_kinematic)]
        for link in [*self.dh.link_transforms(), self.tool]:
            frames.append((frames[-1] * link).applyfunc(simplify_kinematic))
        return frames

    def frames_symbolic(self) -> list[sp.Matrix]:
        """Simplified symbolic transforms base->frame for base, frames 1..n and the tool."""
        return list(self._chain)

    def fk_symbolic(self) -> sp.Matrix:
        """The exact, simplified 0T_tool in the joint symbols.

        >>> from robotlab import report_arm
        >>> report_arm().fk_symbolic()[2, :]
        Matrix([[0, 0, 1, 0]])
        """
        return self._chain[-1]

    def jacobian_symbolic(self) -> sp.Matrix:
        """The simplified 6 x n geometric Jacobian at the tool point, rows [v; omega]."""
        return self._jacobian_of(self._chain).applyfunc(simplify_kinematic)

    def _jacobian_of(self, chain: list[sp.Matrix]) -> sp.Matrix:
        # Joint i moves about z of frame i (modified) or of frame i-1 (standard).
        axes = chain[1:-1] if self.dh.convention == "modified" else chain[:-2]
        return geometric_jacobian(axes, chain[-1], self.dh.kinds)

    # --- numeric -----------------------------------------------------------------------------
    def _kernel(self, matrices, extra: Sequence[sp.Symbol] = (), steps=()) -> Kernel:
        """A kernel of ``matrices`` in the joint variables, then the ``extra`` inputs (and
        the ``steps`` of :class:`~robotlab.codegen.Kernel`)."""
        if self.parameters:
            names = ", ".join(sorted(map(str, self.parameters)))
            raise ValueError(f"{self.name} has symbolic parameters ({names}); numeric results "
                             f"need numbers: use arm.subs({names.split(', ')[0]}=...) first")
        return Kernel(matrices, [*self.variables, *extra], steps)

    @cached_property
    def _fk_kernel(self) -> Kernel:
        return self._kernel(self._chain[-1:])

    @cached_property
    def _frames_kernel(self) -> Kernel:
        return self._kernel(self._chain)

    @cached_property
    def _jacobian_kernel(self) -> Kernel:
        return self._kernel([self._jacobian_of(self._chain)])

    def fk(self, q) -> np.ndarray:
        """Base-to-tool transform: q of shape (n,) gives (4, 4), (N, n) gives (N, 4, 4).

        Revolute values in radians, prismatic values in length units.
        """
        return self._fk_kernel(joint_array(q, self.variables))[..., 0, :, :]

    def frames(self, q) -> np.ndarray:
        """World transforms of base, frames 1..n and the tool: (n + 2, 4, 4), or batched."""
        return self._frames_kernel(joint_array(q, self.variables))

    def jacobian(self, q) -> np.ndarray:
        """Geometric Jacobian at the tool point in the base frame: (6, n), rows [v; omega]."""
        return self._jacobian_kernel(joint_array(q, self.variables))[..., 0, :, :]

    # --- inverse kinematics (robotlab.ik) -------------------------------------------------------
    @property
    def planar_links(self) -> tuple[float, float]:
        """(L1, L2) if joints 1-3 form a planar RRR chain (as in the report), else ValueError."""
        return ik.planar_links(self)

    def ik_frame3(self, x, y=None, phi=None, branch: int = 1) -> np.ndarray:
        """[theta1, theta2, theta3] putting frame 3 at (x, y) with x3 at angle phi:
        :func:`robotlab.ik.ik_frame3`."""
        return ik.ik_frame3(self, x, y, phi, branch)

    def ik_tool(self, x, y, psi, rest, branch: int = 1, *,
                check_limits: bool = True) -> np.ndarray:
        """All n joints for the tool pose (x, y, psi), the joints after frame 3 given in
        ``rest``: :func:`robotlab.ik.ik_tool`."""
        return ik.ik_tool(self, x, y, psi, rest, branch, check_limits=check_limits)

    def ik_tool_auto(self, x, y, psi, fixed=None, branch: int = 1, *,
                     check_limits: bool = True) -> np.ndarray:
        """All n joints for the tool pose (x, y, psi), the redundancy resolved by a policy:
        :func:`robotlab.ik.ik_tool_auto`."""
        return ik.ik_tool_auto(self, x, y, psi, fixed, branch, check_limits=check_limits)

    # --- statics -------------------------------------------------------------------------------
    def joint_loads(self, q, force, moment=(0, 0, 0), frame: str = "tool") -> np.ndarray:
        """Drive torques/forces (length n, or (N, n)) that hold the arm at rest while the tool
        point exerts the wrench (force, moment) on its environment, in the ``"tool"`` or
        ``"base"`` frame; equal to J(q)^T [f; n]. See :func:`robotlab.statics.joint_loads`."""
        return statics.joint_loads(self, q, force, moment, frame)

    def static_loads(self, q, force=(0, 0, 0), moment=(0, 0, 0), frame: str = "tool",
                     masses: statics.LinkMasses | None = None,
                     gravity=(0, 0, -9.81)) -> statics.StaticLoads:
        """Every frame's force and moment and every drive's load; optionally with link weights
        (``masses``) under ``gravity`` (a base-frame vector; the report has no gravity).
        See :func:`robotlab.statics.static_loads`."""
        return statics.static_loads(self, q, force, moment, frame, masses, gravity)

    def statics_symbolic(self, force=None, moment=None) -> statics.StaticLoads:
        """The recursion in symbols; default wrench f6 = (f6x, f6y, f6z), n6 = 0, tool frame.
        See :func:`robotlab.statics.statics_symbolic`."""
        return statics.statics_symbolic(self, force, moment)


def geometric_jacobian(axis_frames: Sequence[sp.Matrix], tool: sp.Matrix,
                       kinds: str) -> sp.Matrix:
    """Columns [z_i x (p_tool - p_i); z_i] (revolute, "R") or [z_i; 0] (prismatic, "P").

    ``axis_frames[i]`` is a world transform whose z axis is joint i's axis and whose origin
    lies on it; ``tool`` is the tool's world transform.
    """
    tool = tool[:3, 3]
    columns = []
    for frame, kind in zip(axis_frames, kinds, strict=True):
        z, p = frame[:3, 2], frame[:3, 3]
        if kind == "R":
            columns.append(sp.Matrix.vstack(z.cross(tool - p), z))
        else:
            columns.append(sp.Matrix.vstack(z, sp.zeros(3, 1)))
    return sp.Matrix.hstack(*columns)


def smallest_singular_value(arm: SerialArm, q, task: str = "planar") -> np.ndarray:
    """The smallest singular value of the Jacobian's task rows at q (a number, or one per
    posture of a batch): 0 at a singular configuration, growing away from one. ``task`` picks
    the rows as in :func:`robotlab.solve_ik` ("planar": x, y and the rotation about z). The
    rows mix m/rad and rad/rad, so read it as a relative measure. A 2R arm with unit links and
    its elbow square has J = [[-1, -1], [1, 0]] (x, y rows), whose sigma_min is (sqrt(5) - 1) / 2:

    >>> from robotlab import planar_2r
    >>> round(float(smallest_singular_value(planar_2r(1, 1), [0, np.pi / 2], "position")), 12)
    0.61803398875
    """
    if task not in TASK_ROWS:
        raise ValueError(f"task must be one of {sorted(TASK_ROWS)}, got {task!r}")
    rows = arm.jacobian(q)[..., TASK_ROWS[task], :]
    return np.linalg.svd(rows, compute_uv=False)[..., -1]

