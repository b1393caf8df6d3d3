"""Robot descriptions: everything robot-specific, as plain data.

A humanoid is described by its URDF, the joints locked in the reduced model, the operational
frames that the rest of locoman names (soles, palms, cameras), a half-sitting posture, joint
groups and step limits. Nothing outside ``locoman.robots`` names a joint of a particular robot.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from locoman.errors import InvalidInput, RobotDescriptionError

SIDES = ("left", "right")


@dataclass(frozen=True)
class FrameSpec:
    """An operational frame added to the model: ``parent`` frame of the URDF, then an offset.

    Attributes:
        parent: name of a URDF link or joint frame.
        translation: offset of the new frame's origin in the parent frame [m].
        rpy: roll, pitch, yaw of the new frame relative to the parent [rad].
    """

    parent: str
    translation: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class SoleGeometry:
    """The sole rectangle, centred on the sole frame, x forward [m]."""

    length: float
    width: float

    def corners(self) -> np.ndarray:
        """(4, 2) corners of the rectangle in the sole frame, counter-clockwise from
        front-left [m]."""
        a, b = self.length / 2, self.width / 2
        return np.array([[a, b], [-a, b], [-a, -b], [a, -b]])


@dataclass(frozen=True)
class StepLimits:
    """Bounds of one step, for a left foot placed relative to the right one.

    ``dx``, ``dy``, ``dyaw`` are the pose of the new footprint in the frame of the previous one
    [m, m, rad]. A right step mirrors them (dy and dyaw change sign). ``dy`` has a positive lower
    bound so that the feet never cross.
    """

    dx: tuple[float, float] = (-0.20, 0.30)
    dy: tuple[float, float] = (0.17, 0.32)
    dyaw: tuple[float, float] = (-0.10, 0.45)

    def shrunk(self, distance: float, angle: float) -> StepLimits:
        """These limits moved inward by ``distance`` [m] (dx, dy) and ``angle`` [rad] (dyaw);
        InvalidInput when a margin is negative or empties a range."""
        if not (distance >= 0.0 and angle >= 0.0):
            raise InvalidInput(f"step margins must be >= 0, got {distance} m and {angle} rad")
        ranges = {}
        for name, (lo, hi), d in (
            ("dx", self.dx, distance),
            ("dy", self.dy, distance),
            ("dyaw", self.dyaw, angle),
        ):
            if lo + d >= hi - d:
                raise InvalidInput(
                    f"a step margin of {d:g} empties the {name} range [{lo:g}, {hi:g}]"
                )
            ranges[name] = (lo + d, hi - d)
        return StepLimits(**ranges)

    def as_dict(self) -> dict[str, list[float]]:
        """JSON form: ``{"dx": [lo, hi], "dy": [...], "dyaw": [...]}``."""
        return {"dx": list(self.dx), "dy": list(self.dy), "dyaw": list(self.dyaw)}


@dataclass(frozen=True)
class WalkingParams:
    """How the robot walks.

    Attributes:
        com_height: CoM height while walking [m]; low enough that the knees stay bent on the
            longest steps.
        single_support: time on one foot in a step [s].
        double_support: time on both feet between two steps [s].
        swing_height: highest point of a swinging sole above the ground [m] (JVRC-1's 0.07;
            `robot init` drafts it in proportion to the leg length).
    """

    com_height: float
    single_support: float = 0.7
    double_support: float = 0.1
    swing_height: float = 0.07


@dataclass(frozen=True)
class Servo:
    """A joint position servo of a group in MuJoCo: ``tau = kp (q_des - q) + kv (qd_des - qd)``.

    Attributes:
        kp: stiffness [N m/rad].
        kv: damping [N m s/rad].
        armature: reflected rotor inertia added to the joint [kg m^2].
        damping: passive joint damping [N m s/rad].
    """

    kp: float
    kv: float
    armature: float = 0.0
    damping: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.kp) and self.kp > 0.0):
            raise InvalidInput(f"servo kp must be finite and > 0, got {self.kp}")
        for name in ("kv", "armature", "damping"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise InvalidInput(f"servo {name} must be finite and >= 0, got {value}")


DEFAULT_SERVOS = {  # stiff, HRP-class position control; armature of a harmonic drive (~100-160)
    "legs": Servo(kp=30000.0, kv=300.0, armature=0.2, damping=1.0),
    "torso": Servo(kp=6000.0, kv=60.0, armature=0.2, damping=1.0),
    "arms": Servo(kp=1200.0, kv=12.0, armature=0.05, damping=0.5),
    "head": Servo(kp=300.0, kv=3.0, armature=0.02, damping=0.2),
    "default": Servo(kp=1000.0, kv=10.0, armature=0.05, damping=0.5),
}
"""Servos by joint group for a 60 kg humanoid (`REFERENCE_MASS` of `robot init`)."""


@dataclass(frozen=True)
class RobotDescription:
    """Everything locoman needs to know about one humanoid (a robot profile, docs/robots.md).

    Attributes:
        name: short name, e.g. ``"jvrc1"``.
        urdf_package: Python package holding the URDF (found through its ``__file__``), or None.
        urdf_path: URDF path, relative to the package folder when ``urdf_package`` is set, to
            the root of ``urdf_distribution`` when that is set, else absolute.
        locked_joints: joints removed from the reduced model, locked at ``locked_values`` (or 0).
        frames: operational frames by locoman name; must include ``left_sole``, ``right_sole``,
            ``left_palm``, ``right_palm``, ``left_camera``, ``right_camera`` and ``gaze``.
        sole: sole rectangle, centred on each sole frame.
        half_sitting: joint angles of the standing posture [rad]; joints not listed are 0.
        groups: joint groups by name (``legs``, ``torso``, ``arms``, ``head``, and per side).
        step_limits: default limits of one step (a left step; right mirrors).
        camera_hfov: horizontal field of view of the cameras [rad] (URDF sensor `hfov`).
        camera_baseline: distance between the two camera centres [m].
        urdf_distribution: installed distribution (PyPI name) whose files hold the URDF.
        urdf_extra: the locoman extra that installs that distribution, named when it is missing.
        package_paths: folders in which ``package://`` paths resolve, on the same base as
            ``urdf_path``; empty: the folder three levels above the URDF.
        walking: CoM height and step timing.
        servos: MuJoCo servo of each joint group (``default`` for joints in none).
        torque_limit_scale: servo torque limit as a multiple of the URDF effort limit.
        source: the profile file it was read from, if any.
    """

    name: str
    urdf_package: str | None
    urdf_path: str
    locked_joints: tuple[str, ...]
    frames: Mapping[str, FrameSpec]
    sole: SoleGeometry
    half_sitting: Mapping[str, float]
    groups: Mapping[str, tuple[str, ...]]
    step_limits: StepLimits = field(default_factory=StepLimits)
    locked_values: Mapping[str, float] = field(default_factory=dict)
    camera_hfov: float = 1.0
    camera_baseline: float = 0.06
    urdf_distribution: str | None = None
    urdf_extra: str | None = None
    package_paths: tuple[str, ...] = ()
    walking: WalkingParams = field(default_factory=lambda: WalkingParams(com_height=0.78))
    servos: Mapping[str, Servo] = field(default_factory=dict)
    torque_limit_scale: float = 2.0
    source: str | None = None

    REQUIRED_FRAMES = (
        "left_sole",
        "right_sole",
        "left_palm",
        "right_palm",
        "left_camera",
        "right_camera",
        "gaze",
    )

    def __post_init__(self) -> None:
        missing = [f for f in self.REQUIRED_FRAMES if f not in self.frames]
        if missing:
            raise RobotDescriptionError(
                f"robot description {self.name!r} lacks frames {missing}; "
                f"required: {list(self.REQUIRED_FRAMES)}"
            )
        if not (self.sole.length > 0 and self.sole.width > 0):
            raise RobotDescriptionError(f"sole of {self.name!r} must have positive size")
        lo, _ = self.step_limits.dy
        if lo <= self.sole.width:
            raise RobotDescriptionError(
                f"step_limits.dy lower bound {lo} m must exceed the sole width "
                f"{self.sole.width} m so that the feet never cross"
            )

    def _base(self) -> Path:
        """The folder that ``urdf_path`` and ``package_paths`` are relative to."""
        if self.urdf_package is not None:
            import importlib

            try:
                pkg = importlib.import_module(self.urdf_package)
            except ImportError as e:
                raise RobotDescriptionError(
                    f"robot {self.name!r} needs the Python package {self.urdf_package!r}: "
                    f"{self._install_hint(self.urdf_package.replace('_', '-'))}"
                ) from e
            return Path(str(pkg.__file__)).parent
        if self.urdf_distribution is not None:
            from importlib import metadata

            try:
                dist = metadata.distribution(self.urdf_distribution)
            except metadata.PackageNotFoundError as e:
                raise RobotDescriptionError(
                    f"robot {self.name!r} needs {self.urdf_distribution!r}: "
                    f"{self._install_hint(self.urdf_distribution)}"
                ) from e
            return Path(str(dist.locate_file("")))
        return Path("/")

    def _install_hint(self, distribution: str) -> str:
        if self.urdf_extra is not None:
            return f"pip install 'locoman[{self.urdf_extra}]'"
        return f"pip install {distribution}"

    def resolve_urdf(self) -> Path:
        """Absolute path of the URDF file; raises if it does not exist."""
        path = self._base() / self.urdf_path
        if not path.is_file():
            raise RobotDescriptionError(f"URDF of robot {self.name!r} not found at {path}")
        return path

    def package_dirs(self) -> list[str]:
        """Folders in which ``package://`` mesh paths of the URDF are resolved."""
        if self.package_paths:
            base = self._base()
            return [str(base / p) for p in self.package_paths]
        # package://<pkg>/meshes/... resolves against the folder that holds <pkg>/
        return [str(self.resolve_urdf().parent.parent.parent)]
