"""The course's Jupyter server settings (`course.py lab` puts this folder on JUPYTER_CONFIG_PATH).

Kernel websockets without Nagle's algorithm. Tornado leaves it on unless told, and a widget
update is a burst of small websocket frames: each one after the first waited for the browser's
delayed ACK (40 ms on Linux). Measured in headless Chromium (benchmarks/run.py), a key press on
a slider of `teach` to its new picture in the page: 43-49 ms median with Nagle, 22-29 ms without;
a trivial widget (a slider setting a few bytes) 53 -> 14 ms.

The live slideshow (jupyterlab-rise, its own page built on JupyterLab 4.3) loads only the widget
manager of Lab's extensions: the others in the environment (Notebook 7's, nbgrader's, jupytext's)
are built for Lab 4.6, fail to load there and fill its console with errors. And Lab's settings
start from lab-settings/overrides.json: RISE's reveal.js theme "white", whose fonts are bundled
(the default, "simple", fetches its fonts from Google at every slideshow), and slides taller than
the screen scroll instead of being cut.
"""

from pathlib import Path

from jupyter_core.paths import jupyter_path
from jupyter_server.services.kernels.connection.channels import ZMQChannelsWebsocketConnection


class NoDelayConnection(ZMQChannelsWebsocketConnection):
    """The standard kernel websocket connection, with TCP_NODELAY set on its socket."""

    def connect(self):
        self.websocket_handler.set_nodelay(True)
        return super().connect()


c = get_config()  # noqa: F821 - provided by traitlets when it loads this file
c.ServerApp.kernel_websocket_connection_class = NoDelayConnection
# A labextensions folder lists the extensions in it and in its @scope/ folders: @jupyter-widgets/
# holds exactly the widget manager (its files are served by Lab, as for Lab itself).
c.RiseApp.labextensions_path = [f"{path}/@jupyter-widgets"
                                for path in jupyter_path("labextensions")]
c.LabApp.app_settings_dir = str(Path(__file__).parent / "lab-settings")
