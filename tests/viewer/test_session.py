"""The viewer's planning state: its plans are the planner's and the replanner's, a refused
target keeps the last safe plan, the ``plan:`` line."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.errors import UnknownChoice
from locoman.planning import FootstepPlanner, Replanner
from locoman.robots import Robot
from locoman.scenarios import RunSettings
from locoman.viewer.session import PlanSession


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def test_the_first_plan_and_the_replans_are_the_run_planners(robot: Robot) -> None:
    session = PlanSession(robot, "ball", target=(1.8, 0.2, 0.1))
    event = session.set_target(session.position)
    settings = RunSettings()
    planner = FootstepPlanner(
        robot,
        com_margin=settings.planner.com_margin,
        step_margin=settings.planner.step_margin,
    )
    top = np.array([1.8, 0.2, 0.2])  # the ball's top, where the run's palm goes
    plan = planner.plan(top, hand="right", obstacles=session.obstacles(session.position))
    assert event.accepted and event.plan is not None
    assert event.plan.footsteps == plan.footsteps
    replanner = Replanner(planner, plan, strategy="frozen")
    moved = np.array([2.1, 0.0, 0.1])
    replanner.set_target(moved + np.array([0.0, 0.0, 0.1]), obstacles=session.obstacles(moved))
    expected = replanner.replan()
    got = session.set_target(moved)
    assert got.accepted and got.plan is not None
    assert got.plan.footsteps == expected.plan.footsteps
    assert got.line().startswith(f"plan: reached {expected.plan.steps} steps ")
    assert got.line().endswith(" ms target 2.100 0.000 0.100")


def test_a_refused_target_keeps_the_last_safe_plan(robot: Robot) -> None:
    session = PlanSession(robot, "ball")
    kept = session.set_target(session.position).plan
    refused = session.set_target((2.0, 0.0, 1.5))  # frozen keeps the palm height
    assert not refused.accepted and refused.status == "unreachable"
    assert "palm height" in refused.reason
    assert refused.plan is kept and refused.steps == 0
    assert refused.line().startswith("plan: unreachable 0 steps ")
    session.set_strategy("full")  # the whole body may move: a higher target is reached
    higher = session.set_target((2.0, 0.0, 0.6))
    assert higher.accepted and higher.plan is not None
    assert np.linalg.norm(higher.plan.target - [2.0, 0.0, 0.7]) < 1e-9


def test_the_hand_and_strategy_are_checked(robot: Robot) -> None:
    session = PlanSession(robot, "ball")
    assert session.hands == ("left", "right")
    with pytest.raises(UnknownChoice, match="hand"):
        session.set_hand("both")
    with pytest.raises(UnknownChoice, match="replanning strategy"):
        session.set_strategy("timeout")
    left = session.set_hand("left")
    assert left.accepted and left.plan is not None and left.plan.hand == "left"
