"""Robot profiles: the TOML form of a `RobotDescription`, read with one clear error per field.

The schema is in docs/robots.md. Every error names the file and the field (``sole.length``)
and says what is allowed; unknown fields are errors too, so that a typo never goes unnoticed.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from locoman.errors import RobotDescriptionError
from locoman.robots.description import (
    FrameSpec,
    RobotDescription,
    Servo,
    SoleGeometry,
    StepLimits,
    WalkingParams,
)

SECTIONS = (
    "name",
    "urdf",
    "locked",
    "half_sitting",
    "groups",
    "frames",
    "sole",
    "step_limits",
    "walking",
    "camera",
    "servos",
)
"""Top-level fields of a profile, in the order they are written."""


class _Fields:
    """One table of a profile being read: typed getters that name the field and the file."""

    def __init__(self, raw: Mapping[str, Any], where: str, prefix: str = ""):
        self.raw, self.where, self.prefix = raw, where, prefix
        self.used: set[str] = set()

    def fail(self, key: str, message: str) -> RobotDescriptionError:
        return RobotDescriptionError(f"{self.where}: field `{self.prefix}{key}` {message}")

    def get(self, key: str, default: Any = None, *, required: bool = False) -> Any:
        self.used.add(key)
        if key not in self.raw:
            if required:
                raise self.fail(key, "is missing")
            return default
        return self.raw[key]

    def table(self, key: str, *, required: bool = False) -> _Fields:
        value = self.get(key, {}, required=required)
        if not isinstance(value, Mapping):
            raise self.fail(key, f"must be a table, got {value!r}")
        return _Fields(value, self.where, f"{self.prefix}{key}.")

    def string(self, key: str, default: str | None = None, *, required: bool = False) -> Any:
        value = self.get(key, default, required=required)
        if value is not None and not (isinstance(value, str) and value):
            raise self.fail(key, f"must be a non-empty string, got {value!r}")
        return value

    def number(
        self, key: str, default: float | None = None, *, positive: bool = False, required=False
    ) -> float:
        value = self.get(key, default, required=required or default is None)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(key, f"must be a number, got {value!r}")
        if not math.isfinite(value) or (positive and value <= 0.0):
            raise self.fail(
                key, f"must be a finite number{' > 0' if positive else ''}, got {value}"
            )
        return float(value)

    def vector(self, key: str, size: int, default: tuple[float, ...] | None = None) -> tuple:
        value = self.get(key, default, required=default is None)
        if not (
            isinstance(value, list | tuple)
            and len(value) == size
            and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
        ):
            raise self.fail(key, f"must be a list of {size} numbers, got {value!r}")
        return tuple(float(v) for v in value)

    def strings(self, key: str) -> tuple[str, ...]:
        value = self.get(key, [], required=True)
        if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
            raise self.fail(key, f"must be a list of joint names, got {value!r}")
        return tuple(value)

    def numbers_by_name(self) -> dict[str, float]:
        """Every field of this table as a number (joint -> angle)."""
        return {key: self.number(key) for key in self.raw}

    def done(self, allowed: tuple[str, ...] | None = None) -> None:
        """Fail on a field that was not read."""
        unknown = sorted(set(self.raw) - self.used)
        if unknown:
            raise self.fail(
                unknown[0], f"is unknown; allowed: {', '.join(allowed or sorted(self.used))}"
            )


def read_profile(path: str | Path) -> RobotDescription:
    """The robot profile in the TOML file ``path``; RobotDescriptionError naming the file and
    the field when one is missing or wrong."""
    path = Path(path)
    try:
        raw = tomllib.loads(path.read_text())
    except (OSError, UnicodeDecodeError) as e:
        raise RobotDescriptionError(f"cannot read robot profile {path}: {e}") from e
    except tomllib.TOMLDecodeError as e:
        raise RobotDescriptionError(f"{path}: not valid TOML: {e}") from e
    return profile_from_dict(raw, where=str(path), folder=path.resolve().parent)


def profile_from_dict(
    raw: Mapping[str, Any], *, where: str = "robot profile", folder: Path | None = None
) -> RobotDescription:
    """A description from a parsed profile; a URDF path without ``package`` or
    ``distribution`` is relative to ``folder`` (the profile's folder)."""
    top = _Fields(raw, where)
    name = top.string("name", required=True)
    urdf = top.table("urdf", required=True)
    package = urdf.string("package")
    distribution = urdf.string("distribution")
    if package is not None and distribution is not None:
        raise urdf.fail("distribution", "cannot be given with `urdf.package`: give one of them")
    urdf_path = urdf.string("path", required=True)
    package_dirs = urdf.get("package_dirs", [])
    if not (isinstance(package_dirs, list) and all(isinstance(p, str) for p in package_dirs)):
        raise urdf.fail("package_dirs", f"must be a list of folders, got {package_dirs!r}")
    if package is None and distribution is None and folder is not None:
        urdf_path = str(folder / urdf_path)
        package_dirs = [str(folder / p) for p in package_dirs]
    extra = urdf.string("extra")
    urdf.done()
    locked = top.table("locked").numbers_by_name()
    half_sitting = top.table("half_sitting").numbers_by_name()
    groups_table = top.table("groups", required=True)
    groups = {key: groups_table.strings(key) for key in groups_table.raw}
    for side in ("left", "right"):
        for limb in ("leg", "arm"):
            groups_table.strings(f"{side}_{limb}")  # required
    for group in ("legs", "arms"):
        groups.setdefault(group, groups[f"left_{group[:-1]}"] + groups[f"right_{group[:-1]}"])
    for group in ("torso", "head"):
        groups.setdefault(group, ())
    frames_table = top.table("frames", required=True)
    frames = {}
    for key in RobotDescription.REQUIRED_FRAMES:
        frames_table.table(key, required=True)
    in_file_order = [k for k in frames_table.raw if k in RobotDescription.REQUIRED_FRAMES]
    for key in in_file_order:
        f = frames_table.table(key, required=True)
        frames[key] = FrameSpec(
            parent=f.string("parent", required=True),
            translation=f.vector("translation", 3, (0.0, 0.0, 0.0)),
            rpy=f.vector("rpy", 3, (0.0, 0.0, 0.0)),
        )
        f.done(("parent", "translation", "rpy"))
    frames_table.done(RobotDescription.REQUIRED_FRAMES)
    sole_table = top.table("sole", required=True)
    sole = SoleGeometry(
        length=sole_table.number("length", positive=True),
        width=sole_table.number("width", positive=True),
    )
    sole_table.done()
    limits_table = top.table("step_limits", required=True)
    limits = {}
    for key in ("dx", "dy", "dyaw"):
        lo, hi = limits_table.vector(key, 2)
        if not lo < hi:
            raise limits_table.fail(
                key, f"must be [lower, upper] with lower < upper, got {[lo, hi]}"
            )
        limits[key] = (lo, hi)
    limits_table.done()
    walking_table = top.table("walking", required=True)
    walking = WalkingParams(
        com_height=walking_table.number("com_height", positive=True),
        single_support=walking_table.number("single_support", 0.7, positive=True),
        double_support=walking_table.number("double_support", 0.1, positive=True),
        swing_height=walking_table.number("swing_height", 0.07, positive=True),
    )
    walking_table.done()
    camera = top.table("camera", required=True)
    hfov = camera.number("hfov", positive=True)
    baseline = camera.number("baseline", positive=True)
    camera.done()
    servos, scale = _servos(top.table("servos"))
    top.done(SECTIONS)
    return RobotDescription(
        name=name,
        urdf_package=package,
        urdf_path=urdf_path,
        urdf_distribution=distribution,
        urdf_extra=extra,
        package_paths=tuple(package_dirs),
        locked_joints=tuple(locked),
        locked_values=locked,
        frames=frames,
        sole=sole,
        half_sitting=half_sitting,
        groups=groups,
        step_limits=StepLimits(**limits),
        walking=walking,
        camera_hfov=hfov,
        camera_baseline=baseline,
        servos=servos,
        torque_limit_scale=scale,
        source=where,
    )


def _servos(table: _Fields) -> tuple[dict[str, Servo], float]:
    """Servos by joint group and the torque limit scale of the ``servos`` table."""
    scale = table.number("torque_limit_scale", 2.0, positive=True)
    servos = {}
    for group in sorted(set(table.raw) - {"torque_limit_scale"}):
        t = table.table(group)
        servos[group] = Servo(
            kp=t.number("kp", positive=True),
            kv=t.number("kv"),
            armature=t.number("armature", 0.0),
            damping=t.number("damping", 0.0),
        )
        t.done(("kp", "kv", "armature", "damping"))
    return servos, scale


def _value(v: Any) -> str:
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    return repr(round(float(v), 6))


def _key(k: str) -> str:
    return k if k.replace("_", "").replace("-", "").isalnum() else _value(k)


def profile_to_toml(d: RobotDescription, *, comments: Mapping[str, str] | None = None) -> str:
    """The TOML text of a description (read back by `read_profile`); ``comments`` by section
    are written above it."""
    urdf: dict[str, Any] = {"path": d.urdf_path}
    if d.urdf_package is not None:
        urdf["package"] = d.urdf_package
    if d.urdf_distribution is not None:
        urdf["distribution"] = d.urdf_distribution
    if d.urdf_extra is not None:
        urdf["extra"] = d.urdf_extra
    if d.package_paths:
        urdf["package_dirs"] = list(d.package_paths)
    sections: dict[str, dict[str, Any]] = {
        "urdf": urdf,
        "locked": {j: d.locked_values.get(j, 0.0) for j in d.locked_joints},
        "half_sitting": dict(d.half_sitting),
        "groups": {k: list(v) for k, v in d.groups.items()},
        "sole": {"length": d.sole.length, "width": d.sole.width},
        "step_limits": d.step_limits.as_dict(),
        "walking": vars(d.walking),
        "camera": {"hfov": d.camera_hfov, "baseline": d.camera_baseline},
        "servos": {"torque_limit_scale": d.torque_limit_scale},
    }
    comments = comments or {}
    lines = [f"name = {_value(d.name)}", ""]
    for section in SECTIONS[1:]:
        if section in comments:
            lines += [f"# {line}" for line in comments[section].splitlines()]
        if section == "frames":
            for name, f in d.frames.items():
                lines += [f"[frames.{name}]", f"parent = {_value(f.parent)}"]
                lines += [f"translation = {_value(f.translation)}", f"rpy = {_value(f.rpy)}", ""]
            continue
        lines.append(f"[{section}]")
        lines += [f"{_key(k)} = {_value(v)}" for k, v in sections[section].items()]
        lines.append("")
        if section == "servos":
            for group, s in d.servos.items():
                lines += [f"[servos.{_key(group)}]"]
                lines += [f"{k} = {_value(v)}" for k, v in vars(s).items()] + [""]
    return "\n".join(lines)
