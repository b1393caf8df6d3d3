"""Tasks of the augmented robot (robot + virtual footstep chain): errors and Jacobians.

Listed in the planner's priority order (docs/planning.md): bounds (joint and step limits), CoM
in the support polygon, self-collision, footprint separation and obstacle clearance, soles on
the final footprints, the hand, the gaze, the posture (and the nominal step of the chain).
"""

from locoman.tasks.base import BoundTask, MinimumTask, Task
from locoman.tasks.com_polygon import ComPolygonTask
from locoman.tasks.footprint_separation import FootprintSeparationTask
from locoman.tasks.gaze import GazeTask
from locoman.tasks.hand import HandTask
from locoman.tasks.limits import JointLimitsTask, StepLimitsTask, side_step_limits
from locoman.tasks.nominal_step import NominalStepTask
from locoman.tasks.obstacle_clearance import ObstacleClearanceTask
from locoman.tasks.obstacles import DiscObstacle, Obstacle, PolygonObstacle
from locoman.tasks.posture import PostureTask
from locoman.tasks.self_collision import SelfCollisionTask
from locoman.tasks.sole import SoleTask
from locoman.tasks.state import AugmentedState

__all__ = [
    "AugmentedState",
    "BoundTask",
    "ComPolygonTask",
    "DiscObstacle",
    "FootprintSeparationTask",
    "GazeTask",
    "HandTask",
    "JointLimitsTask",
    "MinimumTask",
    "NominalStepTask",
    "Obstacle",
    "ObstacleClearanceTask",
    "PolygonObstacle",
    "PostureTask",
    "SelfCollisionTask",
    "SoleTask",
    "StepLimitsTask",
    "Task",
    "side_step_limits",
]
