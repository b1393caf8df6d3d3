"""A whole walk as arrays: the samples of a `PatternGenerator` run to its end."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from locoman.checks import nonnegative
from locoman.errors import InvalidInput
from locoman.geometry import Footstep
from locoman.walking.foot_trajectory import FootState
from locoman.walking.generator import PatternGenerator, WalkSample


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
    """Run ``generator`` from its current sample until it has finished, then ``settle`` [s] more.

    Example: ``generate_walk(PatternGenerator(left, right, zc=0.8, steps=steps))``.
    """
    extra = round(nonnegative("settle", settle, "[s]") / generator.gains.dt)
    footprints = generator.footprints
    samples = [generator.sample()]
    while not generator.finished:
        samples.append(generator.tick())
    samples += [generator.tick() for _ in range(extra)]
    return WalkTrajectory.from_samples(samples, footprints=footprints, zc=generator.gains.zc)
