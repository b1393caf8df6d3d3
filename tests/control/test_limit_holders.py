"""The controller's joint limit holders compose: each adds its own bounds, the tightest wins,
and releasing one restores what the others hold (`LimitHolders`,
`WholeBodyController.keep_knees_bent` and `keep_off_limits`).

Before: each of the two set the ``hqp`` law's whole limit set, so the knees kept bent lost
their bend as soon as an arm was kept off its limits, and releasing either gave the robot's
limits back to both."""

from __future__ import annotations

import re

import numpy as np
import pytest

from locoman.control.controller import WholeBodyController
from locoman.control.limit_holders import LimitHolders
from locoman.errors import InvalidInput
from locoman.robots import Robot
from locoman.robots.joint_margin import limits_with_margin
from locoman.robots.knees import bent_knee_limits


def _law_limits(controller: WholeBodyController) -> tuple[np.ndarray, np.ndarray]:
    limits = controller.law.limits  # type: ignore[attr-defined]
    return limits.lower.copy(), limits.upper.copy()


def test_the_knees_stay_bent_while_an_arm_is_kept_off_its_limits_and_after_it_is_let_go():
    robot = Robot()
    controller = WholeBodyController(robot, hand="right", law="hqp")
    q = robot.half_sitting()
    arm = robot.description.groups["right_arm"]
    lower, upper = robot.lower_limits, robot.upper_limits
    knees = bent_knee_limits(robot, lower, upper, 0.3, q)
    off = limits_with_margin(robot, lower, upper, arm, 0.1, q)
    controller.keep_knees_bent(0.3, q)
    controller.keep_off_limits(arm, 0.1, q)
    both = _law_limits(controller)
    assert np.array_equal(both[0], np.maximum(knees[0], off[0]))
    assert np.array_equal(both[1], np.minimum(knees[1], off[1]))
    controller.keep_off_limits((), None)  # the arm let go: the knees still bent
    assert all(map(np.array_equal, _law_limits(controller), knees))
    controller.keep_off_limits(arm, 0.1, q)
    controller.keep_knees_bent(None)  # the knees let go: the arm still off its limits
    assert all(map(np.array_equal, _law_limits(controller), off))
    controller.keep_off_limits((), None)
    assert all(map(np.array_equal, _law_limits(controller), (lower, upper)))
    assert controller.limit_holders.holders == ()


@pytest.mark.parametrize("seed", range(5))
def test_random_holders_compose_to_the_tightest_bound_whatever_the_order(seed: int):
    """Random holders, each narrowing a random set of joints about a random configuration
    inside the robot's limits (several configurations for some): the composed limits are
    each joint's tightest bound, keep every holder's configurations inside, and releasing
    the holders in a random order leaves each time the tightest of the ones left."""
    rng = np.random.default_rng(seed)
    robot = Robot()
    lower, upper = robot.lower_limits, robot.upper_limits
    q = robot.half_sitting()
    q[7:] = rng.uniform(lower, upper)  # one configuration every holder keeps inside
    holders = LimitHolders(lower, upper, robot.actuated_joint_names)
    held: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for k in range(int(rng.integers(2, 6))):
        joints = list(rng.choice(robot.actuated_joint_names, size=int(rng.integers(1, 12))))
        keep = [q]
        for _ in range(int(rng.integers(0, 3))):
            other = q.copy()
            other[7:] = rng.uniform(lower, upper)
            keep.append(other)
        margin = float(rng.uniform(0.0, 0.5))
        bounds = [limits_with_margin(robot, lower, upper, joints, margin, c) for c in keep]
        holders.hold(f"holder {k}", bounds)
        held[f"holder {k}"] = (
            np.min([b[0] for b in bounds], axis=0),
            np.max([b[1] for b in bounds], axis=0),
        )
    for name in rng.permutation(list(held)):
        low, up = holders.limits()
        expect_low = np.max([lower, *(b[0] for b in held.values())], axis=0)
        expect_up = np.min([upper, *(b[1] for b in held.values())], axis=0)
        assert np.array_equal(low, expect_low) and np.array_equal(up, expect_up)
        assert np.all(low <= q[7:]) and np.all(q[7:] <= up)
        holders.release(str(name))
        del held[str(name)]
    assert all(map(np.array_equal, holders.limits(), (lower, upper)))


def test_a_hold_that_leaves_a_joint_no_room_is_refused_with_the_joint_and_the_holders():
    robot = Robot()
    lower, upper = robot.lower_limits, robot.upper_limits
    holders = LimitHolders(lower, upper, robot.actuated_joint_names)
    i = robot.q_index("R_ELBOW_P") - 7
    low, up = lower.copy(), upper.copy()
    up[i] = lower[i] + 0.1
    holders.hold("near the lower", [(low, up)])
    high = lower.copy()
    high[i] = upper[i] - 0.1
    message = (
        "holder 'far' keeps R_ELBOW_P in [-0.1, 0] rad, outside [-2.531, -2.431] rad held by "
        "'near the lower'"
    )
    with pytest.raises(InvalidInput, match=re.escape(message)):
        holders.hold("far", [(high, upper.copy())])
    holders.hold("near the lower", [(high, upper.copy())])  # a holder replaces its own
    assert holders.limits()[0][i] == high[i]
    assert repr(holders) == "LimitHolders(32 joints, holders=['near the lower'])"
