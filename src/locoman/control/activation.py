"""Smooth task insertion and removal, and the paper's heuristic for when the hand task enters.

A task switched on or off at once makes the joint velocities jump, and with them the momentum:
the ZMP would spike. Tasks are therefore ramped (`Ramp`): their gain is scaled by an activation
that moves between 0 and 1 along the quintic smooth step.

Adding the hand task together with the posture task may drive the hand the fastest way to the
goal, where it gets stuck behind the body (the paper's Fig. 8). The posture task (toward the
planner's final posture) acts first; the hand task enters only once the posture error has
fallen below a threshold (`HandActivation`), then ramps in and stays (latched).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from locoman.control.profile import smooth_step
from locoman.errors import InvalidInput


def _duration(value: float) -> float:
    if not (np.isfinite(value) and value >= 0):
        raise InvalidInput(f"ramp must be a non-negative number of seconds, got {value}")
    return float(value)


class Ramp:
    """An activation in [0, 1] moving smoothly to its target.

    Args:
        value: the initial activation.
        duration: time of a full 0-to-1 move [s] (0: at once).
    """

    def __init__(self, value: float, *, duration: float):
        self.duration = _duration(duration)
        self._start, self._end, self._t0 = float(value), float(value), 0.0

    @property
    def target(self) -> float:
        """Where the activation is heading."""
        return self._end

    def set(self, target: float, t: float) -> None:
        """Head for ``target`` (0 or 1, or between) from the value at time ``t`` [s] on."""
        if not 0.0 <= target <= 1.0:
            raise InvalidInput(f"activation must be in [0, 1], got {target}")
        if target != self._end:
            self._start, self._end, self._t0 = self.value(t), float(target), float(t)

    def finish(self) -> None:
        """Jump to the target."""
        self._start = self._end

    def value(self, t: float) -> float:
        """The activation at time ``t`` [s]."""
        if self.duration == 0.0 or self._start == self._end:  # the same number as the blend
            return self._end
        s, _, _ = smooth_step((t - self._t0) / self.duration)
        return self._start + s * (self._end - self._start)

    def __repr__(self) -> str:
        return f"Ramp({self._start:g} -> {self._end:g} from t={self._t0:g} s, {self.duration:g} s)"


@dataclass(frozen=True)
class Activation:
    """When the hand task entered the stack.

    Attributes:
        time: controller time of the activation [s].
        posture_error: the posture error then [rad] (below the threshold).
    """

    time: float
    posture_error: float


class HandActivation:
    """Latched activation of the hand task on the posture error (the paper's heuristic).

    Args:
        threshold: the posture error (norm of the posture rows) below which the hand enters
            [rad].
        ramp: duration of the hand task's smooth insertion [s] (0: at once).
    """

    def __init__(self, *, threshold: float, ramp: float):
        if not (np.isfinite(threshold) and threshold > 0):
            raise InvalidInput(
                f"posture threshold must be a positive number [rad], got {threshold}"
            )
        self.threshold = float(threshold)
        self.ramp = Ramp(0.0, duration=ramp)
        self.event: Activation | None = None

    def reset(self) -> None:
        """Back to inactive."""
        self.event = None
        self.ramp = Ramp(0.0, duration=self.ramp.duration)

    def release(self, t: float) -> None:
        """Ramp the hand task out from time ``t`` [s]; it enters again (a new event) once
        armed with the posture error below the threshold."""
        self.event = None
        self.ramp.set(0.0, t)

    def update(self, t: float, *, posture_error: float, armed: bool) -> float:
        """The hand task's activation in [0, 1] at time ``t`` [s]; it switches on the first time
        the hand is ``armed`` (has a target) with ``posture_error`` below the threshold."""
        if self.event is None and armed and posture_error < self.threshold:
            self.event = Activation(t, float(posture_error))
            self.ramp.set(1.0, t)
        return self.ramp.value(t)

    def __repr__(self) -> str:
        state = "inactive" if self.event is None else f"active since {self.event.time:.3f} s"
        return f"HandActivation(threshold={self.threshold:g} rad, {state})"
