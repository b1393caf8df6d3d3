"""The final stance a manipulation that goes on after the grasp needs (the door's pull).

A plan's final posture may reach its target with a lean from a stance far away (a replan that
drops steps takes it there): enough for a grasp, not for a pull that first stands up, the CoM
back over the feet and the waist upright, the hand on the handle. `GraspStance` says what the
final stance must allow; `GraspStanceTask` holds a plan's final stance (the midpoint and mean
heading of its last two footprints) to it, as inequality rows on the chain.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from locoman.errors import InvalidInput
from locoman.geometry import rot2, wrap_angle
from locoman.tasks.base import MinimumTask
from locoman.tasks.state import AugmentedState


@dataclass(frozen=True)
class GraspStance:
    """What a plan's final stance must allow beyond the grasp.

    Attributes:
        radius: the target lies within this of the stance's nominal reach point (where the
            planner's walking guess puts the target: ahead and to the hand's side, in the frame
            of the stance's midpoint facing ``heading`` when a tolerance is given, else the
            stance's own heading) [m].
        heading: the stance faces this heading [rad] ...
        heading_tolerance: ... within this much either way [rad] (None: any heading).
        margin: a plan aims this far inside both bounds [m for the radius, rad for the
            heading], and is judged on the bounds themselves: a landing drift of the final
            steps (`StepDrift`, up to 0.05 m and rad per step, half of it at the stance) then
            leaves the stance within them, and the replans of the landings add no steps.
    """

    radius: float
    heading: float = 0.0
    heading_tolerance: float | None = None
    margin: float = 0.05

    def __post_init__(self) -> None:
        if not (np.isfinite(self.radius) and self.radius > self.margin >= 0.0):
            raise InvalidInput(
                f"GraspStance needs radius > margin >= 0 m, got {self.radius!r}, {self.margin!r}"
            )
        if not np.isfinite(self.heading):
            raise InvalidInput(f"GraspStance.heading must be finite, got {self.heading!r}")
        tol = self.heading_tolerance
        if tol is not None and not (np.isfinite(tol) and self.margin < tol < math.pi):
            raise InvalidInput(
                f"GraspStance.heading_tolerance must be in (margin, pi) rad or None, got {tol!r}"
            )


class GraspStanceTask(MinimumTask):
    """Inequality task on the final stance (x, y, yaw) of the chain: its rows, all >= 0,

    - ``radius - |t - p|`` [m]: the target ``t`` (horizontally) within ``radius`` of the
      stance's nominal reach point ``p = m + R(h) r`` (``m`` the stance midpoint, ``r`` the
      point in the stance frame, ``h`` the stance's heading, or the one it must face: a turn
      within the tolerance then does not move the point);
    - ``tol - (yaw - heading)`` and ``tol + (yaw - heading)`` [rad], with a heading tolerance.

    A step aims ``margin`` inside (`step_sides`); a plan is judged at 0 (`MinimumTask`).

    Args:
        stance: what the stance must allow.
        target: (3,) the palm's target in the world [m].
        reach: (2,) the nominal reach point in the stance frame [m] (`approach.reach_point`).
    """

    name = "grasp_stance"
    what = "grasp stance margin"

    def __init__(self, stance: GraspStance, *, target: np.ndarray, reach: np.ndarray):
        self.stance = stance
        self.target = np.asarray(target, dtype=float)[:2].copy()
        self.reach = np.asarray(reach, dtype=float)[:2].copy()
        self.set_target(0.0)

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        a, b = state.footsteps[-2], state.footsteps[-1]
        yaw = float(a[2] + 0.5 * wrap_angle(float(b[2] - a[2])))
        mid = 0.5 * (a[:2] + b[:2])
        tol = self.stance.heading_tolerance
        turn = rot2(yaw if tol is None else self.stance.heading)
        d = self.target - mid - turn @ self.reach
        n = max(math.hypot(float(d[0]), float(d[1])), 1e-12)
        # d(radius - |t - p|) / d(x, y, yaw) of each footprint (each moves m and yaw by half)
        dp_dyaw = np.array([[0.0, -1.0], [1.0, 0.0]]) @ turn @ self.reach
        turning = 0.0 if tol is not None else float(d @ dp_dyaw) / n
        rows = [(self.stance.radius - n, 0.5 * np.array([d[0] / n, d[1] / n, turning]))]
        if tol is not None:
            off = wrap_angle(yaw - self.stance.heading)
            dyaw = np.array([0.0, 0.0, 0.5])
            rows += [(tol - off, -dyaw), (tol + off, dyaw)]
        values = np.array([v for v, _ in rows])
        per_pose = np.array([g for _, g in rows])  # (m, 3): d value / d pose, both footprints
        J_chain = per_pose @ (state.footstep_jacobians[-2] + state.footstep_jacobians[-1])
        return values, state.augment(np.zeros((values.size, state.nv)), J_chain)

    def step_sides(self, state: AugmentedState, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(margin - f, +inf)``: a step aims ``margin`` inside the bounds (judged at 0)."""
        return self.stance.margin - f, np.full(f.size, np.inf)

    def shortfall(self, state: AugmentedState) -> float:
        """How far the state's stance is from allowing the grasp [m or rad] (0: it does)."""
        return max(0.0, -float(np.min(self.evaluate(state)[0])))

    def _describe(self) -> str:
        return f"{self.stance}, reach point {np.round(self.reach, 3).tolist()} m"
