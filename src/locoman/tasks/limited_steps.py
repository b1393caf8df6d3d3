"""A regular walk's steps kept inside the step limits, whatever stance it starts from.

A regular walk (`locoman.walking.walk_footsteps`) keeps the lateral spacing of the feet it
starts from; a landing drift can leave that spacing outside the step limits, and every step of
the walk then repeats it (docs/reliability.md, class 87: a turn in place from a stance 0.335 m
wide, dy's limit 0.32). `spacing_within_step_limits` brings the spacing into the range whose
regular steps are inside the limits, and `steps_within_step_limits` moves each step into the
limits from the foot it is taken from (the first steps, from a staggered or turned stance).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from locoman.geometry import Footstep, other_side
from locoman.robots import StepLimits
from locoman.tasks.limits import within_step_limits


def spacing_within_step_limits(
    spacing: float, limits: StepLimits, turn: float = 0.0, margin: float = 0.0
) -> float:
    """The feet's lateral ``spacing`` [m] brought ``margin`` [m] inside the range where the
    regular steps of a walk turning ``turn`` [rad] per pair of steps are inside the
    ``limits``: the turning foot steps to (-s/2 sin|turn|, s/2 (1 + cos turn), turn) from the
    other one, which then steps to (0, s, 0) beside it (for a spacing s; mirrored for a right
    foot). Where the range is empty, its upper end."""
    lo, hi = limits.dy
    least = 2.0 * (lo + margin) / (1.0 + math.cos(turn))
    most = hi - margin
    if turn != 0.0:  # the turning foot's step backward
        most = min(most, 2.0 * (-limits.dx[0] - margin) / math.sin(abs(turn)))
    return float(np.clip(spacing, least, most))


def steps_within_step_limits(
    feet: Mapping[str, Footstep], steps: Sequence[Footstep], limits: StepLimits
) -> tuple[Footstep, ...]:
    """``steps`` walked from the stance ``feet`` ({side: footprint}), each moved into the step
    ``limits`` of its side from the latest footprint of the other foot (`within_step_limits`:
    a step inside is kept as it is)."""
    latest = dict(feet)
    kept = []
    for step in steps:
        step = within_step_limits(latest[other_side(step.side)], step, limits)
        latest[step.side] = step
        kept.append(step)
    return tuple(kept)
