"""``locoman view``: the browser viewer (argparse and handler)."""

from __future__ import annotations

import argparse
import sys
import threading
from typing import TYPE_CHECKING, Any

from locoman.errors import InvalidInput
from locoman.viewer import STRATEGIES

if TYPE_CHECKING:
    from locoman.robots import Robot

EXIT_INTERRUPTED = 130


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``view`` command to ``subparsers`` (of the ``locoman`` parser)."""
    from locoman.cli import _finite

    p = subparsers.add_parser(
        "view",
        help="open the browser viewer: drag the target, watch the plan follow, walk it",
        description="Serve a browser viewer (viser) of the robot, its footprints and final "
        "posture for a target you drag or type; Walk plays the run in the kinematic simulator "
        "at real time, replanning as the target moves. With --replay, play a run's JSON.",
    )
    p.add_argument("--robot", default="jvrc1", help="built-in robot name or profile (jvrc1)")
    p.add_argument(
        "--scenario", default="ball", metavar="NAME", help="ball, balloon, door or wall (ball)"
    )
    p.add_argument(
        "--target",
        nargs=3,
        type=_finite,
        metavar=("X", "Y", "Z"),
        help="the target object's position [m], as for `locoman run` (the scenario's default)",
    )
    p.add_argument("--replan", choices=STRATEGIES, default="frozen", help="strategy (frozen)")
    p.add_argument("--host", default="127.0.0.1", help="address to serve on (127.0.0.1)")
    p.add_argument("--port", type=int, default=8080, help="port, 0 for any free one (8080)")
    p.add_argument("--replay", metavar="RUN.json", help="play a `locoman run --json` result")
    return p


def run(args: argparse.Namespace) -> int:
    """Serve until Ctrl-C (exit 130); prints ``viewer at http://HOST:PORT`` first."""
    if not 0 <= args.port <= 65535:
        raise InvalidInput(f"--port must be in 0..65535, got {args.port}")
    from locoman.viewer.server import start_server, stop_server, url

    robot = _robot(args.robot)
    if args.replay:
        from locoman.viewer.replay import load_run

        replay = load_run(args.replay, robot)
    else:
        from locoman.viewer.session import PlanSession

        session = PlanSession(robot, args.scenario, target=args.target, strategy=args.replan)
    server = start_server(args.host, args.port)
    try:
        print(f"viewer at {url(server)}", flush=True)
        if args.replay:
            from locoman.viewer.replay import ReplayViewer

            viewer: Any = ReplayViewer(server, robot, replay)
        else:
            from locoman.viewer.live import LiveViewer

            viewer = LiveViewer(server, session, out=lambda line: print(line, flush=True))
        try:
            threading.Event().wait()
        except KeyboardInterrupt:
            print("locoman view: interrupted", file=sys.stderr)
            return EXIT_INTERRUPTED
        finally:
            viewer.close()
    finally:
        stop_server(server)
    return 0


def _robot(name: str) -> Robot:
    """The robot ``name`` (built in: ``jvrc1``)."""
    from locoman.robots import Robot

    if name != "jvrc1":
        raise InvalidInput(f"unknown robot {name!r}: the viewer knows jvrc1")
    return Robot()
