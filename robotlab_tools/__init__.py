"""robotlab_tools: the authors', instructors' and testers' tools, one folder a capability.

- ``authoring``: notebooks from their text twins (``execute``, ``twins``), every chapter and
  assignment checked against its manifest (``units``), new ones made whole (``scaffold``);
- ``editions``: the slides, the book and the student edition (``slides``, ``book``, ``student``;
  their npm lock file, templates and Sphinx configuration in ``editions/assets/``);
- ``grading``: autograding in the sandbox (``autograde``, with ``executor``, ``kernel``,
  ``kernel_side``, ``remote``, ``sandbox`` doing the untrusted part and ``feedback`` what
  students see), the course folder, worked solutions and the students' ``validate``;
- ``hub``: the class hub (``server``), its private submissions (``exchange``) and the real hub
  of its test and benchmark (``harness``);
- ``report``: the report's MATLAB listings (``report/listings/``) run in GNU Octave (``octave``);
- ``testing``: the Jupyter server plus headless Chromium of the browser tests (``browser``).
"""

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent  # the repository (or the student edition)
