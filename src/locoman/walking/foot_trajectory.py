"""Foot trajectories: a stance foot is still; a swing foot follows polynomial profiles whose
velocity, acceleration and jerk vanish at lift-off and touch-down.

With ``tau`` in [0, 1] the phase of the swing:

- horizontal position and yaw: ``start + s(tau) (target - start)`` with the 7th-order
  ``s = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7`` (``s' = 140 tau^3 (1 - tau)^3``);
- height: ``h * 256 tau^4 (1 - tau)^4``, the clearance h reached at mid-swing.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

from locoman.geometry import Footstep

Floats = TypeVar("Floats", float, NDArray[np.float64])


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


def _profiles(tau: Floats, duration: Floats, height: float) -> tuple[Floats, ...]:
    """``(s, s', s'', z, z', z'')`` at phase tau (a number or an array) of a swing of
    ``duration`` [s] and clearance ``height`` [m]: the horizontal fraction and its rates
    [1, 1/s, 1/s²], the height and its rates [m, m/s, m/s²]."""
    w = tau * (1.0 - tau)  # the profiles are polynomials in w and tau
    s = tau**4 * (35.0 - 84.0 * tau + 70.0 * tau**2 - 20.0 * tau**3)
    ds = 140.0 * w**3 / duration
    dds = 420.0 * w * w * (1.0 - 2.0 * tau) / duration**2
    z = 256.0 * height * w**4
    dz = 1024.0 * height * w**3 * (1.0 - 2.0 * tau) / duration
    ddz = 1024.0 * height * w * w * (3.0 * (1.0 - 2.0 * tau) ** 2 - 2.0 * w) / duration**2
    return s, ds, dds, z, dz, ddz


def swing_state(
    start: Footstep, target: Footstep, *, tau: float, duration: float, height: float
) -> FootState:
    """The swing foot at phase ``tau`` in [0, 1] of a swing of ``duration`` [s] from ``start`` to
    ``target`` with clearance ``height`` [m]; ``target.yaw`` is reached as given (no wrapping)."""
    s, ds, dds, z, dz, ddz = _profiles(tau, duration, height)
    dx, dy, dyaw = target.x - start.x, target.y - start.y, target.yaw - start.yaw
    return FootState(
        np.array([start.x + s * dx, start.y + s * dy, z]),
        np.array([ds * dx, ds * dy, dz]),
        np.array([dds * dx, dds * dy, ddz]),
        start.yaw + s * dyaw,
        ds * dyaw,
        dds * dyaw,
    )


def swing_arrays(
    start: NDArray[np.float64],
    change: NDArray[np.float64],
    *,
    tau: NDArray[np.float64],
    duration: NDArray[np.float64],
    height: float,
) -> tuple[NDArray[np.float64], ...]:
    """`swing_state` at n samples at once: lift-off poses ``start`` (n, 3) as (x, y, yaw) [m, rad],
    ``change`` (n, 3) from lift-off to touch-down, phases ``tau`` (n,) of swings of ``duration``
    (n,) [s]. Returns position, velocity, acceleration (n, 3) [m, m/s, m/s²], yaw, yaw rate,
    yaw acceleration (n,) [rad, rad/s, rad/s²]."""
    s, ds, dds, z, dz, ddz = _profiles(tau, duration, height)
    position = start + s[:, None] * change
    velocity, acceleration = ds[:, None] * change, dds[:, None] * change
    yaws = position[:, 2].copy(), velocity[:, 2].copy(), acceleration[:, 2].copy()
    position[:, 2], velocity[:, 2], acceleration[:, 2] = z, dz, ddz
    return position, velocity, acceleration, *yaws
