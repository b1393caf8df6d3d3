"""``locoman plan``: footsteps and the final posture for a hand target (Algorithm 1)."""

from __future__ import annotations

import argparse
from functools import partial
from pathlib import Path
from typing import Any

from locoman.cli.arguments import finite, report
from locoman.cli.outputs import check_outputs, write_results
from locoman.errors import InvalidInput
from locoman.outputs import JSON_FORMATS, OutputSet, plot_formats


def add_parser(sub: Any) -> None:
    """Register ``plan`` on the subparsers ``sub``."""
    p = sub.add_parser(
        "plan",
        help="plan footsteps and the final posture for a hand target",
        description="Plan footsteps and the final whole-body posture (Algorithm 1) so that the "
        "palm point of one hand reaches TARGET, starting from half-sitting at the origin.",
        populate=_arguments,
    )
    p.set_defaults(handler=run)


def _arguments(p: argparse.ArgumentParser) -> None:
    from locoman.tasks.both_hands import HANDS

    p.add_argument(
        "--target",
        nargs=3,
        type=finite,
        required=True,
        metavar=("X", "Y", "Z"),
        help="palm point target in the world [m], Z >= 0 (on or above the ground)",
    )
    p.add_argument(
        "--hand",
        choices=HANDS,
        default="right",
        help="the hand that reaches; both: TARGET is the palms' midpoint",
    )
    p.add_argument(
        "--obstacle",
        nargs=3,
        type=finite,
        action="append",
        default=[],
        metavar=("X", "Y", "R"),
        help="disc obstacle on the ground [m], R >= 0 (repeatable)",
    )
    from locoman.robots import add_robot_argument

    p.add_argument("--palm-down", action="store_true", help="also ask for the palm facing down")
    add_robot_argument(p)
    p.add_argument("--json", metavar="FILE", help="write the plan as JSON (.json)")
    p.add_argument(
        "--plot", metavar="FILE", help="draw footprints, support polygon, CoM, chain (.png, ...)"
    )


def run(args: argparse.Namespace) -> int:
    """Plan, write the outputs as a set, print one summary line."""
    x, y, z = args.target
    if z < 0:
        raise InvalidInput(f"--target Z = {z:g} m is below the ground; a palm target has Z >= 0 m")
    import numpy as np

    from locoman.planning import DiscObstacle, FootstepPlanner
    from locoman.robots import load_robot

    obstacles = [
        DiscObstacle(ox, oy, r, label=f"--obstacle {ox:g} {oy:g} {r:g}")
        for ox, oy, r in args.obstacle
    ]
    paths = check_outputs(args, json=JSON_FORMATS, plot=plot_formats)
    robot = load_robot(args.robot)
    args.activity.doing = "planning"
    planner = FootstepPlanner(robot)
    plan = planner.plan(
        np.array([x, y, z]),
        hand=args.hand,
        obstacles=obstacles,
        orientation="palm_down" if args.palm_down else None,
    )
    with OutputSet(list(paths.values())) as outputs:
        write_results(
            outputs, paths, args.activity, payload=plan.to_dict(), draw=partial(_plot, plan)
        )
    steps = len(plan.footsteps) - 2
    return report(
        f"plan {plan.status}: {steps} steps, hand error {plan.hand_error * 1000:.2f} mm, "
        f"CoM margin {plan.com_margin * 100:.1f} cm, {plan.iterations} iterations, "
        f"{plan.timing_ms:.0f} ms",
        command="plan",
        failure=None if plan.status == "reached" else plan.reason,
    )


def _plot(plan: Any, path: Path) -> None:
    from locoman.viz import plot_plan

    plot_plan(plan, path)
