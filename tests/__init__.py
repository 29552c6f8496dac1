"""The tests, in three tiers (unit, content, system): see conftest.py at the repository's root."""
