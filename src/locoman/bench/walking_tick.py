"""Timing of the pattern generator: the cost of a tick and of a footstep change."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from locoman.walking import Footstep, PatternGenerator, walk_footsteps


@dataclass(frozen=True)
class TickTimes:
    """Wall-clock costs [ms] over one walk.

    Attributes:
        median_ms, p99_ms, max_ms: of one `PatternGenerator.tick`.
        ticks: number of ticks timed.
        change_median_ms: of one footstep change (the last step moved), made at every landing.
        changes: number of changes timed.
    """

    median_ms: float
    p99_ms: float
    max_ms: float
    ticks: int
    change_median_ms: float
    changes: int


def tick_time_benchmark(*, steps: int = 10, stride: float = 0.2, zc: float = 0.814) -> TickTimes:
    """Walk ``steps`` steps of ``stride`` [m] forward with the default timing at 200 Hz, timing
    every tick, and move the last footstep by 1 cm at every landing, timing the change.
    The maximum is the machine's scheduling jitter as much as the generator's cost; p99 tells
    them apart.
    """
    left, right = Footstep("left", 0.0, 0.095), Footstep("right", 0.0, -0.095)
    generator = PatternGenerator(
        left, right, zc=zc, steps=walk_footsteps(left, right, steps, dx=stride)
    )
    ticks, changes = _walk_timed(generator)
    return TickTimes(
        median_ms=float(np.median(ticks)) * 1e3,
        p99_ms=float(np.percentile(ticks, 99)) * 1e3,
        max_ms=float(np.max(ticks)) * 1e3,
        ticks=len(ticks),
        change_median_ms=float(np.median(changes)) * 1e3 if changes else float("nan"),
        changes=len(changes),
    )


def _walk_timed(generator: PatternGenerator) -> tuple[list[float], list[float]]:
    """Durations [s] of every tick to the end, and of a change of the last step per landing."""
    ticks: list[float] = []
    changes: list[float] = []
    in_flight = None
    while not generator.finished:
        start = time.perf_counter()
        generator.tick()
        ticks.append(time.perf_counter() - start)
        landed = in_flight is not None and generator.step_in_flight is None
        in_flight = generator.step_in_flight
        last = len(generator.plan) - 1
        if landed and generator.first_modifiable <= last:
            step = generator.plan[last]
            start = time.perf_counter()
            generator.set_step(last, replace(step, x=step.x + 0.01))
            changes.append(time.perf_counter() - start)
    return ticks, changes
