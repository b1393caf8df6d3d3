"""``locoman sweep``: its arguments (`add_parser`) and its handler (`run`).

Exit codes: 0 every run succeeded, 1 the sweep ran and some run did not succeed, 2 bad input,
130 interrupted (Ctrl-C: the runs finished so far are kept, and summarized).
"""

from __future__ import annotations

import argparse
import signal
import sys
from typing import Any

EXIT_OK, EXIT_FAILED, EXIT_INTERRUPTED = 0, 1, 130


def add_parser(subparsers: Any) -> None:
    """Add ``sweep`` to the ``locoman`` subcommands."""
    from locoman.scenarios import PERCEPTIONS, REPLANS, SIMS
    from locoman.sweep.envelope import ENVELOPES

    p = subparsers.add_parser(
        "sweep",
        help="run a scenario many times over its envelope, on Ray",
        description="Draw RUNS configurations of SCENARIO from its documented envelope "
        "(reproducibly from --seed), run each in a fresh Ray worker process, stream "
        "DIR/runs.jsonl and write DIR/summary.json, summary.md and summary.png. The same "
        "command resumes an interrupted sweep.",
    )
    p.add_argument(
        "scenario", choices=sorted(ENVELOPES), metavar="SCENARIO", help=", ".join(sorted(ENVELOPES))
    )
    p.add_argument("--runs", type=_positive_int, required=True, metavar="N", help="runs (>= 1)")
    p.add_argument("--sim", choices=SIMS, default="kinematic", help="simulator (kinematic)")
    p.add_argument("--perception", choices=PERCEPTIONS, default="ideal", help="(ideal)")
    p.add_argument("--replan", choices=REPLANS, default="full", help="(full)")
    p.add_argument("--seed", type=_seed, default=0, help="seed of the draws (0)")
    p.add_argument(
        "--out",
        metavar="DIR",
        help="the sweep's directory (default sweeps/SCENARIO-SIM-PERCEPTION-REPLAN-seedS)",
    )
    p.add_argument(
        "--address",
        metavar="HOST:PORT",
        help="join this Ray head (default: start a local instance)",
    )
    p.add_argument(
        "--cpus", type=_positive_int, metavar="N", help="CPUs of the local instance (default: all)"
    )
    p.add_argument(
        "--timeout-per-run",
        type=_positive_float,
        default=900.0,
        metavar="S",
        help="a run taking longer is cancelled and recorded as timeout (900 s)",
    )
    p.add_argument("--robot", choices=("jvrc1",), default="jvrc1", help="robot (jvrc1)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Run the sweep of ``args``; print its table on stdout."""
    from locoman.sweep.run import Sweep, sweep

    spec = Sweep(
        args.scenario,
        args.runs,
        sim=args.sim,
        perception=args.perception,
        replan=args.replan,
        seed=args.seed,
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
            progress=not args.no_progress,
        )
    except KeyboardInterrupt:
        print(f"locoman sweep: interrupted; the finished runs are in {out}", file=sys.stderr)
        return EXIT_INTERRUPTED
    from locoman.sweep.summary import markdown

    print(markdown(summary), end="")
    print(f"written: {out}/runs.jsonl, summary.json, summary.md, summary.png")
    return EXIT_OK if summary["succeeded"] == summary["runs"] else EXIT_FAILED


def _interrupt(signum: int, frame: object) -> None:
    del signum, frame
    raise KeyboardInterrupt


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be >= 1")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is negative: a seed is an integer >= 0")
    return value


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (value > 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number > 0")
    return value
