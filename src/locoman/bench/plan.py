"""Benchmark of planning from scratch: the ground ball at 2 m, and a sweep of targets around.

``run_benchmark`` returns plain data (JSON-ready); ``format_table`` prints it. The planner and
the robot are built once, outside the timings; each plan's time is its own wall time.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from locoman.bench.progress import Counter, Report

BALL = (2.0, 0.0, 0.10)
SWEEP_DISTANCES = (0.5, 1.0, 2.0, 3.0, 4.0)  # [m]
SWEEP_DIRECTIONS = 8
SWEEP_HEIGHT = 0.8  # [m]


def _summary(times: list[float]) -> dict[str, float]:
    return {
        "median_ms": float(np.median(times)),
        "min_ms": float(np.min(times)),
        "max_ms": float(np.max(times)),
    }


def run_benchmark(
    *, repeats: int = 5, seed: int = 0, progress: Report | None = None
) -> dict[str, Any]:
    """Plan the ground ball at (2.0, 0, 0.10) ``repeats`` times with the right hand, then a
    sweep of palm targets at 0.8 m height, 0.5 to 4 m away in 8 directions (jittered by up to
    5 degrees with ``seed``).

    Returns:
        ``{"ball": {target, median_ms, min_ms, max_ms, iterations, steps, status},
        "sweep": [{distance, direction_deg, target, ms, iterations, steps, status}, ...],
        "sweep_summary": {median_ms, min_ms, max_ms, reached, total}}``; ``progress`` hears of
        every plan timed.
    """
    from locoman.planning.planner import FootstepPlanner
    from locoman.robots import Robot

    planner = FootstepPlanner(Robot())
    planner.plan(BALL)  # warm-up: imports and first-call costs stay out of the timings
    count = Counter(repeats + len(SWEEP_DISTANCES) * SWEEP_DIRECTIONS, progress)
    ball = []
    for _ in range(repeats):
        ball.append(planner.plan(BALL))
        count()
    result: dict[str, Any] = {
        "ball": {
            "target": list(BALL),
            **_summary([p.timing_ms for p in ball]),
            "iterations": int(np.median([p.iterations for p in ball])),
            "steps": ball[-1].steps,
            "status": ball[-1].status,
        }
    }
    rng = np.random.default_rng(seed)
    sweep: list[dict[str, Any]] = []
    for distance in SWEEP_DISTANCES:
        for i in range(SWEEP_DIRECTIONS):
            angle = 2 * np.pi * i / SWEEP_DIRECTIONS + np.deg2rad(rng.uniform(-5, 5))
            target = (distance * np.cos(angle), distance * np.sin(angle), SWEEP_HEIGHT)
            plan = planner.plan(target)
            count()
            sweep.append(
                {
                    "distance": distance,
                    "direction_deg": float(np.rad2deg(angle)),
                    "target": [float(v) for v in target],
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
    b = result["ball"]
    lines = [
        "planning from scratch, right palm -> ball at "
        f"({b['target'][0]:.2f}, {b['target'][1]:.2f}, {b['target'][2]:.2f}) m",
        f"  median {b['median_ms']:.1f} ms  min {b['min_ms']:.1f} ms  max {b['max_ms']:.1f} ms  "
        f"iterations {b['iterations']}  steps {b['steps']}  {b['status']}",
        "",
        f"sweep at z = {SWEEP_HEIGHT} m (distance [m], direction [deg]):",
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
