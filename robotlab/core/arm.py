"""A serial arm: a DH table, a tool transform, and its kinematics.

Symbolic and numeric results come from one definition: the chain of link transforms of
:mod:`robotlab.core.transforms`. The numeric methods evaluate kernels generated from those same
symbolic matrices (:mod:`robotlab.core.codegen`).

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

from .codegen import Kernel
from .dh import DHTable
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
        the ``steps`` of :class:`~robotlab.core.codegen.Kernel`)."""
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
