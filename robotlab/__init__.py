"""robotlab: the library behind the course on robot kinematics and statics.

Its layers, each a folder, each using only the ones above it in this list:

- ``core``: what an arm is. Transforms, DH tables, :class:`SerialArm` (forward kinematics,
  frames, the Jacobian, symbolic and numeric from one chain), classic arms, poses, the code
  generator that compiles sympy into numeric kernels, input checks.
- ``algorithms``: what is solved for an arm, each a function of one: inverse kinematics (closed
  form and numerical), statics, trajectories, collisions, resolved-rate motion, ellipses.
- ``drawing``: the arm drawn with matplotlib, free-body diagrams, and the widgets.
- ``course``: only what the chapters need (questions, the audit of the report and its proofs,
  the report's own code, the printer of symbolic results, chapter figures, exercise helpers).
  The library never imports it.

The public names are the ones below; an arm knows its own geometry (``arm.fk(q)``,
``arm.jacobian(q)``), everything solved for it is a function that takes it:

>>> import robotlab as rl
>>> arm = rl.report_arm()
>>> arm.fk([0, 0, 0, 0, 0])[:3, 3].tolist()
[7.0, 0.0, 0.0]
>>> [round(float(v), 6) for v in rl.ik_frame3(arm, 16, 0, 0)]
[0.0, 0.0, 0.0]
"""

from .algorithms.collision import self_collisions
from .algorithms.dls import IKResult, TrackedPath, solve_ik, track_path
from .algorithms.ellipses import smallest_singular_value
from .algorithms.ik import (
    elbow_name,
    frame3_pose,
    half_angle_roots,
    ik_frame3,
    ik_tool,
    ik_tool_auto,
    planar_links,
    tool_solutions,
)
from .algorithms.statics import LinkMasses, joint_loads, static_loads, statics_symbolic
from .core.arm import SerialArm, geometric_jacobian
from .core.arms import planar_2r, planar_3r, puma560, report_arm, scara
from .core.dh import DHTable, Joint, prismatic, revolute
from .core.display import configure, tidy
from .core.errors import UnreachableError
from .core.exact import deg
from .core.poses import planar_angle, planar_error, planar_target, pose_error, wrap
from .core.transforms import link_transform, rot_x, rot_z, trans_x, trans_z, translation

__version__ = "0.2.0"

__all__ = [
    "DHTable", "IKResult", "Joint", "LinkMasses", "SerialArm", "TrackedPath", "UnreachableError",
    "configure", "deg", "elbow_name", "frame3_pose", "geometric_jacobian", "half_angle_roots",
    "ik_frame3", "ik_tool", "ik_tool_auto", "joint_loads", "link_transform", "planar_2r",
    "planar_3r", "planar_angle", "planar_error", "planar_links", "planar_target", "pose_error",
    "prismatic", "puma560", "report_arm", "revolute", "rot_x", "rot_z", "scara", "self_collisions",
    "smallest_singular_value", "solve_ik", "static_loads", "statics_symbolic", "tidy",
    "tool_solutions", "track_path", "trans_x", "trans_z", "translation", "wrap",
]

from . import _moved

__getattr__ = _moved.module_getattr
