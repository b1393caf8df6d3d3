"""Benchmark of replanning (the paper's Tables I and II): the ball at 2 m, goal changes.

Usage: ``python benchmarks/bench_replan.py [--trials N] [--seed S] [--json FILE]``
(the same as ``locoman bench replan``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from locoman.planning.replan_benchmark import format_table, run_benchmark


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=20, help="directions per row (default 20)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the directions")
    parser.add_argument("--json", metavar="FILE", help="write the result as JSON")
    args = parser.parse_args(argv)
    result = run_benchmark(trials=args.trials, seed=args.seed)
    print(format_table(result))
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
