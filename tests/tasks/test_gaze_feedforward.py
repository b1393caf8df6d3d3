"""The gaze's feedforward of a moving target (`GazeTask.target_rate`): the change of its error
as the target moves, the robot still, by finite differences."""

import numpy as np

from locoman.planning.augmented import AugmentedRobot
from locoman.planning.chain import FootstepChain
from locoman.tasks import GazeTask


def test_the_target_rate_is_the_errors_change_as_the_target_moves(robot):
    chain = FootstepChain(
        support=np.array([0.0, 0.096, 0.0]), other=np.array([0.0, -0.096, 0.0]), support_side="left"
    )
    aug = AugmentedRobot(robot, chain)
    rng = np.random.default_rng(78)
    for _ in range(5):
        q = robot.half_sitting()
        q[7:] += rng.uniform(-0.2, 0.2, robot.nv - 6)
        state = aug.state(q, np.zeros(0))
        gaze = state.placement(robot.frame_id("gaze"))
        offset = rng.uniform(-0.5, 0.5, 3) + np.array([0.0, 0.0, 1.0])  # ahead of the cameras
        target = gaze.translation + gaze.rotation @ offset
        velocity = rng.uniform(-0.5, 0.5, 3)
        task = GazeTask(robot, target=target)
        task.set_target(target, velocity)
        h = 1e-6
        ahead = GazeTask(robot, target=target + h * velocity).error(state)
        behind = GazeTask(robot, target=target - h * velocity).error(state)
        np.testing.assert_allclose(task.target_rate(state), (ahead - behind) / (2 * h), atol=1e-8)
        task.set_target(target)  # still again: no feedforward
        np.testing.assert_array_equal(task.target_rate(state), 0.0)
