"""``locoman sweep``: its arguments (`add_parser`) and its handler (`run`); the sweep itself
is `locoman.sweep`.

Exit codes: 0 every run succeeded, 1 the sweep ran and some run did not succeed, 2 bad input,
130 interrupted (Ctrl-C or SIGTERM: the runs finished so far are kept, and summarized; the same
command resumes).
"""

from __future__ import annotations

import argparse
import signal
import sys
from typing import Any

from locoman.cli.arguments import (
    EXIT_FAILED,
    EXIT_INTERRUPTED,
    EXIT_OK,
    add_quiet,
    bounded,
    count,
    finite,
    one_line,
)

MAX_RUNS = 100_000
"""The most runs of one sweep."""


def add_parser(sub: Any) -> None:
    """Register ``sweep`` on the subparsers ``sub``."""
    p = sub.add_parser(
        "sweep",
        description="Draw RUNS configurations of SCENARIO from its documented envelope "
        "(reproducibly from --seed), run each in a fresh Ray worker process, stream "
        "DIR/runs.jsonl and write DIR/summary.json, summary.md and summary.png. The same "
        "command resumes an interrupted sweep. Exit 0: every run succeeded; 1: some did not.",
        populate=_arguments,
    )
    p.set_defaults(handler=run)


def _arguments(p: argparse.ArgumentParser) -> None:
    from locoman.scenarios import PERCEPTIONS, REPLANS, SIMS
    from locoman.sweep.envelope import ENVELOPES

    names = sorted(ENVELOPES)
    p.add_argument("scenario", choices=names, metavar="SCENARIO", help=", ".join(names))
    p.add_argument(
        "--runs", type=bounded(1, MAX_RUNS), required=True, metavar="N", help="runs of the sweep"
    )
    p.add_argument("--sim", choices=SIMS, default="kinematic", help="simulator")
    p.add_argument("--perception", choices=PERCEPTIONS, default="ideal", help="target estimate")
    p.add_argument("--replan", choices=REPLANS, default="full", help="replanning strategy")
    p.add_argument("--seed", type=count, default=0, help="seed of the draws, >= 0")
    p.add_argument(
        "--out",
        metavar="DIR",
        help="the sweep's directory (default sweeps/SCENARIO-SIM-PERCEPTION-REPLAN-seedS)",
    )
    p.add_argument(
        "--address", metavar="HOST:PORT", help="join this Ray head (default: a local instance)"
    )
    p.add_argument(
        "--cpus", type=bounded(1, 1024), metavar="N", help="CPUs of the local instance (all)"
    )
    p.add_argument(
        "--timeout-per-run",
        type=finite,
        default=900.0,
        metavar="S",
        help="a run taking longer [s] is cancelled and recorded as timeout",
    )
    from locoman.robots import add_robot_argument

    add_robot_argument(p)
    add_quiet(p)


def run(args: argparse.Namespace) -> int:
    """Run the sweep of ``args``; print its table on stdout."""
    from locoman.cli.progress import shown
    from locoman.sweep.run import Sweep, sweep
    from locoman.sweep.summary import markdown

    spec = Sweep(
        args.scenario,
        args.runs,
        sim=args.sim,
        perception=args.perception,
        replan=args.replan,
        seed=args.seed,
        robot=str(args.robot),
    )
    out = args.out or (
        f"sweeps/{spec.scenario}-{spec.sim}-{spec.perception}-{spec.replan}-seed{spec.seed}"
    )
    signal.signal(signal.SIGTERM, _interrupt)  # a kill also keeps what finished
    try:
        summary = sweep(
            spec,
            out=out,
            address=args.address,
            timeout=args.timeout_per_run,
            cpus=args.cpus,
            progress=shown(quiet=args.quiet),
        )
    except KeyboardInterrupt:
        line = f"locoman sweep: interrupted; the finished runs and their summary are in {out}"
        print(one_line(line), file=sys.stderr)
        return EXIT_INTERRUPTED
    print(markdown(summary), end="")
    print(f"written: {out}/runs.jsonl, summary.json, summary.md, summary.png")
    return EXIT_OK if summary["succeeded"] == summary["runs"] else EXIT_FAILED


def _interrupt(signum: int, frame: object) -> None:
    del signum, frame
    raise KeyboardInterrupt
