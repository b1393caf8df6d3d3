"""Planar geometry of the ground: poses ``(x, y, yaw)``, the one `Footstep` type, rotations.

A pose is an array ``(x, y, yaw)`` [m, m, rad]; a step ``(dx, dy, dyaw)`` is a pose in the frame
of another. A *stance* is the midpoint of two footprints with their mean heading.

Foundation floor: imports nothing of locoman but `errors` and `checks`, so that every layer
(walking's pure numerics included) can use it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal, cast

import numpy as np
from numpy.typing import NDArray

from locoman.checks import finite
from locoman.errors import UnknownChoice

Side = Literal["left", "right"]
SIDES: tuple[Side, Side] = ("left", "right")

S2 = np.array([[0.0, -1.0], [1.0, 0.0]])
"""Rotation by +90 degrees: d R(yaw) / d yaw = S2 R(yaw)."""


def other_side(side: str) -> Side:
    """``right`` for ``left`` and vice versa."""
    return "right" if side == "left" else "left"


def wrap_angle(angle: float) -> float:
    """Angle wrapped into [-pi, pi) [rad]."""
    return float((angle + np.pi) % (2 * np.pi) - np.pi)


def rot2(yaw: float) -> NDArray[np.float64]:
    """(2, 2) rotation of the plane by ``yaw`` [rad]."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])


def yaw_rotation(yaw: float) -> NDArray[np.float64]:
    """(3, 3) rotation about the world z axis by ``yaw`` [rad]."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array((c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)).reshape(3, 3)


def compose(pose: np.ndarray, step: np.ndarray) -> NDArray[np.float64]:
    """The pose (x, y, yaw) reached from ``pose`` by ``step`` (dx, dy, dyaw) in its frame."""
    p = pose[:2] + rot2(float(pose[2])) @ step[:2]
    return np.array([p[0], p[1], pose[2] + step[2]])


def relative(pose_a: np.ndarray, pose_b: np.ndarray) -> NDArray[np.float64]:
    """The step (dx, dy, dyaw) that takes ``pose_a`` to ``pose_b`` (b in the frame of a)."""
    d = rot2(float(pose_a[2])).T @ (pose_b[:2] - pose_a[:2])
    return np.array([d[0], d[1], wrap_angle(float(pose_b[2] - pose_a[2]))])


def stance_midpoint(pose_a: np.ndarray, pose_b: np.ndarray) -> NDArray[np.float64]:
    """Stance ``(x, y, yaw)`` of two footprints: their midpoint [m] and mean heading [rad]
    (``pose_a``'s heading turned half the wrapped turn to ``pose_b``'s)."""
    ax, ay, a_yaw = np.asarray(pose_a, dtype=float).tolist()
    bx, by, b_yaw = np.asarray(pose_b, dtype=float).tolist()
    return np.array([0.5 * (ax + bx), 0.5 * (ay + by), a_yaw + 0.5 * wrap_angle(b_yaw - a_yaw)])


@dataclass(frozen=True)
class Footstep:
    """A footprint: the pose of a sole centre on flat ground (z = 0) in the world frame.

    Attributes:
        side: which foot, ``"left"`` or ``"right"``.
        x, y: position of the sole centre [m].
        yaw: heading of the sole about z [rad].
    """

    side: Side
    x: float
    y: float
    yaw: float = 0.0

    def __post_init__(self) -> None:
        if self.side not in SIDES:
            raise UnknownChoice("side", str(self.side), SIDES)
        x, y, yaw = self.x, self.y, self.yaw
        if type(x) is type(y) is type(yaw) is float and math.isfinite(x + y + yaw):
            return  # the common case: three finite floats (a sum of finite floats may
            # overflow to inf, which only sends them through the field-by-field check)
        for name in ("x", "y", "yaw"):
            unit = "[rad]" if name == "yaw" else "[m]"
            object.__setattr__(self, name, finite(f"footstep {name}", getattr(self, name), unit))

    @staticmethod
    def at(side: str, pose: np.ndarray) -> Footstep:
        """The footstep of ``side`` at ``pose`` (x, y, yaw) [m, m, rad]."""
        x, y, yaw = (float(v) for v in pose)
        return Footstep(cast(Side, side), x, y, yaw)  # the side is checked in __post_init__

    @property
    def position(self) -> NDArray[np.float64]:
        """(2,) sole centre (x, y) [m]."""
        return np.array([self.x, self.y])

    @property
    def pose(self) -> NDArray[np.float64]:
        """(3,) pose (x, y, yaw) [m, m, rad]."""
        return np.array([self.x, self.y, self.yaw])

    def moved(self, dx: float, dy: float, dyaw: float, *, side: Side | None = None) -> Footstep:
        """The pose displaced by (dx, dy) [m] in this sole's frame and turned by dyaw [rad]."""
        cos, sin = math.cos(self.yaw), math.sin(self.yaw)
        return Footstep(
            self.side if side is None else side,
            self.x + cos * dx - sin * dy,
            self.y + sin * dx + cos * dy,
            self.yaw + dyaw,
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON form ``{side, x, y, yaw}``."""
        return {"side": self.side, "x": self.x, "y": self.y, "yaw": self.yaw}


HULL_TOLERANCE = 1e-9
"""[m] a hull point nearer than this to the line through its neighbours is dropped."""


def convex_hull(points: np.ndarray) -> np.ndarray:
    """(k, 2) convex hull of 2D ``points`` (n, 2) [m], counter-clockwise: Andrew's monotone
    chain on the points sorted by x, then y, then each vertex nearer than `HULL_TOLERANCE` to
    the line through its neighbours dropped (two soles side by side: their corners on one line
    but for rounding errors)."""
    unique = {(float(x), float(y)) for x, y in np.asarray(points, dtype=float).reshape(-1, 2)}
    pts = sorted(unique)
    if len(pts) < 3:
        return np.array(pts, dtype=float).reshape(-1, 2)

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for p in seq:
            while len(out) >= 2 and _cross(out[-2], out[-1], p) <= 0.0:
                out.pop()
            out.append(p)
        return out

    hull = half(pts)[:-1] + half(pts[::-1])[:-1]
    dropped = True
    while dropped and len(hull) > 3:  # a vertex (nearly) on its neighbours' line
        dropped = False
        for i in range(len(hull)):
            a, b, c = hull[i - 1], hull[i], hull[(i + 1) % len(hull)]
            if _cross(a, b, c) <= HULL_TOLERANCE * math.hypot(c[0] - a[0], c[1] - a[1]):
                del hull[i]
                dropped = True
                break
    return np.array(hull, dtype=float)


def _cross(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float]) -> float:
    """z of (b - a) x (c - a): positive when a, b, c turn left."""
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def polygon_margin(polygon: np.ndarray, p: np.ndarray) -> float:
    """Signed distance [m] of ``p`` (2,) to the nearest edge line of the convex ``polygon``
    (k >= 3, 2), counter-clockwise (`convex_hull`'s): positive inside."""
    a = np.asarray(polygon, dtype=float)
    e = np.roll(a, -1, axis=0) - a
    w = np.asarray(p, dtype=float)[:2] - a
    cross = e[:, 0] * w[:, 1] - e[:, 1] * w[:, 0]
    return float(np.min(cross / np.sqrt(e[:, 0] ** 2 + e[:, 1] ** 2)))
