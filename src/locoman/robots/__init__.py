"""Robot descriptions and their Pinocchio models (JVRC-1 by default)."""

from locoman.robots.description import (
    SIDES,
    FrameSpec,
    RobotDescription,
    SoleGeometry,
    StepLimits,
    description_from_dict,
)
from locoman.robots.jvrc1 import jvrc1_description
from locoman.robots.robot import Robot

__all__ = [
    "SIDES",
    "FrameSpec",
    "Robot",
    "RobotDescription",
    "SoleGeometry",
    "StepLimits",
    "description_from_dict",
    "jvrc1_description",
]
