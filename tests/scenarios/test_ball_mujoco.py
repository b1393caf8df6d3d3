"""The ball at 2 m in MuJoCo (ideal perception): one run, then 3 s holding the ball."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from locoman.robots import Robot
from locoman.scenarios import RunResult, make_scenario, make_simulator, run
from locoman.sim import MujocoSim

HAND_TOLERANCE = 0.02  # [m]
HOLD = 3.0  # [s]


@dataclass(frozen=True)
class MujocoBall:
    result: RunResult
    fell_after: bool  # fallen during the HOLD seconds after the run


@pytest.fixture(scope="module")
def mujoco_ball() -> MujocoBall:
    robot = Robot()
    scenario = make_scenario("ball")
    sim = make_simulator("mujoco", robot, scenario)
    assert isinstance(sim, MujocoSim)
    result = run(scenario, sim, sim_name="mujoco")
    q_hold = sim.q_measured()
    end = sim.time + HOLD
    while sim.time < end - 1e-9 and not sim.status.fallen:
        sim.step(q_hold)
    return MujocoBall(result, sim.status.fallen)


def test_the_robot_walks_to_the_ball_without_falling(mujoco_ball: MujocoBall) -> None:
    assert not mujoco_ball.result.fell
    assert len(mujoco_ball.result.footsteps_executed) > 2


def test_the_palm_reaches_the_grasp_point_and_grasps(mujoco_ball: MujocoBall) -> None:
    assert mujoco_ball.result.task_error < HAND_TOLERANCE
    assert mujoco_ball.result.grasped


def test_the_robot_still_stands_3_s_later(mujoco_ball: MujocoBall) -> None:
    assert not mujoco_ball.fell_after
