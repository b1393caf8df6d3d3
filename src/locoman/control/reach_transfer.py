"""The move from the end of the walk to the planner's final CoM and waist orientation.

The pattern generator ends with the CoM above the midpoint of the last two footprints, at the
walking height, and the controller walks with the waist upright; the planner's final posture has
its CoM elsewhere in the support polygon (ahead, and much lower to reach the ground) and its
waist bent over. This reference moves both there, feet still, over ``duration``: the CoM along
the quintic that starts with the walk's CoM position, velocity and acceleration (the pattern
generator's CoM is still settling when the walk ends: a velocity step would be an infinite
acceleration, and a spike of the ZMP) and stops at rest at the goal; the waist along a quintic
smooth step ``s(t)`` (it is still at the end of the walk):

    R(t) = R0 Exp(s w),  w = log3(R0^T R1),  omega = s' R0 w.

The reference ZMP is that of the CoM (point mass on flat ground,
``p = c_xy - c_z c''_xy / (g + c''_z)``).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from locoman.checks import validate_point
from locoman.constants import GRAVITY
from locoman.control.profile import smooth_step
from locoman.errors import InvalidInput
from locoman.walking import FootState, WalkSample


class ReachTransfer:
    """References of the CoM and the waist from the last sample of a walk to a final posture.

    Args:
        start: the walk's last sample (its feet stay where they are).
        waist_start: (3, 3) world orientation of the waist at the start.
        com: (3,) where the CoM goes [m].
        waist: (3, 3) world orientation the waist turns to.
        duration: time of the move [s].
    """

    def __init__(
        self,
        start: WalkSample,
        *,
        waist_start: np.ndarray,
        com: np.ndarray,
        waist: np.ndarray,
        duration: float,
    ):
        if not (np.isfinite(duration) and duration > 0):
            raise InvalidInput(
                f"transfer duration must be a positive number of seconds, got {duration}"
            )
        self.t0 = float(start.t)
        self.duration = float(duration)
        self.com_start = np.array(start.com, dtype=float)
        self.com_goal = validate_point(com, "CoM goal")
        self._coefficients = _quintic_to_rest(
            self.com_start, start.com_velocity, start.com_acceleration, self.com_goal, duration
        )
        self.waist_start = np.array(waist_start, dtype=float)
        self._axis = np.asarray(pin.log3(self.waist_start.T @ np.asarray(waist, dtype=float)))
        self.left, self.right = _still(start.left), _still(start.right)

    @property
    def end_time(self) -> float:
        """When the CoM and the waist arrive [s]."""
        return self.t0 + self.duration

    def sample(self, t: float) -> WalkSample:
        """The feet and CoM reference at time ``t`` [s] (held at the goal after `end_time`)."""
        tau = min(max(t - self.t0, 0.0), self.duration)
        powers = tau ** np.arange(6)
        c = self._coefficients  # (6, 3): rows are the powers of tau
        com = powers @ c
        velocity = (np.arange(1, 6) * powers[:5]) @ c[1:]
        acceleration = (np.arange(2, 6) * np.arange(1, 5) * powers[:4]) @ c[2:]
        zmp = com[:2] - com[2] * acceleration[:2] / (GRAVITY + acceleration[2])
        return WalkSample(
            t=t,
            com=com,
            com_velocity=velocity,
            com_acceleration=acceleration,
            zmp_ref=zmp,
            zmp=zmp,
            left=self.left,
            right=self.right,
            support="double",
            step=None,
        )

    def waist(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """The waist's world orientation (3, 3) and angular velocity (3,) [rad/s] at ``t``."""
        s, ds, _ = smooth_step((t - self.t0) / self.duration)
        rotation = self.waist_start @ np.asarray(pin.exp3(s * self._axis))
        return rotation, (ds / self.duration) * (self.waist_start @ self._axis)

    def __repr__(self) -> str:
        return (
            f"ReachTransfer(CoM {np.round(self.com_start, 3).tolist()} -> "
            f"{np.round(self.com_goal, 3).tolist()}, waist turning "
            f"{np.linalg.norm(self._axis):.2f} rad, from t={self.t0:.3f} s "
            f"over {self.duration:g} s)"
        )


def _still(foot: FootState) -> FootState:
    """The foot standing where it is."""
    still = np.zeros(3)
    return FootState(np.array(foot.position), still, still, foot.yaw, 0.0, 0.0)


def _quintic_to_rest(
    p0: np.ndarray, v0: np.ndarray, a0: np.ndarray, p1: np.ndarray, T: float
) -> np.ndarray:
    """(6, 3) coefficients ``c_k`` of ``p(tau) = sum c_k tau^k`` from ``(p0, v0, a0)`` at 0 to
    ``p1`` at rest (zero velocity and acceleration) at ``T`` [s]."""
    h = p1 - p0
    v0, a0 = np.asarray(v0, dtype=float), np.asarray(a0, dtype=float)
    c3 = (20.0 * h - 12.0 * v0 * T - 3.0 * a0 * T**2) / (2.0 * T**3)
    c4 = (-30.0 * h + 16.0 * v0 * T + 3.0 * a0 * T**2) / (2.0 * T**4)
    c5 = (12.0 * h - 6.0 * v0 * T - a0 * T**2) / (2.0 * T**5)
    return np.array([p0, v0, a0 / 2.0, c3, c4, c5])
