"""nbgrader's submit, with the submission readable by its author and the instructor only (the
hub's students' servers use it: robotlab_tools.hub.server writes their nbgrader_config.py).

nbgrader's own submit leaves each submission in the inbound as a folder anyone may write to
and files anyone may read, hidden only by a random name. Here the folder is 0750 and its
files 0640, in the instructor's group (the inbound's set-group-id bit gives new files that
group): the instructor reads them, no other student can, even knowing the name.
"""

import os
import tempfile

from nbgrader.exchange.default.submit import ExchangeSubmit


class PrivateSubmit(ExchangeSubmit):
    """``nbgrader submit`` whose submission only its author and the instructor's group read."""

    def copy_files(self):
        super().copy_files()
        submission = os.path.join(self.inbound_path, self.assignment_filename)
        group = os.stat(self.inbound_path).st_gid
        for folder, _, files in os.walk(submission):
            os.chmod(folder, 0o750)
            for name in files:
                path = os.path.join(folder, name)
                if os.stat(path).st_gid != group:
                    self.regroup(path)
                os.chmod(path, 0o640)

    def regroup(self, path: str) -> None:
        """Give ``path`` the inbound's group. Files nbgrader writes after copying the folder
        (timestamp, secret) miss it: the copy took the set-group-id bit off the folder, and
        a student may not chgrp to a group they are not in. A file made in the inbound itself
        gets the group; it then replaces the original."""
        fd, temporary = tempfile.mkstemp(dir=self.inbound_path, prefix=".")
        with os.fdopen(fd, "wb") as copy, open(path, "rb") as original:
            copy.write(original.read())
        os.replace(temporary, path)
