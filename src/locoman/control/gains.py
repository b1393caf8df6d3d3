"""Gains of the controller's tasks: exponential convergence rates [1/s]."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from locoman.errors import InvalidInput


@dataclass(frozen=True)
class Gains:
    """Convergence rate of each task's error [1/s]: ``de/dt = -gain * e`` (plus feedforward).

    At period ``dt`` the discrete error shrinks by ``1 - gain * dt`` per tick, so each gain must
    stay below ``1 / dt`` (200/s at 5 ms). The feet and the CoM track the pattern generator
    stiffly; the upper-body tasks converge in seconds, smoothly.
    """

    feet: float = 100.0
    com: float = 100.0
    waist: float = 20.0
    hand: float = 3.0
    gaze: float = 3.0
    posture: float = 2.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
                raise InvalidInput(f"gain {f.name} must be a positive number [1/s], got {value!r}")

    def check(self, dt: float) -> None:
        """Raise `InvalidInput` if a gain is too high for the period ``dt`` [s]."""
        for f in fields(self):
            value = getattr(self, f.name)
            if value * dt > 1.0:
                raise InvalidInput(
                    f"gain {f.name} = {value:g}/s is above 1/dt = {1.0 / dt:g}/s: unstable"
                )
