"""Robot descriptions: everything robot-specific, as plain data.

A humanoid is described by its URDF, the joints locked in the reduced model, the operational
frames that the rest of locoman names (soles, palms, cameras), a half-sitting posture, joint
groups and step limits. Nothing outside ``locoman.robots`` names a joint of a particular robot.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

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
class RobotDescription:
    """Everything locoman needs to know about one humanoid.

    Attributes:
        name: short name, e.g. ``"jvrc1"``.
        urdf_package: Python package holding the URDF (found through its ``__file__``), or None
            when ``urdf_path`` is absolute.
        urdf_path: URDF path, relative to the package folder when ``urdf_package`` is set.
        locked_joints: joints removed from the reduced model, locked at ``locked_values`` (or 0).
        frames: operational frames by locoman name; must include ``left_sole``, ``right_sole``,
            ``left_palm``, ``right_palm``, ``left_camera``, ``right_camera`` and ``gaze``.
        sole: sole rectangle, centred on each sole frame.
        half_sitting: joint angles of the standing posture [rad]; joints not listed are 0.
        groups: joint groups by name (``legs``, ``torso``, ``arms``, ``head``, and per side).
        step_limits: default limits of one step (a left step; right mirrors).
        camera_hfov: horizontal field of view of the cameras [rad] (URDF sensor `hfov`).
        camera_baseline: distance between the two camera centres [m].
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

    def resolve_urdf(self) -> Path:
        """Absolute path of the URDF file; raises if it does not exist."""
        if self.urdf_package is None:
            path = Path(self.urdf_path)
        else:
            import importlib

            try:
                pkg = importlib.import_module(self.urdf_package)
            except ImportError as e:
                raise RobotDescriptionError(
                    f"robot {self.name!r} needs the Python package {self.urdf_package!r}: "
                    f"pip install {self.urdf_package.replace('_', '-')}"
                ) from e
            path = Path(str(pkg.__file__)).parent / self.urdf_path
        if not path.is_file():
            raise RobotDescriptionError(f"URDF of robot {self.name!r} not found at {path}")
        return path

    def package_dirs(self) -> list[str]:
        """Folders in which ``package://`` mesh paths of the URDF are resolved."""
        # package://<pkg>/meshes/... resolves against the folder that holds <pkg>/
        return [str(self.resolve_urdf().parent.parent.parent)]

    @staticmethod
    def from_toml(path: str | Path) -> RobotDescription:
        """Load a description from a TOML file (same fields as the dataclass)."""
        try:
            raw = tomllib.loads(Path(path).read_text())
        except (OSError, tomllib.TOMLDecodeError) as e:
            raise RobotDescriptionError(f"cannot read robot description {path}: {e}") from e
        return description_from_dict(raw)


def _frame(raw: Mapping[str, Any]) -> FrameSpec:
    return FrameSpec(
        parent=str(raw["parent"]),
        translation=tuple(float(v) for v in raw.get("translation", (0, 0, 0))),  # type: ignore[arg-type]
        rpy=tuple(float(v) for v in raw.get("rpy", (0, 0, 0))),  # type: ignore[arg-type]
    )


def description_from_dict(raw: Mapping[str, Any]) -> RobotDescription:
    """Build a description from plain data (a parsed TOML or JSON document)."""
    try:
        limits = raw.get("step_limits", {})
        return RobotDescription(
            name=str(raw["name"]),
            urdf_package=raw.get("urdf_package"),
            urdf_path=str(raw["urdf_path"]),
            locked_joints=tuple(raw.get("locked_joints", ())),
            locked_values=dict(raw.get("locked_values", {})),
            frames={k: _frame(v) for k, v in raw["frames"].items()},
            sole=SoleGeometry(float(raw["sole"]["length"]), float(raw["sole"]["width"])),
            half_sitting={k: float(v) for k, v in raw.get("half_sitting", {}).items()},
            groups={k: tuple(v) for k, v in raw.get("groups", {}).items()},
            step_limits=StepLimits(**{k: (float(v[0]), float(v[1])) for k, v in limits.items()}),
            camera_hfov=float(raw.get("camera_hfov", 1.0)),
            camera_baseline=float(raw.get("camera_baseline", 0.06)),
        )
    except (KeyError, TypeError, IndexError) as e:
        raise RobotDescriptionError(f"malformed robot description: missing or bad {e}") from e
