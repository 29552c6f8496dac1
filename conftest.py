"""Tests and doctests draw without a screen. (Notebooks run in their own kernels, which keep
the inline backend: this does not reach them.)

Every test is marked with its tier, from where it lives: ``tests/unit/`` and the doctests of
``robotlab`` and ``robotlab_tools`` are ``unit``, ``tests/content/`` and the notebooks are
``content``, ``tests/system/`` is ``system``. A test that needs more than its folder's tier
says so itself (``@pytest.mark.system``), and keeps only that mark. ``python3 course.py test
--fast`` runs everything but ``system``.
"""

import matplotlib
import pytest

matplotlib.use("Agg")

TIERS = ("unit", "content", "system")


def tier_of(item) -> str:
    own = [tier for tier in TIERS if item.get_closest_marker(tier) is not None]
    if own:
        return own[-1]
    parts = item.path.parts
    if "tests" in parts:
        folder = parts[parts.index("tests") + 1]
        if folder in TIERS:
            return folder
        raise pytest.UsageError(f"{item.path}: a test file belongs in tests/unit, tests/content "
                                "or tests/system")
    return "content" if item.path.suffix == ".ipynb" else "unit"


# The test files that grade in the sandbox share its accounts (robotlab-sandbox-1..7, one set
# for the whole machine) and check what is left in them: one xdist worker runs them one after
# the other. Every other file is a group of its own, as with --dist loadfile (a notebook's
# cells must stay together in one kernel).
SANDBOX_FILES = {"test_grading.py", "test_grading_attacks.py", "test_grading_exercises.py",
                 "test_grading_sandbox.py", "test_formgrader.py"}


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    for item in items:
        item.add_marker(getattr(pytest.mark, tier_of(item)))
        group = "sandbox" if item.path.name in SANDBOX_FILES else str(item.path)
        item.add_marker(pytest.mark.xdist_group(group))
