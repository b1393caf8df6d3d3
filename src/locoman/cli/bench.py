"""``locoman bench``: a benchmark's table on stdout, its measurements as JSON."""

from __future__ import annotations

import argparse
import importlib
from typing import Any, NamedTuple

from locoman.cli.arguments import EXIT_OK, add_quiet, bounded
from locoman.cli.outputs import check_outputs
from locoman.cli.progress import Progress
from locoman.errors import InvalidInput
from locoman.outputs import JSON_FORMATS, OutputSet
from locoman.robots import add_robot_argument
from locoman.robots.registry import DEFAULT as DEFAULT_ROBOT
from locoman.simulators import DEFAULT_SIM, SIMS

MAX_TRIALS = 1000
"""The most ``--trials`` a benchmark repeats (and ``--seeds`` of ``scenarios``)."""
MAX_JOBS = 64
"""The most runs of ``bench scenarios`` side by side."""


class Benchmark(NamedTuple):
    """A module with ``run_benchmark(**options) -> dict`` and ``format_table(result) -> str``;
    ``trials``: the keyword of ``run_benchmark`` that ``--trials`` sets (None: it does not
    repeat; one that repeats also takes ``progress``, `locoman.bench.progress.Report`);
    ``robot``: whether ``run_benchmark`` takes ``robot`` (``--robot``); ``sim``: whether it
    takes ``sim`` (``--sim``)."""

    module: str
    trials: str | None
    robot: bool = False
    sim: bool = False


BENCHMARKS = {
    "balance": Benchmark("locoman.bench.balance", None, robot=True, sim=True),
    "control": Benchmark("locoman.bench.contenders", None),
    "hqp": Benchmark("locoman.bench.hqp", "repeats"),
    "perception": Benchmark("locoman.bench.perception", "trials"),
    "plan": Benchmark("locoman.bench.plan", "repeats", robot=True),
    "replan": Benchmark("locoman.bench.replan", "trials"),
    "scenarios": Benchmark("locoman.bench.scenarios", None, sim=True),
    "walking": Benchmark("locoman.bench.walking", "trials"),
}


def add_parser(sub: Any) -> None:
    """Register ``bench`` on the subparsers ``sub``."""
    p = sub.add_parser(
        "bench",
        description="Measure HQP solve, plan, replan and control times, perception error "
        "against distance, or run every scenario on its acceptance options; print a table "
        "and optionally write JSON.",
    )
    p.add_argument("what", choices=sorted(BENCHMARKS), help="which benchmark")
    repeating = ", ".join(name for name, b in sorted(BENCHMARKS.items()) if b.trials)
    p.add_argument(
        "--trials",
        type=bounded(1, MAX_TRIALS),
        metavar="N",
        help=f"repetitions per row, in [1, {MAX_TRIALS}], of {repeating} (default: each "
        "benchmark's own)",
    )
    p.add_argument(
        "--seeds",
        type=bounded(0, MAX_TRIALS),
        default=5,
        metavar="N",
        help=f"random placements per scenario of `scenarios`, in [0, {MAX_TRIALS}]",
    )
    p.add_argument(
        "--scenario",
        action="append",
        metavar="NAME",
        help="only this scenario in `scenarios` (repeatable; default all)",
    )
    p.add_argument(
        "--jobs",
        type=bounded(1, MAX_JOBS),
        default=1,
        metavar="N",
        help=f"runs side by side in `scenarios`, in [1, {MAX_JOBS}]",
    )
    p.add_argument(
        "--sim", choices=SIMS, default=DEFAULT_SIM, help="simulator of `scenarios` and `balance`"
    )
    p.add_argument("--json", metavar="FILE", help="write the measurements as JSON (.json)")
    add_robot_argument(p)
    add_quiet(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Run the benchmark ``args.what``, print its table, write its JSON."""
    bench = BENCHMARKS[args.what]
    options: dict[str, Any] = {}
    if args.trials is not None:
        if bench.trials is None:
            repeating = ", ".join(n for n, b in sorted(BENCHMARKS.items()) if b.trials)
            raise InvalidInput(
                f"--trials does not apply to `bench {args.what}` (it does not repeat); it applies "
                f"to {repeating}"
            )
        options[bench.trials] = args.trials
    if args.what == "scenarios":
        scenarios = None if args.scenario is None else tuple(args.scenario)
        options |= {"seeds": args.seeds, "jobs": args.jobs, "scenarios": scenarios}
    if bench.sim:
        options["sim"] = args.sim
    if bench.robot:
        from locoman.robots import load_robot

        options["robot"] = load_robot(args.robot)
    elif args.robot != DEFAULT_ROBOT:
        taking = ", ".join(n for n, b in sorted(BENCHMARKS.items()) if b.robot)
        raise InvalidInput(f"--robot does not apply to `bench {args.what}`; it applies to {taking}")
    paths = check_outputs(args, json=JSON_FORMATS)
    args.activity.doing = f"the {args.what} benchmark"
    module = importlib.import_module(bench.module)
    with Progress(f"bench {args.what}", total=None, unit="", quiet=args.quiet) as bar:
        if bench.trials is not None:
            options["progress"] = lambda done, total: bar.set(done, total=total)
        result = module.run_benchmark(**options)
    print(module.format_table(result))
    with OutputSet(list(paths.values())) as outputs:
        if paths["json"] is not None:
            outputs.write_json(paths["json"], result)
        args.activity.written = outputs.commit()
    return EXIT_OK
