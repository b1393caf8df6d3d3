"""PlaCo's `WalkPatternGenerator` planning the footsteps of ``locoman bench walking``.

PlaCo (Rhoban, C++) plans a walk from its supports: the CoM by a jerk QP over the LIPM on a
coarse grid (its default, 10 timesteps per single support: 0.07 s here), then splines for the
CoM and the feet. It is given locoman's footsteps (the two starting feet, then the plan), the
same single (0.7 s), double (0.1 s) and final double (1.0 s) supports, which PlaCo rounds to
its grid (0.07 and 0.98 s; its first double support is as long as its last), the same CoM
height and sole size, and its default horizon (100 timesteps). Its `HumanoidRobot` needs
frames ``left_foot``, ``right_foot`` and ``trunk`` (`placo_model.placo_humanoid`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from locoman.bench.placo_model import placo_humanoid
from locoman.geometry import Footstep
from locoman.robots import Robot
from locoman.walking import StepTiming


class PlacoWalk:
    """PlaCo set up to plan ``steps`` from the feet ``left`` and ``right`` with the supports of
    ``timing`` at CoM height ``zc`` [m]; each call plans once (supports made, then
    `WalkPatternGenerator.plan`) and returns its wall and CPU times [ms].

    Raises ImportError without placo.
    """

    def __init__(
        self,
        robot: Robot,
        left: Footstep,
        right: Footstep,
        steps: Sequence[Footstep],
        *,
        zc: float,
        timing: StepTiming,
    ):
        import placo

        self._placo = placo
        model = placo_humanoid(robot)
        p = placo.HumanoidParameters()
        single = timing.single_support
        p.single_support_duration = single
        p.double_support_ratio = timing.double_support / single
        p.startend_double_support_ratio = timing.final_double_support / single
        p.walk_com_height = zc
        p.feet_spacing = float(np.hypot(left.x - right.x, left.y - right.y))
        p.foot_length, p.foot_width = robot.description.sole.length, robot.description.sole.width
        self._parameters = p
        self._generator = placo.WalkPatternGenerator(model, p)
        self._footsteps = [self._footstep(step) for step in (left, right, *steps)]
        self._com = np.array([0.5 * (left.x + right.x), 0.5 * (left.y + right.y), zc])
        self.supports = 0
        self.duration = 0.0  # [s] of the last walk planned

    def __call__(self) -> None:
        """Plan the walk once (the caller times it)."""
        supports = self._placo.FootstepsPlanner.make_supports(
            self._footsteps, 0.0, True, self._parameters.has_double_support(), True
        )
        trajectory = self._generator.plan(supports, self._com, 0.0)
        self.supports, self.duration = len(supports), float(trajectory.t_end)

    def _footstep(self, step: Footstep) -> Any:
        """A PlaCo footstep of the sole's size at ``step``'s sole centre pose."""
        p = self._parameters
        footstep = self._placo.Footstep(p.foot_width, p.foot_length)
        footstep.side = getattr(self._placo.HumanoidRobot_Side, step.side)
        frame = np.eye(4)
        c, s = np.cos(step.yaw), np.sin(step.yaw)
        frame[:2, :2] = [[c, -s], [s, c]]
        frame[:2, 3] = step.x, step.y
        footstep.frame = frame
        return footstep
