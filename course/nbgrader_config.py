"""nbgrader configuration of the course's graded exercises (run nbgrader from this folder)."""

c = get_config()  # noqa: F821 - provided by nbgrader

c.CourseDirectory.course_id = "robotlab"
# Not copied into releases: the sources' text twins (.md, for authors; they hold the solutions
# and hidden tests), each assignment's manifest and the answers of its hashed checks
# (answers.py), besides nbgrader's defaults.
c.CourseDirectory.ignore = [".ipynb_checkpoints", "*.pyc", "__pycache__", "feedback", "*.md",
                            "assignment.toml", "answers.py"]
# Students' own Validate (course.py validate): a cell that loops forever is interrupted.
c.Execute.timeout = 10
c.Execute.interrupt_on_timeout = True
# Stubs left in the released notebooks.
c.ClearSolutions.code_stub = {"python": "# YOUR CODE HERE\nraise NotImplementedError()"}
c.ClearSolutions.text_stub = "YOUR ANSWER HERE"
# A test cell a student deleted is put back before grading (and run), not scored as missing.
c.OverwriteCells.add_missing_cells = True

# Submissions are untrusted: their cells run in a sandboxed kernel and the graded test cells
# run in the grader's own process (robotlab_tools.grading.executor, in place of nbgrader's Execute).
c.Autograde.autograde_preprocessors = [
    "robotlab_tools.grading.executor.SandboxedExecute",
    "nbgrader.preprocessors.IgnorePattern",
    # The model answer and rubric beside each written answer, for formgrader. A cell of the
    # submission that carries the notes' mark in its metadata is dropped first, so only the
    # notes put there now carry it (the student's own markdown is quoted under a label by
    # SandboxedExecute, so that it cannot pass for the notes either).
    "robotlab_tools.grading.feedback.GraderNotes",
    "nbgrader.preprocessors.LimitOutput",
    "nbgrader.preprocessors.SaveAutoGrades",
    "nbgrader.preprocessors.AssignLatePenalties",
    "nbgrader.preprocessors.CheckCellMetadata",
]
# A cell (or a check's calls into the student's code) that takes longer is interrupted, and
# costs only its own task; a notebook gets this long in all.
c.SandboxedExecute.timeout = 10
c.SandboxedExecute.notebook_timeout = 120
c.SandboxedExecute.memory_limit = 2 * 1024**3  # bytes of address space of a kernel
c.SandboxedExecute.output_limit = 100_000  # bytes of output kept per cell
# Feedback shows which checks failed and why, never the hidden tests' code nor the grader's
# notes.
c.GenerateFeedback.preprocessors = [
    "nbgrader.preprocessors.GetGrades",
    "robotlab_tools.grading.feedback.HideChecks",
    "nbconvert.preprocessors.CSSHTMLHeaderPreprocessor",
]
# Worked solutions for after the deadline: without the hidden tests (the next class's).
c.GenerateSolution.preprocessors = [
    "nbgrader.preprocessors.IncludeHeaderFooter",
    "nbgrader.preprocessors.LockCells",
    "nbgrader.preprocessors.ClearOutput",
    "nbgrader.preprocessors.ClearHiddenTests",
    "nbgrader.preprocessors.ClearMarkScheme",
    "nbgrader.preprocessors.Execute",
]
