"""System tier: a real browser, the grading sandbox, the hub, the editions, Octave."""
