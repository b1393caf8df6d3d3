"""Robot descriptions (profiles) and their Pinocchio models: JVRC-1 by default, Talos, G1, or
any humanoid from its profile file.

`Robot` and `load_robot` (and Pinocchio with them) load on first use, so that the command
line's parsers, which only need `add_robot_argument`, stay fast.
"""

from typing import TYPE_CHECKING, Any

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
from locoman.robots.registry import BUILTIN, add_robot_argument, load_description

if TYPE_CHECKING:
    from locoman.robots.robot import Robot, load_robot


def __getattr__(name: str) -> Any:
    if name in ("Robot", "load_robot"):
        from locoman.robots import robot

        return getattr(robot, name)
    raise AttributeError(f"module 'locoman.robots' has no attribute {name!r}")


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
