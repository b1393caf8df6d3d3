"""The sweep's checks of a run's executed footsteps (``footsteps_executed``, the soles where
they landed in the simulated world): every step inside the robot's step limits, and no
footprint overlapping a ground obstacle of the scene (as the planner sees it: the wall's base
grown by its clearance)."""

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
    footsteps: list[dict[str, Any]], description: RobotDescription, scenario: Scenario
) -> dict[str, list[dict[str, Any]]]:
    """``{"step_violations", "obstacle_overlaps"}``: each step outside its side's limits
    (``index`` in ``footsteps``, its ``step`` (dx, dy, dyaw) from the previous footprint
    [m, m, rad] and the ``limits``), and each footprint overlapping an obstacle (``index``,
    the obstacle's ``label`` and the ``clearance`` [m], negative)."""
    poses = [np.array([f["x"], f["y"], f["yaw"]], dtype=float) for f in footsteps]
    violations = []
    for j in range(2, len(footsteps)):  # the first two are the feet at the start
        if footsteps[j]["side"] == footsteps[j - 1]["side"]:
            continue  # not a step from the other foot
        step = relative(poses[j - 1], poses[j])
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
