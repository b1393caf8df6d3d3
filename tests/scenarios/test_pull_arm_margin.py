"""The holding arm keeps a margin from its joint limits through the door's pull
(`PullPhase`, `WholeBodyController.keep_off_limits`; docs/reliability.md class 75).

Before: the pull's stand-up lowers the body to the walking height (the base 12 cm down from the
reach's posture) with the palm on the handle, and `R_SHOULDER_R` went onto its limit and
stayed there through the first segment's steps, with no room left to move that way (an IK
of the arm alone keeps 0.08 rad there). The soles' slide in MuJoCo is not this (class 76)."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.control.controller import WholeBodyController
from locoman.errors import InvalidInput
from locoman.robots import Robot
from locoman.robots.joint_margin import limits_with_margin
from locoman.scenarios import DoorScenario, make_simulator, run
from locoman.scenarios.phases.pull import ARM_MARGIN
from locoman.scenarios.settings import RunSettings


def _arm_margins(robot: Robot, q: np.ndarray, arm: tuple[str, ...]) -> np.ndarray:
    """(n,) each sample's smallest distance of the ``arm``'s joints to their limits [rad]."""
    idx = np.array([robot.q_index(j) for j in arm])
    joints = q[:, idx]
    return np.minimum(
        joints - robot.lower_limits[idx - 7], robot.upper_limits[idx - 7] - joints
    ).min(1)


def test_the_margin_shrinks_the_chosen_joints_only_and_keeps_the_start_inside():
    robot = Robot()
    q = robot.half_sitting()
    sr = robot.q_index("R_SHOULDER_R")
    q[sr] = robot.upper_limits[sr - 7] - 0.03  # nearer its limit than the margin
    lower, upper = limits_with_margin(
        robot, robot.lower_limits, robot.upper_limits, ("R_SHOULDER_R", "R_ELBOW_P"), 0.1, q
    )
    ep = robot.q_index("R_ELBOW_P") - 7
    assert upper[sr - 7] == pytest.approx(q[sr])  # no nearer than it stands
    assert lower[sr - 7] == pytest.approx(robot.lower_limits[sr - 7] + 0.1)
    assert (lower[ep], upper[ep]) == pytest.approx(
        (robot.lower_limits[ep] + 0.1, robot.upper_limits[ep] - 0.1)
    )
    others = np.ones(lower.size, dtype=bool)
    others[[sr - 7, ep]] = False
    assert np.array_equal(lower[others], robot.lower_limits[others])
    assert np.array_equal(upper[others], robot.upper_limits[others])
    with pytest.raises(InvalidInput, match="non-negative"):
        limits_with_margin(robot, lower, upper, ("R_ELBOW_P",), -0.1, q)


def test_the_controller_keeps_the_arm_off_its_limits_and_lets_go_again():
    robot = Robot()
    controller = WholeBodyController(robot, hand="right", law="hqp")
    arm = robot.description.groups["right_arm"]
    controller.keep_off_limits(arm, ARM_MARGIN, robot.half_sitting())
    limits = controller.law.limits  # type: ignore[attr-defined]
    idx = np.array([robot.q_index(j) for j in arm]) - 7
    assert np.all(limits.lower[idx] >= robot.lower_limits[idx] + ARM_MARGIN - 1e-12)
    assert np.all(limits.upper[idx] <= robot.upper_limits[idx] - ARM_MARGIN + 1e-12)
    controller.keep_off_limits((), None)
    assert np.array_equal(limits.lower, robot.lower_limits)
    assert np.array_equal(limits.upper, robot.upper_limits)


def test_the_kinematic_pull_keeps_the_holding_arm_its_margin_from_its_limits():
    """The default door in the kinematic simulator (its configuration is the controller's):
    from the stand-up's start to the end, the right arm's joints stay `ARM_MARGIN` inside
    their limits (before: `R_SHOULDER_R` on its limit from the stand-up on), the door opens
    and the hand ends on the handle."""
    robot, scenario = Robot(), DoorScenario()
    sim = make_simulator("kinematic", robot, scenario)
    result = run(scenario, sim, sim_name="kinematic")
    assert result.success, result.reason
    pulls = [r for r in result.replans if r.reason == "door turned"]
    stand_up = pulls[0].t - RunSettings().control.reach_duration
    trace = result.trace
    pull = trace.t >= stand_up
    margins = _arm_margins(robot, trace.q[pull], robot.description.groups["right_arm"])
    assert margins.min() >= ARM_MARGIN - 1e-6
    assert result.task_error < 0.01
