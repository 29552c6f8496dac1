"""Shared test settings: hypothesis without deadlines (the first call compiles a kernel)."""

import pytest
from hypothesis import settings

settings.register_profile("robotlab", deadline=None, max_examples=60)
settings.load_profile("robotlab")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Keep each phase's report on the test item (the browser tests name failed screenshots)."""
    outcome = yield
    report = outcome.get_result()
    setattr(item, f"rep_{report.when}", report)
