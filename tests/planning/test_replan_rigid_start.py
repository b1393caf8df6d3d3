"""A full replan starts from the current plan moved rigidly to the target when it can be
(`Replanner._rigid_start`): a goal the moved plan reaches is reached at once, with the frozen
replan's footsteps and posture, and every constraint of the full planner holds there."""

import numpy as np
import pytest
from independent_check import check_plan

from locoman.planning import Replanner

BALL = np.array([2.0, 0.0, 0.10])
DRAWS = 10  # random goal changes per number of steps landed


@pytest.fixture(scope="module")
def plan(planner):
    plan = planner.plan(BALL, hand="right")
    assert plan.reached
    return plan


def _walked(planner, plan, strategy, steps):
    """A replanner on ``plan`` after ``steps`` steps landed where planned."""
    replanner = Replanner(planner, plan, strategy=strategy)
    for f in plan.footsteps[2 : 2 + steps]:
        replanner.on_step_landed(f.side, (f.x, f.y, f.yaw))
    return replanner


@pytest.mark.parametrize("steps", [0, 2])
def test_a_goal_the_moved_plan_reaches_is_reached_at_once(planner, plan, steps):
    rng = np.random.default_rng(12 + steps)
    followed = 0
    for _ in range(DRAWS):
        angle, change = rng.uniform(0.0, 2 * np.pi), rng.uniform(0.01, 0.2)
        target = BALL + change * np.array([np.cos(angle), np.sin(angle), 0.0])
        frozen = _walked(planner, plan, "frozen", steps)
        frozen.set_target(target)
        rigid = frozen.replan(fewer=False)
        if rigid.status != "reached" or rigid.plan.steps != frozen.plan.steps:
            continue  # the moved plan does not reach: the full replan starts as before
        followed += 1
        full = _walked(planner, plan, "full", steps)
        full.set_target(target)
        result = full.replan(fewer=False)
        assert result.status == "reached", result.reason
        assert check_plan(result.plan.to_dict(), target) == []
        if result.plan.steps < rigid.plan.steps:
            continue  # the planner then found a step less: a better plan
        assert result.plan.steps == rigid.plan.steps
        got = np.array([[f.x, f.y, f.yaw] for f in result.plan.footsteps])
        want = np.array([[f.x, f.y, f.yaw] for f in rigid.plan.footsteps])
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
        np.testing.assert_allclose(result.plan.final_q, rigid.plan.final_q, rtol=0, atol=1e-9)
    assert followed >= DRAWS // 2  # the class is exercised
