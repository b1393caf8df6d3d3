"""Helpers of the viewer's tests: a free port, waiting, screenshots' pixel statistics."""

from __future__ import annotations

import socket
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np

SHOTS = Path(__file__).resolve().parents[2] / "docs" / "img"


def free_port() -> int:
    """A TCP port free on 127.0.0.1 right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_for(
    condition: Callable[[], bool], timeout: float = 180.0, what: str = "", page: Any = None
) -> None:
    """Poll ``condition`` until it holds; fail after ``timeout`` [s]. With ``page``, wait through
    Playwright (``page.wait_for_timeout``): its sync API delivers a page's events (websocket
    frames) only while a Playwright call runs, so a plain sleep would never see later frames."""
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            raise AssertionError(f"timed out waiting for {what}")
        if page is None:
            time.sleep(0.2)
        else:
            page.wait_for_timeout(200)


def non_blank(path: Path) -> tuple[float, float]:
    """(standard deviation of the grey levels [0-255], share of pixels off the background
    colour) of a screenshot."""
    from PIL import Image

    grey = np.asarray(Image.open(path).convert("L"), dtype=float)
    background = np.median(grey)
    return float(grey.std()), float(np.mean(np.abs(grey - background) > 24))


def decode_frame(frame: bytes) -> list[dict]:
    """The messages of one websocket frame viser sent (two 8-byte sizes, zstd-compressed
    msgpack, then raw buffers), as dicts with their ``type``."""
    import msgspec
    import zstandard

    size = int.from_bytes(frame[:8], "little")
    compressed = int.from_bytes(frame[8:16], "little")
    inner = zstandard.ZstdDecompressor().decompress(frame[16 : 16 + compressed], size)
    return list(msgspec.msgpack.decode(inner)["messages"])


def scene_messages(frames: list[bytes]) -> list[dict]:
    """Every message of ``frames``, in order."""
    return [m for f in frames for m in decode_frame(f)]


def scene_nodes(frames: list[bytes]) -> dict[str, dict]:
    """The scene the browser holds after ``frames``: node name -> ``{type, position, wxyz}``
    (nodes added, moved, turned and removed in order)."""
    nodes: dict[str, dict] = {}
    for _ in scenes(frames, nodes):
        pass
    return nodes


def scenes(frames: list[bytes], nodes: dict[str, dict] | None = None) -> Iterator[dict]:
    """The scene the browser holds after each of ``frames`` in turn (one dict, updated in
    place: see `scene_nodes`)."""
    nodes = {} if nodes is None else nodes
    for frame in frames:
        for m in decode_frame(frame):
            kind, name = m.get("type", ""), m.get("name")
            if name is None:
                continue
            if kind == "RemoveSceneNodeMessage":
                nodes.pop(name, None)
            elif kind == "SetPositionMessage" and name in nodes:
                nodes[name]["position"] = m["position"]
            elif kind == "SetOrientationMessage" and name in nodes:
                nodes[name]["wxyz"] = m["wxyz"]
            elif kind.endswith("Message") and "props" in m:
                nodes[name] = {"type": kind, "position": [0.0, 0.0, 0.0], "wxyz": [1.0, 0, 0, 0]}
        yield nodes


def footprints_in(nodes: dict[str, dict]) -> list[tuple[float, float, float]]:
    """(x, y, yaw) of the footprint boxes ``/plan/footprints/J``, by J."""
    found = {}
    for name, node in nodes.items():
        tail = name.removeprefix("/plan/footprints/")
        if tail != name and tail.isdigit():
            w, _, _, z = node["wxyz"]
            x, y, _ = node["position"]
            found[int(tail)] = (x, y, 2 * float(np.arctan2(z, w)))
    return [found[j] for j in sorted(found)]


def settled_screenshot(page, path: Path, *, tries: int = 10) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """Screenshot ``page`` to ``path`` once the scene has faded in (the grey levels' spread
    stops growing), the software-WebGL notice closed; returns `non_blank` of it."""
    close = page.locator(".mantine-Notification-closeButton")
    if close.count():
        close.first.click()
    last = (-1.0, 0.0)
    for _ in range(tries):
        page.wait_for_timeout(1500)
        page.screenshot(path=str(path))
        stats = non_blank(path)
        if stats[0] < last[0] + 0.5:
            return stats
        last = stats
    return last
