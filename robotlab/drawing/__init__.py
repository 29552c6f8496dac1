"""The arm drawn with matplotlib (``plotting``), free-body diagrams (``freebody``) and the
widgets that move it (``widgets``). Uses ``robotlab.core`` and ``robotlab.algorithms``."""
