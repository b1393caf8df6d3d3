"""A released hand holds where it is; a posture reference moving along a path is tracked.

Sweep ball seed 5, run 20 (docs/reliability.md, the stand-up class): the stand-up restarted the
posture task toward the standing posture, 1.4 rad off, from activation 0 (its rows then only
keep the previous velocities), and ramped the hand out toward a goal that had rolled 6 cm on;
the back knee ran to its limit in 1.2 s and the robot fell.
"""

import numpy as np
import pytest

from locoman.control import WholeBodyController, standing_configuration
from locoman.errors import InvalidInput
from locoman.tasks.posture import PostureTask
from locoman.walking import Footstep, PatternGenerator

COM = np.array([0.0, 0.0, 0.78])


def _standing(robot):
    left, right = Footstep("left", 0.0, 0.096), Footstep("right", 0.0, -0.096)
    generator = PatternGenerator(left, right, zc=0.78)
    q = standing_configuration(robot, robot.half_sitting(), com=COM)
    return generator.sample(), q


def _palm(robot, q, side="right"):
    return robot.frame_placement(robot.palm_frame(side), q).translation


def test_the_posture_feedforward_is_the_rate_of_its_error_at_fixed_q(robot, random_q):
    q, reference = random_q(1), random_q(2)
    rate = np.random.default_rng(3).normal(0.0, 0.5, robot.nv - 6)
    task = PostureTask(robot, weight=0.7)
    task.set_target(reference, rate=rate)
    h = 1e-6
    moved = robot.integrate(reference, h * np.concatenate([np.zeros(6), rate]))
    e0 = 0.7 * robot.difference(reference, q)[6:]
    e1 = 0.7 * robot.difference(moved, q)[6:]
    np.testing.assert_allclose(task.target_rate(None), (e1 - e0) / h, atol=1e-5)
    task.set_target(reference)  # no rate: a still reference
    np.testing.assert_allclose(task.target_rate(None), 0.0)
    with pytest.raises(InvalidInput, match=f"posture rate must be {robot.nv - 6} finite numbers"):
        task.set_target(reference, rate=np.zeros(3))


def test_a_released_hand_leaves_the_stack_and_no_longer_pulls_toward_its_target(robot):
    """The hand, on its way to a target 15 cm ahead, is released: it is out of the stack at
    once and the palm stops (before, ramped out over 0.5 s, it went on toward it by 2.8 cm)."""
    sample, q = _standing(robot)
    controller = WholeBodyController(robot, law="hqp", ramp=0.5)
    controller.set_posture(q)
    start = _palm(robot, q)
    goal = start + np.array([0.15, 0.0, 0.0])
    controller.set_hand_target(goal)
    for _ in range(120):  # 0.6 s: the hand has entered and moves toward the goal
        controller.track(sample)
        q = controller.step(q).q_des
    released = _palm(robot, q)
    assert np.dot(released - start, (goal - start) / 0.15) > 0.05  # [m]: well on its way
    controller.release_hand()
    toward = []
    for _ in range(100):  # 0.5 s
        controller.track(sample)
        out = controller.step(q)
        q = out.q_des
        toward.append(np.dot(_palm(robot, q) - released, (goal - start) / 0.15))
    assert not out.hand_active and out.errors["hand"] == np.inf
    assert max(toward) < 0.01  # [m]
