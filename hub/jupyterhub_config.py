"""JupyterHub configuration of the course's class hub (started by ``python3 course.py hub``).

One server, local accounts: students log in with their account's password (PAM), each gets a
JupyterLab of their own (the course's Python, started as them) on their own copy of the chapters
(``~/robotlab-course``, synced at every spawn without touching their edits), with the
Assignments tab of nbgrader's exchange and the course's server settings (jupyter-config/:
TCP_NODELAY); the instructor (an admin of the hub) owns the course and the exchange. Idle
servers are stopped by jupyterhub-idle-culler. robotlab_tools.hub.server sets the environment
variables read here.
"""

import os
import sys
from pathlib import Path

from robotlab_tools.hub.server import CHAPTERS, python_env

c = get_config()  # noqa: F821 - provided by traitlets when it loads this file

ROOT = Path(__file__).resolve().parent.parent

BIN = ROOT / ".venv" / "bin"
STATE = Path(os.environ.get("ROBOTLAB_HUB_STATE", ROOT / "hub" / "state"))
INSTRUCTOR = os.environ.get("ROBOTLAB_HUB_INSTRUCTOR", "instructor")
GROUP = os.environ.get("ROBOTLAB_HUB_GROUP", "robotlab-students")

c.JupyterHub.ip = os.environ.get("ROBOTLAB_HUB_IP", "0.0.0.0")
c.JupyterHub.port = int(os.environ.get("ROBOTLAB_HUB_PORT", "8000"))
c.JupyterHub.hub_ip = "127.0.0.1"
c.JupyterHub.hub_port = int(os.environ.get("ROBOTLAB_HUB_API_PORT", "8081"))
c.ConfigurableHTTPProxy.api_url = (
    f"http://127.0.0.1:{os.environ.get('ROBOTLAB_HUB_PROXY_API_PORT', '8001')}")
c.JupyterHub.db_url = f"sqlite:///{STATE / 'hub' / 'jupyterhub.sqlite'}"
c.JupyterHub.cookie_secret_file = str(STATE / "hub" / "jupyterhub_cookie_secret")
c.JupyterHub.pid_file = str(STATE / "hub" / "jupyterhub.pid")
c.ConfigurableHTTPProxy.command = [str(ROOT / "hub" / "node_modules" / ".bin" /
                                       "configurable-http-proxy")]
c.ConfigurableHTTPProxy.pid_file = str(STATE / "hub" / "jupyterhub-proxy.pid")

# Who may log in: the students' group and the instructor, with their local passwords (PAM).
c.JupyterHub.authenticator_class = "pam"
c.Authenticator.allowed_users = {INSTRUCTOR}
c.LocalAuthenticator.allowed_groups = {GROUP}
c.Authenticator.admin_users = {INSTRUCTOR}

# Each user's server: the course's JupyterLab, started as that user by the local spawner.
c.JupyterHub.spawner_class = "localprocess"
c.Spawner.cmd = [str(BIN / "jupyterhub-singleuser")]
c.Spawner.notebook_dir = f"~/{CHAPTERS}"
c.Spawner.default_url = "/lab/tree/00-start-here.ipynb"
c.Spawner.start_timeout = 300  # a whole class logging in at once (70 s for 30 on 2 cores)
c.Spawner.http_timeout = 300
c.JupyterHub.concurrent_spawn_limit = 100


async def before_spawn(spawner):
    """Sync the chapters into the user's ~/robotlab-course (as that user, never as root: a student's
    folder may hold symlinks), and give the server the settings of its role."""
    import asyncio

    role = "instructor" if spawner.user.name == INSTRUCTOR else "student"
    shared = [f"{key}={value}" for key, value in python_env().items()]
    sync = await asyncio.create_subprocess_exec(
        "runuser", "-u", spawner.user.name, "--", "env", *shared, sys.executable,
        "-m", "robotlab_tools.hub.server", "sync-chapters",
        stdout=asyncio.subprocess.PIPE, stderr=asyncio.subprocess.STDOUT, cwd="/")
    out, _ = await sync.communicate()
    if sync.returncode:
        raise RuntimeError(f"could not copy the chapters for {spawner.user.name}: {out[-500:]}")
    spawner.environment.update({
        # the role's settings (exchange, UI), then the course's own (jupyter-config/)
        "JUPYTER_CONFIG_PATH": os.pathsep.join([str(STATE / f"{role}-config"),
                                                str(ROOT / "jupyter-config")]),
        "JUPYTER_PLATFORM_DIRS": "1",
        "PATH": f"{BIN}{os.pathsep}/usr/local/bin:/usr/bin:/bin",
        **python_env(),
    })


c.Spawner.pre_spawn_hook = before_spawn

# Servers idle for an hour are stopped (their files stay; the next login starts them again).
c.JupyterHub.services = [{
    "name": "idle-culler",
    "command": [sys.executable, "-m", "jupyterhub_idle_culler",
                f"--timeout={os.environ.get('ROBOTLAB_HUB_CULL_TIMEOUT', '3600')}"],
}]
c.JupyterHub.load_roles = [{
    "name": "idle-culler", "services": ["idle-culler"],
    "scopes": ["list:users", "read:users:activity", "read:servers", "delete:servers"],
}]

# Scripts of the instructor (and the tests) may drive the hub with this token: admin rights.
if os.environ.get("ROBOTLAB_HUB_API_TOKEN"):
    c.JupyterHub.services.append({"name": "robotlab-scripts",
                                  "api_token": os.environ["ROBOTLAB_HUB_API_TOKEN"]})
    c.JupyterHub.load_roles.append({"name": "robotlab-scripts", "services": ["robotlab-scripts"],
                                    "scopes": ["admin:users", "admin:servers", "tokens",
                                               "access:servers"]})
