"""Content tier: the chapters and assignments (twins, questions, audit, exercises)."""
