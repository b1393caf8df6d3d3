"""Parameters of the MuJoCo model and of the physics loop, as frozen (hashable) data.

Everything that changes the compiled model is here, so that a hash of these dataclasses (with
the URDF and the package version) keys the model cache.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from locoman.errors import InvalidInput
from locoman.robots import Robot, Servo
from locoman.robots.description import DEFAULT_SERVOS

ServoGains = Servo
"""A joint position servo (`locoman.robots.Servo`: kp, kv, armature, damping)."""


def _default_servos() -> Mapping[str, ServoGains]:
    return MappingProxyType(dict(DEFAULT_SERVOS))


@dataclass(frozen=True)
class ContactParams:
    """Contact model of the robot's collision geometry (MuJoCo soft constraints).

    Attributes:
        sole_friction: sliding, torsional, rolling friction of the sole boxes.
        friction: the same for every other robot primitive.
        solref: (time constant [s], damping ratio) of the contact spring.
        solimp: (dmin, dmax, width [m], midpoint, power) impedance of the contact.
        sole_thickness: height of the sole boxes [m] (their bottom lies on the sole plane).
    """

    sole_friction: tuple[float, float, float] = (1.0, 0.02, 0.001)
    friction: tuple[float, float, float] = (0.8, 0.02, 0.001)
    solref: tuple[float, float] = (0.004, 1.0)
    solimp: tuple[float, float, float, float, float] = (0.95, 0.99, 0.001, 0.5, 2.0)
    sole_thickness: float = 0.02


@dataclass(frozen=True)
class SimParams:
    """Model and loop parameters.

    Attributes:
        timestep: physics step [s] (at most 2 ms).
        control_period: period of `MujocoSim.step` [s], a whole number of physics steps.
        servos: gains by joint group of the robot description (``legs``, ``torso``, ``arms``,
            ``head``); joints outside every group use ``"default"``.
        torque_limit_scale: servo torque limit as a multiple of the URDF effort limit, or None
            for unlimited torques.
        contact: contact parameters.
        fall_height: the robot has fallen when its base is lower than this fraction of its
            half-sitting height ...
        fall_tilt: ... or its z axis tilted by more than this from that of the commanded base
            orientation (the last ``q_des``'s free flyer; the vertical before any) [rad] ...
        max_speed: the simulation diverged when a generalized speed exceeds this [m/s, rad/s].
        grasp_tolerance: the palm must be this close to an object's surface to grasp it [m].
        camera_size: (width, height) of the robot's camera images [px]; with the description's
            horizontal field of view it sets the cameras' vertical one.
        track_camera_offset: position of the video camera from the robot's base, world axes [m].
    """

    timestep: float = 0.001
    control_period: float = 0.005
    servos: Mapping[str, ServoGains] = field(default_factory=_default_servos)
    torque_limit_scale: float | None = 2.0
    contact: ContactParams = field(default_factory=ContactParams)
    fall_height: float = 0.55
    fall_tilt: float = math.radians(45.0)
    max_speed: float = 100.0
    grasp_tolerance: float = 0.03
    camera_size: tuple[int, int] = (320, 240)
    track_camera_offset: tuple[float, float, float] = (-1.4, -2.8, 0.8)

    def __post_init__(self) -> None:
        if not (0.0 < self.timestep <= 0.002):
            raise InvalidInput(f"timestep must be in (0, 0.002] s, got {self.timestep}")
        ratio = self.control_period / self.timestep
        if self.control_period <= 0.0 or abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise InvalidInput(
                f"control_period {self.control_period} s must be a positive multiple of the "
                f"timestep {self.timestep} s"
            )
        if "default" not in self.servos:
            raise InvalidInput(
                f"servos needs a 'default' entry; given: {', '.join(sorted(self.servos))}"
            )
        if not 0.0 < self.fall_height < 1.0:
            raise InvalidInput(f"fall_height must be a fraction in (0, 1), got {self.fall_height}")
        if self.torque_limit_scale is not None and not self.torque_limit_scale > 0.0:
            raise InvalidInput(f"torque_limit_scale must be > 0, got {self.torque_limit_scale}")

    @staticmethod
    def for_robot(robot: Robot) -> SimParams:
        """The defaults with the servos and torque limit scale of the robot's profile (where
        it gives servos; it must then give a ``default`` group)."""
        d = robot.description
        if not d.servos:
            return SimParams(torque_limit_scale=d.torque_limit_scale)
        servos = MappingProxyType(dict(d.servos))
        return SimParams(servos=servos, torque_limit_scale=d.torque_limit_scale)

    @property
    def substeps(self) -> int:
        """Physics steps per control period."""
        return round(self.control_period / self.timestep)

    def key(self) -> str:
        """A stable text form of every parameter that shapes the compiled model."""
        servos = sorted((k, v) for k, v in self.servos.items())
        return repr(
            (
                self.timestep,
                servos,
                self.torque_limit_scale,
                self.contact,
                self.camera_size,
                self.track_camera_offset,
            )
        )
