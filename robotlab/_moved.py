"""The names of robotlab 0.1, kept working for lecturers' and graders' scripts, each with a
DeprecationWarning that says where the name lives now. To be removed in robotlab 0.3.

- Modules moved into the layers: ``from robotlab import widgets`` and ``import robotlab.ik``
  still work, and give the module at its new home (``robotlab.drawing.widgets``, ...).
- The arm's solving methods became functions of an arm: ``arm.ik_frame3(x, y, phi)`` still
  works and calls ``robotlab.ik_frame3(arm, x, y, phi)``; ``arm.planar_links`` calls
  ``robotlab.planar_links(arm)``.

>>> import warnings, robotlab as rl
>>> with warnings.catch_warnings(record=True) as caught:
...     warnings.simplefilter("always")
...     q = rl.report_arm().ik_frame3(16, 0, 0)
>>> print(caught[0].message)
arm.ik_frame3(...) is robotlab.ik_frame3(arm, ...) since robotlab 0.2
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import warnings

from .algorithms import ik, statics
from .core.arm import SerialArm

LAYERS = {
    "core": ("transforms", "dh", "arm", "arms", "codegen", "poses", "validation", "errors",
             "exact", "display"),
    "algorithms": ("ik", "dls", "statics", "trajectory", "collision", "resolved_rate",
                   "ellipses"),
    "drawing": ("plotting", "widgets", "freebody"),
    "course": ("notebook", "printing", "quiz", "questions", "errata", "errata_proofs",
               "report_code", "report_figures", "schematic", "ik_figures", "path_figures",
               "exercises"),
}
MODULES = {f"robotlab.{name}": f"robotlab.{layer}.{name}"
           for layer, names in LAYERS.items() for name in names}


def _warn(old: str, new: str) -> None:
    warnings.warn(f"{old} is {new} since robotlab 0.2", DeprecationWarning, stacklevel=3)


class _MovedModules(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """``import robotlab.ik`` gives ``robotlab.algorithms.ik`` (one module, two names)."""

    def find_spec(self, name, path=None, target=None):
        if name not in MODULES:
            return None
        return importlib.util.spec_from_loader(name, self)

    def create_module(self, spec):
        _warn(spec.name, MODULES[spec.name])
        return importlib.import_module(MODULES[spec.name])

    def exec_module(self, module) -> None:
        """The module at its new home has run already."""


def module_getattr(name: str):
    """``robotlab.widgets`` (an attribute, as in ``rl.ik.tool_solutions``) at its new home."""
    if f"robotlab.{name}" in MODULES:
        _warn(f"robotlab.{name}", MODULES[f"robotlab.{name}"])
        return importlib.import_module(MODULES[f"robotlab.{name}"])
    raise AttributeError(f"module 'robotlab' has no attribute {name!r}")


def _moved_method(name: str, function):
    def method(arm, *args, **kwargs):
        _warn(f"arm.{name}(...)", f"robotlab.{name}(arm, ...)")
        return function(arm, *args, **kwargs)
    method.__name__ = method.__qualname__ = name
    method.__doc__ = f"Deprecated: ``robotlab.{name}(arm, ...)``."
    return method


def _planar_links(arm):
    _warn("arm.planar_links", "robotlab.planar_links(arm)")
    return ik.planar_links(arm)


for _name, _function in {"ik_frame3": ik.ik_frame3, "ik_tool": ik.ik_tool,
                         "ik_tool_auto": ik.ik_tool_auto, "joint_loads": statics.joint_loads,
                         "static_loads": statics.static_loads,
                         "statics_symbolic": statics.statics_symbolic}.items():
    setattr(SerialArm, _name, _moved_method(_name, _function))
SerialArm.planar_links = property(_planar_links, doc="Deprecated: robotlab.planar_links(arm).")

if not any(isinstance(finder, _MovedModules) for finder in sys.meta_path):
    sys.meta_path.append(_MovedModules())
