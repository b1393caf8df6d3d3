"""Timing of the controller: one tick (targets + kinematics + tasks + law) of the full stack.

A closed kinematic loop (the commanded configuration becomes the next one) walks 8 steps of
0.2 m on JVRC-1 with every task of the stack in: feet, CoM, waist, angular momentum, hand (its
threshold set so that it enters at once), gaze and posture. Each law is timed over the same walk.
``locoman bench control`` prints `format_table`, with the pattern generator's tick beside it
(`locoman.walking.tick_time_benchmark`).
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from locoman.control.controller import LAWS, WholeBodyController
from locoman.control.standing import standing_configuration
from locoman.robots import Robot
from locoman.walking import Footstep, PatternGenerator, tick_time_benchmark, walk_footsteps

BUDGET_CONTROL_MS = 1.0  # median controller tick, full stack
BUDGET_WALK_MS = 0.1  # median pattern-generator tick


@dataclass(frozen=True)
class ControlTimes:
    """Wall-clock cost of one controller tick [ms] over a walk.

    Attributes:
        law: the resolution law.
        median_ms, p99_ms, max_ms: wall time of one tick (`track` + `step`).
        cpu_median_ms: median CPU time of the thread in one tick (what the tick costs when
            other processes share the cores).
        ticks: number of ticks timed.
        rows: rows of the stack (all levels) in a tick.
    """

    law: str
    median_ms: float
    p99_ms: float
    max_ms: float
    cpu_median_ms: float
    ticks: int
    rows: int


def control_tick_benchmark(
    robot: Robot, *, law: str, steps: int = 8, stride: float = 0.2, zc: float | None = None
) -> ControlTimes:
    """Time every tick of the full stack with ``law`` on a walk of ``steps`` of ``stride`` [m]
    at CoM height ``zc`` [m] (the robot's walking height when None), from its half-sitting
    feet."""
    zc = robot.description.walking.com_height if zc is None else zc
    q_half = robot.half_sitting()
    y = robot.frame_placement(robot.sole_frame("left"), q_half).translation[1]
    left, right = Footstep("left", 0.0, y), Footstep("right", 0.0, -y)
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, zc]))
    generator = PatternGenerator(
        left, right, zc=zc, steps=walk_footsteps(left, right, steps, dx=stride)
    )
    controller = WholeBodyController(robot, law=law, posture_threshold=1e3)
    controller.set_posture(q)
    target = np.array([steps * stride + 0.5, -0.2, 0.6])
    controller.set_gaze_target(target)
    controller.set_hand_target(target)
    ticks: list[float] = []
    cpu: list[float] = []
    while not generator.finished:
        sample = generator.sample()
        start, start_cpu = time.perf_counter(), time.thread_time()
        controller.track(sample)
        q = controller.step(q).q_des
        ticks.append(time.perf_counter() - start)
        cpu.append(time.thread_time() - start_cpu)
        generator.tick()
    ms = np.array(ticks) * 1e3
    return ControlTimes(
        law=law,
        median_ms=float(np.median(ms)),
        p99_ms=float(np.percentile(ms, 99)),
        max_ms=float(np.max(ms)),
        cpu_median_ms=float(np.median(cpu)) * 1e3,
        ticks=int(ms.size),
        rows=sum(e.error.size for level in controller.levels for e in level.tasks),
    )


def run_benchmark() -> dict[str, Any]:
    """Controller ticks of every law and the pattern generator's tick, with the budgets."""
    robot = Robot()
    laws = {law: asdict(control_tick_benchmark(robot, law=law)) for law in LAWS}
    walk = asdict(tick_time_benchmark())
    return {
        "robot": robot.description.name,
        "nv": robot.nv,
        "control": laws,
        "walking": walk,
        "budget": {
            "control_ms": BUDGET_CONTROL_MS,
            "walking_ms": BUDGET_WALK_MS,
            "control_ok": {law: t["median_ms"] <= BUDGET_CONTROL_MS for law, t in laws.items()},
            "walking_ok": walk["median_ms"] <= BUDGET_WALK_MS,
        },
    }


def format_table(result: dict[str, Any]) -> str:
    """The benchmark as a text table: median, p99 and max per tick, and the budgets."""
    budget = result["budget"]
    lines = [
        f"{'tick':<38} {'median':>9} {'p99':>9} {'max':>9} {'cpu med':>9} {'ticks':>6}  budget",
        f"{'':<38} {'[ms]':>9} {'[ms]':>9} {'[ms]':>9} {'[ms]':>9}",
    ]
    for law, t in result["control"].items():
        ok = "OK" if budget["control_ok"][law] else "MISSED"
        name = f"controller {law} ({t['rows']} rows, nv {result['nv']})"
        lines.append(
            f"{name:<38} {t['median_ms']:9.3f} {t['p99_ms']:9.3f} {t['max_ms']:9.3f} "
            f"{t['cpu_median_ms']:9.3f} {t['ticks']:6d}  <= {budget['control_ms']} ms median: {ok}"
        )
    w = result["walking"]
    ok = "OK" if budget["walking_ok"] else "MISSED"
    lines.append(
        f"{'pattern generator':<38} {w['median_ms']:9.3f} {w['p99_ms']:9.3f} {w['max_ms']:9.3f} "
        f"{'':>9} {w['ticks']:6d}  <= {budget['walking_ms']} ms median: {ok}"
    )
    return "\n".join(lines)
