"""The course's Jupyter server settings (`course.py lab` puts this folder on JUPYTER_CONFIG_PATH).

Kernel websockets without Nagle's algorithm. Tornado leaves it on unless told, and a widget
update is a burst of small websocket frames: each one after the first waited for the browser's
delayed ACK (40 ms on Linux). Measured in headless Chromium (benchmarks/run.py), a key press on
a slider of `teach` to its new picture in the page: 43-49 ms median with Nagle, 22-29 ms without;
a trivial widget (a slider setting a few bytes) 53 -> 14 ms.
"""

from jupyter_server.services.kernels.connection.channels import ZMQChannelsWebsocketConnection


class NoDelayConnection(ZMQChannelsWebsocketConnection):
    """The standard kernel websocket connection, with TCP_NODELAY set on its socket."""

    def connect(self):
        self.websocket_handler.set_nodelay(True)
        return super().connect()


c = get_config()  # noqa: F821 - provided by traitlets when it loads this file
c.ServerApp.kernel_websocket_connection_class = NoDelayConnection
