"""``locoman view``: the browser viewer (argparse and handler)."""

from __future__ import annotations

import argparse
import threading
from typing import Any

from locoman.errors import InvalidInput
from locoman.viewer import STRATEGIES


def add_parser(sub: Any) -> None:
    """Register ``view`` on the subparsers ``sub`` (of the ``locoman`` parser, whose parsers
    take ``populate``: the arguments are added on first use). The viewer sits below the
    ``cli`` package, so it checks its values itself (in `run` and `PlanSession`)."""
    p = sub.add_parser(
        "view",
        description="Serve a browser viewer (viser) of the robot, its footprints and final "
        "posture for a target you drag or type; Walk plays the run in the kinematic simulator "
        "at real time, replanning as the target moves. With --replay, play a run's JSON.",
        populate=_arguments,
    )
    p.set_defaults(handler=run)


def _arguments(p: argparse.ArgumentParser) -> None:
    from locoman.robots import add_robot_argument

    add_robot_argument(p)
    p.add_argument("--scenario", default="ball", metavar="NAME", help="ball, balloon, door, wall")
    p.add_argument(
        "--target",
        nargs=3,
        type=float,
        metavar=("X", "Y", "Z"),
        help="the target object's position [m], as for `locoman run` (the scenario's default)",
    )
    p.add_argument("--replan", choices=STRATEGIES, default="frozen", help="replanning strategy")
    p.add_argument("--host", default="127.0.0.1", help="address to serve on")
    p.add_argument("--port", type=int, default=8080, help="port in 0..65535, 0: any free one")
    p.add_argument("--replay", metavar="RUN.json", help="play a `locoman run --json` result")


def run(args: argparse.Namespace) -> int:
    """Serve until Ctrl-C; prints ``viewer at http://HOST:PORT`` first, then a line per plan."""
    from locoman.viewer.server import start_server, stop_server, url

    if not 0 <= args.port <= 65535:
        raise InvalidInput(f"--port must be in 0..65535, got {args.port}")
    if args.target is not None:
        from locoman.checks import validate_point

        validate_point(args.target, "--target")
    from locoman.robots import load_robot

    robot = load_robot(args.robot)
    if args.replay:
        from locoman.viewer.replay import load_run

        replay = load_run(args.replay, robot)
    else:
        from locoman.viewer.session import PlanSession

        session = PlanSession(robot, args.scenario, target=args.target, strategy=args.replan)
    server = start_server(args.host, args.port)
    viewer: Any = None
    activity = getattr(args, "activity", None)
    if activity is not None:  # serving from here on: a Ctrl-C while the viewer builds says so
        activity.doing = f"serving {url(server)}"
    try:
        print(f"viewer at {url(server)}", flush=True)
        if args.replay:
            from locoman.viewer.replay import ReplayViewer

            viewer = ReplayViewer(server, robot, replay)
        else:
            from locoman.viewer.live import LiveViewer

            viewer = LiveViewer(server, session, out=lambda line: print(line, flush=True))
        threading.Event().wait()  # until Ctrl-C
    finally:
        if viewer is not None:
            viewer.close()
        stop_server(server)
    return 0
