"""How far a contender's velocity is from the lexicographic optimum of locoman's stack.

A weighted law (pink, mink, PlaCo's soft tasks) trades its tasks off against each other; its
velocity ``v`` at a configuration ``q`` is measured in locoman's problem at that ``q``: the
full stack's levels as the exact law solves them (`WholeBodyController` with the ``hqp`` law
and the same targets: its rows, and its rates, bounded by its loop gain below the first two
levels), solved by the general cascade (`locoman.hqp.solve_equalities`). Each
level's gap is ``(v_i - r_i) / max(r_i, 1e-6)`` with ``v_i = |J_i v - rate_i|^2`` and ``r_i``
the reference's, as `locoman.bench.control` measures the laws; the bounds (joint position and
velocity limits as the exact law has them) are the excess of ``v`` beyond them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import numpy as np

from locoman.control import WholeBodyController
from locoman.control.hqp_law import HqpLaw
from locoman.errors import HqpError
from locoman.hqp import solve_equalities
from locoman.robots import Robot
from locoman.walking import WalkSample


@dataclass(frozen=True)
class TickGaps:
    """One tick's comparison. levels: gap of each level by name (nan when the reference
    failed on the tick); bound_excess: largest excess of ``v`` beyond its bounds [m/s, rad/s]."""

    levels: dict[str, float]
    bound_excess: float


class LevelGaps:
    """locoman's stack, aimed each tick at the contender's targets, as the measure of its
    velocities; ``posture``: the posture reference (nq,)."""

    def __init__(self, robot: Robot, posture: np.ndarray):
        self.controller = WholeBodyController(robot, law="hqp", posture_threshold=1e3)
        self.controller.set_posture(posture)
        self.law = cast(HqpLaw, self.controller.law)

    def __call__(
        self, sample: WalkSample, target: np.ndarray, q: np.ndarray, v: np.ndarray
    ) -> TickGaps:
        """The gaps of ``v`` (nv,) at ``q`` (nq,) on the tick aiming at ``sample`` with the palm
        and gaze on ``target`` (3,) [m]."""
        controller = self.controller
        controller.set_gaze_target(target)
        controller.set_hand_target(target)
        controller.track(sample)
        controller.step(q)
        J, rate, sizes, names, lb, ub = self.law.problem
        excess = float(np.max(np.maximum(np.maximum(lb - v, v - ub), 0.0)))
        try:
            reference = solve_equalities(J, rate, sizes, names, lb, ub, backend="cascade")
        except HqpError:
            return TickGaps({name: float("nan") for name in names}, excess)
        residual = J @ v - rate
        ends = np.cumsum(sizes)
        gaps = {}
        for name, end, size, r in zip(names, ends, sizes, reference.level_violations, strict=True):
            d = residual[end - size : end]
            gaps[name] = (float(d @ d) - r) / max(r, 1e-6)
        return TickGaps(gaps, excess)
