"""A whole walk as arrays: the samples of a `PatternGenerator` run to its end."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from locoman.checks import nonnegative
from locoman.errors import InvalidInput
from locoman.geometry import Footstep
from locoman.walking.foot_trajectory import FootState, swing_arrays
from locoman.walking.generator import PatternGenerator, WalkSample
from locoman.walking.schedule import Phase
from locoman.walking.stretch import Stretch


@dataclass(frozen=True)
class FootTrajectory:
    """One foot over n samples: position, velocity, acceleration (n, 3) [m, m/s, m/s²], and yaw,
    yaw_rate, yaw_acceleration (n,) [rad, rad/s, rad/s²]."""

    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    yaw: NDArray[np.float64]
    yaw_rate: NDArray[np.float64]
    yaw_acceleration: NDArray[np.float64]

    @classmethod
    def from_states(cls, states: Sequence[FootState]) -> FootTrajectory:
        """Stack per-sample states."""
        return cls(
            *(np.array([getattr(s, name) for s in states]) for name in cls.__dataclass_fields__)
        )


@dataclass(frozen=True)
class WalkTrajectory:
    """A walk sampled every ``dt`` [s]: the fields of `WalkSample` stacked over n samples.

    Attributes:
        t: (n,) [s]. com, com_velocity, com_acceleration: (n, 3). zmp_ref, zmp: (n, 2) [m].
        left, right: the feet. support: (n,) "double", "left" or "right".
        step: (n,) index of the step in flight, -1 in double support.
        footprints: the two starting feet (left, right), then the steps walked.
        zc: cart-table height [m].
    """

    t: NDArray[np.float64]
    com: NDArray[np.float64]
    com_velocity: NDArray[np.float64]
    com_acceleration: NDArray[np.float64]
    zmp_ref: NDArray[np.float64]
    zmp: NDArray[np.float64]
    left: FootTrajectory
    right: FootTrajectory
    support: NDArray[np.str_]
    step: NDArray[np.int_]
    footprints: tuple[Footstep, ...]
    zc: float

    @classmethod
    def from_samples(
        cls, samples: Sequence[WalkSample], *, footprints: Sequence[Footstep], zc: float
    ) -> WalkTrajectory:
        """Stack samples (at least one)."""
        if not samples:
            raise InvalidInput("a trajectory needs at least one sample")
        return cls(
            t=np.array([s.t for s in samples]),
            com=np.array([s.com for s in samples]),
            com_velocity=np.array([s.com_velocity for s in samples]),
            com_acceleration=np.array([s.com_acceleration for s in samples]),
            zmp_ref=np.array([s.zmp_ref for s in samples]),
            zmp=np.array([s.zmp for s in samples]),
            left=FootTrajectory.from_states([s.left for s in samples]),
            right=FootTrajectory.from_states([s.right for s in samples]),
            support=np.array([s.support for s in samples]),
            step=np.array([-1 if s.step is None else s.step for s in samples]),
            footprints=tuple(footprints),
            zc=zc,
        )


def generate_walk(generator: PatternGenerator, *, settle: float = 0.0) -> WalkTrajectory:
    """Run ``generator`` from its current sample until it has finished, then ``settle`` [s] more
    (`PatternGenerator.advance`: the samples `tick` would give, computed at once).

    Example: ``generate_walk(PatternGenerator(left, right, zc=0.8, steps=steps))``.
    """
    extra = round(nonnegative("settle", settle, "[s]") / generator.gains.dt)
    footprints = generator.footprints
    now = round(generator.time / generator.gains.dt)
    stretch = generator.advance(max(generator.phases[-1].end - now, 0) + extra)
    return _from_stretch(generator, stretch, footprints)


def _from_stretch(
    generator: PatternGenerator, stretch: Stretch, footprints: Sequence[Footstep]
) -> WalkTrajectory:
    """The trajectory of the samples of ``stretch``: per phase a table (the feet's poses, the
    swing), indexed by each sample's phase."""
    phases, dt = stretch.phases, generator.gains.dt
    table = np.array([_phase_row(phase) for phase in phases])[stretch.phase]
    feet = {"left": _FootArrays(table[:, 0:3]), "right": _FootArrays(table[:, 3:6])}
    swing = table[:, 6] > 0.0
    on_left = table[swing, 6] == 1.0
    rows = table[swing]
    arrays = swing_arrays(
        rows[:, 7:10],
        rows[:, 10:13],
        tau=(stretch.k[swing] - rows[:, 13]) / rows[:, 14],
        duration=rows[:, 14] * dt,
        height=generator.timing.swing_height,
    )
    for side, mask in (("left", on_left), ("right", ~on_left)):
        feet[side].swing(np.flatnonzero(swing)[mask], [values[mask] for values in arrays])
    return WalkTrajectory(
        t=stretch.k.astype(np.float64) * dt,
        com=stretch.com.copy(),
        com_velocity=stretch.com_velocity.copy(),
        com_acceleration=stretch.com_acceleration.copy(),
        zmp_ref=stretch.zmp_ref.copy(),
        zmp=stretch.zmp.copy(),
        left=feet["left"].trajectory(),
        right=feet["right"].trajectory(),
        support=np.array([phase.support for phase in phases])[stretch.phase],
        step=np.array([-1 if p.target is None else p.step for p in phases])[stretch.phase],
        footprints=tuple(footprints),
        zc=generator.gains.zc,
    )


def _phase_row(phase: Phase) -> list[float]:
    """A phase as numbers: left and right (x, y, yaw) at its start, the swing side (0 none,
    1 left, 2 right), the swing's lift-off (x, y, yaw) and change to touch-down, its first
    sample and its length in samples (1 when there is no swing)."""
    feet = [phase.left.x, phase.left.y, phase.left.yaw, phase.right.x, phase.right.y]
    feet.append(phase.right.yaw)
    target = phase.target
    if target is None:
        return [*feet, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    start = phase.left if target.side == "left" else phase.right
    return [
        *feet,
        1.0 if target.side == "left" else 2.0,
        start.x,
        start.y,
        start.yaw,
        target.x - start.x,
        target.y - start.y,
        target.yaw - start.yaw,
        float(phase.start),
        float(phase.end - phase.start),
    ]


class _FootArrays:
    """One foot's arrays over n samples: standing on ``poses`` (n, 3) as (x, y, yaw), then
    swinging where `swing` says."""

    def __init__(self, poses: NDArray[np.float64]):
        n = len(poses)
        position = np.zeros((n, 3))
        position[:, :2] = poses[:, :2]
        self.fields = [position, np.zeros((n, 3)), np.zeros((n, 3)), poses[:, 2].copy()]
        self.fields += [np.zeros(n), np.zeros(n)]

    def swing(self, samples: NDArray[np.intp], arrays: list[NDArray[np.float64]]) -> None:
        """Swinging at ``samples`` (`swing_arrays`, at those samples)."""
        for field, values in zip(self.fields, arrays, strict=True):
            field[samples] = values

    def trajectory(self) -> FootTrajectory:
        """The arrays as a `FootTrajectory`."""
        return FootTrajectory(*self.fields)
