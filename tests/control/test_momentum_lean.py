"""The angular momentum regulation against a torso that leans back to look up (the balloon,
docs/reliability.md class 3): the arms balance the swing leg, but do not mirror the lean."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from locoman.control import WholeBodyController
from locoman.control.standing import standing_configuration
from locoman.robots import Robot
from locoman.walking import PatternGenerator, walk_footsteps

HIGH = np.array([1.2, 0.0, 2.5])  # the balloon's release point, 0.7 rad above the cameras


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def _walk(robot: Robot, *, gaze: np.ndarray | None, momentum: bool = True) -> dict:
    """Walk 4 steps of 0.1 m with the full stack (HQP law) and the gaze on ``gaze``; the
    largest arm excursion from the posture [rad], waist pitch [rad] and |L_xy| [kg m^2/s]."""
    zc = robot.description.walking.com_height
    left, right = robot.half_sitting_feet()
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, zc]))
    q0 = q.copy()
    generator = PatternGenerator(left, right, zc=zc, steps=walk_footsteps(left, right, 4, dx=0.1))
    controller = WholeBodyController(robot, hand="both", law="hqp")
    controller.set_posture(q)
    controller.regulate_momentum(momentum)
    if gaze is not None:
        controller.set_gaze_target(gaze)
    arms = robot.group_v_indices("arms") + 1  # q index of a revolute joint: its v index + 1
    waist_p = robot.v_index("WAIST_P") + 1
    data = robot.model.createData()
    arm, lean, momenta = 0.0, 0.0, []
    while not generator.finished:
        controller.track(generator.sample())
        step = controller.step(q)
        q = step.q_des
        A = pin.computeCentroidalMap(robot.model, data, q)
        momenta.append(float(np.linalg.norm(np.asarray(A[3:5]) @ step.v)))
        arm = max(arm, float(np.max(np.abs(q[arms] - q0[arms]))))
        lean = min(lean, float(q[waist_p] - q0[waist_p]))
        generator.tick()
    return {"arm": arm, "lean": lean, "momentum": float(np.sqrt(np.mean(np.square(momenta))))}


def test_a_torso_leaning_back_to_look_up_does_not_spin_the_arms(robot):
    # Held at zero above the gaze, the momentum made the arms mirror the lean (2 rad and more
    # of shoulder travel, into their limits): the robot fell in still air.
    walk = _walk(robot, gaze=HIGH)
    assert walk["lean"] < -0.3  # the torso leans back to look up ...
    assert walk["arm"] < 0.5  # ... and the arms stay near their posture


def test_the_arms_still_balance_the_swing_leg(robot):
    on, off = _walk(robot, gaze=None), _walk(robot, gaze=None, momentum=False)
    assert on["momentum"] < 0.7 * off["momentum"]
