"""The viser server of the viewer, bound where the user asked, with the scene's basics."""

from __future__ import annotations

import contextlib
import os
import socket
from collections.abc import Iterator

import viser

from locoman.errors import InvalidInput


def start_server(host: str, port: int) -> viser.ViserServer:
    """A viser server on ``host``:``port`` (0: a free port), z up, a ground grid, the camera
    behind the robot's start looking ahead.

    Raises:
        InvalidInput: the port is taken or the host cannot be bound.
    """
    if port != 0:
        _check_free(host, port)
    with _quiet():  # viser prints its own banner on stdout, where our lines go
        server = viser.ViserServer(host=host, port=port, verbose=False)
    server.scene.set_up_direction("+z")
    server.scene.add_grid("/grid", width=8.0, height=8.0, position=(1.5, 0.0, 0.0))
    server.initial_camera.position = (-1.6, -2.6, 1.9)
    server.initial_camera.look_at = (1.2, 0.0, 0.5)
    return server


def stop_server(server: viser.ViserServer) -> None:
    """Stop ``server`` and its threads (without viser's goodbye on stdout)."""
    with _quiet():
        server.stop()


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    with open(os.devnull, "w") as sink, contextlib.redirect_stdout(sink):
        yield


def url(server: viser.ViserServer) -> str:
    """``http://HOST:PORT`` of the server."""
    return f"http://{server.get_host()}:{server.get_port()}"


def _check_free(host: str, port: int) -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        try:
            s.bind((host, port))
        except OSError as e:
            raise InvalidInput(
                f"cannot serve on {host}:{port} ({e.strerror}): give a free --port (1-65535, "
                "0 for any free port) and a local --host"
            ) from None
