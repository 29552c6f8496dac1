"""Grading: autograding in the sandbox, the course folder, worked solutions, the students'
validate."""
