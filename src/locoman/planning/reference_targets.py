"""Six planning problems scaled to a robot, for its benchmark and its tests.

Every distance is a multiple of the robot's standing height ``h``: the height of its CoM at
half-sitting [m] (about 0.85 m for an adult-sized humanoid). The targets: a ball on the ground
at 2.4 h ahead, a table-height point to the side, a point behind, a point the hand reaches
without a step (just ahead of the palm at half-sitting), a point beyond a disc obstacle, and a
point far to the side.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from locoman.robots import Robot
from locoman.tasks.obstacles import DiscObstacle


@dataclass(frozen=True)
class ReferenceTarget:
    """A palm target [m] in the world, with the ground obstacles around it; ``no_step``: the
    robot should reach it without stepping."""

    name: str
    target: tuple[float, float, float]
    obstacles: tuple[DiscObstacle, ...] = ()
    no_step: bool = False


def standing_height(robot: Robot) -> float:
    """Height of the CoM at half-sitting [m]."""
    return float(robot.com(robot.half_sitting())[2])


def reference_targets(robot: Robot) -> list[ReferenceTarget]:
    """The six problems of the module docstring, for the right hand, scaled to ``robot``."""
    h = standing_height(robot)
    palm = robot.frame_placement(robot.palm_frame("right"), robot.half_sitting()).translation

    def at(x: float, y: float, z: float) -> tuple[float, float, float]:
        return (round(x * h, 3), round(y * h, 3), round(z * h, 3))

    near = (float(palm[0]) + 0.1 * h, float(palm[1]), float(palm[2]) + 0.1 * h)
    return [
        ReferenceTarget("ground ball", at(2.4, 0.0, 0.15)),
        ReferenceTarget("table to the side", at(0.5, -1.2, 0.9)),
        ReferenceTarget("behind", at(-1.4, 0.2, 0.9)),
        ReferenceTarget("in reach", tuple(round(v, 3) for v in near), no_step=True),  # type: ignore[arg-type]
        ReferenceTarget(
            "beyond an obstacle",
            at(2.4, 0.0, 0.9),
            obstacles=(DiscObstacle(round(1.2 * h, 3), 0.0, round(0.2 * h, 3)),),
        ),
        ReferenceTarget("far to the side", at(0.0, -3.5, 0.9)),
    ]


def as_arrays(target: ReferenceTarget) -> tuple[np.ndarray, list[DiscObstacle]]:
    """The target as an array and its obstacles as a list, for `FootstepPlanner.plan`."""
    return np.array(target.target), list(target.obstacles)
