"""The class hub: JupyterHub for a class (``server``), private submissions (``exchange``), the
real hub of its test and benchmark (``harness``)."""
