"""What the browser tests and the benchmark drive: a Jupyter server and headless Chromium
(``browser``)."""
