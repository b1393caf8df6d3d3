"""Robot descriptions (profiles) and their Pinocchio models: JVRC-1 by default, Talos, G1, or
any humanoid from its profile file."""

from locoman.robots.description import (
    SIDES,
    FrameSpec,
    RobotDescription,
    Servo,
    SoleGeometry,
    StepLimits,
    WalkingParams,
)
from locoman.robots.profile import profile_from_dict, profile_to_toml, read_profile
from locoman.robots.registry import (
    BUILTIN,
    add_robot_argument,
    load_description,
    load_robot,
)
from locoman.robots.robot import Robot

__all__ = [
    "BUILTIN",
    "SIDES",
    "FrameSpec",
    "Robot",
    "RobotDescription",
    "Servo",
    "SoleGeometry",
    "StepLimits",
    "WalkingParams",
    "add_robot_argument",
    "load_description",
    "load_robot",
    "profile_from_dict",
    "profile_to_toml",
    "read_profile",
]
