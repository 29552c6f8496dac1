"""Shared test settings: hypothesis without deadlines (the first call compiles a kernel)."""

from hypothesis import settings

settings.register_profile("robotlab", deadline=None, max_examples=60)
settings.load_profile("robotlab")
