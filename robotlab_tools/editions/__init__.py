"""The editions: offline reveal.js slides, the book, the student edition (``assets/``: their
npm lock file, templates and Sphinx configuration)."""
