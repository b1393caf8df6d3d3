"""The ZMP reference of a schedule, sampled: constant in single support, a smooth shift (cubic,
zero slope at both ends) across each double support."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from locoman.geometry import Footstep
from locoman.walking.schedule import Phase, replan, standing
from locoman.walking.timing import StepTiming


def sample_zmp(phases: Sequence[Phase], first: int, last: int) -> NDArray[np.float64]:
    """(last - first + 1, 2) ZMP reference [m] at samples first..last; held after the end."""
    k = np.arange(first, last + 1)
    index = np.maximum(np.searchsorted([p.start for p in phases], k, side="right") - 1, 0)
    shift_start = np.array([p.shift_start for p in phases])[index]
    length = np.maximum(np.array([p.shift_end for p in phases])[index] - shift_start, 1)
    u = np.clip((k - shift_start) / length, 0.0, 1.0)[:, None]
    zmp_start = np.array([p.zmp_start for p in phases])[index]
    zmp_end = np.array([p.zmp_end for p in phases])[index]
    return zmp_start + u * u * (3.0 - 2.0 * u) * (zmp_end - zmp_start)


def zmp_reference(
    left: Footstep,
    right: Footstep,
    steps: Sequence[Footstep],
    *,
    timing: StepTiming | None = None,
    dt: float = 0.005,
) -> NDArray[np.float64]:
    """(n, 2) ZMP reference [m] of a walk from standing through ``steps``, sampled every dt [s]
    from t = 0 to the end of the final double support: what `PatternGenerator` follows."""
    ticks = (timing if timing is not None else StepTiming()).ticks(dt)
    phases = replan(standing(0, left, right), steps, now=0, ticks=ticks)
    return sample_zmp(phases, 0, phases[-1].end)
