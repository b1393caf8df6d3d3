"""``locoman bench balance``: 6-step walks in a simulator, the measured ZMP against the soles.

Three walks of `STEPS` steps from the robot's walking stance, scaled to its step limits (one
left step in the frame of the previous footprint: dx, dy, dyaw in `StepLimits`): ``forward``
half its longest stride, ``sideways`` the leading foot a quarter of its widest step beyond
the stance, ``turning`` the leading foot a quarter of its largest turn each pair of steps
(`walk_footsteps`). Each walk runs the run's control loop (pattern generator, stack of tasks,
the walking stabilizer in MuJoCo) until the final double support has ended and `SETTLE` more.
Every control period the simulator's ZMP (MuJoCo: from the sole contact forces; kinematic:
the multibody ZMP) is measured against its support polygon (the hull of the soles' contact
points); the share of periods with the ZMP inside it, its smallest margin [m], and whether
the robot fell are reported. The acceptance of issue 16: inside 95 % of the time, no fall.
"""

from __future__ import annotations

import math
import os
import time
from typing import Any

import numpy as np

from locoman.errors import UnknownChoice
from locoman.geometry import Footstep
from locoman.robots import Robot
from locoman.simulators import SIMS
from locoman.walking import walk_footsteps

STEPS = 6
SETTLE = 1.0  # [s] after the final double support
INSIDE = 0.95  # share of periods the ZMP must stay inside the support polygon
MOTIONS = ("forward", "sideways", "turning")


def motion(robot: Robot, name: str) -> dict[str, float]:
    """The ``walk_footsteps`` increments (dx [m], dy [m], dyaw [rad]) of walk ``name``."""
    limits = robot.description.step_limits
    left, right = robot.half_sitting_feet()
    stance = math.hypot(left.x - right.x, left.y - right.y)
    if name == "forward":
        return {"dx": 0.5 * limits.dx[1]}
    if name == "sideways":  # the leading foot steps 2 dy beyond the stance
        return {"dy": 0.25 * (limits.dy[1] - stance)}
    if name == "turning":  # the leading foot turns by 2 dyaw
        return {"dyaw": 0.25 * limits.dyaw[1]}
    raise UnknownChoice("walk", name, MOTIONS)


def footsteps(robot: Robot, increments: dict[str, float]) -> tuple[Footstep, ...]:
    """The `STEPS`-step walk from the robot's stance by ``increments`` (`motion`)."""
    left, right = robot.half_sitting_feet()
    get = increments.get
    return walk_footsteps(
        left, right, STEPS, dx=get("dx", 0.0), dy=get("dy", 0.0), dyaw=get("dyaw", 0.0)
    )


def walk_balance(robot: Robot, name: str, *, sim: str = "mujoco") -> dict[str, Any]:
    """Walk ``name`` (`MOTIONS`) on simulator ``sim``; its ZMP measurements (the module)."""
    from locoman.control.controller import WholeBodyController
    from locoman.scenarios.loop import ControlLoop, Reference
    from locoman.scenarios.recorder import Recorder
    from locoman.scenarios.settings import RunSettings
    from locoman.scenarios.start import ready
    from locoman.walking import PatternGenerator

    control = RunSettings().for_robot(robot).control
    simulator = _simulator(sim, robot)
    q0 = ready(robot, control.zc)
    simulator.reset(q0)
    controller = WholeBodyController(
        robot,
        law=control.law,
        gains=control.gains,
        dt=simulator.params.control_period,
        posture_threshold=control.posture_threshold,
    )
    recorder = Recorder(robot)
    loop = ControlLoop(simulator, controller, settings=control, recorder=recorder)
    controller.set_posture(loop.q_ref)
    left, right = robot.half_sitting_feet()
    increments = motion(robot, name)
    steps = footsteps(robot, increments)
    generator = PatternGenerator(
        left, right, zc=control.zc, steps=steps, timing=control.timing, dt=loop.dt
    )
    end = generator.phases[-1].end * loop.dt + SETTLE
    start = time.perf_counter()
    fall = None
    while loop.t < end and fall is None:
        sample = generator.sample()
        tick = loop.tick(Reference(sample, footprints=generator.footprints, generator=generator))
        fall = tick.verdict.reason if tick.verdict is not None else None
    wall = time.perf_counter() - start
    margins = np.asarray(recorder.rows["zmp_margin"], dtype=float)
    inside = np.nan_to_num(margins, nan=-1.0) >= 0.0
    return {
        "motion": name,
        "increments": increments,
        "steps": len(steps),
        "landed": len(loop.footsteps),
        "periods": len(margins),
        "inside": float(np.mean(inside)) if len(margins) else 0.0,
        "min_margin": float(np.nanmin(margins)) if np.isfinite(margins).any() else math.nan,
        "fell": fall,
        "sim_time": loop.t,
        "wall_s": wall,
    }


def _simulator(name: str, robot: Robot) -> Any:
    """An empty world of simulator ``name`` for ``robot``."""
    if name == "kinematic":
        from locoman.sim.kinematic import KinematicSim

        return KinematicSim(robot, ())
    if name == "mujoco":
        from locoman.sim import MujocoSim

        return MujocoSim(robot, ())
    raise UnknownChoice("simulator", name, SIMS)


def run_benchmark(*, robot: Robot | None = None, sim: str = "mujoco") -> dict[str, Any]:
    """The three walks of the module on ``sim`` (JVRC-1 when ``robot`` is None).

    Returns:
        ``{"robot", "sim", "load", "inside_required", "walks": [{motion, increments, steps,
        landed, periods, inside, min_margin, fell, sim_time, wall_s}, ...]}`` (load: the
        1-minute load average at the start; ``fell``: the reason, or None).
    """
    robot = Robot() if robot is None else robot
    load = os.getloadavg()[0]
    walks = [walk_balance(robot, name, sim=sim) for name in MOTIONS]
    return {
        "robot": robot.description.name,
        "sim": sim,
        "load": load,
        "inside_required": INSIDE,
        "walks": walks,
    }


def format_table(result: dict[str, Any]) -> str:
    """The walks as a table: share inside, smallest margin, fall."""
    lines = [
        f"{STEPS}-step walks of {result['robot']} on {result['sim']} (load {result['load']:.1f}):"
        f" measured ZMP inside the support polygon (required {result['inside_required']:.0%})",
        f"  {'walk':<9} {'per step':<22} {'landed':>6} {'inside':>7} {'min margin':>11}  result",
    ]
    for w in result["walks"]:
        per = ", ".join(f"{k} {v:.3f}" for k, v in w["increments"].items())
        ok = w["fell"] is None and w["inside"] >= result["inside_required"]
        outcome = w["fell"] or ("ok" if ok else "ZMP outside too often")
        lines.append(
            f"  {w['motion']:<9} {per:<22} {w['landed']:>3}/{w['steps']:<2} {w['inside']:>7.1%} "
            f"{w['min_margin'] * 100:>8.1f} cm  {outcome}"
        )
    return "\n".join(lines)
