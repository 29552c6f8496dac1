"""Tests and doctests draw without a screen. (Notebooks run in their own kernels, which keep
the inline backend: this does not reach them.)"""

import matplotlib

matplotlib.use("Agg")
