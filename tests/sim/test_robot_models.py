"""MuJoCo models of Talos and G1 built from their profiles: one servo per unlocked joint with
the profile's gains and torque limits, and the robot stands at half-sitting."""

import mujoco
import numpy as np
import pytest

from locoman.robots import Robot
from locoman.sim import MujocoSim


@pytest.mark.slow
@pytest.mark.parametrize("name", ["talos", "g1"])
def test_model_from_the_profile_stands(name, cache_dir):
    robot = Robot.load(name)
    sim = MujocoSim(robot, [], cache_dir=cache_dir)
    model = sim.model
    assert model.nu == len(robot.actuated_joint_names)
    legs = robot.description.servos["legs"]
    for joint in robot.description.groups["legs"]:
        a = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, joint)
        assert model.actuator_gainprm[a, 0] == pytest.approx(legs.kp)
        effort = robot.model.effortLimit[robot.v_index(joint)]
        limit = effort * robot.description.torque_limit_scale
        np.testing.assert_allclose(model.actuator_forcerange[a], [-limit, limit])
    q = robot.half_sitting()
    sim.reset(q)
    for _ in range(200):  # 1 s
        status = sim.step(q)
    assert not status.fallen
    assert sim.base_height == pytest.approx(q[2], abs=0.01)
    zmp = sim.zmp()
    assert zmp is not None and np.linalg.norm(zmp[:2]) < 0.01  # between the feet
