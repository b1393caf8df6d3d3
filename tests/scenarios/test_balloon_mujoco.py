"""The default balloon in MuJoCo, seen through the robot's cameras: caught in the world."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.robots import SIDES, Robot
from locoman.scenarios import make_scenario, make_simulator, run
from locoman.sim import MujocoSim


@pytest.mark.slow
def test_the_camera_run_catches_the_drifting_balloon_in_mujoco():
    robot = Robot()
    scenario = make_scenario("balloon")
    sim = make_simulator("mujoco", robot, scenario)
    assert isinstance(sim, MujocoSim)
    result = run(scenario, sim, sim_name="mujoco", perception="camera")
    assert result.success, result.reason
    assert not result.fell
    q = sim.q_measured()
    left, right = (robot.frame_placement(robot.palm_frame(s), q).translation for s in SIDES)
    balloon = sim.object_state("balloon").position  # MuJoCo's body, where the flight put it
    assert np.linalg.norm(balloon - 0.5 * (left + right)) <= 0.05
    assert balloon[1] > 0.3  # drifted by the wind
    seen = [u for u in result.perception_updates if u.estimate.position is not None]
    assert seen and any(u.in_view for u in seen)  # the estimate came from the images
    assert any(r.reason == "target moved" for r in result.replans[1:])
