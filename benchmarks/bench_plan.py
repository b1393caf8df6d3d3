"""Benchmark of footstep-and-posture planning from scratch (the ball at 2 m, a sweep around).

Usage: ``python benchmarks/bench_plan.py [--repeats N] [--seed S] [--json FILE]``
(the same as ``locoman bench plan``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from locoman.planning.benchmark import format_table, run_benchmark


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="plans of the ball (default 5)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the sweep's jitter")
    parser.add_argument("--json", metavar="FILE", help="write the result as JSON")
    args = parser.parse_args(argv)
    result = run_benchmark(repeats=args.repeats, seed=args.seed)
    print(format_table(result))
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
