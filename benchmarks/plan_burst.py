"""A short burst of the planning benchmarks' work, for interleaved A/B runs on a loaded machine.

Usage: ``python benchmarks/plan_burst.py [--seed N] [--json FILE]``: five plans of the ground
ball (2.0, 0, 0.10) m, then 3 full and 10 frozen replans from its plan per goal change of
Table I/II (seeded directions); prints the median plan and the mean replan process time [ms]
with the 1-minute load. Run it alternately with two source trees on ``PYTHONPATH`` (docs/
planning.md) so that both see the same load.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from locoman.planning import FootstepPlanner
from locoman.planning.replanner import Replanner
from locoman.robots import Robot

BALL = np.array([2.0, 0.0, 0.10])  # [m], the ball of `locoman bench replan`
GOAL_CHANGES = (0.01, 0.02, 0.05, 0.1, 0.2, 0.5)  # [m], the rows of Tables I and II
TRIALS = {"full": 3, "frozen": 10}  # replans per goal change


def run(seed: int) -> dict[str, list[float]]:
    """Process times [ms] of the burst: ``plan`` (5), ``full`` and ``frozen`` (per replan)."""
    planner = FootstepPlanner(Robot())
    plan = planner.plan(BALL)
    times: dict[str, list[float]] = {"plan": [], "full": [], "frozen": []}
    for _ in range(5):
        c0 = time.process_time()
        planner.plan(BALL)
        times["plan"].append((time.process_time() - c0) * 1000)
    rng = np.random.default_rng(seed)
    for strategy, trials in TRIALS.items():
        for change in GOAL_CHANGES:
            for angle in rng.uniform(0.0, 2 * np.pi, trials):
                replanner = Replanner(planner, plan, strategy=strategy)
                replanner.set_target(BALL + change * np.array([np.cos(angle), np.sin(angle), 0]))
                c0 = time.process_time()
                replanner.replan()
                times[strategy].append((time.process_time() - c0) * 1000)
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0, help="seed of the directions (default 0)")
    parser.add_argument("--json", help="write the result as JSON to this file")
    args = parser.parse_args()
    t = run(args.seed)
    load = os.getloadavg()[0]
    print(
        f"load {load:.1f}: plan median {np.median(t['plan']):.2f} ms, full mean "
        f"{np.mean(t['full']):.2f} ms, frozen mean {np.mean(t['frozen']):.3f} ms (process time)"
    )
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"load": load, "times_ms": t}, f, indent=1)


if __name__ == "__main__":
    main()
