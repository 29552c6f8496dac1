"""robotlab's layers as its __init__ states them: core, then algorithms, then drawing, then the
course's wing; each module imports only from its own layer and the ones before it, the library
never from the course's wing, and no module's imports lead back to it. Read from the source
(ast), not from what happens to be imported."""

from __future__ import annotations

import ast
import warnings
from pathlib import Path

import pytest

import robotlab as rl
from robotlab_tools import ROOT

PACKAGE = ROOT / "robotlab"
ORDER = ("core", "algorithms", "drawing", "course")


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imported_modules(path: Path) -> set[str]:
    """The robotlab modules a file imports (``from . import x`` counted as module x)."""
    here = module_name(path).split(".")
    package = here if path.name == "__init__.py" else here[:-1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join([*package[:len(package) - node.level + 1], *filter(None, [base])])
            found.add(base)
            found |= {f"{base}.{alias.name}" for alias in node.names}
    modules = {m.removesuffix(".__init__") for m in map(module_name, PACKAGE.rglob("*.py"))}
    return {name for name in found if name in modules and name != module_name(path)}


LIBRARY = sorted(p for p in PACKAGE.rglob("*.py") if p.relative_to(PACKAGE).parts[0] in ORDER)


def layer(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in ORDER else None


@pytest.mark.parametrize("path", LIBRARY, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_a_module_imports_only_its_own_layer_and_the_ones_before_it(path):
    mine = ORDER.index(layer(module_name(path)))
    upward = sorted(m for m in imported_modules(path)
                    if layer(m) is not None and ORDER.index(layer(m)) > mine)
    assert not upward, f"{module_name(path)} ({ORDER[mine]}) imports {upward}"


def test_no_module_leads_back_to_itself():
    graph = {module_name(p): imported_modules(p) for p in LIBRARY}

    def reaches(start, goal, seen):
        for nxt in graph.get(start, ()):
            if nxt == goal or (nxt not in seen and reaches(nxt, goal, seen | {nxt})):
                return True
        return False

    circles = [m for m in graph if reaches(m, m, {m})]
    assert not circles, f"import circles through {circles}"


def test_the_public_names_are_listed_once_and_each_has_one_home():
    assert len(rl.__all__) == len(set(rl.__all__))
    for name in rl.__all__:
        home = getattr(rl, name).__module__
        assert layer(home) in ("core", "algorithms"), f"rl.{name} lives in {home}"


def test_the_old_names_still_work_and_say_where_they_moved():
    arm = rl.report_arm()
    with pytest.warns(DeprecationWarning, match=r"robotlab.drawing.widgets"):
        from robotlab import widgets
    assert widgets.__name__ == "robotlab.drawing.widgets"
    with pytest.warns(DeprecationWarning, match=r"robotlab.ik_frame3\(arm, \.\.\.\)"):
        old = arm.ik_frame3(10.0, 3.0, 0.2)
    assert old.tolist() == rl.ik_frame3(arm, 10.0, 3.0, 0.2).tolist()
    with pytest.warns(DeprecationWarning, match=r"robotlab.joint_loads\(arm, \.\.\.\)"):
        loads = arm.joint_loads([0, 0, 0, 1, 0], [0, -1, 0])
    assert loads.tolist() == rl.joint_loads(arm, [0, 0, 0, 1, 0], [0, -1, 0]).tolist()
    with pytest.warns(DeprecationWarning, match=r"robotlab.planar_links\(arm\)"):
        assert arm.planar_links == rl.planar_links(arm)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the new names warn of nothing
        rl.ik_tool_auto(arm, 10.0, 3.0, 0.2)
