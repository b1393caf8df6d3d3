"""Planning with both hands: the palms around the target, across the final stance."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from locoman import cli
from locoman.control.state import robot_state
from locoman.errors import InvalidInput
from locoman.planning import FootstepPlanner
from locoman.robots import SIDES, Robot
from locoman.tasks.both_hands import DEFAULT_SPACING, BothHandsTask


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def _palms(robot: Robot, q: np.ndarray) -> list[np.ndarray]:
    robot.forward(q)
    return [robot.data.oMf[robot.frame_id(robot.palm_frame(s))].translation.copy() for s in SIDES]


def test_the_task_is_zero_at_half_sitting_around_the_palms_midpoint(robot):
    left, right = _palms(robot, robot.half_sitting())
    spacing = float(np.linalg.norm(left - right))
    task = BothHandsTask(robot, target=0.5 * (left + right), spacing=spacing)
    state = robot_state(robot, robot.half_sitting())
    np.testing.assert_allclose(task.error(state), 0.0, atol=1e-9)
    task.set_target(0.5 * (left + right) + np.array([0.1, 0.0, 0.0]))
    np.testing.assert_allclose(task.error(state), np.tile([-0.1, 0.0, 0.0], 2), atol=1e-9)


@pytest.mark.parametrize("target", [(1.2, 0.3, 1.0), (1.0, -0.4, 0.9)])
def test_a_two_hand_plan_puts_the_palms_around_the_target_across_its_stance(robot, target):
    plan = FootstepPlanner(robot).plan(np.array(target), hand="both")
    assert plan.reached, plan.reason
    assert plan.hand == "both" and plan.steps >= 2
    left, right = _palms(robot, plan.final_q)
    assert np.linalg.norm(0.5 * (left + right) - target) < 1e-3
    assert np.linalg.norm(left - right) == pytest.approx(DEFAULT_SPACING, abs=2e-3)
    heading = np.mean([f.yaw for f in plan.footsteps[-2:]])
    across = (left - right) / np.linalg.norm(left - right)
    assert across @ [-math.sin(heading), math.cos(heading), 0.0] > 0.999  # left palm on the left


def test_two_hands_take_no_orientation(robot):
    with pytest.raises(InvalidInput, match="a two-hand target takes no palm orientation"):
        FootstepPlanner(robot).plan(np.array([1.0, 0.0, 1.0]), hand="both", orientation="palm_down")


def test_the_plan_command_plans_with_both_hands(tmp_path):
    out = tmp_path / "plan.json"
    code = cli.main(["plan", "--target", "1.2", "0.3", "1.0", "--hand", "both", "--json", str(out)])
    assert code == cli.EXIT_OK
    plan = json.loads(out.read_text())
    assert plan["hand"] == "both" and plan["status"] == "reached" and plan["hand_error"] < 1e-3
