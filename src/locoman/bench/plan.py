"""Benchmark of planning from scratch: six problems scaled to the robot (`reference_targets`),
and a sweep of targets around.

``run_benchmark`` returns plain data (JSON-ready); ``format_table`` prints it. The planner and
the robot are built once, outside the timings; each plan's time is its own wall time.
"""

from __future__ import annotations

import os
import time
from typing import Any

import numpy as np

from locoman.bench.progress import Counter, Report
from locoman.planning.reference_targets import as_arrays, reference_targets, standing_height
from locoman.robots import Robot

SWEEP_DISTANCES = (0.5, 1.0, 2.0, 3.0, 4.0)  # [m]
SWEEP_DIRECTIONS = 8
SWEEP_HEIGHT = 0.95  # [standing height, `standing_height`]


def _summary(times: list[float]) -> dict[str, float]:
    return {
        "median_ms": float(np.median(times)),
        "min_ms": float(np.min(times)),
        "max_ms": float(np.max(times)),
    }


def run_benchmark(
    *,
    robot: Robot | None = None,
    repeats: int = 5,
    seed: int = 0,
    progress: Report | None = None,
) -> dict[str, Any]:
    """Plan each of the robot's six `reference_targets` ``repeats`` times with the right hand,
    then a sweep of palm targets at 0.95 of its standing height, 0.5 to 4 m away in 8
    directions (jittered by up to 5 degrees with ``seed``); JVRC-1 when ``robot`` is None.

    Returns:
        ``{"robot", "load", "targets": [{name, target, obstacles, median_ms, min_ms, max_ms,
        cpu_median_ms, iterations, steps, status}, ...], "sweep": [{distance, direction_deg,
        target, ms, iterations, steps, status}, ...], "sweep_summary": {median_ms, min_ms,
        max_ms, reached, total}}`` (load: the 1-minute load average at the start);
        ``progress`` hears of every plan timed.
    """
    from locoman.planning.planner import FootstepPlanner

    robot = Robot() if robot is None else robot
    planner = FootstepPlanner(robot)
    problems = reference_targets(robot)
    planner.plan(problems[0].target)  # warm-up: imports and first-call costs stay out
    count = Counter(len(problems) * repeats + len(SWEEP_DISTANCES) * SWEEP_DIRECTIONS, progress)
    load = os.getloadavg()[0]  # 1-minute load average at the start
    result: dict[str, Any] = {"robot": robot.description.name, "load": load, "targets": []}
    for problem in problems:
        target, obstacles = as_arrays(problem)
        plans, cpu = [], []
        for _ in range(repeats):
            c0 = time.process_time()
            plans.append(planner.plan(target, obstacles=obstacles))
            cpu.append((time.process_time() - c0) * 1000)
            count()
        result["targets"].append(
            {
                "name": problem.name,
                "target": list(problem.target),
                "obstacles": [o.to_dict() for o in problem.obstacles],
                **_summary([p.timing_ms for p in plans]),
                "cpu_median_ms": float(np.median(cpu)),
                "iterations": int(np.median([p.iterations for p in plans])),
                "steps": plans[-1].steps,
                "status": plans[-1].status,
            }
        )
    height = SWEEP_HEIGHT * standing_height(robot)
    rng = np.random.default_rng(seed)
    sweep: list[dict[str, Any]] = []
    for distance in SWEEP_DISTANCES:
        for i in range(SWEEP_DIRECTIONS):
            angle = 2 * np.pi * i / SWEEP_DIRECTIONS + np.deg2rad(rng.uniform(-5, 5))
            point = (distance * np.cos(angle), distance * np.sin(angle), height)
            plan = planner.plan(point)
            count()
            sweep.append(
                {
                    "distance": distance,
                    "direction_deg": float(np.rad2deg(angle)),
                    "target": [float(v) for v in point],
                    "ms": plan.timing_ms,
                    "iterations": plan.iterations,
                    "steps": plan.steps,
                    "status": plan.status,
                }
            )
    result["sweep"] = sweep
    result["sweep_summary"] = {
        **_summary([s["ms"] for s in sweep]),
        "reached": sum(s["status"] == "reached" for s in sweep),
        "total": len(sweep),
    }
    return result


def format_table(result: dict[str, Any]) -> str:
    """Human-readable tables of a `run_benchmark` result."""
    lines = [
        f"planning from scratch on {result['robot']}, right palm (median of repeats, wall "
        f"and CPU [ms], load {result['load']:.1f}):",
        f"  {'problem':<20} {'target [m]':<24} {'median':>7} {'min':>7} {'max':>7} {'cpu':>7} "
        f"{'iter':>5} {'steps':>5}  status",
    ]
    for t in result["targets"]:
        target = "(" + ", ".join(f"{v:.2f}" for v in t["target"]) + ")"
        lines.append(
            f"  {t['name']:<20} {target:<24} {t['median_ms']:7.1f} {t['min_ms']:7.1f} "
            f"{t['max_ms']:7.1f} {t['cpu_median_ms']:7.1f} {t['iterations']:5d} "
            f"{t['steps']:5d}  {t['status']}"
        )
    z = result["sweep"][0]["target"][2]
    lines += [
        "",
        f"sweep at z = {z:.2f} m (distance [m], direction [deg]):",
        f"  {'dist':>5} {'dir':>6} {'ms':>8} {'iter':>5} {'steps':>5}  status",
    ]
    for s in result["sweep"]:
        lines.append(
            f"  {s['distance']:5.1f} {s['direction_deg']:6.0f} {s['ms']:8.1f} {s['iterations']:5d} "
            f"{s['steps']:5d}  {s['status']}"
        )
    m = result["sweep_summary"]
    lines.append(
        f"  sweep: median {m['median_ms']:.1f} ms, min {m['min_ms']:.1f} ms, "
        f"max {m['max_ms']:.1f} ms, {m['reached']}/{m['total']} reached"
    )
    return "\n".join(lines)
