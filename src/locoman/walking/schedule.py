"""The schedule of a walk: its support phases on a grid of samples, built from footsteps.

A walk from standing through steps s_0 ... s_{n-1} is the sequence of phases

    DS(start) SS(s_0) DS SS(s_1) ... DS SS(s_{n-1}) DS(final)

In single support (SS) the ZMP reference stays on the stance sole centre while the other foot
swings to its footstep. In double support (DS) it shifts smoothly to the next support foot (the
one that does not move in the next step), or, in the final DS, to halfway between the last two
feet, where it stays while the CoM settles. The start DS first holds the ZMP still for
``start_delay``, so that the preview controller sees the shift coming (a shift that starts at
once makes the ZMP swing several centimetres the wrong way), then shifts it over
``initial_double_support``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from locoman.geometry import Footstep, other_side
from locoman.walking.footsteps import midpoint
from locoman.walking.timing import PhaseTicks

Support = Literal["double", "left", "right"]


@dataclass(frozen=True)
class Phase:
    """One support phase over samples ``start <= k < end`` (the last phase holds after end).

    Attributes:
        start, end: sample indices; the next phase starts at ``end``.
        shift_start, shift_end: samples between which the ZMP reference moves.
        zmp_start, zmp_end: (2,) ZMP reference before and after the shift [m].
        left, right: the feet at ``start`` (in SS the swing foot's lift-off pose).
        step: in SS the index of the swinging step, in DS the index of the next step.
        target: in SS where the swing foot lands (its yaw moved by whole turns to within pi of
            the lift-off yaw); None in DS.
    """

    start: int
    end: int
    shift_start: int
    shift_end: int
    zmp_start: NDArray[np.float64]
    zmp_end: NDArray[np.float64]
    left: Footstep
    right: Footstep
    step: int
    target: Footstep | None

    @property
    def support(self) -> Support:
        """Which foot carries the robot: "double", or the side of the stance foot."""
        return "double" if self.target is None else other_side(self.target.side)


def standing(start: int, left: Footstep, right: Footstep) -> Phase:
    """A robot standing from sample ``start`` on, before any step, its ZMP between its feet."""
    zmp = midpoint(left, right)
    return Phase(start, start, start, start, zmp, zmp, left, right, 0, None)


def replan(phase: Phase, plan: Sequence[Footstep], *, now: int, ticks: PhaseTicks) -> list[Phase]:
    """The schedule from sample ``now``, in ``phase``, after the plan became ``plan``.

    The steps of ``plan`` before ``phase.step`` have landed. In SS the swing goes on and the
    steps after it follow its landing. In DS, if the ZMP must now head elsewhere, the shift
    under way (if any) completes, then the ZMP holds for ``ticks.delay`` and shifts to the new
    target, as from standing: the reference stays continuous and the preview sees the new shift
    coming.
    """
    if phase.target is not None:
        return _walk(phase, plan[phase.step + 1 :], ticks)
    pending = plan[phase.step :]
    first = pending[0] if pending else None
    target = _double_support_target(phase.left, phase.right, first)
    if np.array_equal(target, phase.zmp_end):
        return _walk(phase, pending, ticks)
    if first is not None:
        shift, length = ticks.initial, ticks.initial
    else:
        shift, length = ticks.double, ticks.final
    moving = phase.shift_start <= now < phase.shift_end
    begin = phase.shift_end if moving else now
    hold = begin + ticks.delay
    restart = Phase(
        begin,
        hold + length,
        hold,
        hold + shift,
        phase.zmp_start if now < phase.shift_start else phase.zmp_end,
        target,
        phase.left,
        phase.right,
        phase.step,
        None,
    )
    return [replace(phase, end=begin), *_walk(restart, pending, ticks)]


def _walk(phase: Phase, steps: Sequence[Footstep], ticks: PhaseTicks) -> list[Phase]:
    """``phase`` followed by the phases that walk through ``steps``, which come after it."""
    phases = [phase]
    feet = {"left": phase.left, "right": phase.right}
    if phase.target is not None:
        feet[phase.target.side] = phase.target
        phases.append(_after_landing(phase, steps[0] if steps else None, feet, ticks))
    for i, step in enumerate(steps):
        last = phases[-1]
        stance = feet[other_side(step.side)].position
        target = _unwrapped(step, feet[step.side].yaw)
        swing = Phase(
            last.end,
            last.end + ticks.single,
            last.end,
            last.end + ticks.single,
            stance,
            stance,
            feet["left"],
            feet["right"],
            last.step,
            target,
        )
        feet[step.side] = target
        following = steps[i + 1] if i + 1 < len(steps) else None
        phases += [swing, _after_landing(swing, following, feet, ticks)]
    return phases


def _after_landing(
    swing: Phase, following: Footstep | None, feet: dict[str, Footstep], ticks: PhaseTicks
) -> Phase:
    """The DS after ``swing`` lands: to the next support foot, or the final DS."""
    start = swing.end
    end = start + (ticks.double if following is not None else ticks.final)
    return Phase(
        start,
        end,
        start,
        start + ticks.double,
        swing.zmp_end,
        _double_support_target(feet["left"], feet["right"], following),
        feet["left"],
        feet["right"],
        swing.step + 1,
        None,
    )


def _double_support_target(
    left: Footstep, right: Footstep, following: Footstep | None
) -> NDArray[np.float64]:
    """(2,) where the ZMP goes in DS: the sole centre that stays for ``following``, or between
    the feet if no step follows [m]."""
    if following is None:
        return midpoint(left, right)
    return (right if following.side == "left" else left).position


def _unwrapped(step: Footstep, yaw: float) -> Footstep:
    """``step`` with its yaw moved by whole turns to within pi of ``yaw`` [rad]."""
    if abs(step.yaw - yaw) <= math.pi:
        return step
    turns = round((step.yaw - yaw) / (2.0 * math.pi))
    return replace(step, yaw=step.yaw - 2.0 * math.pi * turns)
