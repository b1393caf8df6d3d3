"""Scripted disturbances of a run: the target object moved during the walk, landing drift.

`ObjectMove`: from time ``at`` the object rolls in a straight line by ``(dx, dy)`` at a constant
``speed``, then stays (``locoman run ball --move DX DY --move-at T --move-speed V``); at most
``MAX_MOVE`` (the paper's goal changes reach 0.5 m), at a speed in ``MOVE_SPEEDS``.

`StepDrift`: each step lands away from its commanded footprint by a seeded random error, uniform
in [-scale, scale] in x [m], y [m] and yaw [rad] (``--drift S``). The error is given to the
pattern generator as the step's footprint just before its lift-off (the step is then locked),
so the foot really lands there in either simulator, the CoM reference follows it, and nothing
tells the planner: it learns the drift from the measured sole pose at touchdown, where the
replanner re-roots its chain. The commanded footprint (`OnlinePlan`) is within the step limits
from where the stance foot really is; the error is the disturbance the walk absorbs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from locoman.errors import InvalidInput
from locoman.walking import Footstep

MAX_MOVE = 1.0
"""[m] the longest roll of an `ObjectMove`."""
MOVE_SPEEDS = (0.1, 1.0)
"""[m/s] the range of an `ObjectMove`'s roll speed (a slow push to a kick)."""
DEFAULT_MOVE_SPEED = 0.5
"""[m/s] the roll speed when none is given."""
MAX_DRIFT = 0.05
"""[m and rad] the largest landing error of a `StepDrift`."""


@dataclass(frozen=True)
class ObjectMove:
    """The object rolls by ``(dx, dy)`` [m] from time ``at`` [s] on, at ``speed`` [m/s]."""

    dx: float
    dy: float
    at: float
    speed: float = DEFAULT_MOVE_SPEED

    def __post_init__(self) -> None:
        values = (self.dx, self.dy, self.at, self.speed)
        if not all(math.isfinite(v) for v in values):
            raise InvalidInput(f"a move needs finite numbers, got {values}")
        if self.at < 0:
            raise InvalidInput(f"--move-at must be >= 0 s, got {self.at:g}")
        low, high = MOVE_SPEEDS
        if not low <= self.speed <= high:
            raise InvalidInput(
                f"--move-speed must be in [{low:g}, {high:g}] m/s, got {self.speed:g}"
            )
        if math.hypot(self.dx, self.dy) > MAX_MOVE:
            raise InvalidInput(
                f"--move of {math.hypot(self.dx, self.dy):g} m is too long: at most {MAX_MOVE:g} m"
            )

    @property
    def duration(self) -> float:
        """How long the roll lasts [s]."""
        return math.hypot(self.dx, self.dy) / self.speed

    def active(self, t: float, dt: float) -> bool:
        """Whether the move writes the object's state in the control period ``[t, t + dt)``
        [s]: from ``at`` until one whole period after the arrival, so that the last write
        is the object at rest at its end, whatever the roll's duration in periods (a
        simulator that integrates the object would keep the rolling velocity of the last
        write otherwise)."""
        return self.at <= t <= self.at + self.duration + dt + 1e-9

    def state(self, start: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Position [m] and velocity [m/s] at ``t`` of an object that was at ``start``."""
        d = np.array([self.dx, self.dy, 0.0])
        if self.duration == 0.0:
            return start + d, np.zeros(3)
        s = min(max((t - self.at) / self.duration, 0.0), 1.0)
        velocity = d / self.duration if t >= self.at and s < 1.0 else np.zeros(3)
        return start + s * d, velocity


class StepDrift:
    """Seeded landing errors of ``scale`` [m and rad] (0: none)."""

    def __init__(self, scale: float, *, seed: int = 0):
        if not (math.isfinite(scale) and 0.0 <= scale <= MAX_DRIFT):
            raise InvalidInput(f"--drift must be in [0, {MAX_DRIFT:g}] m/rad, got {scale:g}")
        self.scale = float(scale)
        self.rng = np.random.default_rng(seed)

    def error(self) -> np.ndarray:
        """A fresh random error (3,): world x, y [m] and yaw [rad] (zeros at scale 0)."""
        if self.scale == 0.0:
            return np.zeros(3)
        return self.rng.uniform(-self.scale, self.scale, 3)

    def displace(self, step: Footstep) -> Footstep:
        """``step`` moved by a fresh random error."""
        if self.scale == 0.0:
            return step
        return moved(step, self.error())

    def __repr__(self) -> str:
        return f"StepDrift(scale={self.scale:g})"


def moved(step: Footstep, error: np.ndarray) -> Footstep:
    """``step`` moved by ``error`` (world x, y [m] and yaw [rad])."""
    return Footstep(step.side, step.x + error[0], step.y + error[1], step.yaw + error[2])
