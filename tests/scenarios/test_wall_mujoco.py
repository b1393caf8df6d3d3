"""The wall scenario in MuJoCo on its acceptance options (noisy perception, frozen replanning):
the frozen replans follow the sighted ball (its estimated height a few millimetres off the
assumed one), and the palm ends on the ball behind the wall, judged in the simulated world."""

import numpy as np

from locoman.planning import FootstepPlanner
from locoman.robots import Robot
from locoman.scenarios import make_simulator, run
from locoman.scenarios.wall import WallScenario


def test_the_mujoco_robot_walks_around_the_wall_and_reaches_the_hidden_ball():
    robot = Robot()
    scenario = WallScenario()
    sim = make_simulator("mujoco", robot, scenario)
    result = run(scenario, sim, sim_name="mujoco", perception="noisy", replan="frozen")
    assert result.success, result.reason
    assert result.task_error < scenario.tolerance  # the palm on the ball's top, in the world
    sighted = [r for r in result.replans if r.t > 0 and "target moved" in r.reason]
    assert sighted and all(r.accepted for r in sighted)  # the frozen replans follow the ball
    (grown,) = scenario.obstacles()
    sole = FootstepPlanner(robot).sole
    clearances = [
        grown.clearance(np.array([f.x, f.y, f.yaw]), sole)[0] for f in result.footsteps_executed
    ]
    assert min(clearances) > 0.0  # the physical soles landed off the grown wall
