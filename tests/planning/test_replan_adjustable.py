"""`Replanner.adjustable`: whether a replan can change the plan without adding steps."""

import numpy as np
import pytest

from locoman.planning import FootstepPlanner, Replanner
from locoman.robots import Robot


@pytest.fixture(scope="module")
def setup():
    planner = FootstepPlanner(Robot())
    plan = planner.plan(np.array([2.0, 0.0, 0.2]))
    assert plan.reached and plan.steps >= 4
    return planner, plan


def walk_to_the_end(replanner: Replanner) -> list[bool]:
    """``adjustable`` after each step landed where planned, until none is left."""
    seen = []
    while len(replanner.plan.footsteps) > 2:
        f = replanner.plan.footsteps[2]
        replanner.on_step_landed(f.side, (f.x, f.y, f.yaw))
        seen.append(replanner.adjustable)
    return seen


def test_full_replanning_can_always_move_the_posture(setup):
    planner, plan = setup
    assert all(walk_to_the_end(Replanner(planner, plan, strategy="full")))


def test_a_frozen_posture_is_stuck_once_only_the_locked_and_the_last_link_are_left(setup):
    planner, plan = setup
    replanner = Replanner(planner, plan, strategy="frozen", locked=1)
    assert replanner.adjustable
    seen = walk_to_the_end(replanner)
    # k steps left after each landing: the first is locked, the last fixed by the final
    # stance, so a link is free only while more than two are left
    left = [plan.steps - i for i in range(1, plan.steps + 1)]
    assert seen == [k > 2 for k in left]
