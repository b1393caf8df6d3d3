"""The sweep's checks of a run's executed footsteps: every step inside the robot's step limits,
no footprint overlapping a ground obstacle of the scene (as the planner sees it: the wall's
base grown by its clearance), and no sole sliding on the ground.

An executed step is the target the step was commanded to at its lift-off
(``footsteps_commanded``), taken from the stance foot it was commanded from (the other foot's
latest landing: a foot that steps twice in turn, the first step of a turn in place after a
walk's last step, steps from the same stance foot twice; docs/reliability.md class 87): where
the controller held that sole when it landed (``footsteps_held``, its own configuration's sole,
the landing drift included; `StepDrift` is a disturbance the walk absorbs). A step commanded
in the controller's frame is judged in it: compared with the measured sole of the stance foot
instead (``footsteps_executed``, the soles in the simulated world), a sole that slid on the
ground made steps commanded inside the limits look outside them (the door's pull in MuJoCo,
docs/reliability.md class 50). The sliding is its own check: each step as executed (between
the measured soles) against the same step as held, more than `SLIP` apart. A
footprint is the commanded one. A run without ``footsteps_held`` (older runs) takes the
stance foot from the landed soles, one without ``footsteps_commanded`` is checked on its
landed soles alone."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from locoman.geometry import other_side, relative
from locoman.robots import RobotDescription
from locoman.scenarios.scenario import Scenario
from locoman.tasks.limits import side_step_limits

TOLERANCE = 1e-6
"""[m, rad] a step this little over a limit is still inside (rounding)."""
SLIP = (0.01, 0.02)
"""[m, rad] the soles slid when a step as executed differs from the step as held by more than
this (distance, yaw) (MuJoCo's soft contacts creep by millimetres)."""


def check_footsteps(
    footsteps: list[dict[str, Any]],
    description: RobotDescription,
    scenario: Scenario,
    commanded: list[dict[str, Any]] | None = None,
    held: list[dict[str, Any]] | None = None,
) -> dict[str, list[dict[str, Any]]]:
    """``{"step_violations", "obstacle_overlaps", "foot_slips"}`` of the landed ``footsteps``,
    the ``commanded`` targets and the ``held`` soles of the same steps (defaults: the landed
    ones; see the module): each step outside its side's limits (``index`` in ``footsteps``,
    its ``step`` (dx, dy, dyaw) from the stance foot [m, m, rad] and the ``limits``), each
    commanded footprint overlapping an obstacle (``index``, the obstacle's ``label`` and the
    ``clearance`` [m], negative), and each landing at which the soles had slid
    (`foot_slips`)."""
    landed = [_pose(f) for f in footsteps]
    poses = landed if not commanded else [_pose(f) for f in commanded]
    stance = landed if not held else [_pose(f) for f in held]
    for name, given in (("commanded", poses), ("held", stance)):
        if len(given) != len(landed):
            raise ValueError(f"{len(given)} {name} steps for {len(landed)} landed ones")
    violations = []
    latest = {footsteps[0]["side"]: 0, footsteps[1]["side"]: 1}  # each foot's latest landing
    for j in range(2, len(footsteps)):  # the first two are the feet at the start
        side = footsteps[j]["side"]
        step = relative(stance[latest[other_side(side)]], poses[j])
        box = side_step_limits(description.step_limits, side)
        if np.any(step < box[:, 0] - TOLERANCE) or np.any(step > box[:, 1] + TOLERANCE):
            violations.append(
                {"index": j, "step": step.round(4).tolist(), "limits": box.round(4).tolist()}
            )
        latest[side] = j
    overlaps = []
    for obstacle in scenario.obstacles():
        for j, pose in enumerate(poses):
            gap = obstacle.clearance(pose, description.sole)[0]
            if gap < 0:
                label = getattr(obstacle, "label", "") or type(obstacle).__name__
                overlaps.append({"index": j, "label": label, "clearance": round(gap, 4)})
    return {
        "step_violations": violations,
        "obstacle_overlaps": overlaps,
        "foot_slips": foot_slips(footsteps, landed, stance),
    }


def foot_slips(
    footsteps: list[dict[str, Any]], landed: list[np.ndarray], held: list[np.ndarray]
) -> list[dict[str, Any]]:
    """The landings (index from 2) whose step as executed (from the other foot's latest landed
    sole to this one) differs from the step as held (the same two held soles) by more than
    `SLIP`: the stance foot slid while it stood, or the sole on landing; the ``slip`` is
    (dx, dy, dyaw) of the difference in the stance sole's frame [m, m, rad]."""
    latest = {footsteps[0]["side"]: 0, footsteps[1]["side"]: 1}
    slips = []
    for j in range(2, len(footsteps)):
        side = footsteps[j]["side"]
        k = latest[other_side(side)]
        change = relative(landed[k], landed[j]) - relative(held[k], held[j])
        change[2] = math.remainder(change[2], 2.0 * math.pi)
        if math.hypot(change[0], change[1]) > SLIP[0] or abs(change[2]) > SLIP[1]:
            slips.append({"index": j, "slip": change.round(4).tolist()})
        latest[side] = j
    return slips


def _pose(footstep: dict[str, Any]) -> np.ndarray:
    """(x, y, yaw) of a footstep's JSON [m, m, rad]."""
    return np.array([footstep["x"], footstep["y"], footstep["yaw"]], dtype=float)
