"""The HQP resolution law: the levels as strict-priority equality levels, with joint position
and velocity limits as hard bounds on ``v`` (`locoman.hqp.solve`).

A joint approaches a position limit no faster than ``limit_rate`` times its distance to it (a
velocity damper: an exponential approach that never crosses the limit while
``limit_rate * dt <= 1``), and no faster than its velocity limit (the URDF's, times
``velocity_scale``):

    max(-vmax, k (q_min - q)) <= v_j <= min(vmax, k (q_max - q)),   k = limit_rate.

The free flyer is unbounded.

Each level below the balance is asked its reachable rate (`locoman.control.reachable`): the
part of its rate a damped least-squares step in the freedom left above it delivers inside the
bounds, damped and scaled so that the discrete loop ``q <- q + dt v(q)`` has a gain of at most
``loop_gain`` along every direction (docs/control.md, "the loop-gain bound"). Without it a
level that cannot close its error chatters at period 2.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from locoman.compiled import compiled
from locoman.control.reachable import ReachableRates
from locoman.control.stack import LevelRows
from locoman.errors import InvalidInput
from locoman.hqp import HqpSolution, solve_equalities
from locoman.hqp.daqp_native import balanced
from locoman.hqp.warm_bounded import WarmBounded
from locoman.robots import SIDES, Robot
from locoman.tasks.limits import JointLimitsTask

DAMPING = 0.2
"""A constant damping of the reachable rates (session 6) [m/rad for the palm rows, rad/rad for
the posture]; the loop-gain bound (`LOOP_GAIN`) replaces it by default (0)."""

LOOP_GAIN = 0.5
"""``kappa``: the bound on each level's discrete loop gain ``dt |dv/dq|`` (dimensionless, below
1: no sign alternation; docs/control.md, "the loop-gain bound")."""


def curvature(robot: Robot) -> float:
    """``H`` [m/rad^2]: the largest distance from a torso or arm joint to a palm at half-sitting,
    the bound of the palm's second derivative ``|d2p/dq2 [a, b]| <= H |a| |b|`` that the
    loop-gain bound uses (exact for one joint: the lever arm's centripetal term)."""
    q = robot.half_sitting()
    robot.forward(q)
    groups = robot.description.groups
    names = [name for group in ("torso", "arms") for name in groups.get(group, ())]
    origins = [robot.data.oMi[robot.joint_id(name)].translation for name in names]
    palms = [robot.frame_placement(robot.palm_frame(side), q).translation for side in SIDES]
    return max(float(np.linalg.norm(p - o)) for p in palms for o in origins)


class HqpLaw:
    """Strict priorities by the hierarchical QP, joint limits as bounds.

    Args:
        robot: the robot (joint limits, velocity limits).
        dt: control period [s].
        limit_rate: ``k`` of the velocity damper [1/s], at most ``1 / dt``; low values brake
            a joint early and gently (a joint stopped at once by its limit makes the momentum,
            so the ZMP, jump).
        velocity_scale: multiple of the URDF velocity limits allowed (> 0).
        backend: ``"cascade"`` (default): the exact lexicographic optimum, by
            `locoman.hqp.bounded.solve_bounded` warm started from the last two ticks' working
            sets (`WarmBounded`) and certified by its KKT check (the general cascade if that
            fails); any
            other `locoman.hqp` backend by name, e.g. ``"daqp"`` (DAQP's hierarchical mode:
            faster, but its answers are not always the lexicographic optimum, see
            docs/control.md).
        damping: the least damping of the levels' reachable rates (`reachable.reachable_rates`) [row
            units per rad], >= 0.
        loop_gain: ``kappa`` of the loop-gain bound, in [0, 1) (`LOOP_GAIN`); 0 with
            ``damping`` 0: the rates as the tasks ask them.
        keep: the first ``keep`` levels (the controller's feet and CoM, and waist: the
            balance) are asked their rates as they are.
    """

    name = "hqp"

    def __init__(
        self,
        robot: Robot,
        *,
        dt: float,
        limit_rate: float = 5.0,
        velocity_scale: float = 1.0,
        backend: str = "cascade",
        damping: float = 0.0,
        loop_gain: float = LOOP_GAIN,
        keep: int = 2,
    ):
        if not (np.isfinite(dt) and dt > 0):
            raise InvalidInput(f"dt must be a positive number of seconds, got {dt}")
        if not 0 < limit_rate * dt <= 1:
            raise InvalidInput(
                f"limit_rate must be in (0, 1/dt = {1 / dt:g}] 1/s, got {limit_rate}"
            )
        if not (np.isfinite(velocity_scale) and velocity_scale > 0):
            raise InvalidInput(f"velocity_scale must be a positive number, got {velocity_scale}")
        if not (np.isfinite(damping) and damping >= 0):
            raise InvalidInput(f"damping must be a non-negative number, got {damping}")
        if not (np.isfinite(loop_gain) and 0 <= loop_gain < 1):
            raise InvalidInput(f"loop_gain must be in [0, 1), got {loop_gain}")
        self.damping = float(damping)
        self.loop_gain = float(loop_gain)
        self.loop = dt * curvature(robot) / loop_gain if loop_gain > 0 else 0.0  # [s m/rad^2]
        self.keep = int(keep)
        self.reachable = ReachableRates(self.damping, self.keep, loop=self.loop)
        self.robot = robot
        self.dt = float(dt)
        self.limit_rate = float(limit_rate)
        self.backend = backend
        self.limits = JointLimitsTask(robot)
        self.velocity_limit = velocity_scale * np.asarray(robot.model.velocityLimit[6:], float)
        self._speed = np.r_[np.full(6, np.inf), self.velocity_limit]
        self._free = np.full(robot.nv, -np.inf)  # lower bounds before the joints' are set
        self._warm = WarmBounded(robot.nv)
        self._other: HqpSolution | None = None  # the last tick's of another backend
        self.problem: tuple[np.ndarray, np.ndarray, list[int], list[str], np.ndarray, np.ndarray]
        self.problem = (np.zeros((0, robot.nv)), np.zeros(0), [], [], self._free, -self._free)

    @property
    def solution(self) -> HqpSolution | None:
        """The last tick's solution (None before the first); ``problem`` holds its problem."""
        return self._warm.solution if self._other is None else self._other

    def bounds(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(nv,) bounds on ``v`` at ``q`` [m/s, rad/s]; the free flyer's are infinite."""
        lb, ub = np.empty(self._free.size), np.empty(self._free.size)  # (nv,)
        limits = self.limits
        _bounds(q, limits.lower, limits.upper, self.velocity_limit, self.limit_rate, lb, ub)
        return lb, ub

    def solve(self, levels: Sequence[LevelRows], q: np.ndarray) -> np.ndarray:
        """``v`` (nv,): the lexicographic optimum of the levels inside the bounds at ``q``."""
        active = [lv for lv in levels if lv.size]
        if not active:
            raise InvalidInput("the stack has no level")
        J = np.concatenate([lv.J for lv in active]) if len(active) > 1 else active[0].J
        lb, ub = self.bounds(q)
        sizes, names = [lv.size for lv in active], [lv.name for lv in active]
        rate = np.concatenate([lv.rate for lv in active]) if len(active) > 1 else active[0].rate
        if self.damping > 0 or self.loop > 0:
            rate = self.reachable(J, rate, sizes, lb, ub, self._speed)
        self.problem = (J, rate, sizes, names, lb, ub)
        finite = _finite(J, rate)
        if self.backend != "cascade" or not finite:
            A, b = balanced(J, rate, sizes) if finite and self.backend == "daqp" else (J, rate)
            self._other = solve_equalities(A, b, sizes, names, lb, ub, backend=self.backend)
            return self._other.x
        self._other = None
        return self._warm.solve(J, rate, sizes, names, lb, ub)

    def __repr__(self) -> str:
        return (
            f"HqpLaw(dt={self.dt:g} s, limit_rate={self.limit_rate:g}/s, backend={self.backend!r})"
        )


@compiled
def _bounds(q, lower, upper, vmax, k, lb, ub):
    """`HqpLaw.bounds` into lb, ub (nv,): the free flyer's infinite, a joint's
    ``max(-vmax, k (q_min - q)) <= v <= min(vmax, k (q_max - q))`` (its lower side at most its
    upper one) [rad/s]."""
    for j in range(6):
        lb[j], ub[j] = -np.inf, np.inf
    for j in range(vmax.size):
        up = max(min(k * (upper[j] - q[7 + j]), vmax[j]), -vmax[j])
        low = max(min(k * (lower[j] - q[7 + j]), vmax[j]), -vmax[j])
        lb[6 + j], ub[6 + j] = min(low, up), up


@compiled
def _finite(J, rate):
    """True when every entry of J (M, nv) and rate (M,) is finite (one pass, no temporary)."""
    for row in range(J.shape[0]):
        if not np.isfinite(rate[row]):
            return False
        for col in range(J.shape[1]):
            if not np.isfinite(J[row, col]):
                return False
    return True
