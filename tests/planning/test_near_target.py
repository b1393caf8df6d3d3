"""A target nearer than the nominal reach, planned from the stance (docs/reliability.md class
37): the plan steps back or not at all; it does not turn the robot round."""

from __future__ import annotations

import pytest

from locoman.geometry import stance_midpoint, wrap_angle
from locoman.planning.step_bound import fewest_steps


@pytest.mark.parametrize(
    ("target", "hand"),
    [
        ((0.25, 0.0, 1.0), "both"),  # the balloon landing just short of the stance's reach
        ((0.28, 0.05, 1.0), "both"),
        ((0.2, -0.25, 0.9), "right"),
        ((0.4, -0.2, 0.1), "right"),  # a ball at the feet, nearer than the bent-over reach
    ],
)
def test_a_target_nearer_than_the_reach_needs_a_short_plan_facing_it(planner, target, hand):
    # Before: 12 steps turning 2.4 rad for the balloon's two targets (the goal stance on the
    # target's far side, facing back), 4 and 3 steps for the others.
    plan = planner.plan(target, hand=hand)
    assert plan.reached, plan.reason
    start = stance_midpoint(plan.footsteps[0].pose, plan.footsteps[1].pose)
    final = stance_midpoint(plan.footsteps[-1].pose, plan.footsteps[-2].pose)
    assert plan.steps <= fewest_steps(start, final, planner.step_limits.limits_left) + 1
    assert all(abs(wrap_angle(f.yaw)) < 0.35 for f in plan.footsteps)
    assert plan.steps <= 2
