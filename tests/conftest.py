"""Shared test settings: hypothesis without deadlines (the first call compiles a kernel);
under CI (CI=true) with a fixed seed, so a landing is judged on the same examples every time,
while developers' runs keep exploring new ones."""

import os

import pytest
from hypothesis import settings

settings.register_profile("robotlab", deadline=None, max_examples=60,
                          derandomize=bool(os.environ.get("CI")), print_blob=True)
settings.load_profile("robotlab")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Keep each phase's report on the test item (the browser tests name failed screenshots)."""
    outcome = yield
    report = outcome.get_result()
    setattr(item, f"rep_{report.when}", report)
