"""A point that glides to each new goal: from where it is, at a constant rate, over a fixed
duration (a first-order hold of goals that arrive at a fixed period, one period late).

The reach's hand target follows the goal this way in a scenario whose object rolls
(`Scenario.target_rolls`). Set at each 10 Hz perception update, a stepped target stepped the
hand task's velocity (``gain * error``) within one control period: a 4 cm step of a ball's
estimate moved the arm's momentum fast enough to put the ZMP 8 cm out at that tick
(docs/reliability.md class 92). Gliding over the period, the velocity stays continuous and its
rate is ``gain * step / duration``.
"""

from __future__ import annotations

import numpy as np

from locoman.errors import InvalidInput


class Glide:
    """A point (3,) [m] moving from ``start`` to ``end`` over ``duration`` [s] from ``t`` [s]."""

    def __init__(self, start: np.ndarray, end: np.ndarray, t: float, duration: float):
        if not duration > 0.0:
            raise InvalidInput(f"a glide's duration must be positive [s], got {duration!r}")
        self.start = np.array(start, dtype=float)
        self.end = np.array(end, dtype=float)
        self.t = float(t)
        self.duration = float(duration)

    def at(self, t: float) -> np.ndarray:
        """(3,) [m] the point at ``t`` [s]: ``start`` before the glide, ``end`` after it."""
        s = max((t - self.t) / self.duration, 0.0)
        return self.end.copy() if s >= 1.0 else self.start + s * (self.end - self.start)

    def done(self, t: float) -> bool:
        """Whether the point has arrived at ``end`` by ``t`` [s]."""
        return t >= self.t + self.duration - 1e-9

    def __repr__(self) -> str:
        return (
            f"Glide({np.round(self.start, 4).tolist()} -> {np.round(self.end, 4).tolist()}, "
            f"from {self.t:g} s over {self.duration:g} s)"
        )
