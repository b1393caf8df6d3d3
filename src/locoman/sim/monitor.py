"""Fall and divergence detection from the simulated state."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from locoman.sim.params import SimParams

_BAD_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADCTRL,
)


@dataclass(frozen=True)
class SimStatus:
    """Outcome of the simulation so far.

    Attributes:
        time: simulated time [s].
        fallen: the robot has fallen (latched until the next reset).
        fall_reason: why, e.g. ``"base tilted 52 deg"``; None while standing.
        fall_time: when the fall was detected [s].
    """

    time: float
    fallen: bool = False
    fall_reason: str | None = None
    fall_time: float | None = None


def tilt(R: np.ndarray, R_reference: np.ndarray | None = None) -> float:
    """Angle between a frame's z axis and that of ``R_reference`` (the world vertical when
    None) [rad]."""
    up = R[2, 2] if R_reference is None else R[:, 2] @ R_reference[:, 2]
    return math.acos(max(-1.0, min(1.0, float(up))))


def fall_reason(
    *,
    base_height: float,
    min_height: float,
    R_world_base: np.ndarray,
    ground_touches: tuple[str, ...],
    params: SimParams,
    R_world_commanded: np.ndarray | None = None,
) -> str | None:
    """Why the robot counts as fallen (base lower than ``min_height`` [m], its z axis tilted
    beyond ``params.fall_tilt`` from that of the commanded base orientation
    ``R_world_commanded`` (the vertical when None: a robot bending over on purpose has not
    fallen), a non-foot part on the ground), or None."""
    if base_height < min_height:
        return f"base at {base_height:.3f} m, below {min_height:.3f} m"
    angle = tilt(R_world_base, R_world_commanded)
    if angle > params.fall_tilt:
        limit = math.degrees(params.fall_tilt)
        return f"base tilted {math.degrees(angle):.0f} deg (limit {limit:.0f})"
    if ground_touches:
        return f"{', '.join(ground_touches)} touching the ground"
    return None


class DivergenceMonitor:
    """Detects a diverging simulation: non-finite state, runaway speeds, MuJoCo's warnings of
    bad positions, velocities, accelerations or controls (after which MuJoCo resets the data).

    Args:
        params: holds the speed limit.
    """

    def __init__(self, params: SimParams):
        self.max_speed = params.max_speed
        self._seen = np.zeros(len(_BAD_WARNINGS), dtype=int)

    def _counts(self, data: mujoco.MjData) -> np.ndarray:
        return np.asarray(data.warning.number)[[int(w) for w in _BAD_WARNINGS]]

    def reset(self, data: mujoco.MjData) -> None:
        """Forget warnings raised before now."""
        self._seen = self._counts(data)

    def check(self, data: mujoco.MjData) -> str | None:
        """What diverged since the last check, or None."""
        counts = self._counts(data)
        new = counts > self._seen
        self._seen = counts
        if new.any():
            names = [
                w.name.removeprefix("mjWARN_") for w, n in zip(_BAD_WARNINGS, new, strict=True) if n
            ]
            return f"MuJoCo warning {', '.join(names)}"
        speed = float(np.abs(data.qvel).max(initial=0.0))
        if not speed <= self.max_speed:  # also catches NaN
            return f"speed {speed:.3g} beyond {self.max_speed:.3g}"
        return None
