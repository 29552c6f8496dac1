"""course.py on a fresh machine: the README's first command, ``python3 course.py lab``, starts
JupyterLab on notebooks/ (as root too, as in a container) with the course's server settings and
serves the chapter notebooks; a Python that cannot make a venv gets told what to install."""

from __future__ import annotations

import importlib.util
import json
import os
import signal
import subprocess
import sys
import urllib.request

import pytest

from robotlab_tools import ROOT
from robotlab_tools.testing.browser import free_port, wait_until_serving

TOKEN = "robotlab-course-command-test"


def get_json(url: str):
    with urllib.request.urlopen(url, timeout=2) as response:
        return json.load(response)


def test_course_lab_serves_the_notebooks():
    port = free_port()
    server = subprocess.Popen(
        [sys.executable, str(ROOT / "course.py"), "lab", "--no-browser", "--ip=127.0.0.1",
         f"--port={port}", f"--IdentityProvider.token={TOKEN}"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
        start_new_session=True)  # course.py runs jupyter as a child: stop the whole group
    url = f"http://127.0.0.1:{port}/api"
    try:
        wait_until_serving(f"{url}/status?token={TOKEN}", server)
        served = {item["name"] for item in get_json(f"{url}/contents?token={TOKEN}")["content"]}
        on_disk = {p.name for p in (ROOT / "notebooks").glob("*.ipynb")}
        assert on_disk and on_disk <= served
        lab_page = urllib.request.urlopen(f"http://127.0.0.1:{port}/lab?token={TOKEN}",
                                          timeout=5).read().decode()
        assert "JupyterLab" in lab_page
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(timeout=30)


def test_course_lab_uses_the_course_server_settings():
    result = subprocess.run([sys.executable, str(ROOT / "course.py"), "lab", "--show-config"],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    # jupyter-config/jupyter_server_config.py: kernel websockets without Nagle's delay
    assert "kernel_websocket_connection_class = <class 'NoDelayConnection'>" in result.stdout


def test_a_python_without_ensurepip_gets_told_what_to_install(tmp_path, monkeypatch):
    """Debian's python3 without python3-venv cannot make a venv with pip: say so, and leave no
    half-made .venv behind (the next run would take it for a working one)."""
    spec = importlib.util.spec_from_file_location("course_script", ROOT / "course.py")
    course = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(course)
    monkeypatch.setattr(course, "VENV", tmp_path / ".venv")

    def no_ensurepip(path, with_pip):
        (path / "bin").mkdir(parents=True)  # what venv leaves when ensurepip fails
        raise subprocess.CalledProcessError(1, ["python", "-m", "ensurepip"])

    monkeypatch.setattr(course.venv, "create", no_ensurepip)
    with pytest.raises(SystemExit, match="sudo apt install python3-venv"):
        course.create_venv()
    assert not (tmp_path / ".venv").exists()
