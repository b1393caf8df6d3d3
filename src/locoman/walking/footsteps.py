"""Regular walks made of footsteps (`locoman.geometry.Footstep`), and the midpoint of two."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from locoman.errors import InvalidInput, UnknownChoice
from locoman.geometry import SIDES, Footstep, Side, other_side, stance_midpoint


def midpoint(left: Footstep, right: Footstep) -> NDArray[np.float64]:
    """(2,) point halfway between two sole centres [m]."""
    return np.array([(left.x + right.x) / 2.0, (left.y + right.y) / 2.0])


def stance_half_width(left: Footstep, right: Footstep) -> float:
    """Half the lateral spacing of two feet [m]: the left sole's offset from the right one
    across their mean heading, halved (the width `walk_footsteps` keeps by default)."""
    heading = stance_midpoint(left.pose, right.pose)[2]
    return ((left.y - right.y) * math.cos(heading) - (left.x - right.x) * math.sin(heading)) / 2.0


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
    half_width: float | None = None,
) -> tuple[Footstep, ...]:
    """A regular walk from two feet: the body advances (dx, dy, dyaw) per step on average.

    The body frame starts halfway between the feet with their mean heading; the feet keep their
    initial lateral spacing in it (or ``half_width`` [m] either side of it). Every step advances
    ``dx`` [m]; sideways motion ``2 dy`` [m] and turning ``2 dyaw`` [rad] are taken only by steps
    of the foot on the side of the motion, so the feet open and then close and never cross.
    ``first`` defaults to the side the walk turns or moves sideways to (left for straight walks).
    ``close`` adds, when needed, a last step that puts the feet side by side.
    """
    if isinstance(n_steps, bool) or not isinstance(n_steps, int) or n_steps < 0:
        raise InvalidInput(f"n_steps must be an integer >= 0, got {n_steps!r}")
    if first is not None and first not in SIDES:
        raise UnknownChoice("side", str(first), SIDES)
    body = Footstep.at("left", stance_midpoint(left.pose, right.pose))  # the body frame
    if half_width is None:
        half_width = stance_half_width(left, right)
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
