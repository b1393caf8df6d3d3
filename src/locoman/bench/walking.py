"""``locoman bench walking``: the pattern generator planning a whole walk, and its online tick.

A 6-step walk of 0.2 m strides on the default robot's stance (7 footsteps with the closing
one), at its walking CoM height (JVRC-1: 0.78 m), 0.7 s single + 0.1 s double support,
200 Hz: `PatternGenerator` built on the plan, then `generate_walk` (CoM, ZMP, supports and
feet trajectories to the end of the final double support). The online tick and the cost of
a footstep change come from `locoman.bench.walking_tick.tick_time_benchmark` (a 10-step
walk, the last step moved at every landing). PlaCo's `WalkPatternGenerator` plans the same
footsteps with the same supports beside it (`locoman.bench.placo_walk`), interleaved trial by
trial.
"""

from __future__ import annotations

import os
from dataclasses import asdict
from typing import Any

import numpy as np

from locoman.bench.placo_walk import PlacoWalk
from locoman.bench.progress import Counter, Report
from locoman.bench.stopwatch import Stopwatch
from locoman.bench.walking_tick import tick_time_benchmark
from locoman.walking import PatternGenerator, StepTiming, generate_walk, walk_footsteps

BUDGET_WALK_MS = 5.0  # median, a 6-step walk planned
BUDGET_TICK_MS = 0.02  # median online tick


def walk_plan_times(
    *, trials: int = 50, steps: int = 6, stride: float = 0.2, progress: Report | None = None
) -> dict[str, Any]:
    """Wall and CPU times [ms] of planning a walk of ``steps`` of ``stride`` [m], ``trials``
    times (``progress`` hears of each), and PlaCo's on the same footsteps in the same trials
    (``placo``; None without placo)."""
    from locoman.robots import Robot

    robot = Robot.load()
    left, right = robot.half_sitting_feet()
    walking = robot.description.walking
    zc = walking.com_height
    footsteps = walk_footsteps(left, right, steps, dx=stride)
    timing = StepTiming(
        single_support=walking.single_support, double_support=walking.double_support
    )
    try:
        placo: PlacoWalk | None = PlacoWalk(robot, left, right, footsteps, zc=zc, timing=timing)
    except ImportError:
        placo = None
    laps: list[Stopwatch] = []
    placo_laps: list[Stopwatch] = []
    count = Counter(trials, progress)
    for _ in range(trials):
        with Stopwatch() as lap:
            walk = generate_walk(
                PatternGenerator(left, right, zc=zc, steps=footsteps, timing=timing)
            )
        laps.append(lap)
        if placo is not None:
            with Stopwatch() as lap:
                placo()
            placo_laps.append(lap)
        count()
    return {
        "steps": steps,
        "samples": len(walk.t),
        **_times(laps),
        "trials": trials,
        "placo": None
        if placo is None
        else {
            "supports": placo.supports,
            "duration_s": placo.duration,
            **_times(placo_laps),
        },
    }


def _times(laps: list[Stopwatch]) -> dict[str, float]:
    """Median and p99 of the wall times, medians of the CPU times and of the waits for a core
    (the run queue: the machine's load) [ms]."""
    ms = [lap.wall_ms for lap in laps]
    return {
        "median_ms": float(np.median(ms)),
        "p99_ms": float(np.percentile(ms, 99)),
        "cpu_median_ms": float(np.median([lap.cpu_ms for lap in laps])),
        "waited_median_ms": float(np.median([lap.waited_ms for lap in laps])),
    }


def run_benchmark(*, trials: int = 50, progress: Report | None = None) -> dict[str, Any]:
    """The walk planned (``trials`` times, reported to ``progress``), the online tick, the
    budgets and the load."""
    load = os.getloadavg()[0]
    walk = walk_plan_times(trials=trials, progress=progress)
    tick = asdict(tick_time_benchmark())
    return {
        "load": load,
        "walk": walk,
        "tick": tick,
        "budget": {
            "walk_ms": BUDGET_WALK_MS,
            "tick_ms": BUDGET_TICK_MS,
            "walk_ok": walk["median_ms"] <= BUDGET_WALK_MS,
            "tick_ok": tick["median_ms"] <= BUDGET_TICK_MS,
        },
    }


def format_table(result: dict[str, Any]) -> str:
    """The benchmark as a text table."""
    walk, tick, budget = result["walk"], result["tick"], result["budget"]

    def verdict(ok: bool) -> str:
        return "OK" if ok else "MISSED"

    planned = f"walk planned ({walk['steps']} steps, {walk['samples']} samples)"
    return "\n".join(
        [
            f"pattern generator, load {result['load']:.2f}",
            f"{'':<44} {'median':>9} {'p99':>9} {'count':>6}  budget",
            f"{'':<44} {'[ms]':>9} {'[ms]':>9}",
            f"{planned:<44} {walk['median_ms']:9.3f} {walk['p99_ms']:9.3f} {walk['trials']:6d}"
            f"  <= {budget['walk_ms']} ms: {verdict(budget['walk_ok'])}",
            *_cpu_rows(walk),
            *_placo_rows(walk.get("placo")),
            f"{'online tick':<44} {tick['median_ms']:9.4f} {tick['p99_ms']:9.4f} {tick['ticks']:6d}"
            f"  <= {budget['tick_ms']} ms: {verdict(budget['tick_ok'])}",
            f"{'footstep change (last step moved)':<44} {tick['change_median_ms']:9.3f}"
            f" {'':>9} {tick['changes']:6d}",
        ]
    )


def _placo_rows(placo: dict[str, Any] | None) -> list[str]:
    """PlaCo's rows of the table (a note when it is not installed)."""
    if placo is None:
        return ["PlaCo's WalkPatternGenerator: placo not installed, skipped"]
    name = f"PlaCo, the same footsteps ({placo['supports']} supports)"
    return [
        f"{name:<44} {placo['median_ms']:9.3f} {placo['p99_ms']:9.3f}",
        *_cpu_rows(placo),
    ]


def _cpu_rows(times: dict[str, float]) -> list[str]:
    """The CPU and run-queue rows under a wall-time row."""
    return [
        f"{'  the same, CPU time of the thread':<44} {times['cpu_median_ms']:9.3f}",
        f"{'  the same, waiting for a core (load)':<44} {times['waited_median_ms']:9.3f}",
    ]
