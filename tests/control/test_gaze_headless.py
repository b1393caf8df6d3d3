"""A robot without neck joints keeps the gaze out of the controller (as the planner does):
only the trunk that carries its cameras would aim them. G1 walking to a ground ball with it
pitched its waist to the limit and the ZMP left its 6.8 cm sole (docs/robots.md)."""

import numpy as np
import pytest

from locoman.control import WholeBodyController, standing_configuration
from locoman.robots import Robot
from locoman.walking import PatternGenerator


@pytest.mark.slow
def test_g1_keeps_its_trunk_still_for_a_gaze_target_on_the_ground():
    robot = Robot.load("g1")
    assert not robot.description.groups["head"]
    left, right = robot.half_sitting_feet()
    height = robot.description.walking.com_height
    generator = PatternGenerator(left, right, zc=height)
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, height]))
    controller = WholeBodyController(robot, law="hqp", ramp=0.05)
    controller.set_posture(q)
    controller.set_gaze_target(np.array([0.6, -0.3, 0.1]))  # a ball on the ground, ahead
    torso = robot.group_v_indices("torso") + 1  # q indices of the waist joints
    start = q[torso].copy()
    for _ in range(200):  # 1 s
        controller.track(generator.sample())
        q = controller.step(q).q_des
        generator.tick()
    np.testing.assert_allclose(q[torso], start, atol=1e-6)
