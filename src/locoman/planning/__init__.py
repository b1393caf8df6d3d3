"""Footstep and posture planning on the robot augmented by its virtual footstep chain.

`FootstepPlanner.plan` returns a `Plan` (footsteps, final posture, JSON form); obstacles on the
ground are `DiscObstacle` and `PolygonObstacle`. `Replanner` keeps a plan up to date while the
robot walks and the target moves (`ReplanResult`). `GraspStance`: what a plan's final stance
must allow beyond the grasp (the door's pull).
"""

from locoman.geometry import Footstep
from locoman.planning.augmented import AugmentedRobot
from locoman.planning.chain import FootstepChain
from locoman.planning.hierarchy import TrustRegion
from locoman.planning.plan import Plan, RobotFrames
from locoman.planning.planner import FootstepPlanner
from locoman.planning.replanner import Replanner, ReplanResult
from locoman.tasks.grasp_stance import GraspStance
from locoman.tasks.obstacles import DiscObstacle, PolygonObstacle

__all__ = [
    "AugmentedRobot",
    "DiscObstacle",
    "Footstep",
    "FootstepChain",
    "FootstepPlanner",
    "GraspStance",
    "Plan",
    "PolygonObstacle",
    "ReplanResult",
    "Replanner",
    "RobotFrames",
    "TrustRegion",
]
