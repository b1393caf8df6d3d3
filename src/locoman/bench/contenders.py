"""``locoman bench control`` with contenders: other whole-body IK libraries on the same walk.

`locoman.bench.control` times locoman's laws; this adds, in the same process and run,
pink (`pin-pink`, weighted tasks, one QP per tick through qpsolvers and DAQP) on the same
closed kinematic loop, robot, pattern and motions: soles 6D, CoM, waist orientation, palm
position, upper-body posture, joint position and velocity limits (pink's defaults). pink has
no gaze or angular-momentum task, so its stack has 4 rows fewer (2 + 2). Priorities become weights
(1e3 feet and CoM, 1e2 waist, 10 hand, 0.1 posture) and locoman's gains [1/s] pink's
per-tick gains (``gain * dt``). A contender that is not installed is skipped with a note.
PlaCo and mink are not wired in yet (PlaCo needs its own URDF model, mink a MuJoCo one).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from locoman.bench import control
from locoman.control import Gains, standing_configuration
from locoman.geometry import yaw_rotation
from locoman.robots import Robot
from locoman.walking import PatternGenerator, walk_footsteps


def pink_ticks(
    robot: Robot, *, motion: str, steps: int = 8, stride: float = 0.2, zc: float | None = None
) -> dict[str, Any] | None:
    """Tick times of pink on the walk of `control.control_tick_benchmark`; None without pink."""
    try:
        import pink
        import pinocchio as pin
        from pink.tasks import ComTask, FrameTask, PostureTask
    except ImportError:
        return None
    dt, gains = 0.005, Gains()
    zc = robot.description.walking.com_height if zc is None else zc
    left, right = robot.half_sitting_feet()
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, zc]))
    generator = PatternGenerator(
        left, right, zc=zc, steps=walk_footsteps(left, right, steps, dx=stride)
    )
    feet = {
        side: FrameTask(robot.sole_frame(side), 1e3, 1e3, gain=gains.feet * dt)
        for side in ("left", "right")
    }
    com = ComTask(1e3, gain=gains.com * dt)
    waist = FrameTask(robot.joint_names[0], 0.0, 1e2, gain=gains.waist * dt)
    hand = FrameTask(robot.palm_frame("right"), 10.0, 0.0, gain=gains.hand * dt)
    posture = PostureTask(0.1, gain=gains.posture * dt)
    posture.set_target(q)
    tasks = [*feet.values(), com, waist, hand, posture]
    configuration = pink.Configuration(robot.model, robot.model.createData(), q)
    far = np.array([steps * stride + 0.5, -0.2, 0.6])
    ticks: list[float] = []
    cpu: list[float] = []
    while not generator.finished:
        sample = generator.sample()
        target = far if motion == "conflicting" else control._circle(sample.com, sample.t)
        start, start_cpu = time.perf_counter(), time.thread_time()
        for side, foot in (("left", sample.left), ("right", sample.right)):
            feet[side].set_target(pin.SE3(yaw_rotation(foot.yaw), np.asarray(foot.position)))
        com.set_target(np.asarray(sample.com))
        heading = 0.5 * (sample.left.yaw + sample.right.yaw)
        waist.set_target(pin.SE3(yaw_rotation(heading), np.zeros(3)))
        hand.set_target(pin.SE3(np.eye(3), target))
        v = pink.solve_ik(configuration, tasks, dt, solver="daqp")
        configuration.integrate_inplace(v, dt)
        ticks.append(time.perf_counter() - start)
        cpu.append(time.thread_time() - start_cpu)
        generator.tick()
    ms = np.array(ticks) * 1e3
    return {
        "law": "pink+daqp",
        "motion": motion,
        "median_ms": float(np.median(ms)),
        "p99_ms": float(np.percentile(ms, 99)),
        "max_ms": float(np.max(ms)),
        "cpu_median_ms": float(np.median(cpu)) * 1e3,
        "ticks": int(ms.size),
        "rows": 12 + 3 + 3 + 3 + 20,
        "certified": float("nan"),
        "max_gap": float("nan"),
        "median_gap": float("nan"),
    }


def run_benchmark() -> dict[str, Any]:
    """`control.run_benchmark` and the installed contenders on both motions."""
    result = control.run_benchmark()
    robot = Robot()
    notes = []
    for motion in control.MOTIONS:
        row = pink_ticks(robot, motion=motion)
        if row is None:
            notes.append("pink not installed: skipped")
            break
        result["control"].append(row)
    result["notes"] = [*notes, "PlaCo, mink: not wired in"]
    return result


def format_table(result: dict[str, Any]) -> str:
    """`control.format_table`, then the notes."""
    return "\n".join([control.format_table(result), *result.get("notes", [])])
