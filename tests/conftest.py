"""Shared test settings: no GUI backend; hypothesis without deadlines (first calls compile)."""

import matplotlib
from hypothesis import settings

matplotlib.use("Agg")

settings.register_profile("robotlab", deadline=None, max_examples=60)
settings.load_profile("robotlab")
