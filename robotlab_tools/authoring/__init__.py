"""Authoring: the notebooks made from their text twins and run (``execute``, ``twins``)."""
