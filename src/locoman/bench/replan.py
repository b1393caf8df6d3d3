"""Replanning benchmark: the paper's Tables I (full) and II (frozen posture), ours beside theirs.

The ball on the ground at (2.0, 0, 0.10) m, right hand: from the converged plan (and from
states in the middle of the walk, after 1, 3 and 5 steps re-rooted on the landed footprints),
the goal moves by 0.01 to 0.5 m in seeded random horizontal directions and the replanner
re-converges. Each row: wall time (min, max, average) [ms], iterations, converged fraction.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from locoman.bench.progress import Counter, Report
from locoman.bench.stopwatch import Stopwatch
from locoman.planning.plan import Plan
from locoman.planning.planner import FootstepPlanner
from locoman.planning.replanner import Replanner
from locoman.robots import Robot

BALL = np.array([2.0, 0.0, 0.10])  # [m], palm target of the right hand
GOAL_CHANGES = (0.01, 0.02, 0.05, 0.1, 0.2, 0.5)  # [m]
STRATEGIES = ("full", "frozen")
MID_WALK_STEPS = (1, 3, 5)
PAPER = {
    "full": {
        "avg_ms": (595.1, 673.2, 920.7, 1299.8, 1977.0, 3685.3),
        "min_ms": (251, 275, 488, 593, 608, 610),
        "max_ms": (2615, 2159, 2343, 2498, 4166, 7123),
    },
    "frozen": {
        "avg_ms": (10.7, 11.4, 11.0, 15.5, 20.0, 33.6),
        "min_ms": (8, 7, 9, 9, 11, 15),
        "max_ms": (16, 38, 12, 48, 23, 117),
    },
}
"""Tables I and II of the paper (C++, 2011), by goal change in `GOAL_CHANGES` order [ms]."""


def run_benchmark(
    *, trials: int = 20, seed: int = 0, progress: Report | None = None
) -> dict[str, Any]:
    """``{"full": rows, "frozen": rows, "mid_walk": {steps: {"full": rows, "frozen": rows}},
    "load"}`` (the 1-minute load average at the start), one row per goal change:
    ``goal_change_m``, ``trials``, ``min_ms``, ``max_ms``, ``avg_ms`` (wall), ``cpu_avg_ms``,
    ``cpu_max_ms`` (the thread's CPU time), ``waited_avg_ms`` (its wait for a core: the load),
    ``iterations_avg``, ``converged`` (a fraction); ``progress`` hears of every replan timed.
    One replan of each strategy runs untimed first (the compiled loops load on first call)."""
    load = os.getloadavg()[0]
    planner = FootstepPlanner(Robot())
    plan = planner.plan(BALL, hand="right")
    if not plan.reached:
        raise RuntimeError(f"the benchmark's plan failed: {plan.reason}")
    for strategy in STRATEGIES:  # warm-up, untimed
        warm = Replanner(planner, plan, strategy=strategy)
        warm.set_target(BALL + np.array([0.05, 0.0, 0.0]))
        warm.replan()
    rng = np.random.default_rng(seed)
    mid_walk = [steps for steps in MID_WALK_STEPS if steps < plan.steps]
    count = Counter((1 + len(mid_walk)) * len(STRATEGIES) * len(GOAL_CHANGES) * trials, progress)
    result: dict[str, Any] = {s: _rows(planner, plan, s, 0, trials, rng, count) for s in STRATEGIES}
    result["load"] = load
    result["mid_walk"] = {
        str(steps): {s: _rows(planner, plan, s, steps, trials, rng, count) for s in STRATEGIES}
        for steps in mid_walk
    }
    return result


def _walked(planner: FootstepPlanner, plan: Plan, strategy: str, steps: int) -> Replanner:
    """A replanner on ``plan`` after ``steps`` steps landed where planned."""
    replanner = Replanner(planner, plan, strategy=strategy)
    for f in plan.footsteps[2 : 2 + steps]:
        replanner.on_step_landed(f.side, (f.x, f.y, f.yaw))
    return replanner


def _rows(
    planner: FootstepPlanner,
    plan: Plan,
    strategy: str,
    steps: int,
    trials: int,
    rng: np.random.Generator,
    count: Counter,
) -> list[dict[str, Any]]:
    """One row per goal change, each over ``trials`` random horizontal directions (each one
    counted by ``count``)."""
    rows = []
    for change in GOAL_CHANGES:
        ms, cpu, waited, iterations, converged = [], [], [], [], 0
        for angle in rng.uniform(0.0, 2 * np.pi, trials):
            replanner = _walked(planner, plan, strategy, steps)
            replanner.set_target(BALL + change * np.array([np.cos(angle), np.sin(angle), 0.0]))
            with Stopwatch() as lap:
                result = replanner.replan()
            cpu.append(lap.cpu_ms)
            waited.append(lap.waited_ms)
            ms.append(result.ms)
            iterations.append(result.iterations)
            converged += result.status == "reached"
            count()
        rows.append(
            {
                "goal_change_m": change,
                "trials": trials,
                "min_ms": float(np.min(ms)),
                "max_ms": float(np.max(ms)),
                "avg_ms": float(np.mean(ms)),
                "cpu_avg_ms": float(np.mean(cpu)),
                "cpu_max_ms": float(np.max(cpu)),
                "waited_avg_ms": float(np.mean(waited)),
                "iterations_avg": float(np.mean(iterations)),
                "converged": converged / trials,
            }
        )
    return rows


def format_table(result: dict[str, Any]) -> str:
    """The two tables, ours beside the paper's (ratio: paper / ours, on the average), and the
    mid-walk averages, as plain text."""
    titles = {"full": "Table I, full replanning", "frozen": "Table II, frozen posture"}
    lines = []
    for strategy in STRATEGIES:
        paper = PAPER[strategy]
        lines += [
            f"{titles[strategy]} [ms] (ours vs the paper, wall; cpu: our average and largest "
            f"CPU time, wait: our average wait for a core; load {result['load']:.1f})",
            f"{'change m':>8} {'min':>13} {'max':>13} {'avg':>15} {'ratio':>7} {'cpu':>6} "
            f"{'cpu max':>7} {'wait':>6} {'iter':>5} {'conv':>5}",
        ]
        for i, row in enumerate(result[strategy]):
            lines.append(
                f"{row['goal_change_m']:>8.2f} "
                f"{row['min_ms']:>6.1f}/{paper['min_ms'][i]:<6} "
                f"{row['max_ms']:>6.1f}/{paper['max_ms'][i]:<6} "
                f"{row['avg_ms']:>7.2f}/{paper['avg_ms'][i]:<7} "
                f"{paper['avg_ms'][i] / row['avg_ms']:>6.0f}x "
                f"{row['cpu_avg_ms']:>6.2f} {row['cpu_max_ms']:>7.2f} {row['waited_avg_ms']:>6.2f} "
                f"{row['iterations_avg']:>5.1f} {row['converged']:>5.0%}"
            )
        lines.append("")
    lines.append("Mid-walk (avg / max ms, converged), by goal change " + str(GOAL_CHANGES))
    for steps, by_strategy in result["mid_walk"].items():
        for strategy, rows in by_strategy.items():
            cells = " ".join(
                f"{r['avg_ms']:.1f}/{r['max_ms']:.1f} {r['converged']:.0%}" for r in rows
            )
            lines.append(f"after {steps} steps, {strategy:>6}: {cells}")
    return "\n".join(lines)
