"""Foot trajectories: a stance foot is still; a swing foot follows polynomial profiles whose
velocity, acceleration and jerk vanish at lift-off and touch-down.

With ``tau`` in [0, 1] the phase of the swing:

- horizontal position and yaw: ``start + s(tau) (target - start)`` with the 7th-order
  ``s = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7`` (``s' = 140 tau^3 (1 - tau)^3``);
- height: ``h * 256 tau^4 (1 - tau)^4``, the clearance h reached at mid-swing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from locoman.geometry import Footstep


@dataclass(frozen=True)
class FootState:
    """Pose and its first two derivatives of a sole centre, in the world frame.

    Treat the arrays as read-only: a stance state is shared by all the samples of a phase.

    Attributes:
        position, velocity, acceleration: (3,) [m], [m/s], [m/s²]; z = 0 on the ground.
        yaw, yaw_rate, yaw_acceleration: heading about z [rad], [rad/s], [rad/s²]; continuous
            (not wrapped) along a walk.
    """

    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    yaw: float
    yaw_rate: float
    yaw_acceleration: float


def stance_state(foot: Footstep) -> FootState:
    """A foot standing on its footprint."""
    position, still = np.array([foot.x, foot.y, 0.0]), np.zeros(3)
    position.flags.writeable = still.flags.writeable = False
    return FootState(position, still, still, foot.yaw, 0.0, 0.0)


def swing_state(
    start: Footstep, target: Footstep, *, tau: float, duration: float, height: float
) -> FootState:
    """The swing foot at phase ``tau`` in [0, 1] of a swing of ``duration`` [s] from ``start`` to
    ``target`` with clearance ``height`` [m]; ``target.yaw`` is reached as given (no wrapping)."""
    w = tau * (1.0 - tau)  # the profiles are polynomials in w and tau
    s = tau**4 * (35.0 - 84.0 * tau + 70.0 * tau**2 - 20.0 * tau**3)
    ds = 140.0 * w**3 / duration
    dds = 420.0 * w * w * (1.0 - 2.0 * tau) / duration**2
    z = 256.0 * height * w**4
    dz = 1024.0 * height * w**3 * (1.0 - 2.0 * tau) / duration
    ddz = 1024.0 * height * w * w * (3.0 * (1.0 - 2.0 * tau) ** 2 - 2.0 * w) / duration**2
    dx, dy, dyaw = target.x - start.x, target.y - start.y, target.yaw - start.yaw
    return FootState(
        np.array([start.x + s * dx, start.y + s * dy, z]),
        np.array([ds * dx, ds * dy, dz]),
        np.array([dds * dx, dds * dy, ddz]),
        start.yaw + s * dyaw,
        ds * dyaw,
        dds * dyaw,
    )
