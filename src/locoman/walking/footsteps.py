"""Footsteps: where a sole is put on the ground, and regular walks made of them."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from locoman.errors import InvalidInput, UnknownChoice
from locoman.walking._checks import finite

Side = Literal["left", "right"]
SIDES: tuple[Side, Side] = ("left", "right")


@dataclass(frozen=True)
class Footstep:
    """Pose of a sole centre on flat ground (z = 0) in the world frame.

    Attributes:
        side: which foot, "left" or "right".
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
        for name in ("x", "y", "yaw"):
            unit = "[rad]" if name == "yaw" else "[m]"
            object.__setattr__(self, name, finite(f"footstep {name}", getattr(self, name), unit))

    @property
    def position(self) -> NDArray[np.float64]:
        """(2,) sole centre (x, y) [m]."""
        return np.array([self.x, self.y])

    def moved(self, dx: float, dy: float, dyaw: float, *, side: Side | None = None) -> Footstep:
        """The pose displaced by (dx, dy) [m] in this sole's frame and turned by dyaw [rad]."""
        cos, sin = math.cos(self.yaw), math.sin(self.yaw)
        return Footstep(
            self.side if side is None else side,
            self.x + cos * dx - sin * dy,
            self.y + sin * dx + cos * dy,
            self.yaw + dyaw,
        )


def other_side(side: Side) -> Side:
    """The opposite foot."""
    return "right" if side == "left" else "left"


def midpoint(left: Footstep, right: Footstep) -> NDArray[np.float64]:
    """(2,) point halfway between two sole centres [m]."""
    return np.array([(left.x + right.x) / 2.0, (left.y + right.y) / 2.0])


def walk_footsteps(
    left: Footstep,
    right: Footstep,
    n_steps: int,
    *,
    dx: float = 0.0,
    dy: float = 0.0,
    dyaw: float = 0.0,
    first: Side | None = None,
    close: bool = True,
) -> tuple[Footstep, ...]:
    """A regular walk from two feet: the body advances (dx, dy, dyaw) per step on average.

    The body frame starts halfway between the feet with their mean heading; the feet keep their
    initial lateral spacing in it. Every step advances ``dx`` [m]; sideways motion ``2 dy`` [m]
    and turning ``2 dyaw`` [rad] are taken only by steps of the foot on the side of the motion, so
    the feet open and then close and never cross. ``first`` defaults to the side the walk turns
    or moves sideways to (left for straight walks). ``close`` adds, when needed, a last step that
    puts the feet side by side.
    """
    if isinstance(n_steps, bool) or not isinstance(n_steps, int) or n_steps < 0:
        raise InvalidInput(f"n_steps must be an integer >= 0, got {n_steps!r}")
    if first is not None and first not in SIDES:
        raise UnknownChoice("side", str(first), SIDES)
    mid = midpoint(left, right)
    heading = math.atan2(
        math.sin(left.yaw) + math.sin(right.yaw), math.cos(left.yaw) + math.cos(right.yaw)
    )
    body = Footstep("left", float(mid[0]), float(mid[1]), heading)  # the body frame as a pose
    half_width = (
        (left.y - right.y) * math.cos(heading) - (left.x - right.x) * math.sin(heading)
    ) / 2.0
    lateral_side: Side = "left" if dy >= 0.0 else "right"
    turning_side: Side = "left" if dyaw >= 0.0 else "right"
    side: Side = first if first is not None else (lateral_side if dy != 0.0 else turning_side)
    feet = {"left": left, "right": right}
    steps: list[Footstep] = []
    for _ in range(n_steps):
        body = body.moved(
            dx,
            2.0 * dy if side == lateral_side else 0.0,
            2.0 * dyaw if side == turning_side else 0.0,
        )
        steps.append(_placed(body, side, half_width))
        feet[side] = steps[-1]
        side = other_side(side)
    closing = _placed(body, side, half_width)
    if close and steps and not _same_pose(closing, feet[side]):
        steps.append(closing)
    return tuple(steps)


def _placed(body: Footstep, side: Side, half_width: float) -> Footstep:
    return body.moved(0.0, half_width if side == "left" else -half_width, 0.0, side=side)


def _same_pose(a: Footstep, b: Footstep) -> bool:
    return math.hypot(a.x - b.x, a.y - b.y) < 1e-9 and abs(a.yaw - b.yaw) < 1e-9
