"""The ``locoman`` command: ``plan``, ``run``, ``bench`` and ``robot``.

Exit codes: 0 success, 1 the job ran but failed (unreachable target, robot fell), 2 bad input,
always with a one-line reason on stderr.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

from locoman.errors import InvalidInput, LocomanError
from locoman.robots.command import add_robot_command
from locoman.robots.registry import DEFAULT as DEFAULT_ROBOT
from locoman.robots.registry import add_robot_argument, load_robot

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error on stderr and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is negative: a seed is an integer >= 0")
    return value


def _write_json(path: str | None, payload: dict[str, Any]) -> None:
    if path:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(json.dumps(payload, indent=2) + "\n")


# -- plan ------------------------------------------------------------------------------------
def _add_plan(sub: Any) -> None:
    p = sub.add_parser(
        "plan",
        help="plan footsteps and the final posture for a hand target",
        description="Plan footsteps and the final whole-body posture (Algorithm 1) so that the "
        "palm point of one hand reaches TARGET, starting from half-sitting at the origin.",
    )
    p.add_argument(
        "--target",
        nargs=3,
        type=_finite,
        required=True,
        metavar=("X", "Y", "Z"),
        help="palm point target in the world [m]",
    )
    p.add_argument(
        "--hand",
        choices=("right", "left", "both"),
        default="right",
        help="hand (default right); both: TARGET is the palms' midpoint",
    )
    p.add_argument(
        "--obstacle",
        nargs=3,
        type=_finite,
        action="append",
        default=[],
        metavar=("X", "Y", "R"),
        help="disc obstacle on the ground [m] (repeatable)",
    )
    p.add_argument("--palm-down", action="store_true", help="also ask for the palm facing down")
    p.add_argument("--json", metavar="FILE", help="write the plan as JSON")
    p.add_argument("--plot", metavar="FILE", help="draw footprints, support polygon, CoM, chain")
    add_robot_argument(p)
    p.set_defaults(handler=_cmd_plan)


def _cmd_plan(args: argparse.Namespace) -> int:
    import numpy as np

    from locoman.planning import DiscObstacle, FootstepPlanner

    obstacles = [DiscObstacle(x, y, r) for x, y, r in args.obstacle]
    planner = FootstepPlanner(load_robot(args.robot))
    plan = planner.plan(
        np.array(args.target),
        hand=args.hand,
        obstacles=obstacles,
        orientation="palm_down" if args.palm_down else None,
    )
    _write_json(args.json, plan.to_dict())
    if args.plot:
        from locoman.viz import plot_plan

        plot_plan(plan, args.plot)
    steps = len(plan.footsteps) - 2
    print(
        f"plan {plan.status}: {steps} steps, hand error {plan.hand_error * 1000:.2f} mm, "
        f"CoM margin {plan.com_margin * 100:.1f} cm, {plan.iterations} iterations, "
        f"{plan.timing_ms:.0f} ms"
    )
    if plan.status != "reached":
        print(f"locoman plan: {plan.reason}", file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK


# -- run -------------------------------------------------------------------------------------
def _add_run(sub: Any) -> None:
    from locoman.scenarios import PERCEPTIONS, REPLANS, SCENARIOS, SIMS

    p = sub.add_parser(
        "run",
        help="run a scenario end to end (plan, walk, control, simulate)",
        description="Run SCENARIO: plan the footsteps and final posture, walk them with the "
        "pattern generator and the stack-of-tasks controller in the simulator, reach, and report "
        "whether the hand got to its grasp point.",
    )
    p.add_argument(
        "scenario", choices=sorted(SCENARIOS), metavar="SCENARIO", help=", ".join(sorted(SCENARIOS))
    )
    p.add_argument("--sim", choices=SIMS, default="mujoco", help="simulator (default mujoco)")
    p.add_argument(
        "--perception", choices=PERCEPTIONS, default="ideal", help="target estimate (ideal)"
    )
    p.add_argument("--replan", choices=REPLANS, default="full", help="replanning strategy")
    p.add_argument("--seed", type=_count, default=0, help="seed of the perception noise")
    p.add_argument(
        "--law", choices=("hqp", "projected"), default="hqp", help="controller law (hqp)"
    )
    p.add_argument(
        "--target",
        nargs=3,
        type=_finite,
        metavar=("X", "Y", "Z"),
        help="the object's position [m]: the ball's centre (default 2.0 0.0 0.10); for the door "
        "the x of its plane, the y of its middle and the handle height (1.5 -0.35 1.0); where "
        "the balloon is let go (1.2 0.0 2.5)",
    )
    p.add_argument(
        "--placement",
        type=_count,
        metavar="SEED",
        help="place the object at random within the scenario's documented ranges (seeded)",
    )
    p.add_argument(
        "--move",
        nargs=2,
        type=_finite,
        metavar=("DX", "DY"),
        help="the object rolls by DX DY [m] during the walk (with --move-at)",
    )
    p.add_argument(
        "--move-at", type=_finite, metavar="T", help="when the object starts rolling [s]"
    )
    p.add_argument(
        "--drift",
        type=_finite,
        default=0.0,
        metavar="S",
        help="each step lands off its footprint by a seeded error up to S [m and rad] (0)",
    )
    p.add_argument(
        "--wind",
        action="append",
        nargs=3,
        type=_finite,
        metavar=("T", "VX", "VY"),
        help="balloon: from time T [s] the wind is VX VY [m/s] (repeatable, times increasing; "
        "default: 0.5 0 0.3, 3 0 -0.2, 4.5 0 0)",
    )
    p.add_argument("--json", metavar="FILE", help="write the run as JSON")
    p.add_argument("--video", metavar="FILE", help="render an MP4 of the run")
    p.add_argument("--plot", metavar="FILE", help="draw footprints, CoM and ZMP (PNG)")
    add_robot_argument(p)
    p.set_defaults(handler=_cmd_run)


def _cmd_run(args: argparse.Namespace) -> int:
    from locoman.scenarios import RunSettings, run_scenario

    result = run_scenario(
        args.scenario,
        sim=args.sim,
        perception=args.perception,
        replan=args.replan,
        seed=args.seed,
        target=args.target,
        move=args.move,
        move_at=args.move_at,
        drift=args.drift,
        settings=RunSettings(law=args.law),
        robot=load_robot(args.robot),
        video=args.video,
        placement=args.placement,
        wind=args.wind,
    )
    _write_json(args.json, result.to_dict())
    if args.plot:
        from locoman.viz.run_plot import plot_run

        plot_run(result, args.plot)
    steps = len(result.footsteps_executed) - 2
    print(
        f"run {args.scenario} ({args.sim}): {'success' if result.success else 'failure'}, "
        f"{steps} steps, hand {result.task_error * 1000:.1f} mm from the grasp point, "
        f"{result.sim_time:.2f} s simulated in {result.wall_time:.1f} s"
    )
    if not result.success:
        print(f"locoman run: {result.reason}", file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK


# -- bench -----------------------------------------------------------------------------------
BENCHMARKS = {
    "control": "locoman.control.benchmark",
    "hqp": "locoman.hqp.benchmark",
    "perception": "locoman.perception.benchmark",
    "plan": "locoman.planning.benchmark",
    "replan": "locoman.planning.replan_benchmark",
    "scenarios": "locoman.scenarios.benchmark",
}
"""Benchmark name -> module with ``run_benchmark(**options) -> dict`` and ``format_table``."""
ROBOT_BENCHMARKS = ("plan",)
"""Benchmarks whose ``run_benchmark`` takes ``robot``."""


def _add_bench(sub: Any) -> None:
    p = sub.add_parser(
        "bench",
        help="run a benchmark and print its table",
        description="Measure HQP solve, plan, replan and control times, perception error "
        "against distance, or run every scenario on its acceptance options; print a table "
        "and optionally write JSON.",
    )
    p.add_argument("what", choices=sorted(BENCHMARKS), help="which benchmark")
    p.add_argument("--trials", type=int, default=20, help="trials per row of `replan` (20)")
    p.add_argument(
        "--seeds", type=int, default=5, help="random placements per scenario of `scenarios` (5)"
    )
    p.add_argument(
        "--scenario",
        action="append",
        metavar="NAME",
        help="only this scenario in `scenarios` (repeatable; default all)",
    )
    p.add_argument("--jobs", type=int, default=1, help="runs side by side in `scenarios` (1)")
    p.add_argument(
        "--sim",
        choices=("mujoco", "kinematic"),
        default="mujoco",
        help="simulator of `scenarios` (mujoco)",
    )
    p.add_argument("--json", metavar="FILE", help="write the measurements as JSON")
    add_robot_argument(p)
    p.set_defaults(handler=_cmd_bench)


def _cmd_bench(args: argparse.Namespace) -> int:
    import importlib

    module = importlib.import_module(BENCHMARKS[args.what])
    options: dict[str, Any] = {}
    if args.what in ROBOT_BENCHMARKS:
        options["robot"] = load_robot(args.robot)
    elif args.robot != DEFAULT_ROBOT:
        raise InvalidInput(
            f"`bench {args.what}` runs on the default robot only; --robot applies to "
            f"{', '.join(ROBOT_BENCHMARKS)}"
        )
    if args.what == "replan":
        options["trials"] = args.trials
    elif args.what == "scenarios":
        scenarios = None if args.scenario is None else tuple(args.scenario)
        options |= {"seeds": args.seeds, "jobs": args.jobs, "scenarios": scenarios, "sim": args.sim}
    result = module.run_benchmark(**options)
    print(module.format_table(result))
    _write_json(args.json, result)
    return EXIT_OK


# -- entry point -----------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``locoman`` command."""
    parser = _Parser(
        prog="locoman",
        description="Humanoid locomotion and manipulation as one prioritized optimization, "
        "with realtime footstep replanning (any humanoid from its profile, MuJoCo).",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    _add_plan(sub)
    _add_run(sub)
    _add_bench(sub)
    add_robot_command(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    args = build_parser().parse_args(argv)
    try:
        code: int = args.handler(args)
    except InvalidInput as e:
        print(f"locoman {args.command}: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except LocomanError as e:
        print(f"locoman {args.command}: {e}", file=sys.stderr)
        return EXIT_FAILED
    return code


if __name__ == "__main__":
    sys.exit(main())
