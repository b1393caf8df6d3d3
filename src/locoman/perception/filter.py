"""Target filtering and the replan trigger.

`TargetFilter` is a constant-velocity Kalman filter on the target's world position, fed with
measurements whose covariance comes from the stereo noise model at their distance, so that far
(noisy) measurements weigh less than near ones. An innovation gate rejects outliers; a run of
rejections that agree with each other (a constant-velocity motion) means the target really
jumped or was kicked, and the filter restarts there at the run's velocity; a run of scattered
outliers (a target cut differently at each frame by the robot's own arm) does not restart it.
While the target is not seen, its last velocity is extrapolated for a short horizon only
(`FilterParams.coast`), and only if it is significant (beyond ``gate`` under its covariance: a
target at rest whose last few noisy measurements drift is not carried off by that drift); after
that the filter holds the target where it was last predicted, its covariance still growing.

`ReplanTrigger` decides when the filtered goal has moved enough since the last replan.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from locoman.errors import InvalidInput


@dataclass(frozen=True)
class FilterParams:
    """Tuning of `TargetFilter`.

    Attributes:
        accel_sigma: white-noise acceleration of the target, sqrt of its spectral density
            [m/s^2/sqrt(Hz)]; small for a ball at rest, larger for a rolling ball or balloon.
        initial_speed_sigma: standard deviation of the unknown speed at the first measurement
            [m/s] (per axis).
        gate: squared Mahalanobis distance of the innovation above which a measurement is an
            outlier (16.27: chi-square with 3 DoF at 99.9 %).
        max_rejections: consecutive rejected measurements after which the filter restarts at the
            latest one, if they agree with a constant velocity: from 3 on, each one but the
            first and the last within ``gate`` of where its neighbours put it at its time.
        coast: how long after the last accepted measurement the filter's velocity still moves
            its prediction [s], if that velocity is significant (``gate``); later the target is
            held where it was last predicted.
    """

    accel_sigma: float = 0.1
    initial_speed_sigma: float = 0.3
    gate: float = 16.27
    max_rejections: int = 3
    coast: float = 0.3

    def __post_init__(self) -> None:
        if not (self.accel_sigma >= 0 and self.initial_speed_sigma >= 0 and self.gate > 0):
            raise InvalidInput(
                "filter needs accel_sigma >= 0, initial_speed_sigma >= 0 and gate > 0, got "
                f"{self.accel_sigma}, {self.initial_speed_sigma}, {self.gate}"
            )
        if self.max_rejections < 1:
            raise InvalidInput(f"filter max_rejections must be >= 1, got {self.max_rejections}")
        if not self.coast >= 0:
            raise InvalidInput(f"filter coast must be >= 0 s, got {self.coast}")


class TargetFilter:
    """Constant-velocity Kalman filter of a target in the world: state (p [m], v [m/s]).

    Args:
        params: tuning (defaults when None).
    """

    def __init__(self, *, params: FilterParams | None = None):
        self.params = params if params is not None else FilterParams()
        self.reset()

    def reset(self) -> None:
        """Forget the target; the next measurement initializes the filter."""
        self._x = np.zeros(6)
        self._P = np.zeros((6, 6))
        self._t: float | None = None
        self._t_seen = 0.0  # time of the last accepted measurement [s]
        self._rejected: list[tuple[float, np.ndarray, np.ndarray]] = []  # (t, z, R) rejected

    @property
    def initialized(self) -> bool:
        """Whether a measurement has been accepted since the last reset."""
        return self._t is not None

    @property
    def position(self) -> np.ndarray | None:
        """Filtered target position, world [m]; None before the first measurement."""
        return self._x[:3].copy() if self.initialized else None

    @property
    def velocity(self) -> np.ndarray | None:
        """Filtered target velocity, world [m/s]; None before the first measurement."""
        return self._x[3:].copy() if self.initialized else None

    @property
    def position_covariance(self) -> np.ndarray | None:
        """Covariance (3, 3) of `position` [m^2]; None before the first measurement."""
        return self._P[:3, :3].copy() if self.initialized else None

    @property
    def moving(self) -> bool:
        """Whether the filtered velocity is significantly non-zero: its squared Mahalanobis
        norm under its covariance beyond ``gate`` (False before the first measurement)."""
        if not self.initialized:
            return False
        v, P = self._x[3:], self._P[3:, 3:]
        return float(v @ np.linalg.solve(P, v)) > self.params.gate

    def predict(self, t: float) -> np.ndarray | None:
        """Advance the state to time ``t`` [s] without a measurement; the predicted position.

        The velocity moves the position only until ``coast`` [s] after the last accepted
        measurement, and only if it was significant then (`moving` at the first prediction
        after it). Once the coast has ended the velocity is zero (the target is held), and the
        covariance grows with the process noise alone."""
        if self._t is not None and t > self._t == self._t_seen and not self.moving:
            self._t_seen = self._t - self.params.coast  # nothing to coast on
        return self._propagate(t)

    def extrapolate(self, t: float) -> tuple[np.ndarray, np.ndarray] | None:
        """(position [m], velocity [m/s]) that `predict` gives at ``t`` [s] (not before the
        filter's time), without advancing the filter: the velocity moves the position until
        ``coast`` after the last accepted measurement, if significant (`moving`), and is zero
        after; None before the first measurement."""
        if self._t is None:
            return None
        still = self._t == self._t_seen and not self.moving  # nothing to coast on
        end = self._t if still else self._t_seen + self.params.coast
        moving = min(max(end - self._t, 0.0), max(t - self._t, 0.0))
        v = self._x[3:]
        return self._x[:3] + moving * v, (v.copy() if t < end else np.zeros(3))

    def _propagate(self, t: float) -> np.ndarray | None:
        """The constant-velocity prediction to ``t`` [s], the velocity held to zero from
        ``coast`` after the last accepted measurement."""
        if self._t is None:
            return None
        dt = t - self._t
        if dt > 0:
            moving = min(max(self._t_seen + self.params.coast - self._t, 0.0), dt)
            F = np.eye(6)
            F[:3, 3:] = moving * np.eye(3)
            q = self.params.accel_sigma**2
            Q = np.zeros((6, 6))
            Q[:3, :3] = q * dt**3 / 3 * np.eye(3)
            Q[:3, 3:] = Q[3:, :3] = q * dt**2 / 2 * np.eye(3)
            Q[3:, 3:] = q * dt * np.eye(3)
            self._x = F @ self._x
            self._P = F @ self._P @ F.T + Q
            if moving < dt:  # beyond the coasting horizon: held, velocity unknown again
                self._x[3:] = 0.0
                self._P[:3, 3:] = self._P[3:, :3] = 0.0
                self._P[3:, 3:] = self.params.initial_speed_sigma**2 * np.eye(3)
            self._t = t
        return self.position

    def update(self, t: float, p_world_measured: ArrayLike, covariance: ArrayLike) -> bool:
        """Fuse a position measurement [m] with covariance (3, 3) [m^2] taken at ``t`` [s].

        Returns whether the measurement was accepted (False: rejected by the gate).
        """
        z = np.asarray(p_world_measured, dtype=float).reshape(3)
        R = np.asarray(covariance, dtype=float).reshape(3, 3)
        if self._t is None:
            self._start(t, z, R)
            return True
        self._propagate(t)
        innovation = z - self._x[:3]
        S = self._P[:3, :3] + R
        if float(innovation @ np.linalg.solve(S, innovation)) > self.params.gate:
            self._rejected.append((t, z, R))
            jump = self._jump()
            if jump is not None:
                self._start(t, z, R, jump)
                return True
            return False
        self._rejected = []
        self._t_seen = t
        K = np.linalg.solve(S, self._P[:3, :]).T  # (6, 3) gain, S symmetric
        self._x = self._x + K @ innovation
        I_KH = np.eye(6)
        I_KH[:, :3] -= K
        self._P = I_KH @ self._P @ I_KH.T + K @ R @ K.T  # Joseph form
        return True

    def _start(
        self,
        t: float,
        z: np.ndarray,
        R: np.ndarray,
        jump: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
    ) -> None:
        """Restart at ``z`` (covariance ``R``), at rest with the prior speed, or at a jump's
        (velocity, its covariance, its cross-covariance with ``z``) (`_jump`)."""
        self._P = np.zeros((6, 6))
        self._P[:3, :3] = R
        if jump is None:
            self._x = np.concatenate([z, np.zeros(3)])
            self._P[3:, 3:] = self.params.initial_speed_sigma**2 * np.eye(3)
        else:
            velocity, self._P[3:, 3:], cross = jump
            self._x = np.concatenate([z, velocity])
            self._P[:3, 3:], self._P[3:, :3] = cross, cross.T
        self._t = t
        self._t_seen = t
        self._rejected = []

    def _jump(self) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """The run of the last ``max_rejections`` rejected measurements, if they agree with a
        constant velocity (each inner one within ``gate`` of the interpolation of its
        neighbours, under the covariance of that difference): its velocity [m/s] from the
        first and last, that velocity's covariance [m^2/s^2] and its cross-covariance with the
        last measurement [m^2/s]; else None."""
        run = self._rejected[-self.params.max_rejections :]
        if len(run) < self.params.max_rejections:
            return None
        for (t0, z0, R0), (t1, z1, R1), (t2, z2, R2) in zip(run, run[1:], run[2:], strict=False):
            a = (t1 - t0) / (t2 - t0) if t2 > t0 else 0.5
            d = z1 - ((1 - a) * z0 + a * z2)
            S = R1 + (1 - a) ** 2 * R0 + a**2 * R2
            if float(d @ np.linalg.solve(S, d)) > self.params.gate:
                return None
        (t_first, z_first, R_first), (t_last, z_last, R_last) = run[0], run[-1]
        if t_last <= t_first:
            return np.zeros(3), self.params.initial_speed_sigma**2 * np.eye(3), np.zeros((3, 3))
        span = t_last - t_first
        return (z_last - z_first) / span, (R_first + R_last) / span**2, R_last / span

    def __repr__(self) -> str:
        where = (
            "empty" if self._t is None else f"p={np.round(self._x[:3], 3).tolist()} at t={self._t}"
        )
        return f"TargetFilter({where})"


class ReplanTrigger:
    """Decides when the goal estimate has moved enough since the last replan to replan again.

    The goal has moved when the estimate is more than ``threshold`` [m] from the goal of the
    last replan; when covariances are given, by a margin of ``significance`` standard
    deviations of that displacement (under the sum of both estimates' covariances), so that a
    far, noisy target does not trigger a replan at every update.
    The trigger fires when the goal has moved on ``confirmations`` consecutive updates (a
    debounce) and at least ``min_interval`` [s] after the last firing. The first update fires
    (there is no plan yet).

    Args:
        threshold: goal displacement that justifies a replan [m].
        min_interval: shortest time between two firings [s].
        confirmations: consecutive updates with the goal moved needed to fire.
        significance: standard deviations of margin beyond the threshold [-].
    """

    def __init__(
        self,
        *,
        threshold: float = 0.02,
        min_interval: float = 0.3,
        confirmations: int = 2,
        significance: float = 2.0,
    ):
        if not (threshold > 0 and min_interval >= 0 and confirmations >= 1 and significance >= 0):
            raise InvalidInput(
                "replan trigger needs threshold > 0 m, min_interval >= 0 s, confirmations >= 1 "
                f"and significance >= 0, got {threshold}, {min_interval}, {confirmations}, "
                f"{significance}"
            )
        self.threshold = threshold
        self.min_interval = min_interval
        self.confirmations = confirmations
        self.significance = significance
        self.reference: np.ndarray | None = None
        self._reference_covariance = np.zeros((3, 3))
        self._t_fired = -math.inf
        self._count = 0

    def reset(self, t: float, p_world_goal: ArrayLike, covariance: ArrayLike | None = None) -> None:
        """Record a replan made at ``t`` [s] for the goal ``p_world_goal`` [m] (estimated with
        ``covariance`` (3, 3) [m^2], if known)."""
        self.reference = np.asarray(p_world_goal, dtype=float).copy()
        self._reference_covariance = (
            np.zeros((3, 3)) if covariance is None else np.asarray(covariance, dtype=float)
        )
        self._t_fired = t
        self._count = 0

    def displacement(self, p_world_estimate: ArrayLike) -> float:
        """Distance [m] from the goal of the last replan (inf before the first)."""
        if self.reference is None:
            return math.inf
        return float(np.linalg.norm(np.asarray(p_world_estimate, dtype=float) - self.reference))

    def moved(self, p_world_estimate: ArrayLike, covariance: ArrayLike | None = None) -> bool:
        """Whether the estimate [m] (with ``covariance`` (3, 3) [m^2], if known) is more than
        ``threshold`` from the goal of the last replan, by ``significance`` standard deviations
        of the displacement (along its direction) when covariances are known."""
        if self.reference is None:
            return True
        distance = self.displacement(p_world_estimate)
        if covariance is None or distance <= self.threshold:
            return distance > self.threshold
        direction = (np.asarray(p_world_estimate, dtype=float) - self.reference) / distance
        total = np.asarray(covariance, dtype=float) + self._reference_covariance
        sigma = math.sqrt(max(float(direction @ total @ direction), 0.0))
        return distance - self.significance * sigma > self.threshold

    def update(
        self, t: float, p_world_estimate: ArrayLike, covariance: ArrayLike | None = None
    ) -> bool:
        """Whether to replan at ``t`` [s] for the estimate ``p_world_estimate`` [m] (with its
        ``covariance`` (3, 3) [m^2], if known); firing makes it the new reference."""
        first = self.reference is None
        self._count = self._count + 1 if self.moved(p_world_estimate, covariance) else 0
        if first or (self._count >= self.confirmations and t - self._t_fired >= self.min_interval):
            self.reset(t, p_world_estimate, covariance)
            return True
        return False

    def __repr__(self) -> str:
        return (
            f"ReplanTrigger(threshold={self.threshold} m, min_interval={self.min_interval} s, "
            f"confirmations={self.confirmations}, significance={self.significance})"
        )
