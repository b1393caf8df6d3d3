"""The controller's tracking tasks: Jacobians and feedforward against finite differences."""

import numpy as np
import pinocchio as pin
import pytest

from locoman.control import robot_state
from locoman.errors import InvalidInput
from locoman.tasks.angular_momentum import AngularMomentumTask
from locoman.tasks.com import ComTask
from locoman.tasks.frame_pose import FramePoseTask

EPS = 1e-6


def numeric_jacobian(robot, task, q):
    columns = []
    for i in range(robot.nv):
        dv = np.zeros(robot.nv)
        dv[i] = EPS
        plus = task.error(robot_state(robot, robot.integrate(q, dv)))
        minus = task.error(robot_state(robot, robot.integrate(q, -dv)))
        columns.append((plus - minus) / (2 * EPS))
    return np.column_stack(columns)


def frame_task(robot, q):
    task = FramePoseTask(robot, "right_sole")
    target = pin.SE3(pin.rpy.rpyToMatrix(0.1, -0.2, 0.3), np.array([0.1, -0.1, 0.05]))
    task.set_target(target, velocity=np.array([0.2, -0.1, 0.3, 0.5, -0.4, 0.8]))
    return task


@pytest.mark.parametrize("seed", [0, 1])
def test_frame_pose_jacobian(robot, random_q, seed):
    q = random_q(seed)
    task = frame_task(robot, q)
    e, J = task.evaluate(robot_state(robot, q))
    assert e.shape == (6,) and J.shape == (6, robot.nv)
    np.testing.assert_allclose(J, numeric_jacobian(robot, task, q), atol=1e-6)


def test_frame_pose_target_rate_is_the_error_rate_of_the_moving_target(robot, random_q):
    q = random_q(2)
    task = frame_task(robot, q)
    state = robot_state(robot, q)
    rate = task.target_rate(state)
    target, twist = pin.SE3(task.rotation, task.position), task.velocity.copy()

    def error_after(dt):
        moved = pin.SE3(
            pin.exp3(twist[3:] * dt) @ target.rotation, target.translation + twist[:3] * dt
        )
        task.set_target(moved, velocity=twist)
        return task.error(state)

    np.testing.assert_allclose(rate, (error_after(EPS) - error_after(-EPS)) / (2 * EPS), atol=1e-6)


def test_com_task(robot, random_q):
    q = random_q(3)
    task = ComTask(target=np.array([0.1, 0.0, 0.8]))
    task.set_target(np.array([0.1, 0.0, 0.8]), velocity=np.array([0.3, 0.1, 0.0]))
    e, J = task.evaluate(robot_state(robot, q))
    np.testing.assert_allclose(e, robot.com(q) - [0.1, 0.0, 0.8], atol=1e-12)
    np.testing.assert_allclose(J, numeric_jacobian(robot, task, q), atol=1e-6)
    np.testing.assert_allclose(task.target_rate(robot_state(robot, q)), [-0.3, -0.1, 0.0])


def test_angular_momentum_rows_give_the_centroidal_angular_momentum(robot, random_q):
    q = random_q(4)
    v = np.random.default_rng(4).normal(0.0, 0.5, robot.nv)
    task = AngularMomentumTask(robot)
    J = task.jacobian(robot_state(robot, q))
    h = pin.computeCentroidalMomentum(robot.model, robot.model.createData(), q, v)
    np.testing.assert_allclose(J @ v * robot.mass, h.angular, atol=1e-9)
    task.set_target(np.array([1.0, 2.0, 3.0]))
    np.testing.assert_allclose(
        task.target_rate(robot_state(robot, q)), -np.array([1, 2, 3]) / robot.mass
    )
    assert np.all(task.error(robot_state(robot, q)) == 0)


def test_bad_targets_are_refused(robot):
    task = FramePoseTask(robot, "left_sole")
    with pytest.raises(InvalidInput, match=r"must be a pinocchio\.SE3"):
        task.set_target(np.eye(4))
    with pytest.raises(InvalidInput, match="velocity must be 6 finite numbers"):
        task.set_target(pin.SE3.Identity(), velocity=np.zeros(3))
    with pytest.raises(InvalidInput, match="CoM velocity must be 3 finite numbers"):
        ComTask().set_target(np.zeros(3), velocity=[np.nan, 0, 0])
