"""Cost of one planning iteration, by part, at the ground ball's final state (issue 18 profile).

Usage: ``python benchmarks/plan_iteration.py [--calls N] [--json FILE]``. Each part is called
N times (default 100); the table gives the minimum and the median process time [ms] (the
minimum is the steadiest figure on a loaded machine), with the 1-minute load average.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from collections.abc import Callable

import numpy as np

from locoman.planning import FootstepPlanner
from locoman.planning.chain import FootstepChain
from locoman.robots import Robot

BALL = np.array([2.0, 0.0, 0.10])  # [m], the ball of `locoman bench replan`


def _times(part: Callable[[], object], calls: int) -> dict[str, float]:
    """Minimum and median process time of ``calls`` calls of ``part`` [ms]."""
    times = []
    for _ in range(calls):
        c0 = time.process_time()
        part()
        times.append((time.process_time() - c0) * 1000)
    return {"min_ms": float(np.min(times)), "median_ms": float(np.median(times))}


def run(calls: int) -> dict[str, object]:
    """The parts of an iteration at the ball plan's final state, each timed ``calls`` times."""
    planner = FootstepPlanner(Robot())
    plan = planner.plan(BALL)
    poses = np.array([[f.x, f.y, f.yaw] for f in plan.footsteps])
    chain = FootstepChain(support=poses[1], other=poses[0], support_side=plan.footsteps[1].side)
    run = planner._run(chain, BALL, "right", (), None, None)
    links = chain.links_from_footsteps(poses[2:])
    state = run.aug.state(plan.final_q, links)
    values = run.values(state)

    def step() -> None:
        run.qp(state, values, planner.trust_region).solve(planner.backend)

    parts = {
        "kinematics (state)": lambda: run.aug.state(plan.final_q, links),
        "task values": lambda: run.values(state),
        "  of which self-collision": lambda: planner.self_collision.evaluate(state),
        "HQP build": lambda: run.qp(state, values, planner.trust_region),
        "HQP build + solve": step,
    }
    load = os.getloadavg()[0]
    return {"load": load, "parts": {name: _times(f, calls) for name, f in parts.items()}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=100, help="calls per part (default 100)")
    parser.add_argument("--json", help="write the result as JSON to this file")
    args = parser.parse_args()
    if args.calls < 1:
        parser.error(f"--calls must be >= 1, got {args.calls}")
    result = run(args.calls)
    print(
        f"one planning iteration at the ball's final state, process time [ms], load "
        f"{result['load']:.1f}:"
    )
    print(f"  {'part':<28} {'min':>7} {'median':>7}")
    for name, t in result["parts"].items():  # type: ignore[attr-defined]
        print(f"  {name:<28} {t['min_ms']:7.3f} {t['median_ms']:7.3f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
