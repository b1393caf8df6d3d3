"""Start-up time of the ``locoman`` command: median wall time of fresh interpreters running
``import locoman``, ``locoman --help``, ``locoman plan --help`` and ``locoman run --help``.

Usage: ``python benchmarks/cli_startup.py [--repeats N] [--json FILE]``. Prints a table (with
the machine's load from ``uptime``) and writes the measurements as JSON. The budget of
``locoman --help`` is 0.5 s (issue 15).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

CASES = {
    "import locoman": ["-c", "import locoman"],
    "locoman --help": ["-m", "locoman.cli", "--help"],
    "locoman plan --help": ["-m", "locoman.cli", "plan", "--help"],
    "locoman run --help": ["-m", "locoman.cli", "run", "--help"],
}
BUDGET_HELP_S = 0.5


def measure(argv: list[str], repeats: int) -> list[float]:
    """Wall times [s] of ``repeats`` fresh interpreters running ``argv``."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run([sys.executable, *argv], check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return times


def main() -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7, help="interpreters per case (7)")
    parser.add_argument("--json", metavar="FILE", help="write the measurements as JSON")
    args = parser.parse_args()
    load = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    rows = {}
    for name, argv in CASES.items():
        times = measure(argv, args.repeats)
        rows[name] = {
            "median_s": statistics.median(times),
            "min_s": min(times),
            "max_s": max(times),
        }
    result = {
        "load": load,
        "cpus": os.cpu_count(),
        "repeats": args.repeats,
        "cases": rows,
        "budget_help_s": BUDGET_HELP_S,
        "help_ok": rows["locoman --help"]["median_s"] <= BUDGET_HELP_S,
    }
    print(f"{'case':24s} {'median [s]':>10s} {'min [s]':>8s} {'max [s]':>8s}")
    for name, row in rows.items():
        print(f"{name:24s} {row['median_s']:10.3f} {row['min_s']:8.3f} {row['max_s']:8.3f}")
    verdict = "ok" if result["help_ok"] else "MISSED"
    print(f"budget: locoman --help median <= {BUDGET_HELP_S} s: {verdict}; load: {load}")
    if args.json:
        from locoman.outputs import write_json

        write_json(args.json, result)
    return result


if __name__ == "__main__":
    main()
