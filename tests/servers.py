"""Helpers of the tests that start a Jupyter server: a free port, and waiting until it answers."""

from __future__ import annotations

import socket
import subprocess
import time
import urllib.request


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_until_serving(url: str, server: subprocess.Popen, timeout: float = 90) -> None:
    """Poll ``url`` until it answers; fail if the server exits or ``timeout`` seconds pass."""
    deadline = time.monotonic() + timeout
    while True:
        if server.poll() is not None:
            errors = server.stderr.read()[-2000:] if server.stderr else ""
            raise AssertionError(f"the server exited with status {server.returncode}\n{errors}")
        try:
            urllib.request.urlopen(url, timeout=1)
            return
        except OSError:
            if time.monotonic() > deadline:
                raise AssertionError(f"no answer from {url} within {timeout:.0f} s") from None
            time.sleep(0.3)
