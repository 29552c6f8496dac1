"""Tests and doctests draw without a screen. (Notebooks run in their own kernels, which keep
the inline backend: this does not reach them.)"""

import matplotlib
import pytest

matplotlib.use("Agg")


# The test files that grade in the sandbox share its accounts (robotlab-sandbox-1..7, one set
# for the whole machine) and check what is left in them: one xdist worker runs them one after
# the other. Every other file is a group of its own, as with --dist loadfile (a notebook's
# cells must stay together in one kernel).
SANDBOX_FILES = {"test_grading.py", "test_grading_attacks.py", "test_grading_exercises.py",
                 "test_grading_sandbox.py", "test_formgrader.py"}


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    for item in items:
        group = "sandbox" if item.path.name in SANDBOX_FILES else str(item.path)
        item.add_marker(pytest.mark.xdist_group(group))
