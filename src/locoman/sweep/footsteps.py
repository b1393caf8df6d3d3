"""The sweep's checks of a run's executed footsteps: every step inside the robot's step limits,
and no footprint overlapping a ground obstacle of the scene (as the planner sees it: the wall's
base grown by its clearance).

An executed step is the target the step was commanded to at its lift-off
(``footsteps_commanded``), taken from where the stance foot really landed
(``footsteps_executed``, the soles in the simulated world): the landing drift (`StepDrift`) is a
disturbance the walk absorbs, and the step commanded must be within the limits from the foot
it is taken from. A footprint is the commanded one. A run without ``footsteps_commanded``
(older runs) is checked on its landed soles alone."""

from __future__ import annotations

from typing import Any

import numpy as np

from locoman.geometry import relative
from locoman.robots import RobotDescription
from locoman.scenarios.scenario import Scenario
from locoman.tasks.limits import side_step_limits

TOLERANCE = 1e-6
"""[m, rad] a step this little over a limit is still inside (rounding)."""


def check_footsteps(
    footsteps: list[dict[str, Any]],
    description: RobotDescription,
    scenario: Scenario,
    commanded: list[dict[str, Any]] | None = None,
) -> dict[str, list[dict[str, Any]]]:
    """``{"step_violations", "obstacle_overlaps"}`` of the landed ``footsteps`` and the
    ``commanded`` targets of the same steps (default: the landed ones; see the module): each
    step outside its side's limits (``index`` in ``footsteps``, its ``step`` (dx, dy, dyaw)
    from the previous landed footprint [m, m, rad] and the ``limits``), and each commanded
    footprint overlapping an obstacle (``index``, the obstacle's ``label`` and the
    ``clearance`` [m], negative)."""
    landed = [_pose(f) for f in footsteps]
    poses = landed if not commanded else [_pose(f) for f in commanded]
    if len(poses) != len(landed):
        raise ValueError(f"{len(poses)} commanded steps for {len(landed)} landed ones")
    violations = []
    for j in range(2, len(footsteps)):  # the first two are the feet at the start
        if footsteps[j]["side"] == footsteps[j - 1]["side"]:
            continue  # not a step from the other foot
        step = relative(landed[j - 1], poses[j])
        box = side_step_limits(description.step_limits, footsteps[j]["side"])
        if np.any(step < box[:, 0] - TOLERANCE) or np.any(step > box[:, 1] + TOLERANCE):
            violations.append(
                {"index": j, "step": step.round(4).tolist(), "limits": box.round(4).tolist()}
            )
    overlaps = []
    for obstacle in scenario.obstacles():
        for j, pose in enumerate(poses):
            gap = obstacle.clearance(pose, description.sole)[0]
            if gap < 0:
                label = getattr(obstacle, "label", "") or type(obstacle).__name__
                overlaps.append({"index": j, "label": label, "clearance": round(gap, 4)})
    return {"step_violations": violations, "obstacle_overlaps": overlaps}


def _pose(footstep: dict[str, Any]) -> np.ndarray:
    """(x, y, yaw) of a footstep's JSON [m, m, rad]."""
    return np.array([footstep["x"], footstep["y"], footstep["yaw"]], dtype=float)
