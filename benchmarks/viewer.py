"""Benchmark of ``locoman view`` in headless Chromium (Debian's ``chromium``, Playwright).

1. Edit -> footprints sent: the ``target x`` field gets a new value ``--edits`` times with
   frozen replanning. (a) From a websocket client speaking viser's protocol, as the page does:
   from sending the field's update to receiving the frame carrying the new footprint boxes.
   (b) In headless Chromium: typed, Enter, to that frame as received by the browser
   (Playwright's event: an upper bound, it includes Playwright's relay and the page's own
   software-WebGL rendering, which on a loaded 2-core machine delays the key press itself).
   Beside them, the planner's time and the server's whole callback (replan, scene and panel).
2. Walk while replanning: Walk with the ball moved every ``--move-every`` seconds of simulated
   time during the walk (`MOVING`), the browser connected and drawing. The real-time factor is
   simulated time over the wall time of the run's thread: each `WalkFrame` carries its
   simulated time and the thread's clock when made; the factor of each second of simulated
   time is interpolated from them, and the median and minimum over the run are reported.
   Pacing off (speed inf: how fast the loop runs while replanning and drawing; >= 1.0 means
   it can play at real time), then paced at 1.0x (the factor it then plays at). Beside them,
   the same run without the viewer (``locoman run ball --sim kinematic --replan frozen --move
   0 0.1 --move-at 1``: its ``real_time_factor``, simulated over the loop's wall time), measured
   just before: the load on a shared machine moves both alike, their ratio is the viewer's cost.

Prints a table and writes JSON (medians; the machine's load from ``uptime``).
Usage: ``python benchmarks/viewer.py [--edits N] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from locoman.robots import Robot
from locoman.viewer.live import LiveViewer
from locoman.viewer.server import start_server, stop_server, url
from locoman.viewer.session import PlanSession

CHROMIUM = "/usr/bin/chromium"
MOVING = 4.0  # [s] of simulated time during which the ball moves (the walk; then the reach)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--edits", type=int, default=40, help="edits timed by the client (40)")
    parser.add_argument(
        "--browser-edits", type=int, default=10, help="edits timed in Chromium (10)"
    )
    parser.add_argument(
        "--move-every", type=float, default=1.0, help="[s] simulated, between ball moves (1.0)"
    )
    parser.add_argument("--json", metavar="FILE", help="write the measurements as JSON")
    args = parser.parse_args(argv)
    from playwright.sync_api import sync_playwright

    result: dict[str, Any] = {"load_before": os.getloadavg(), "uptime": _uptime()}
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    lines: list[str] = []
    server = start_server("127.0.0.1", port)
    viewer = LiveViewer(server, PlanSession(Robot(), "ball", strategy="frozen"), out=lines.append)
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM)
            page = browser.new_page(viewport={"width": 640, "height": 480})
            arrivals: list[tuple[float, bytes]] = []

            def listen(ws: Any) -> None:
                ws.on("framereceived", lambda f: arrivals.append((time.perf_counter(), f)))

            page.on("websocket", listen)
            result["edit_websocket"] = _socket_edits(viewer, args.edits)
            print(f"websocket client: {result['edit_websocket']['median_ms']:.1f} ms median")
            page.set_default_timeout(180_000)
            page.goto(url(server))
            page.get_by_text("Connected").wait_for()
            page.wait_for_timeout(2000)
            result["walk"] = {}
            result["run_alone"] = _run_alone()
            print(f"the run alone: {result['run_alone']['real_time_factor']:.2f}x")
            for name, speed in (("pacing off", float("inf")), ("paced 1.0x", 1.0)):
                result["walk"][name] = w = _walk(page, viewer, speed=speed, every=args.move_every)
                print(f"walk {name}: {w['median_factor']:.2f}x median ({w['min_factor']:.2f} min)")
            result["edit"] = _edits(page, viewer, arrivals, args.browser_edits)
            browser.close()
    finally:
        viewer.close()
        stop_server(server)
    result["load_after"] = os.getloadavg()
    print(format_table(result))
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
    return 0


def _edits(page: Any, viewer: LiveViewer, arrivals: list, edits: int) -> dict[str, Any]:
    """Time ``edits`` typed targets from the key press to the footprints' frame."""
    field = page.get_by_label("target x")
    browser_ms, server_ms, planner_ms = [], [], []
    original = viewer.set_target

    def timed(position: Any) -> Any:
        t0 = time.perf_counter()
        event = original(position)
        server_ms.append((time.perf_counter() - t0) * 1000)
        return event

    viewer.set_target = timed  # type: ignore[method-assign]
    try:
        for i in range(edits):
            x = _edit_value(i)
            field.fill(f"{x}")
            before = len(arrivals)
            t0 = time.perf_counter()
            field.press("Enter")
            while not _footprints_after(arrivals, before):
                page.wait_for_timeout(1)
            browser_ms.append((_footprints_after(arrivals, before) - t0) * 1000)
            if viewer.last_event is not None:
                planner_ms.append(viewer.last_event.ms)
    finally:
        viewer.set_target = original  # type: ignore[method-assign]
    return {
        "edits": edits,
        "browser_median_ms": statistics.median(browser_ms),
        "browser_max_ms": max(browser_ms),
        "server_median_ms": statistics.median(server_ms),
        "planner_median_ms": statistics.median(planner_ms),
        "browser_ms": browser_ms,
    }


def _socket_edits(viewer: LiveViewer, edits: int) -> dict[str, Any]:
    """Time ``edits`` updates of ``target x`` sent by a websocket client, as the page sends
    them, to the frame with the new footprints."""
    import threading

    import msgspec
    import viser
    from websockets.sync.client import connect

    ws_url = url(viewer.server).replace("http", "ws", 1)
    field = viewer.controls.fields[0]
    uuid = field._impl.uuid  # viser's id of the field, which the page sends back
    arrivals: list[tuple[float, bytes]] = []
    with connect(ws_url, subprotocols=[f"viser-v{viser.__version__}"]) as ws:  # type: ignore[list-item]

        def receive() -> None:
            try:
                for frame in ws:
                    if isinstance(frame, bytes):
                        arrivals.append((time.perf_counter(), frame))
            except Exception:
                return

        threading.Thread(target=receive, daemon=True).start()
        camera = {  # viser registers a client at its first camera message, as a page sends
            "type": "ViewerCameraMessage",
            "wxyz": [1.0, 0.0, 0.0, 0.0],
            "position": [-1.6, -2.6, 1.9],
            "fov": 1.3,
            "near": 0.01,
            "far": 1000.0,
            "image_height": 480,
            "image_width": 640,
            "look_at": [1.2, 0.0, 0.5],
            "up_direction": [0.0, 0.0, 1.0],
        }
        ws.send(msgspec.msgpack.encode(camera))
        time.sleep(2.0)  # the scene's backlog
        latencies = []
        for i in range(edits):
            x = _edit_value(i)
            before = len(arrivals)
            t0 = time.perf_counter()
            ws.send(
                msgspec.msgpack.encode(
                    {"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": x}}
                )
            )
            while not _footprints_after(arrivals, before):
                if time.perf_counter() - t0 > 60:
                    raise RuntimeError(f"no footprints 60 s after edit {i}")
                time.sleep(0.0005)
            latencies.append((_footprints_after(arrivals, before) - t0) * 1000)
    return {
        "edits": edits,
        "median_ms": statistics.median(latencies),
        "max_ms": max(latencies),
        "ms": latencies,
    }


def _edit_value(i: int) -> float:
    """The ``i``-th value typed into ``target x`` [m]: never the previous one (an unchanged
    value does not replan)."""
    return round(2.01 + 0.03 * (i % 10) + 0.001 * (i % 2), 3)


def _footprints_after(arrivals: list, start: int) -> float:
    """Arrival time [s] of the first frame after ``start`` that adds footprint boxes, or 0."""
    for t, frame in arrivals[start:]:
        if isinstance(frame, bytes) and b"/plan/footprints/" in _inner(frame):
            return float(t)
    return 0.0


def _inner(frame: bytes) -> bytes:
    """The decompressed msgpack of one viser frame."""
    import zstandard

    size = int.from_bytes(frame[:8], "little")
    compressed = int.from_bytes(frame[8:16], "little")
    return bytes(zstandard.ZstdDecompressor().decompress(frame[16 : 16 + compressed], size))


def _walk(page: Any, viewer: LiveViewer, *, speed: float, every: float) -> dict[str, Any]:
    """Walk at ``speed`` (inf: pacing off) with the ball moved every ``every`` seconds of
    simulated time during the first `MOVING` (then it stays for the reach); the real-time
    factor per second of simulated time, from the frames' clocks (see the module)."""
    viewer.reset_walk()
    viewer.set_target(np.array([2.0, 0.0, 0.1]))
    viewer.walk.set_speed(speed)
    clocks: list[tuple[float, float]] = []  # (simulated, the run thread's wall) [s]
    drawn = viewer.walk.on_frame

    def on_frame(frame: Any) -> None:
        clocks.append((frame.t, frame.wall))
        drawn(frame)

    viewer.walk.on_frame = on_frame
    viewer.last_result = None
    page.wait_for_timeout(500)
    page.get_by_role("button", name="Walk").click()
    moves = 0
    try:
        while not viewer.walk.running and viewer.last_result is None:
            page.wait_for_timeout(10)
        while viewer.walk.running:
            page.wait_for_timeout(10)
            t = viewer.walk.sim_time
            if t < MOVING and t >= every * (moves + 1):
                viewer.set_target(np.array([2.0, 0.1 * (-1) ** moves, 0.1]))
                moves += 1
    finally:
        viewer.walk.on_frame = drawn
    result = viewer.last_result
    t, wall = np.array(clocks).T
    grid = np.arange(np.ceil(t[0]), t[-1], 1.0)  # whole seconds of simulated time
    factors = 1.0 / np.diff(np.interp(grid, t, wall))
    return {
        "speed": speed,
        "target_moves": moves,
        "sim_time_s": float(t[-1] - t[0]),
        "wall_time_s": float(wall[-1] - wall[0]),
        "median_factor": float(np.median(factors)),
        "min_factor": float(np.min(factors)),
        "factors": factors.tolist(),
        "success": bool(result is not None and result.success),
        "replans": 0 if result is None else len(result.replans),
        "walk_replans_drawn": len(viewer.walk_replans),
    }


def _run_alone() -> dict[str, Any]:
    """The kinematic ball run, the ball rolled during the walk, without the viewer."""
    from locoman.scenarios import run_scenario

    r = run_scenario("ball", sim="kinematic", replan="frozen", move=(0.0, 0.1), move_at=1.0)
    return {"real_time_factor": r.real_time_factor, "success": r.success, "sim_time_s": r.sim_time}


def _uptime() -> str:
    """The ``uptime`` line (the machine's load)."""
    import subprocess

    return subprocess.run(["uptime"], capture_output=True, text=True, check=False).stdout.strip()


def format_table(result: dict[str, Any]) -> str:
    """The benchmark's table (Markdown)."""
    e, s = result["edit"], result["edit_websocket"]
    rows = [
        "| measure | median | max (walk: min) |",
        "|---|---|---|",
        f"| edit -> footprints received, websocket client [ms] ({s['edits']} edits, frozen) | "
        f"{s['median_ms']:.1f} | {s['max_ms']:.1f} |",
        f"| edit -> footprints in headless Chromium [ms] ({e['edits']} edits, frozen) | "
        f"{e['browser_median_ms']:.1f} | {e['browser_max_ms']:.1f} |",
        f"| the server's whole callback (replan, scene and panel updates) [ms] | "
        f"{e['server_median_ms']:.1f} | |",
        f"| the planner's time [ms] | {e['planner_median_ms']:.1f} | |",
    ]
    for name, w in result["walk"].items():
        rows.append(
            f"| walk, {name} ({w['target_moves']} target moves, {w['replans']} plans, "
            f"{'success' if w['success'] else 'failure'}): real-time factor per simulated "
            f"second | {w['median_factor']:.2f} | {w['min_factor']:.2f} |"
        )
    alone = result["run_alone"]
    rows.append(
        "| the same kinematic run without the viewer (ball rolled during the walk): "
        f"real-time factor of the whole run | {alone['real_time_factor']:.2f} | |"
    )
    load = ", ".join(f"{v:.2f}" for v in result["load_before"])
    after = ", ".join(f"{v:.2f}" for v in result["load_after"])
    rows.append(f"\nload average before: {load}; after: {after}")
    return "\n".join(rows)


if __name__ == "__main__":
    sys.exit(main())
